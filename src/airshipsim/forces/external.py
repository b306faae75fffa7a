"""A user-supplied wrench: the generic hook for disturbances and models not yet built in."""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import equinox as eqx
import jax.numpy as jnp

from airshipsim.forces.context import FlightState

if TYPE_CHECKING:
    from jaxtyping import Array, Float

__all__ = ["ExternalWrench"]


class ExternalWrench(eqx.Module):
    """Wrench from a pure JAX function ``function(t, x, u) -> (6,)``.

    The function returns ``[X, Y, Z, L, M, N]`` in body axes about the body origin
    [N, N m]. It must be traceable (no Python branching on values, no randomness).

    Attributes
    ----------
    function : callable
        ``(t [s], x (n_x,), u (n_u,)) -> (6,)`` body wrench about the origin.
    name : str
        Label of the contribution in trajectory outputs.
    """

    function: Callable = eqx.field(static=True)
    name: str = eqx.field(static=True, default="external")

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        return jnp.asarray(self.function(s.t, s.x, s.u), dtype=float).reshape(6)
