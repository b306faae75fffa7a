"""``[flight_control]`` to ``core.flight_control.FlightControl`` and the lags of its actuators.

The vehicle's force models read positions (``build_model`` names them); a flight control
sets some of them from its commands. The model's inputs are then the commands followed by
the positions it does not set, in their order (docs/jsbsim.md, "Flight control").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from airshipsim.core.flight_control import FlightControl
from airshipsim.vehicle.jsbsim_fcs_xml import FCSComponent, FCSDefinition, parse_channels
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError
from airshipsim.vehicle.validation import SpecError

if TYPE_CHECKING:
    from airshipsim.vehicle.flight_control_spec import FlightControlSpec
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["FlightControlParts", "flight_control_parts"]

_T = "flight_control"


@dataclass(frozen=True)
class FlightControlParts:
    """A vehicle's parsed ``[flight_control]``: its table and its channels."""

    table: FlightControlSpec
    definition: FCSDefinition

    def producer(self, position: str) -> FCSComponent:
        """The component that sets ``position``'s property."""
        prop = self.table.positions[position]
        return next(c for c in reversed(self.definition.components) if prop in c.sets)

    def lags(self) -> dict[str, tuple[float, float]]:
        """``{position: (time constant [s], rate limit [unit/s])}`` of the lagged positions."""
        out = {}
        for position in self.table.positions:
            c = self.producer(position)
            if c.lagged:
                tau = c.time_constant if c.time_constant is not None else self.table.time_constant
                out[position] = (tau, c.rate_limit)
        return out

    def check_positions(self, positions: tuple[str, ...]) -> None:
        """Every position it sets is one the force models read."""
        for name in self.table.positions:
            if name not in positions:
                raise SpecError(
                    _T, f"positions.{name}", f"no force model reads it; they read {list(positions)}"
                )

    def module(self, positions: tuple[str, ...]) -> tuple[FlightControl, tuple[str, ...]]:
        """The ``FlightControl`` for the force models' ``positions`` and the model's input
        names (the commands, then the positions passed through)."""
        table = self.table
        self.check_positions(positions)
        passed = [p for p in positions if p not in table.positions]
        inputs = (*table.commands.values(), *passed)
        clash = sorted(set(table.commands.values()) & set(passed))
        if clash:
            raise SpecError(_T, "commands", f"{clash} are also force-model inputs: rename them")
        sources: list[tuple[str, str | int]] = []
        for p in positions:
            if p in table.positions:
                sources.append(("property", table.positions[p]))
            else:
                sources.append(("input", len(table.commands) + passed.index(p)))
        components = self.definition.components
        module = FlightControl(
            nodes=tuple(c.value for c in components),
            sets=tuple(c.sets for c in components),
            commands=(*table.commands, *([None] * len(passed))),
            positions=tuple(sources),
            position_names=tuple(positions),
        )
        return module, inputs


def flight_control_parts(spec: VehicleSpec) -> FlightControlParts | None:
    """The vehicle's ``[flight_control]`` parsed and checked: every property its channels read
    is a command or set by a component before, every position is set, every command read."""
    table = spec.flight_control
    if table is None:
        return None
    try:
        definition = parse_channels((c["file"], c["name"]) for c in table.channels)
    except JSBSimFileError as exc:
        raise SpecError(_T, "channels", str(exc)) from None
    set_by = {name for c in definition.components for name in c.sets}
    for position, prop in table.positions.items():
        if prop not in set_by:
            raise SpecError(
                _T, f"positions.{position}", f"no component of the channels sets {prop!r}"
            )
    reads = definition.reads()
    missing = sorted(reads - set(table.commands))
    if missing:
        raise SpecError(_T, "commands", f"the channels read {missing}: give each an input name")
    unread = sorted(set(table.commands) - reads)
    if unread:
        raise SpecError(_T, "commands", f"no channel reads {unread}")
    return FlightControlParts(table, definition)
