"""The flight-control system block: commands in, surface and swivel positions out.

``FlightControl(u)`` maps the model's input vector (the commands) to the positions the force
models read, before the actuator lags (``core/model.py``, ``Lags``): each position is either
a property computed by the flight-control components, in their order, from the commands, or
one of the inputs passed through. The components are ``function_tree`` nodes (JSBSim's
static components, ``vehicle/jsbsim_fcs_xml.py``), so the map is pure ``jax.numpy`` and
works under ``jit``, ``vmap`` and ``grad``.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.forces.aerodynamics.function_tree import Node

if TYPE_CHECKING:
    from jaxtyping import Array, Float

__all__ = ["FlightControl"]


class FlightControl(eqx.Module):
    """Commands to positions through flight-control components.

    Attributes
    ----------
    nodes : the components' values, in order, each a node of the properties set so far
    sets : per node, the properties it sets (static)
    commands : the property of each command input ``u[k]``, ``None`` for a passed input
    positions : per position, ``("property", name)`` or ``("input", k)`` (static)
    position_names : the positions' names, the force models' input names (static)
    """

    nodes: tuple[Node, ...]
    sets: tuple[tuple[str, ...], ...] = eqx.field(static=True)
    commands: tuple[str | None, ...] = eqx.field(static=True)
    positions: tuple[tuple[str, str | int], ...] = eqx.field(static=True)
    position_names: tuple[str, ...] = eqx.field(static=True)

    def __check_init__(self) -> None:
        known = {c for c in self.commands if c is not None}
        for names in self.sets:
            known |= set(names)
        for kind, source in self.positions:
            if kind == "property" and source not in known:
                raise ValueError(f"no flight-control component sets {source!r}")
            if kind == "input" and not 0 <= int(source) < len(self.commands):
                raise ValueError(f"input index {source} outside the {len(self.commands)} inputs")

    def properties(self, u: Float[Array, " n_u"]) -> dict[str, jax.Array]:
        """Every property: the commands and what each component sets [their units]."""
        values = {p: u[k] for k, p in enumerate(self.commands) if p is not None}
        for node, names in zip(self.nodes, self.sets, strict=True):
            value = node(values)
            values.update(dict.fromkeys(names, value))
        return values

    def __call__(self, u: Float[Array, " n_u"]) -> Float[Array, " n_pos"]:
        """The positions for commands ``u`` (shape ``(len(position_names),)``)."""
        values = self.properties(u)
        return jnp.stack(
            [values[str(s)] if kind == "property" else u[int(s)] for kind, s in self.positions]
        )
