"""The state-vector layout, defined once and used by the RHS, results, plots and GUI.

``x = [p_n(3), q_nb(4), nu(6), extra states]`` (docs/conventions.md): position of the body origin in
NED [m], attitude quaternion body to NED (scalar first) [-], body velocities of the origin
relative to the earth ``[u, v, w]`` [m/s] and body rates ``[p, q, r]`` [rad/s].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    import jax
    import numpy as np

__all__ = ["StateLayout", "RIGID_BODY_LAYOUT"]

# A state array, JAX or NumPy: ``view`` returns slices of the same kind.
_ArrayT = TypeVar("_ArrayT", "jax.Array", "np.ndarray")


@dataclass(frozen=True)
class StateLayout:
    """Named blocks of the state vector.

    Attributes
    ----------
    blocks : tuple of (str, int, tuple of str[, tuple of float])
        ``(block name, size, component names[, divergence scales])`` in order. A component
        whose magnitude exceeds ``scale * divergence_limit`` counts as diverged (default
        scale 1).
    """

    blocks: tuple

    @property
    def size(self) -> int:
        """Number of states."""
        return sum(block[1] for block in self.blocks)

    def slice(self, block: str) -> slice:
        """Slice of ``block`` in the state vector."""
        start = 0
        for name, n, *_ in self.blocks:
            if name == block:
                return slice(start, start + n)
            start += n
        raise KeyError(f"no state block {block!r}; blocks are {[b for b, _, _ in self.blocks]}")

    @property
    def names(self) -> tuple[str, ...]:
        """Name of every state component, in order."""
        return tuple(c for block in self.blocks for c in block[2])

    @property
    def divergence_scales(self) -> tuple[float, ...]:
        """Per-component scale of the divergence limit."""
        out = []
        for block in self.blocks:
            out.extend(block[3] if len(block) > 3 else (1.0,) * block[1])
        return tuple(out)

    def view(self, x: _ArrayT) -> dict[str, _ArrayT]:
        """Dict of the blocks of ``x`` (array slices; the last axis is the state axis)."""
        return {block[0]: x[..., self.slice(block[0])] for block in self.blocks}


# Divergence limits with the default 1e8: 1e8 m, 1e5 m/s, 1e4 rad/s, |q_i| 10.
RIGID_BODY_LAYOUT = StateLayout(
    (
        ("p_n", 3, ("north", "east", "down")),
        ("q_nb", 4, ("q0", "q1", "q2", "q3"), (1e-7,) * 4),
        ("nu", 6, ("u", "v", "w", "p", "q", "r"), (1e-3,) * 3 + (1e-4,) * 3),
    )
)
