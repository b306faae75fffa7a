"""Ground contact points: landing gear and structure touching the flat ground.

Each point ``i`` is fixed in the body (``r_i`` from the origin, body axes). The ground is the
horizontal plane at ``ground_altitude`` [m], its normal up (``n = -z_NED``). With the point's
NED position ``p_i = p_n + R_nb r_i`` and velocity ``v_i = R_nb (v + omega x r_i)``:

- penetration ``d = ground_altitude + p_i,z`` (below the ground when positive), its rate
  ``d_dot = v_i,z`` (positive while compressing);
- normal force ``F_n = max(0, k d + c d_dot)`` along ``n``: a spring and damper that never
  pulls (JSBSim's FGLGear strut force, linear spring, the same damping both ways; the same
  Kelvin-Voigt law as the fleet contacts, ``forces/contact.py``);
- friction opposing the slip ``v_t`` (the point's velocity along the ground), Coulomb's law
  regularized below ``v_eps``: ``F_t = -F_n (mu_roll v_r e_r + mu_side v_s e_s) /
  max(|v_t|, v_eps)``, ``e_r`` the wheel's rolling direction (the body x axis laid on the
  ground), ``e_s = n x e_r``. A structure point, or a castering wheel (JSBSim's
  ``max_steer`` of 360 deg, which turns freely into the slip), has one coefficient in every
  direction (``mu_roll = mu_side``).

Named simplification: there is no sticking. JSBSim holds a point still with its static
friction (a constraint solved in FGAccelerations); here, below ``v_eps`` the friction is
viscous, so on a slope or in a steady wind a parked vehicle creeps at about ``v_eps x (the
tangential load) / (mu F_n)``; ``v_eps`` (default 1e-3 m/s) sets how slowly.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.contact_geometry import unit_or
from airshipsim.forces.context import FlightState
from airshipsim.frames import dot, rotate_rows

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Array, Float

__all__ = ["GroundContacts"]


def _nonnegative(name: str, value: npt.ArrayLike, n: int) -> jax.Array:
    array = np.broadcast_to(np.asarray(value, dtype=float), (n,))
    if not np.all(np.isfinite(array)) or np.any(array < 0.0):
        raise ValueError(f"GroundContacts.{name}: must be finite and >= 0, got {array}")
    return jnp.asarray(array)


class GroundContacts(eqx.Module):
    """Contact points against the flat ground (module docstring).

    Parameters
    ----------
    r : (S, 3) points relative to the body origin, body axes [m]
    k : (S,) spring constants [N/m]
    c : (S,) damping constants [N s/m]
    mu_roll : (S,) friction along the rolling direction [-]
    mu_side : (S,) friction across it [-]
    ground_altitude : altitude of the ground [m]
    v_eps : slip speed below which friction is viscous [m/s]
    name : label of the contribution in the outputs
    """

    r: jax.Array
    k: jax.Array
    c: jax.Array
    mu_roll: jax.Array
    mu_side: jax.Array
    ground_altitude: jax.Array
    v_eps: jax.Array
    name: str = eqx.field(static=True)

    def __init__(
        self,
        r: npt.ArrayLike,
        k: npt.ArrayLike,
        c: npt.ArrayLike,
        mu_roll: npt.ArrayLike = 0.0,
        mu_side: npt.ArrayLike = 0.0,
        ground_altitude: float = 0.0,
        v_eps: float = 1e-3,
        name: str = "ground",
    ):
        points = np.asarray(r, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or not np.all(np.isfinite(points)):
            raise ValueError(f"GroundContacts.r: must be finite, shape (S, 3), got {points.shape}")
        n = points.shape[0]
        self.r = jnp.asarray(points)
        self.k = _nonnegative("k", k, n)
        self.c = _nonnegative("c", c, n)
        self.mu_roll = _nonnegative("mu_roll", mu_roll, n)
        self.mu_side = _nonnegative("mu_side", mu_side, n)
        self.ground_altitude = jnp.asarray(float(ground_altitude))
        if not float(v_eps) > 0.0:
            raise ValueError(f"GroundContacts.v_eps: must be > 0 [m/s], got {v_eps}")
        self.v_eps = jnp.asarray(float(v_eps))
        self.name = name

    def point_forces(self, s: FlightState) -> Float[Array, "S 3"]:
        """The force on each point, NED axes [N]."""
        p_i = s.p_n + rotate_rows(s.R_nb, self.r)
        v_b = s.nu[:3] + jnp.cross(s.nu[3:], self.r)
        v_i = rotate_rows(s.R_nb, v_b)
        d = self.ground_altitude + p_i[:, 2]
        f_n = jnp.where(d > 0.0, jnp.maximum(self.k * d + self.c * v_i[:, 2], 0.0), 0.0)
        x_ground = jnp.array([s.R_nb[0, 0], s.R_nb[1, 0], 0.0])
        e_r = unit_or(x_ground, jnp.array([1.0, 0.0, 0.0]))  # nose straight up: north
        e_s = jnp.array([-e_r[1], e_r[0], 0.0])  # n x e_r with n = (0, 0, -1)
        v_r, v_s = dot(v_i, e_r), dot(v_i, e_s)
        slip = jnp.maximum(jnp.sqrt(v_r**2 + v_s**2), self.v_eps)
        f_t = -(f_n / slip)[:, None] * (
            (self.mu_roll * v_r)[:, None] * e_r + (self.mu_side * v_s)[:, None] * e_s
        )
        return f_t + f_n[:, None] * jnp.array([0.0, 0.0, -1.0])

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        F_b = rotate_rows(s.R_nb.T, self.point_forces(s))
        return jnp.concatenate([F_b.sum(axis=0), jnp.cross(self.r, F_b).sum(axis=0)])
