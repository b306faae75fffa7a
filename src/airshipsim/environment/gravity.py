"""Gravity models: magnitude of the gravitational acceleration along local NED down.

Assumptions: flat-earth NED frame, gravity along +z_n (down); the round-earth model only
changes the magnitude with altitude, ``g(h) = GM / (R + h)^2``. Earth rotation (centripetal
and Coriolis) is not modelled.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax.numpy as jnp

if TYPE_CHECKING:
    import jax
    from jax.typing import ArrayLike

__all__ = ["ConstantGravity", "InverseSquareGravity", "STANDARD_GRAVITY"]

STANDARD_GRAVITY = 9.80665  # [m/s^2] conventional standard gravity (CGPM 1901)


class ConstantGravity(eqx.Module):
    """Uniform gravity ``g`` [m/s^2] along NED down (papers use 9.8 or 9.80665)."""

    g: float = STANDARD_GRAVITY

    def __call__(self, h: ArrayLike) -> jax.Array:
        """Gravitational acceleration [m/s^2] at geometric altitude ``h`` [m]."""
        return jnp.full(jnp.shape(h), self.g, dtype=jnp.result_type(float))


class InverseSquareGravity(eqx.Module):
    """Point-mass gravitation ``g(h) = mu / (R + h)^2`` along NED down.

    Attributes
    ----------
    mu : float
        Gravitational parameter GM [m^3/s^2]; default WGS-84 (3.986004418e14).
    radius : float
        Earth radius R [m] at which ``h = 0``; default the mean radius 6371008.8 m.
    """

    mu: float = 3.986004418e14
    radius: float = 6_371_008.8

    def __call__(self, h: ArrayLike) -> jax.Array:
        """Gravitational acceleration [m/s^2] at geometric altitude ``h`` [m]."""
        r = self.radius + jnp.asarray(h, dtype=jnp.result_type(float))
        return self.mu / (r * r)
