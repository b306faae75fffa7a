"""The controller interface: a controller in the loop owns its state."""

from __future__ import annotations

import abc

import equinox as eqx

__all__ = ["Controller"]


class Controller(eqx.Module):
    """Interface of a controller in the loop; it owns its state.

    Subclasses set ``dt`` (its sample period [s], an integer multiple of the simulation
    step) and implement ``init(x0) -> state`` and ``step(state, t, x) -> (state, u)``, both
    pure and JAX-traceable. The output ``u`` is held until the next sample.
    """

    dt: float = eqx.field(static=True)

    @abc.abstractmethod
    def init(self, x0):
        """See the class docstring."""

    @abc.abstractmethod
    def step(self, state, t, x):
        """See the class docstring."""
