"""A user controller written as a plain function, run inside the compiled simulation."""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.core.controller import Controller

if TYPE_CHECKING:
    from jaxtyping import Array, Float

__all__ = ["FunctionController"]


class FunctionController(Controller):
    """Wrap a pure function as a ``Controller``.

    Two forms:

    - stateless, ``function(t, x, params) -> u`` (``initial_state`` None);
    - with state, ``function(state, t, x) -> (state, u)`` starting from ``initial_state``
      (any pytree of arrays; use ``()`` for none).

    The function runs inside ``jit`` and ``lax.scan``: it must be JAX-traceable, i.e. written
    with ``jax.numpy``, with no Python ``if`` on values (use ``jnp.where`` / ``lax.cond``), no
    NumPy calls on ``x``, no randomness, no I/O, and it must return arrays of fixed shape,
    ``u`` of shape ``(model.n_inputs,)``. ``params`` (any pytree of arrays) is traced, so a
    new value does not recompile; the function itself is static: a new function object
    (e.g. a new ``lambda``) compiles the loop again.

    Parameters
    ----------
    function : callable
        The law (see above).
    dt : float
        Sample period [s]; the output is held in between.
    params : pytree, optional
        Parameters passed to a stateless ``function``.
    initial_state : pytree, optional
        Initial state; giving it selects the stateful form.
    """

    function: Callable = eqx.field(static=True)
    params: Any
    initial_state: Any
    stateful: bool = eqx.field(static=True)

    def __init__(
        self, function: Callable, dt: float = 0.01, params: Any = None, initial_state: Any = None
    ):
        if not callable(function):
            raise TypeError(f"FunctionController: function must be callable, got {function!r}")
        self.function = function
        self.params = params
        self.stateful = initial_state is not None
        self.initial_state = initial_state
        if self.stateful and params is not None:
            raise ValueError(
                "FunctionController: params are for the stateless form f(t, x, params); "
                "a stateful f(state, t, x) closes over its parameters or keeps them in state"
            )
        self.dt = float(dt)

    def init(self, x0: Float[Array, " n_x"]) -> Any:
        """The initial state (``()`` for the stateless form)."""
        return jax.tree_util.tree_map(jnp.asarray, self.initial_state) if self.stateful else ()

    def step(
        self, state: Any, t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[Any, Float[Array, " n_u"]]:
        """``(state, u)``."""
        if self.stateful:
            return self.function(state, t, x)
        return state, self.function(t, x, self.params)
