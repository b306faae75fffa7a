"""Classical stability-derivative aerodynamics: coefficients linear in the air data and rates.

Each of the six coefficients ``k`` in (C_D, C_Y, C_L, C_l, C_m, C_n) is

    C_k = C_k0 + C_k_alpha alpha + C_k_beta beta
          + C_k_p p_hat + C_k_q q_hat + C_k_r r_hat
          + C_k_de delta_e + C_k_da delta_a + C_k_dr delta_r,

with the non-dimensional rates (Etkin & Reid 1996, *Dynamics of Flight: Stability and
Control*, 3rd ed.; PBO2V, QCO2V, RBO2V in the NESC DAVE-ML brick model)

    p_hat = p b / (2 V_e),  q_hat = q c / (2 V_e),  r_hat = r b / (2 V_e),
    V_e = max(V, v_min).

Axes (one choice, used throughout): the FORCE coefficients are WIND-AXIS drag, side force and
lift, ``F_w = qbar S [-C_D, C_Y, -C_L]`` (drag along ``-v_r``, lift normal to ``v_r`` in the
body x-z plane, side force along ``y_w``), rotated to the body by ``C_bw(alpha, beta)``; the
MOMENT coefficients are BODY-axis, ``[L, M, N] = qbar S [b C_l, c C_m, b C_n]`` about
``r_ref``. This is the convention of the NESC check cases (DAVE-ML ``totalCoefficientOfDrag``
and ``aeroBodyMomentCoefficient_*``), so a tumbling body's drag always opposes its motion.

Hover: ``qbar = 1/2 rho V^2`` uses the true airspeed, only the rate non-dimensionalisation uses
``V_e``: below ``v_min`` the rate damping is ``1/4 rho V^2 S l^2 C_k_rate omega / v_min``, which
stays finite and goes to 0 with V (as in the NESC brick model, where ``trueAirspeed`` has
``minValue = 0.5 ft/s``; NASA/TM-2015-218675 check case 3). Linear derivatives are a
small-angle model: outside it (backwards flight, 90 deg sideslip) the forces stay finite
(``|alpha| <= pi``, ``|beta| <= pi/2``) but a nonzero ``C_k_alpha`` jumps where ``alpha``
wraps from pi to -pi and near 90 deg sideslip, where ``alpha`` is undefined (set to 0).

Names are case-sensitive: ``C_L`` is lift, ``C_l`` rolling moment. The constant terms may be
written ``C_D0`` or ``C_D_0`` (both accepted).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.aerodynamics.common import (
    air_data,
    as_vector3,
    check_index,
    check_positive,
    input_value,
    wind_to_body,
)
from airshipsim.forces.context import FlightState, air_velocity_at
from airshipsim.frames import matvec, transport_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = ["DerivativeAero", "COEFFICIENTS", "VARIABLES", "derivative_names"]

COEFFICIENTS = ("C_D", "C_Y", "C_L", "C_l", "C_m", "C_n")
VARIABLES = ("0", "alpha", "beta", "p", "q", "r", "de", "da", "dr")


def derivative_names() -> tuple[str, ...]:
    """Every accepted derivative name, e.g. ``C_L_alpha``, ``C_m_q``, ``C_n_r``, ``C_D0``."""
    names = []
    for k in COEFFICIENTS:
        names.append(f"{k}0")
        names.extend(f"{k}_{var}" for var in VARIABLES)
    return tuple(names)


def _parse(name: str) -> tuple[int, int] | None:
    """(row, column) of a derivative name in the (6, 9) matrix, or None."""
    for i, k in enumerate(COEFFICIENTS):
        if name == f"{k}0":
            return i, 0
        for j, var in enumerate(VARIABLES):
            if name == f"{k}_{var}":
                return i, j
    return None


class DerivativeAero(eqx.Module):
    """Stability-derivative aerodynamics with reference area, span and chord.

    Parameters
    ----------
    reference_area : float
        S [m^2].
    span : float
        b [m]: reference length of roll and yaw (``p_hat``, ``r_hat``, ``C_l``, ``C_n``).
    chord : float
        c [m]: reference length of pitch (``q_hat``, ``C_m``).
    coefficients : dict of str to float
        Named derivatives (module docstring), per rad for alpha, beta and the deflections,
        per unit non-dimensional rate for p, q, r; unnamed ones are 0. Unknown names raise
        ValueError.
    r_ref : (3,) array_like
        Moment reference point relative to the body origin [m]; the air data are those of
        this point.
    v_min : float
        Floor of the airspeed in the rate non-dimensionalisation [m/s], > 0. Default 0.1524
        m/s (0.5 ft/s, the NESC brick value).
    elevator_index, aileron_index, rudder_index : int or None
        Positions of delta_e, delta_a, delta_r [rad] in the input vector; None = no surface.
    name : str
        Label of the contribution in the outputs.

    Attributes
    ----------
    derivatives : jax.Array, shape (6, 9)
        Rows C_D, C_Y, C_L, C_l, C_m, C_n; columns 0, alpha, beta, p, q, r, de, da, dr.
    """

    reference_area: jax.Array
    span: jax.Array
    chord: jax.Array
    derivatives: jax.Array
    r_ref: jax.Array
    v_min: jax.Array
    elevator_index: int | None = eqx.field(static=True)
    aileron_index: int | None = eqx.field(static=True)
    rudder_index: int | None = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        reference_area: ArrayLike,
        span: ArrayLike,
        chord: ArrayLike,
        coefficients: dict | None = None,
        r_ref: npt.ArrayLike = (0.0, 0.0, 0.0),
        v_min: ArrayLike = 0.1524,
        elevator_index: int | None = None,
        aileron_index: int | None = None,
        rudder_index: int | None = None,
        name: str = "aero_derivatives",
    ):
        self.reference_area = check_positive("DerivativeAero", "reference_area", reference_area)
        self.span = check_positive("DerivativeAero", "span", span)
        self.chord = check_positive("DerivativeAero", "chord", chord)
        self.v_min = check_positive("DerivativeAero", "v_min", v_min)
        table = np.zeros((len(COEFFICIENTS), len(VARIABLES)))
        given = coefficients or {}
        entries: dict[tuple[int, int], str] = {}
        for key in given:
            where = _parse(key)
            if where is None:
                raise ValueError(
                    f"DerivativeAero: unknown coefficient {key!r}; names are C_k0 or C_k_x with "
                    f"k in {COEFFICIENTS} and x in {VARIABLES[1:]} (e.g. C_L_alpha, C_m_q)"
                )
            if where in entries:
                raise ValueError(f"DerivativeAero: {key!r} and {entries[where]!r} are the same")
            entries[where] = key
        derivatives = jnp.asarray(table)
        for where, key in entries.items():
            derivatives = derivatives.at[where].set(jnp.asarray(given[key], dtype=float))
        self.derivatives = derivatives
        self.r_ref = as_vector3("DerivativeAero", "r_ref", r_ref)
        self.elevator_index = check_index("DerivativeAero", "elevator_index", elevator_index)
        self.aileron_index = check_index("DerivativeAero", "aileron_index", aileron_index)
        self.rudder_index = check_index("DerivativeAero", "rudder_index", rudder_index)
        self.name = name

    def coefficient(self, name: str) -> jax.Array:
        """The value of one named derivative (e.g. ``"C_m_q"``)."""
        where = _parse(name)
        if where is None:
            raise KeyError(name)
        return self.derivatives[where]

    def coefficients_at(
        self,
        alpha: ArrayLike,
        beta: ArrayLike,
        rates_hat: npt.ArrayLike,
        deflections: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> Float[Array, " 6"]:
        """``[C_D, C_Y, C_L, C_l, C_m, C_n]`` [-] at given air data.

        Parameters
        ----------
        alpha, beta : [rad]
        rates_hat : (3,) non-dimensional rates ``p_hat, q_hat, r_hat`` [-]
        deflections : (3,) ``delta_e, delta_a, delta_r`` [rad]
        """
        one = jnp.ones_like(jnp.asarray(alpha, dtype=float))
        x = jnp.concatenate(
            [
                jnp.stack([one, alpha * one, beta * one]),
                jnp.asarray(rates_hat, dtype=float),
                jnp.asarray(deflections, dtype=float),
            ]
        )
        return matvec(self.derivatives, x)

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        ad = air_data(air_velocity_at(s, self.r_ref), s.air.density)
        p, q, r = s.nu_r[3], s.nu_r[4], s.nu_r[5]
        v_e = jnp.maximum(ad.airspeed, self.v_min)
        rates_hat = jnp.stack([p * self.span, q * self.chord, r * self.span]) / (2.0 * v_e)
        deflections = jnp.stack(
            [
                input_value(s.u, self.elevator_index),
                input_value(s.u, self.aileron_index),
                input_value(s.u, self.rudder_index),
            ]
        )
        c = self.coefficients_at(ad.alpha, ad.beta, rates_hat, deflections)
        qs = ad.dynamic_pressure * self.reference_area
        F_w = qs * jnp.stack([-c[0], c[1], -c[2]])
        F_b = matvec(wind_to_body(ad.alpha, ad.beta), F_w)
        M_b = qs * jnp.stack([self.span * c[3], self.chord * c[4], self.span * c[5]])
        return transport_wrench(jnp.concatenate([F_b, M_b]), self.r_ref)
