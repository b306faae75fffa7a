"""``[[aerodynamics]] model = "polynomial"``: force and moment coefficients as polynomials in
the angle of attack and sideslip, in velocity (wind) or body axes, with linear rate damping.

The force model is ``forces/aerodynamics/polynomial.py`` (conventions in its docstring). In a
vehicle file each channel is a list of terms ``[coefficient, power of alpha, power of beta]``
(or inline tables ``{ coefficient = c, alpha = i, beta = j }``, missing powers 0)::

    [[aerodynamics]]
    model = "polynomial"
    axes = "velocity"                 # channels D, S, L, M1, M2, M3; "body": X, Y, Z, M1..M3
    reference_area = 0.25             # [m^2]
    reference_length = 1.0            # [m]; 1 m: moment coefficients are lengths [m]
    damping = [-0.0503, -0.0264, -0.0137]   # K [N m s], diagonal or 3x3: M = K omega
    v_min = 0.05                      # [m/s]: the coefficient terms fade out below
    [aerodynamics.coefficients]
    D = [[0.2425, 0, 0], [4.4195, 2, 0], [7.5080, 0, 2]]   # 0.2425 + 4.4195 a^2 + 7.508 b^2
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from airshipsim.forces.aerodynamics.polynomial import DAMPING_AXES, MAX_POWER, POLYNOMIAL_CHANNELS
from airshipsim.vehicle.validation import SpecError, as_choice, as_float, as_matrix, as_vector3

__all__ = ["PolynomialAerodynamics"]


_T = "aerodynamics"


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


def _power(key: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise SpecError(_T, key, f"powers must be integers, got {value!r}")
    if not 0 <= int(value) <= MAX_POWER:
        raise SpecError(_T, key, f"powers must be within 0..{MAX_POWER}, got {value}")
    return int(value)


def _term(channel: str, i: int, term: object) -> tuple[float, int, int]:
    """One term as ``(coefficient, power of alpha, power of beta)``."""
    key = f"coefficients.{channel}[{i}]"
    if isinstance(term, dict):
        unknown = sorted(set(term) - {"coefficient", "alpha", "beta"})
        if unknown or "coefficient" not in term:
            raise SpecError(
                _T, key, "a term table needs `coefficient` and optional `alpha`, `beta` powers"
            )
        c, a, b = term["coefficient"], term.get("alpha", 0), term.get("beta", 0)
    elif isinstance(term, tuple | list) and len(term) == 3:
        c, a, b = term
    else:
        raise SpecError(
            _T, key, f"a term is [coefficient, power of alpha, power of beta], got {term!r}"
        )
    return (as_float(_T, key, c), _power(key, a), _power(key, b))


@dataclass(frozen=True)
class PolynomialAerodynamics:
    """``[[aerodynamics]] model = "polynomial"``: polynomial coefficients in alpha and beta.

    Attributes
    ----------
    reference_area : float
        S [m^2], > 0.
    coefficients : dict
        ``{channel: [(c, i, j), ...]}``: the coefficient of that channel is
        ``sum c alpha^i beta^j`` (alpha, beta in rad). Channels ``D, S, L, M1, M2, M3``
        (``axes = "velocity"``) or ``X, Y, Z, M1, M2, M3`` (``"body"``); missing ones are 0.
    axes : str
        ``"velocity"``: drag ``D`` along ``-v_r``, side force ``S`` along ``y_w``, lift ``L``
        along ``-z_w`` and the moment components ``M1..M3`` about the wind axes ``x_w, y_w,
        z_w``, rotated to the body; ``"body"``: components along/about the FRD body axes.
    reference_length : float
        l [m], > 0: moments are ``qbar S l C_M``. The default 1 m makes the moment
        coefficients lengths [m] (dimensional moments ``qbar S (...)``, as RGBlimp's).
    point : (3,) optional
        Moment reference point, where the air data are taken, datum frame [m]; default the
        centre of volume (CG without an envelope).
    damping : (3,) or 3x3, optional
        Rate damping K [N m s]: the moment ``K omega`` (``omega`` the body rates), a diagonal
        given as three numbers or a full matrix. Not faded at low airspeed.
    damping_axes : str
        ``"body"`` (default): ``K omega`` is a body-axis moment. ``"velocity"``: ``K omega``
        is added to the wind-axis moments and rotated with them (RGBlimp authors' code,
        ``models/RGBlimp_dynamics.py``); only with ``axes = "velocity"``.
    v_min : float
        Airspeed [m/s], >= 0, below which the coefficient terms fade smoothly to zero
        (``s = x^2 (3 - 2 x)``, ``x = V / v_min``); 0: no fade.
    name : str, optional
        Label: the contribution is ``aero_<name>`` in the outputs (default
        ``aero_polynomial``, numbered when there are several).
    """

    reference_area: float
    coefficients: dict | None = None
    model: str = "polynomial"
    axes: str = "velocity"
    reference_length: float = 1.0
    point: tuple | None = None
    damping: tuple | None = None
    damping_axes: str = "body"
    v_min: float = 0.0
    name: str | None = None

    def __post_init__(self) -> None:
        as_choice(_T, "model", self.model, ("polynomial",))
        as_choice(_T, "axes", self.axes, tuple(POLYNOMIAL_CHANNELS))
        as_choice(_T, "damping_axes", self.damping_axes, DAMPING_AXES)
        if self.damping_axes == "velocity" and self.axes != "velocity":
            raise SpecError(_T, "damping_axes", "'velocity' needs axes = 'velocity'")
        for key in ("reference_area", "reference_length"):
            _set(self, key, as_float(_T, key, getattr(self, key), minimum=0.0, strictly=True))
        _set(self, "v_min", as_float(_T, "v_min", self.v_min, minimum=0.0))
        if self.point is not None:
            _set(self, "point", as_vector3(_T, "point", self.point))
        if self.damping is not None:
            shape = np.shape(self.damping)
            if shape not in ((3,), (3, 3)):
                raise SpecError(_T, "damping", f"must be 3 numbers or a 3x3 matrix, got {shape}")
            _set(self, "damping", as_matrix(_T, "damping", self.damping, shape))
        if self.name is not None and (not isinstance(self.name, str) or not self.name):
            raise SpecError(_T, "name", f"must be a non-empty string, got {self.name!r}")
        _set(self, "coefficients", self._normalized_coefficients())

    def _normalized_coefficients(self) -> dict[str, tuple[tuple[float, int, int], ...]]:
        given = self.coefficients if self.coefficients is not None else {}
        if not isinstance(given, dict):
            raise SpecError(_T, "coefficients", "must be a table {channel = [[c, i, j], ...]}")
        allowed = POLYNOMIAL_CHANNELS[self.axes]
        out = {}
        for channel, terms in given.items():
            if channel not in allowed:
                raise SpecError(
                    _T,
                    f"coefficients.{channel}",
                    f"unknown channel for axes = '{self.axes}' (allowed: {', '.join(allowed)})",
                )
            if not isinstance(terms, tuple | list):
                raise SpecError(_T, f"coefficients.{channel}", "must be a list of terms")
            out[channel] = tuple(_term(channel, i, t) for i, t in enumerate(terms))
        return out

    def damping_matrix(self) -> np.ndarray:
        """K as a 3x3 array [N m s] (zero without damping)."""
        if self.damping is None:
            return np.zeros((3, 3))
        K = np.asarray(self.damping, dtype=float)
        return np.diag(K) if K.ndim == 1 else K
