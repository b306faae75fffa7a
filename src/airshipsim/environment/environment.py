"""The environment a vehicle flies in: atmosphere, gravity and wind, as one pytree."""

from __future__ import annotations

import equinox as eqx
import numpy as np

from airshipsim.environment.atmosphere import StandardAtmosphere
from airshipsim.environment.gravity import ConstantGravity
from airshipsim.environment.wind import SteadyWind, Wind

__all__ = ["Environment"]


class Environment(eqx.Module):
    """Atmosphere, gravity and wind models passed to ``derivatives``.

    Attributes
    ----------
    atmosphere : callable
        ``atmosphere(h) -> Air`` at geometric altitude ``h`` [m]; default US 1976.
    gravity : callable
        ``gravity(h) -> g`` [m/s^2] along NED down; default constant 9.80665 m/s^2.
    wind : Wind
        ``wind(t, p_n) -> (v_wind_n [m/s], a_wind_n [m/s^2])``; default calm air.
    """

    atmosphere: eqx.Module = eqx.field(default_factory=StandardAtmosphere)
    gravity: eqx.Module = eqx.field(default_factory=ConstantGravity)
    wind: Wind = eqx.field(default_factory=SteadyWind)

    @property
    def altitude_range(self) -> tuple[float, float]:
        """Geometric altitudes [m] where the atmosphere model is defined: the US 1976's
        ``[-2000, 86000]``, unbounded for a model that declares no ``altitude_range``."""
        lo, hi = getattr(self.atmosphere, "altitude_range", (-np.inf, np.inf))
        return float(lo), float(hi)
