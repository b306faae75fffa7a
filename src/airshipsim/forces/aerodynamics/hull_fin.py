"""Hull, fin, gondola and control-surface aerodynamics from geometry (seed 002, Mueller 2004).

The semi-empirical model of Jones & DeLaurier (1983) as used by Mueller, Paluszek & Zhao
(2004), Li, Nahon & Sharf (2011) and the UETT paper (docs/papers 002.1), written so that every
part sees its own air-relative velocity ``v + omega x r - v_wind(r)``:

- hull, potential flow (at the centre of volume, incidence ``alpha``, ``beta`` of the hull):
  normal force ``-q K_h I1 S_h cos(a/2) sin 2a`` and axial ``q K_h I1 S_h sin 2a sin(a/2)``,
  with ``K_h = (k2 - k1) eta_k``, plus the axial drag ``-q C_Dh0 S_h cos^2 a cos^2 b``;
- hull, potential-flow moment ``-q K_h I3 S_h L cos(a/2) sin 2a`` (Munk, separation-truncated
  at ``x0``). ``C_A(nu_r)`` in the equations of motion already holds the ideal Munk moment
  ``(M_A11 v_r) x v_r``; with ``potential_moment = "jones_delaurier"`` this model adds the
  difference, so the total is the Jones & DeLaurier value and nothing is counted twice;
  ``"added_mass"`` keeps the ideal moment and adds nothing;
- hull, viscous crossflow ``dF = -1/2 rho C_Dch 2 r(s) |v_perp(s)| v_perp(s) ds`` integrated
  over ``[x0, L]`` with the local velocity at each station: uniform flow gives the
  ``C_Dch J1`` and ``J2`` terms of docs/papers 002.1; rates give hull damping; a wind gradient
  along the hull gives its moment;
- each fin at its aerodynamic centre, local incidence ``a_f = atan2(v.n, |v.x|)``: normal
  force ``-q_f A [a_L eta_f 1/2 sin 2a_f sigma + C_Dcf sin a_f |sin a_f|]`` along the fin
  normal ``n`` (opposing the normal velocity forward and backward), skin friction
  ``-1/2 rho C_Df0 A u|u|``; ``sigma`` is a smooth stall cut-off;
- each control surface (the movable part of its fin): ``-1/2 rho u|u| A a_delta eta_f delta``
  along ``n``, ``delta`` positive with the trailing edge towards ``+n``;
- gondola: bluff-body drag ``-1/2 rho C_Dg0 A_x u|u|`` and crossflow
  ``-1/2 rho C_Dcg |v_perp| (A_y v, A_z w)`` at its centre.

Fin normal ``n = x_b x e_r`` for the outward radial direction ``e_r``: ``+y`` for the top fin,
``+z`` for the starboard fin. Surface mixing from elevator (trailing edge down), rudder
(trailing edge left) and aileron commands: ``delta_i = c_e delta_e + c_r delta_r + delta_a``
with ``c_e = n . z_b`` and ``c_r = -n . y_b`` (docs/papers 002.1, control-surface forces).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.constants import SQRT_GUARD
from airshipsim.forces.context import FlightState, air_velocity_at, air_velocity_components
from airshipsim.frames import dot, matvec

if TYPE_CHECKING:
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = ["HullAero", "FinAero", "SurfaceAero", "GondolaAero", "stall_factor"]


def _speed(v: Float[Array, "*batch 3"]) -> Float[Array, "*batch"]:
    return jnp.sqrt(dot(v, v) + SQRT_GUARD)


def stall_factor(v_axial: jax.Array, v_normal: jax.Array, alpha_stall: ArrayLike) -> jax.Array:
    """Smooth lift cut-off ``1 / (1 + (tan a / tan a_s)^8)``, ``tan a = |v_n| / |v_x|``.

    1 below stall, about 0 well past it; written without angles (and with the ratio capped)
    so that it and its gradient stay finite at zero airspeed and at 90 deg incidence.
    """
    ratio = jnp.abs(v_normal) / (jnp.tan(alpha_stall) * jnp.abs(v_axial) + 1e-12)
    return 1.0 / (1.0 + jnp.minimum(ratio, 1e4) ** 8)


def _wrenches(
    F: tuple[jax.Array, jax.Array, jax.Array], r: Float[Array, "n 3"]
) -> Float[Array, " 6"]:
    """Sum of point forces ``(Fx, Fy, Fz)`` (each (n,)) at points ``r`` (n, 3): one wrench.

    Written component by component and reduced once, so XLA fuses it into one kernel.
    """
    Fx, Fy, Fz = F
    rx, ry, rz = r[:, 0], r[:, 1], r[:, 2]
    terms = jnp.stack([Fx, Fy, Fz, ry * Fz - rz * Fy, rz * Fx - rx * Fz, rx * Fy - ry * Fx])
    return jnp.sum(terms, axis=1)


class HullAero(eqx.Module):
    """Hull forces: potential flow at the CV, viscous crossflow strips over ``[x0, L]``.

    Attributes
    ----------
    r_cv : (3,) centre of volume relative to the origin [m]
    K_h_I1_S_h : ``(k2 - k1) eta_k I1 S_h`` [m^2]
    K_h_I3_S_h_L : ``(k2 - k1) eta_k I3 S_h L`` [m^3]
    CD0_S_h : ``C_Dh0 S_h`` [m^2]
    strip_r : (n, 3) crossflow strip positions relative to the origin [m]
    strip_weight : (n,) ``C_Dch 2 r(s) ds`` per strip [m^2]
    M_A11 : (3, 3) translational added mass, for the Munk difference [kg]
    subtract_ideal_munk : static, True for ``potential_moment = "jones_delaurier"``
    """

    r_cv: jax.Array
    K_h_I1_S_h: jax.Array
    K_h_I3_S_h_L: jax.Array
    CD0_S_h: jax.Array
    strip_r: jax.Array
    strip_weight: jax.Array
    M_A11: jax.Array
    subtract_ideal_munk: bool = eqx.field(static=True, default=True)
    name: str = eqx.field(static=True, default="aero_hull")

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        rho = s.air.density
        v = air_velocity_at(s, self.r_cv)
        # The formulas are written for forward flight; flying backwards they are mirrored
        # (u -> |u|; X, M, N change sign with u), so the forces stay dissipative.
        sign_u = jnp.where(v[0] < 0.0, -1.0, 1.0)
        u, vy, w = jnp.abs(v[0]), v[1], v[2]
        uw2 = u * u + w * w
        V2 = uw2 + vy * vy
        # Trigonometry from the velocity, without angles: safe (double where) at V = 0 and in
        # pure sideslip, where alpha is undefined.
        in_plane = uw2 > 1e-24
        uw = jnp.sqrt(jnp.where(in_plane, uw2, 1.0))
        cos_a = jnp.where(in_plane, u / uw, 1.0)
        sin_a = jnp.where(in_plane, w / uw, 0.0)
        moving = V2 > 1e-24
        V = jnp.sqrt(jnp.where(moving, V2, 1.0))
        cos_b = jnp.where(moving, jnp.where(in_plane, uw, 0.0) / V, 1.0)
        sin_b = jnp.where(moving, vy / V, 0.0)
        cos_a2 = jnp.sqrt(0.5 * (1.0 + cos_a))  # alpha in [-90, 90] deg: cos(alpha/2) >= 0.7
        cos_b2 = jnp.sqrt(0.5 * (1.0 + cos_b))
        sin_a2, sin_b2 = sin_a / (2.0 * cos_a2), sin_b / (2.0 * cos_b2)
        sin_2a, sin_2b = 2.0 * sin_a * cos_a, 2.0 * sin_b * cos_b
        q = 0.5 * rho * V2
        X = q * (
            -self.CD0_S_h * cos_a**2 * cos_b**2
            + self.K_h_I1_S_h * (sin_2a * sin_a2 + sin_2b * sin_b2)
        )
        Y = -q * self.K_h_I1_S_h * cos_b2 * sin_2b
        Z = -q * self.K_h_I1_S_h * cos_a2 * sin_2a
        M = -q * self.K_h_I3_S_h_L * cos_a2 * sin_2a
        N = q * self.K_h_I3_S_h_L * cos_b2 * sin_2b
        Fx = sign_u * X
        Mx, My, Mz = 0.0 * M, sign_u * M, sign_u * N
        if self.subtract_ideal_munk:
            # exactly the translational Munk couple that C_A(nu_r) adds (origin velocity)
            v_o = s.nu_r[:3]
            munk = jnp.cross(matvec(self.M_A11, v_o), v_o)
            Mx, My, Mz = Mx - munk[0], My - munk[1], Mz - munk[2]
        rx, ry, rz = self.r_cv[0], self.r_cv[1], self.r_cv[2]
        tau = jnp.stack(
            [Fx, Y, Z, Mx + ry * Z - rz * Y, My + rz * Fx - rx * Z, Mz + rx * Y - ry * Fx]
        )
        return tau + self._crossflow(s, rho)

    def _crossflow(self, s: FlightState, rho: jax.Array) -> Float[Array, " 6"]:
        _, vy, vz = air_velocity_components(s, self.strip_r)
        k = -0.5 * rho * self.strip_weight * jnp.sqrt(vy * vy + vz * vz + SQRT_GUARD)
        return _wrenches((0.0 * vy, k * vy, k * vz), self.strip_r)


class FinAero(eqx.Module):
    """Fins at local incidence: lift (with stall), crossflow drag and skin friction.

    Attributes
    ----------
    r_ac : (n_fins, 3) aerodynamic centres relative to the origin [m]
    normal : (n_fins, 3) unit fin normals ``n = x_b x e_r``
    area : planform area of one fin [m^2]
    lift_slope_eta : ``a_L eta_f`` [1/rad]
    cd_cross : crossflow drag coefficient ``C_Dcf`` [-]
    cd_skin : zero-incidence drag coefficient ``C_Df0`` [-]
    alpha_stall : stall incidence [rad]
    """

    r_ac: jax.Array
    normal: jax.Array
    area: jax.Array
    lift_slope_eta: jax.Array
    cd_cross: jax.Array
    cd_skin: jax.Array
    alpha_stall: jax.Array
    name: str = eqx.field(static=True, default="aero_fins")

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        rho = s.air.density
        vx, vy, vz = air_velocity_components(s, self.r_ac)
        ny, nz = self.normal[:, 1], self.normal[:, 2]  # fin normals have no x component
        vn = vy * ny + vz * nz
        # Normal force opposes the normal velocity, forward or backward:
        # q sin 2a -> rho |vx| vn and q sin a |sin a| -> rho vn |vn| / 2 (no angles needed).
        lift = self.lift_slope_eta * 0.5 * rho * jnp.abs(vx) * vn
        lift = lift * stall_factor(vx, vn, self.alpha_stall)
        normal_force = -self.area * (lift + self.cd_cross * 0.5 * rho * vn * jnp.abs(vn))
        skin = -0.5 * rho * self.cd_skin * self.area * vx * jnp.abs(vx)
        return _wrenches((skin, normal_force * ny, normal_force * nz), self.r_ac)


class SurfaceAero(eqx.Module):
    """Control surfaces: the flap increment of each fin, from the inputs.

    Attributes
    ----------
    r_ac, normal, area, alpha_stall : as ``FinAero``
    flap_slope_eta : ``a_delta eta_f`` [1/rad]
    mixing : (n_fins, k) map from the k surface inputs to each fin's deflection (n-convention)
    max_deflection : deflection limit of each surface [rad]
    input_slice : static (start, stop) of the surface inputs in ``u``
    """

    r_ac: jax.Array
    normal: jax.Array
    area: jax.Array
    flap_slope_eta: jax.Array
    alpha_stall: jax.Array
    mixing: jax.Array
    max_deflection: jax.Array
    input_slice: tuple = eqx.field(static=True)
    name: str = eqx.field(static=True, default="aero_surfaces")

    def deflections(self, u: Float[Array, " n_u"]) -> Float[Array, " n_fins"]:
        """Deflection of each fin's surface [rad] (n-convention), after the limits."""
        commands = u[self.input_slice[0] : self.input_slice[1]]
        delta = matvec(self.mixing, commands)
        return jnp.clip(delta, -self.max_deflection, self.max_deflection)

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        rho = s.air.density
        delta = self.deflections(s.u)
        vx, vy, vz = air_velocity_components(s, self.r_ac)
        ny, nz = self.normal[:, 1], self.normal[:, 2]
        vn = vy * ny + vz * nz
        force = -0.5 * rho * vx * jnp.abs(vx) * self.area * self.flap_slope_eta * delta
        force = force * stall_factor(vx, vn, self.alpha_stall)
        return _wrenches((0.0 * force, force * ny, force * nz), self.r_ac)


class GondolaAero(eqx.Module):
    """Gondola bluff-body drag at its centre, with the local air velocity.

    Attributes
    ----------
    r_g : (3,) gondola centre relative to the origin [m]
    area : (3,) projected areas normal to x, y, z [m^2]
    cd_axial : ``C_Dg0`` [-]
    cd_cross : ``C_Dcg`` [-]
    """

    r_g: jax.Array
    area: jax.Array
    cd_axial: jax.Array
    cd_cross: jax.Array
    name: str = eqx.field(static=True, default="aero_gondola")

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        rho = s.air.density
        r = self.r_g[None, :]
        vx, vy, vz = air_velocity_components(s, r)
        k = -0.5 * rho * self.cd_cross * jnp.sqrt(vy * vy + vz * vz + SQRT_GUARD)
        F_axial = -0.5 * rho * self.cd_axial * self.area[0] * vx * jnp.abs(vx)
        return _wrenches((F_axial, k * self.area[1] * vy, k * self.area[2] * vz), r)
