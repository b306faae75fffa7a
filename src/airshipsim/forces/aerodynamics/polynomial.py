"""Polynomial aerodynamics: coefficients as polynomials in alpha and beta, plus rate damping.

Each of six channels is ``C_k(alpha, beta) = sum_t c_t alpha^i_t beta^j_t`` with ``alpha =
atan2(w_r, u_r)`` and ``beta = asin(v_r / V)`` of the velocity of the reference point relative
to the air (``common.air_data``), ``qbar = 1/2 rho V^2`` and the fade ``s(V)`` (below)::

    axes = "velocity":  F_w = s qbar S [-C_D, C_S, -C_L],   M_w = s qbar S l [C_M1, C_M2, C_M3]
                        F_b = C_bw F_w,                      M_b = C_bw M_w + K omega
    axes = "body":      F_b = s qbar S [C_X, C_Y, C_Z],      M_b = s qbar S l [C_M1, C_M2, C_M3]
                                                                   + K omega

``C_bw = common.wind_to_body(alpha, beta)`` has the wind axes as columns: ``x_w = v_r / V``,
``y_w = [-cos a sin b, cos b, -sin a sin b]``, ``z_w = [-sin a, 0, cos a]``. So drag ``D``
opposes the air-relative velocity, lift ``L`` is normal to it in the body x-z plane (upward,
``-z_b``, at ``alpha = 0``) and the side force ``S`` acts along ``y_w`` (starboard at
``beta = 0``). This is the ``R_bv`` matrix and the ``[-D, S, -L]`` of the RGBlimp authors' code
(Zhu, Cheng & Zhang 2024, repository ``zhu-yj/ABNODE``, ``models/RGBlimp_dynamics.py``), and the
NESC convention of ``derivatives.py``. ``K`` [N m s] is the rate damping, ``omega`` the body
rates; with ``damping_axes = "velocity"`` the authors' code variant is used instead:
``M_b = C_bw (M_w + K omega)`` (``tests/test_rgblimp.py`` checks both against the data).

The wrench acts about the reference point ``r_ref`` and is transported to the body origin.

Low airspeed: ``s = 1`` for ``V >= v_min`` and ``s = x^2 (3 - 2 x)``, ``x = V / v_min``, below
(C^1, zero at ``V = 0``); ``v_min = 0`` turns the fade off. Even without it the coefficient
wrench is ``qbar`` times a bounded function on the angle ranges (``|alpha| <= pi``, ``|beta| <=
pi/2``), so it vanishes like ``V^2``: at ``V = 0`` the air data are ``alpha = beta = 0`` with
zero gradients (``common``), and the wrench and its Jacobian are finite (zero). The damping
``K omega`` does not fade: it is what remains in hover.

Range of validity: a polynomial fit holds where it was fitted (the RGBlimp fit: forward glide,
``alpha`` of about 0.1 to 0.7 rad, small ``beta``). Outside, the forces stay finite but follow
the polynomial (e.g. backwards, ``alpha`` near ``+-pi``), and a term odd in ``alpha`` jumps
where ``alpha`` wraps from pi to -pi.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.aerodynamics.common import air_data, as_vector3, check_positive, wind_to_body
from airshipsim.forces.context import FlightState, air_velocity_at
from airshipsim.frames import matvec, transport_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "DAMPING_AXES",
    "MAX_POWER",
    "POLYNOMIAL_CHANNELS",
    "PolynomialAero",
    "fade",
    "monomials",
]

# Channel names per axes: forces first, then the moment components in the same axes.
POLYNOMIAL_CHANNELS = {
    "velocity": ("D", "S", "L", "M1", "M2", "M3"),
    "body": ("X", "Y", "Z", "M1", "M2", "M3"),
}
DAMPING_AXES = ("body", "velocity")
MAX_POWER = 12  # highest power of alpha or beta accepted (a sanity limit)


def fade(airspeed: jax.Array | float, v_min: ArrayLike) -> jax.Array:
    """Smooth fade ``s(V)`` [-]: 1 above ``v_min``, ``x^2 (3 - 2 x)`` below, ``x = V/v_min``.

    ``v_min = 0`` gives 1 everywhere (no fade). Finite gradients everywhere.
    """
    v_min = jnp.asarray(v_min, dtype=float)
    x = airspeed / jnp.where(v_min > 0.0, v_min, 1.0)
    smooth = jnp.where(x >= 1.0, 1.0, x * x * (3.0 - 2.0 * x))
    return jnp.where(v_min > 0.0, smooth, 1.0)


def _pow(x: ArrayLike, n: int) -> jax.Array:
    # Integer powers with exact derivatives; x**0 = 1 with a zero gradient (no 0 * inf).
    if n == 0:
        return jnp.ones_like(x)
    return jax.lax.integer_pow(x, n)


def monomials(
    alpha: ArrayLike, beta: ArrayLike, powers: Sequence[tuple[int, int]]
) -> Float[Array, " n"]:
    """``[alpha^i beta^j for (i, j) in powers]`` as an array of shape ``(len(powers),)``."""
    return jnp.stack([_pow(alpha, i) * _pow(beta, j) for i, j in powers])


class PolynomialAero(eqx.Module):
    """Aerodynamic wrench from polynomial coefficients in alpha and beta (module docstring).

    Parameters
    ----------
    terms : dict
        ``{channel: [(c, i, j), ...]}``, the coefficient ``sum c alpha^i beta^j``; channels
        ``D, S, L, M1, M2, M3`` (``axes="velocity"``) or ``X, Y, Z, M1, M2, M3`` (``"body"``).
        Force coefficients [-], moment coefficients [-] (times ``reference_length``).
    reference_area : float
        S [m^2].
    reference_length : float
        l [m] of the moments; 1 m makes the moment coefficients lengths [m].
    axes : str
        ``"velocity"`` or ``"body"`` (static).
    damping : array_like, shape (3,) or (3, 3), optional
        K [N m s]: the moment ``K omega``; three numbers are a diagonal.
    damping_axes : str
        ``"body"`` or ``"velocity"`` (the RGBlimp code's ``C_bw (M_w + K omega)``), static.
    v_min : float
        Fade airspeed [m/s], >= 0 (0: no fade).
    r_ref : array_like, shape (3,)
        Reference point relative to the body origin [m].
    name : str
        Label of the contribution in the outputs.

    Attributes
    ----------
    coefficients : jax.Array, shape (6, n)
        The coefficient of monomial ``powers[k]`` in channel ``i`` (a pytree leaf, so the
        model is differentiable with respect to it).
    powers : tuple of (int, int)
        Distinct ``(i, j)`` power pairs of all channels (static).
    """

    coefficients: jax.Array
    reference_area: jax.Array
    reference_length: jax.Array
    damping: jax.Array
    v_min: jax.Array
    r_ref: jax.Array
    powers: tuple = eqx.field(static=True)
    axes: str = eqx.field(static=True)
    damping_axes: str = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        terms: dict,
        reference_area: ArrayLike,
        reference_length: ArrayLike = 1.0,
        axes: str = "velocity",
        damping: npt.ArrayLike | None = None,
        damping_axes: str = "body",
        v_min: ArrayLike = 0.0,
        r_ref: npt.ArrayLike = (0.0, 0.0, 0.0),
        name: str = "aero_polynomial",
    ):
        owner = "PolynomialAero"
        if axes not in POLYNOMIAL_CHANNELS:
            raise ValueError(f"{owner}.axes must be one of {tuple(POLYNOMIAL_CHANNELS)}")
        if damping_axes not in DAMPING_AXES or (damping_axes == "velocity" and axes != "velocity"):
            raise ValueError(f"{owner}.damping_axes must be 'body', or 'velocity' with those axes")
        channels = POLYNOMIAL_CHANNELS[axes]
        unknown = sorted(set(terms) - set(channels))
        if unknown:
            raise ValueError(f"{owner}: unknown channels {unknown} for axes '{axes}': {channels}")
        powers = sorted({(int(i), int(j)) for ts in terms.values() for _, i, j in ts}) or [(0, 0)]
        if any(not (0 <= p <= MAX_POWER) for pair in powers for p in pair):
            raise ValueError(f"{owner}: powers must be within 0..{MAX_POWER}, got {powers}")
        table = np.zeros((6, len(powers)))
        for channel, ts in terms.items():
            for c, i, j in ts:
                table[channels.index(channel), powers.index((int(i), int(j)))] += float(c)
        self.coefficients = jnp.asarray(table)
        self.powers = tuple(powers)
        self.reference_area = check_positive(owner, "reference_area", reference_area)
        self.reference_length = check_positive(owner, "reference_length", reference_length)
        K = np.zeros((3, 3)) if damping is None else np.asarray(damping, dtype=float)
        if K.shape == (3,):
            K = np.diag(K)
        if K.shape != (3, 3):
            raise ValueError(f"{owner}.damping must have shape (3,) or (3, 3), got {K.shape}")
        self.damping = jnp.asarray(K)
        self.v_min = check_positive(owner, "v_min", v_min, allow_zero=True)
        self.r_ref = as_vector3(owner, "r_ref", r_ref)
        self.axes = axes
        self.damping_axes = damping_axes
        self.name = name

    def coefficients_at(self, alpha: ArrayLike, beta: ArrayLike) -> Float[Array, " 6"]:
        """The six channel coefficients at ``alpha``, ``beta`` [rad], in ``axes`` order."""
        return matvec(self.coefficients, monomials(alpha, beta, self.powers))

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        ad = air_data(air_velocity_at(s, self.r_ref), s.air.density)
        c = self.coefficients_at(ad.alpha, ad.beta)
        qs = fade(ad.airspeed, self.v_min) * ad.dynamic_pressure * self.reference_area
        moment = qs * self.reference_length * c[3:]
        damping = matvec(self.damping, s.nu_r[3:])
        if self.axes == "velocity":
            C_bw = wind_to_body(ad.alpha, ad.beta)
            force = matvec(C_bw, qs * jnp.stack([-c[0], c[1], -c[2]]))
            if self.damping_axes == "velocity":
                moment = matvec(C_bw, moment + damping)
            else:
                moment = matvec(C_bw, moment) + damping
        else:
            force = qs * c[:3]
            moment = moment + damping
        return transport_wrench(jnp.concatenate([force, moment]), self.r_ref)
