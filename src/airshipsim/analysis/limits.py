"""Limits of each input of a model, read from its force models (for trim bounds)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from airshipsim.core.model import Model
    from airshipsim.forces.propulsion import Thruster

__all__ = ["input_limits"]


def _thruster_command_limits(f: Thruster) -> tuple[float, float]:
    if f.curve_command is not None:
        return float(f.curve_command[0]), float(f.curve_command[-1])
    hi = float(f.max_thrust)
    gain = float(f.reverse_gain)
    lo = float(f.min_thrust) / gain if gain > 0 and float(f.min_thrust) < 0 else 0.0
    return lo, hi


def input_limits(model: Model) -> dict[str, tuple[float, float]]:
    """``{input name: (lower, upper)}`` of the commands the force models accept.

    Thrust commands [N] between the reverse and forward limits (``Thruster.thrust``),
    vectoring angles [rad], rotor speeds ``[0, max_speed]`` [rad/s], control surfaces
    ``+-max_deflection`` [rad] (mixed elevator, rudder and aileron commands each within the
    surface limit), blowers, valves and payload releases ``[0, 1]``; every other input is
    unbounded. With a flight control, the limits are those of the positions passed through
    as inputs; its commands are unbounded (its components clip them).
    """
    from airshipsim.forces.aerodynamics.hull_fin import SurfaceAero
    from airshipsim.forces.propulsion import Rotor, Thruster

    names = model.position_names
    limits = {name: (-math.inf, math.inf) for name in names}
    for f in model.forces:
        if isinstance(f, Thruster):
            limits[names[f.input_index]] = _thruster_command_limits(f)
            if f.vector_index is not None:
                lo, hi = np.asarray(f.vector_limits, dtype=float)
                limits[names[f.vector_index]] = (float(lo), float(hi))
        elif isinstance(f, Rotor):
            limits[names[f.speed_index]] = (0.0, float(f.max_speed))
        elif isinstance(f, SurfaceAero):
            limit = float(np.max(np.asarray(f.max_deflection)))
            for i in range(*f.input_slice):
                limits[names[i]] = (-limit, limit)
    for name in names:
        if name.startswith(("blower_", "valve_", "release_")):
            limits[name] = (0.0, 1.0)
    return {name: limits.get(name, (-math.inf, math.inf)) for name in model.input_names}
