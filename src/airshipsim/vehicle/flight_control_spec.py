"""``[flight_control]``: a JSBSim flight-control file between the inputs and the positions.

The vehicle's inputs become the commands the file's channels read; the positions the force
models read (a surface deflection, a thruster's swivel angle) are the properties its
components set (``core/flight_control.py``, ``vehicle/jsbsim_fcs_xml.py``, docs/jsbsim.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from airshipsim.vehicle.validation import SpecError, as_float

__all__ = ["FlightControlSpec"]


def _names(table: str, key: str, value: object, what: str, distinct: bool) -> dict[str, str]:
    if not isinstance(value, dict) or not value:
        raise SpecError(table, key, f"must be a table {{{what}}}")
    for k, v in value.items():
        if not isinstance(v, str) or not v.strip():
            raise SpecError(table, f"{key}.{k}", f"must be a non-empty name, got {v!r}")
    if distinct and len(set(value.values())) != len(value):
        raise SpecError(table, key, "two entries have the same value")
    return dict(value)


@dataclass(frozen=True)
class FlightControlSpec:
    """``[flight_control]`` of a vehicle file.

    Attributes
    ----------
    channels : list
        ``[{file, name}]``: the JSBSim channels, in JSBSim's order, each the one
        ``<channel name=...>`` of a JSBSim file (relative to the vehicle file's folder).
    commands : dict
        ``{property: input name}``: the commands the channels read, each an input of the
        vehicle [the property's unit, e.g. normalized -1..1].
    positions : dict
        ``{position name: property}``: the force models' inputs the channels set [SI: rad
        for a ``-rad`` property]; several may read one property (an elevator moving two
        surfaces). The force models' other inputs stay inputs.
    time_constant : float
        Time constant [s] of the lag given to an ``<actuator>`` without ``<lag>`` and to a
        ``<kinematic>``, which JSBSim moves at their rate limit (default 0.05 s).
    """

    channels: list
    commands: dict
    positions: dict
    time_constant: float = 0.05

    def __post_init__(self) -> None:
        t = "flight_control"
        if not isinstance(self.channels, list | tuple) or not self.channels:
            raise SpecError(t, "channels", "must be an array of {file, name} tables")
        channels = []
        for k, entry in enumerate(self.channels):
            key = f"channels.#{k + 1}"
            if not isinstance(entry, dict) or set(entry) != {"file", "name"}:
                raise SpecError(t, key, f"must be a table {{file, name}}, got {entry!r}")
            if not all(isinstance(v, str) and v.strip() for v in entry.values()):
                raise SpecError(t, key, f"file and name must be non-empty strings, got {entry!r}")
            channels.append(dict(entry))
        object.__setattr__(self, "channels", channels)
        object.__setattr__(
            self, "commands", _names(t, "commands", self.commands, "property = input name", True)
        )
        object.__setattr__(
            self, "positions", _names(t, "positions", self.positions, "position = property", False)
        )
        tau = as_float(t, "time_constant", self.time_constant, minimum=0.0, strictly=True)
        object.__setattr__(self, "time_constant", tau)
