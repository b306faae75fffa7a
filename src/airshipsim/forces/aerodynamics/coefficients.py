"""Coefficient-expansion hull aerodynamics (Mueller et al. 2004 structure), seeds 001 and 002.

docs/papers 001.1 "Aerodynamics" (SEED, structure only) prints, with ``qbar = 1/2 rho V^2``,
``alpha = atan(w/u)``, ``beta = asin(v/V)`` and ``[X, Y, Z, L, M, N] = qbar [...]``::

    C_X = C_X1 cos^2(a) cos^2(b) + C_X2 [sin(2a) sin(a/2) + sin(2b) sin(b/2)]
    C_Y = C_Y1 cos(b/2) sin(2b) + C_Y2 sin(2b) + C_Y3 sin(b) sin|b|
    C_Z = C_Z1 cos(a/2) sin(2a) + C_Z2 sin(2a) + C_Z3 sin(a) sin|a|
    C_L = C_L2 sin(b) sin|b|
    C_M = C_M1 cos(a/2) sin(2a) + C_M2 sin(2a) + C_M3 sin(a) sin|a|
    C_N = C_N1 cos(b/2) sin(2b) + C_N2 sin(2b) + C_N3 sin(b) sin|b|

The ``sin(2b) sin(b/2)`` axial term is Mueller's full form (docs/papers 001.1 last note, and the
002.1 reconstruction); Frye's printed 001 omits it (``axial_sideslip_term=False``). As
docs/papers 001.4 item 10 and "Reference areas" note, the printed ``Vol^(2/3)`` cannot make the
moments dimensionally right, so here, as in the 002 model, the coefficients are DIMENSIONAL:
the ``qbar`` factor is the only one, forces take coefficients in m^2 and moments in m^3.
``sin(x) sin|x| = sin(x) |sin(x)|`` on the ranges used (``|alpha| <= pi``, ``|beta| <= pi/2``).

Control surfaces (docs/papers 002.1 "Control-surface forces"): ``C_Y4 delta_r``,
``C_Z4 delta_e``, ``C_L4 delta_a``, ``C_M4 delta_e``, ``C_N4 delta_r`` (index 4 = control,
as in Mueller's list), the deflections [rad] read from the input vector ``s.u`` at static
indices.

Sign convention: FRD body axes, ``alpha = atan2(w_r, u_r)`` in (-pi, pi],
``beta = asin(v_r/V)``; the user gives coefficients with the signs that produce the right FRD
forces. With the 002.1 (NED) hull-fin-gondola grouping: ``C_X1 = -D_0``,
``C_X2 = K_h I_1 S_h``; ``C_Y1 = C_Z1 = -K_h I_1 S_h``, ``C_Y2 = C_Z2 = -F_alpha``,
``C_Y3 = C_Z3 = -D_c``; ``C_M1 = -K_h I_3 S_h L``, ``C_M2 = -F_alpha l_f1``,
``C_M3 = -(C_Dch J_2 S_h L + C_Dcf S_f l_f2 - C_Dcg S_g l_gx)``, ``C_N_i = -C_M_i``;
``C_L2 = C_Dcg S_g l_gz``; ``C_Z4 = -F_delta``, ``C_M4 = -F_delta l_f1``,
``C_Y4 = +F_delta``, ``C_N4 = -F_delta l_f1``, ``C_L4 = F_delta l_f3``.

Range of validity, as published (not altered here):

- forward flight: with ``C_Y_i = C_Z_i`` and ``C_N_i = -C_M_i`` the model is symmetric under a
  90 deg roll (``Y(beta) = Z(alpha)``, ``N(beta) = -M(alpha)``) for ``u_r > 0``;
- flying backwards (``u_r < 0``): ``alpha`` runs to +-pi while ``beta`` stays within +-pi/2,
  so the alpha and beta formulas differ there and the roll symmetry does not hold;
- 90 deg sideslip (``u_r = w_r = 0``): ``alpha`` is undefined and is set to 0; the alpha terms
  are not weighted by the crossflow in the x-z plane, so the forces jump when ``alpha``
  changes quickly near ``u_r = w_r = 0`` (the limit depends on the direction of approach);
- hover (``V -> 0``): every term is ``qbar`` times a bounded function, so forces and moments
  go to 0 like ``V^2`` with a finite (zero) Jacobian at ``V = 0``.

References
----------
Mueller, J. B., Paluszek, M. A. & Zhao, Y. (2004). Development of an aerodynamic model and
control law of a small unmanned airship. AIAA 2004-6479.
Frye, M. T., Gammon, S. M. & Qian, C. (2007). The 6-DOF dynamic model and simulation of the
Tri-Turbofan remote-controlled airship. ACC 2007 (seed 001).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.forces.aerodynamics.common import air_data, as_vector3, check_index, input_value
from airshipsim.forces.context import FlightState, air_velocity_at
from airshipsim.frames import transport_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = ["CoefficientAero", "COEFFICIENT_NAMES"]

COEFFICIENT_NAMES = (
    "C_X1",
    "C_X2",
    "C_Y1",
    "C_Y2",
    "C_Y3",
    "C_Y4",
    "C_Z1",
    "C_Z2",
    "C_Z3",
    "C_Z4",
    "C_L2",
    "C_L4",
    "C_M1",
    "C_M2",
    "C_M3",
    "C_M4",
    "C_N1",
    "C_N2",
    "C_N3",
    "C_N4",
)


class CoefficientAero(eqx.Module):
    """Mueller/Frye coefficient expansion with user-given dimensional coefficients.

    ``[X, Y, Z, L, M, N] = qbar [C_X, C_Y, C_Z, C_L, C_M, C_N]`` about the reference point
    ``r_ref`` (module docstring for the expansion), transported to the body origin.
    ``qbar``, ``alpha`` and ``beta`` come from the velocity of ``r_ref`` relative to the air
    (wind sampled there) and the density at the centre of volume.

    Parameters
    ----------
    C_X1, C_X2 : float
        Axial force coefficients [m^2] (``C_X1 < 0``: drag at zero incidence).
    C_Y1, C_Y2, C_Y3 : float
        Side force: hull potential flow, fin lift, crossflow drag [m^2].
    C_Z1, C_Z2, C_Z3 : float
        Normal force, same grouping as ``C_Y*`` [m^2].
    C_L2 : float
        Rolling moment from sideslip [m^3].
    C_M1, C_M2, C_M3, C_N1, C_N2, C_N3 : float
        Pitching and yawing moments about ``r_ref`` [m^3].
    C_Y4, C_Z4 : float
        Side force per rudder and normal force per elevator deflection [m^2/rad].
    C_L4, C_M4, C_N4 : float
        Moments per aileron, elevator and rudder deflection [m^3/rad].
    r_ref : (3,) array_like
        Moment reference point (the centre of volume) relative to the body origin [m].
    elevator_index, rudder_index, aileron_index : int or None
        Positions of delta_e, delta_r, delta_a [rad] in the input vector ``u``; None for no
        such surface (the term is omitted). Static.
    axial_sideslip_term : bool
        Include Mueller's ``sin(2 beta) sin(beta/2)`` in ``C_X`` (default True); False gives
        Frye's printed 001 form.
    name : str
        Label of the contribution in the outputs.
    """

    C_X1: jax.Array
    C_X2: jax.Array
    C_Y1: jax.Array
    C_Y2: jax.Array
    C_Y3: jax.Array
    C_Y4: jax.Array
    C_Z1: jax.Array
    C_Z2: jax.Array
    C_Z3: jax.Array
    C_Z4: jax.Array
    C_L2: jax.Array
    C_L4: jax.Array
    C_M1: jax.Array
    C_M2: jax.Array
    C_M3: jax.Array
    C_M4: jax.Array
    C_N1: jax.Array
    C_N2: jax.Array
    C_N3: jax.Array
    C_N4: jax.Array
    r_ref: jax.Array
    elevator_index: int | None = eqx.field(static=True)
    rudder_index: int | None = eqx.field(static=True)
    aileron_index: int | None = eqx.field(static=True)
    axial_sideslip_term: bool = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        *,
        C_X1: ArrayLike = 0.0,
        C_X2: ArrayLike = 0.0,
        C_Y1: ArrayLike = 0.0,
        C_Y2: ArrayLike = 0.0,
        C_Y3: ArrayLike = 0.0,
        C_Y4: ArrayLike = 0.0,
        C_Z1: ArrayLike = 0.0,
        C_Z2: ArrayLike = 0.0,
        C_Z3: ArrayLike = 0.0,
        C_Z4: ArrayLike = 0.0,
        C_L2: ArrayLike = 0.0,
        C_L4: ArrayLike = 0.0,
        C_M1: ArrayLike = 0.0,
        C_M2: ArrayLike = 0.0,
        C_M3: ArrayLike = 0.0,
        C_M4: ArrayLike = 0.0,
        C_N1: ArrayLike = 0.0,
        C_N2: ArrayLike = 0.0,
        C_N3: ArrayLike = 0.0,
        C_N4: ArrayLike = 0.0,
        r_ref: npt.ArrayLike = (0.0, 0.0, 0.0),
        elevator_index: int | None = None,
        rudder_index: int | None = None,
        aileron_index: int | None = None,
        axial_sideslip_term: bool = True,
        name: str = "aero_coefficients",
    ):
        given = locals()
        for key in COEFFICIENT_NAMES:
            value = jnp.asarray(given[key], dtype=float)
            if value.shape != ():
                raise ValueError(f"CoefficientAero.{key} must be a scalar, got {value.shape}")
            setattr(self, key, value)
        self.r_ref = as_vector3("CoefficientAero", "r_ref", r_ref)
        self.elevator_index = check_index("CoefficientAero", "elevator_index", elevator_index)
        self.rudder_index = check_index("CoefficientAero", "rudder_index", rudder_index)
        self.aileron_index = check_index("CoefficientAero", "aileron_index", aileron_index)
        self.axial_sideslip_term = bool(axial_sideslip_term)
        self.name = name

    @classmethod
    def from_dict(cls, coefficients: dict, **kwargs: Any) -> CoefficientAero:
        """Build from a mapping ``{"C_X1": ..., ...}``; unknown names raise ValueError."""
        unknown = sorted(set(coefficients) - set(COEFFICIENT_NAMES))
        if unknown:
            raise ValueError(
                f"CoefficientAero: unknown coefficients {unknown}; known: {COEFFICIENT_NAMES}"
            )
        return cls(**coefficients, **kwargs)

    def coefficients(
        self,
        alpha: ArrayLike,
        beta: ArrayLike,
        delta_e: ArrayLike = 0.0,
        delta_r: ArrayLike = 0.0,
        delta_a: ArrayLike = 0.0,
    ) -> Float[Array, " 6"]:
        """Dimensional ``[C_X, C_Y, C_Z] [m^2], [C_L, C_M, C_N] [m^3]`` at one incidence.

        Parameters
        ----------
        alpha, beta : angle of attack and sideslip [rad]
        delta_e, delta_r, delta_a : elevator, rudder, aileron deflections [rad]
        """
        sa, sb = jnp.sin(alpha), jnp.sin(beta)
        s2a, s2b = jnp.sin(2.0 * alpha), jnp.sin(2.0 * beta)
        ca2, cb2 = jnp.cos(0.5 * alpha), jnp.cos(0.5 * beta)
        sa_abs, sb_abs = sa * jnp.abs(sa), sb * jnp.abs(sb)
        axial = s2a * jnp.sin(0.5 * alpha)
        if self.axial_sideslip_term:
            axial = axial + s2b * jnp.sin(0.5 * beta)
        c_x = self.C_X1 * jnp.cos(alpha) ** 2 * jnp.cos(beta) ** 2 + self.C_X2 * axial
        c_y = self.C_Y1 * cb2 * s2b + self.C_Y2 * s2b + self.C_Y3 * sb_abs + self.C_Y4 * delta_r
        c_z = self.C_Z1 * ca2 * s2a + self.C_Z2 * s2a + self.C_Z3 * sa_abs + self.C_Z4 * delta_e
        c_l = self.C_L2 * sb_abs + self.C_L4 * delta_a
        c_m = self.C_M1 * ca2 * s2a + self.C_M2 * s2a + self.C_M3 * sa_abs + self.C_M4 * delta_e
        c_n = self.C_N1 * cb2 * s2b + self.C_N2 * s2b + self.C_N3 * sb_abs + self.C_N4 * delta_r
        return jnp.stack([c_x, c_y, c_z, c_l, c_m, c_n])

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        ad = air_data(air_velocity_at(s, self.r_ref), s.air.density)
        tau_ref = ad.dynamic_pressure * self.coefficients(
            ad.alpha,
            ad.beta,
            input_value(s.u, self.elevator_index),
            input_value(s.u, self.rudder_index),
            input_value(s.u, self.aileron_index),
        )
        return transport_wrench(tau_ref, self.r_ref)
