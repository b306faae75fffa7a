"""Isotropic quadratic drag at a point: ``F = -0.5 rho S C_D |v_r| v_r``.

Used by NESC check case 4 (sphere, constant C_D) and by the micro-airship of seed 000
(eq. 6-7, ``S = Vol^(2/3)``). It produces no lift, side force or moment about its point; a
moment about the origin comes only from the lever arm.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.constants import SQRT_GUARD
from airshipsim.forces.context import FlightState
from airshipsim.frames import transport_wrench

if TYPE_CHECKING:
    from jaxtyping import Array, Float

__all__ = ["QuadraticDrag"]


class QuadraticDrag(eqx.Module):
    """Quadratic drag of the air-relative velocity of a point.

    Attributes
    ----------
    reference_area : reference area S [m^2]
    drag_coefficient : C_D [-]
    r_point : (3,) point where drag acts, relative to the origin, body axes [m]
    """

    reference_area: jax.Array
    drag_coefficient: jax.Array
    r_point: jax.Array
    name: str = eqx.field(static=True, default="aerodynamics")

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Wrench about the origin [N, N m]."""
        v_r = s.nu_r[:3] + jnp.cross(s.nu_r[3:], self.r_point)
        # sqrt(|v|^2 + tiny) keeps the gradient finite at v = 0, where the force is 0 anyway.
        speed = jnp.sqrt(v_r @ v_r + SQRT_GUARD)
        F_b = -0.5 * s.air.density * self.reference_area * self.drag_coefficient * speed * v_r
        return transport_wrench(jnp.concatenate([F_b, jnp.zeros(3)]), self.r_point)
