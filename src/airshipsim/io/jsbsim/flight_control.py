"""The JSBSim channels that set what the imported vehicle reads, as ``[flight_control]``.

The imported force models read positions: the aerodynamics' surface positions
(``fcs/elevator-pos-deg`` reads ``fcs/elevator-pos-rad``, which JSBSim's flight control
sets) and the engines' swivel angles (``propulsion/engine[k]/pitch-angle-rad``). The
channels that set them, and the channels those read, are imported in JSBSim's order
(every ``<system>``, then ``<autopilot>``, then ``<flight_control>``: FGFDMExec's
LoadModel); what they read and nothing sets becomes a command input (``pilot_pitch_cmd``
for ``fcs/pilot/pitch-cmd-norm``). The other channels are refused unless skipped
(``channel:NAME``, or ``system:NAME`` / ``flight_control`` when none of theirs is imported).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from airshipsim.vehicle.jsbsim_fcs_xml import (
    FCSComponent,
    FCSDefinition,
    component_property,
    find_channel,
    parse_channel,
)
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError, XMLNode, read_xml, to_xml

if TYPE_CHECKING:
    from airshipsim.io.jsbsim.refusals import Refusals

__all__ = [
    "ChannelSource",
    "command_name",
    "import_flight_control",
    "wanted_positions",
    "channels_xml",
]

_COMMAND_PREFIXES = ("fcs/", "ap/")  # what a pilot or an autopilot sets
_ORDER = {"system": 0, "autopilot": 1, "flight_control": 2}


@dataclass
class ChannelSource:
    """A ``<system>``, ``<autopilot>`` or ``<flight_control>``: its element in the aircraft
    file, its body (the included file's root) and its skip label."""

    node: XMLNode
    body: XMLNode
    label: str
    imported: list[str] = field(default_factory=list)


def command_name(prop: str) -> str:
    """The input name of a command property: ``fcs/pilot/pitch-cmd-norm`` ->
    ``pilot_pitch_cmd``."""
    base = prop.removeprefix("fcs/").removesuffix("-norm")
    return base.replace("/", "_").replace("-", "_")


def wanted_positions(controls: Mapping[str, str], n_engines: int) -> dict[str, str]:
    """``{property: position name}`` a flight control may set: the ``-pos-rad`` property of
    each surface the aerodynamics read (``controls``: property -> input), and each engine's
    pitch (swivel) angle (``vector_engine<k>``)."""
    wanted = {}
    for prop, name in controls.items():
        for suffix in ("-pos-deg", "-pos-rad"):
            if prop.endswith(suffix):
                wanted[prop.removesuffix(suffix) + "-pos-rad"] = name
    for k in range(n_engines):
        wanted[f"propulsion/engine[{k}]/pitch-angle-rad"] = f"vector_engine{k}"
    return wanted


def _component_sets(element: XMLNode) -> set[str]:
    """What a component element sets, read from its XML (also when it cannot be imported)."""
    try:
        own = {component_property(element)}
    except JSBSimFileError:
        own = set()
    return own | {o.text.strip() for o in element.find_all("output")}


@dataclass
class _Channel:
    source: ChannelSource
    node: XMLNode
    components: tuple[FCSComponent, ...] | None
    error: JSBSimFileError | None
    sets: set[str]

    @property
    def name(self) -> str:
        return self.node.attrib.get("name", "")

    def reads(self) -> set[str]:
        """What its components read that none of them sets before."""
        return set(FCSDefinition(self.components or ()).reads())


def _channels(sources: list[ChannelSource]) -> list[_Channel]:
    ordered = sorted(sources, key=lambda s: _ORDER[s.node.tag])
    out = []
    for source in ordered:
        for node in source.body.find_all("channel"):
            sets = set().union(*(_component_sets(c) for c in node.children))
            try:
                out.append(_Channel(source, node, parse_channel(node), None, sets))
            except JSBSimFileError as exc:
                out.append(_Channel(source, node, None, exc, sets))
    return out


def _needed(channels: list[_Channel], wanted: set[str]) -> list[_Channel]:
    """The channels that set a wanted property or what such a channel reads (fixpoint)."""
    props, needed = set(wanted), []
    changed = True
    while changed:
        changed = False
        for ch in channels:
            if ch not in needed and ch.sets & props:
                needed.append(ch)
                props |= ch.reads()
                changed = True
    return [ch for ch in channels if ch in needed]


def import_flight_control(
    sources: list[ChannelSource], wanted: Mapping[str, str], refuse: Refusals
) -> dict[str, Any] | None:
    """The ``[flight_control]`` table of the channels that set ``wanted`` properties (None
    when none does). Unimportable needed channels raise unless skipped (``channel:NAME``);
    the channels not needed are refused unless skipped."""
    channels = _channels(sources)
    needed, refused = [], []
    for ch in _needed(channels, set(wanted)):
        token = f"channel:{ch.name}"
        if ch.source.label in refuse.skip:
            continue  # left out with its whole system, below
        if ch.error is not None:
            refuse.why[token] = f"it sets what the vehicle reads, but {ch.error}"
        if token in refuse.skip or ch.error is not None:
            refuse(ch.node, token)
            refused.append(ch)
            continue
        needed.append(ch)
    set_by_needed = set().union(*(ch.sets for ch in needed)) if needed else set()
    commands: dict[str, str] = {}
    for ch in needed:
        for prop in sorted(ch.reads() - set_by_needed):
            if not prop.startswith(_COMMAND_PREFIXES):
                raise JSBSimFileError(ch.node.file, ch.node.line, "channel",
                                      f"{ch.name!r} reads {prop!r}, a flight quantity a flight "
                                      "control cannot read here; to leave it out pass "
                                      f"skip=['channel:{ch.name}']")  # fmt: skip
            commands[prop] = command_name(prop)
    for ch in needed:
        ch.source.imported.append(ch.name)
    for source in sources:
        left = [ch for ch in channels if ch.source is source and ch not in needed + refused]
        if not source.imported and len(left) == len(source.body.find_all("channel")):
            refuse(source.node, source.label)
            refuse.outputs(source.body, source.label)
            continue
        for ch in left:
            refuse(ch.node, f"channel:{ch.name}")
            refuse.outputs(ch.node, f"channel {ch.name!r}")
    if not needed:
        return None
    positions = {name: prop for prop, name in wanted.items() if prop in set_by_needed}
    return {
        "channels": [{"file": str(ch.node.file), "name": ch.name} for ch in needed],
        "commands": commands,
        "positions": positions,
    }


def channels_xml(channels: list[Mapping[str, str]], name: str) -> str:
    """One ``<flight_control>`` file holding the channels ``[{file, name}]`` in order, each
    headed by a comment naming the file and line it was copied from."""
    roots: dict[str, XMLNode] = {}
    parts = ['<?xml version="1.0"?>\n',
             f"<!-- The channels of {name} that set what the airshipsim vehicle reads, copied "
             "by `airshipsim import jsbsim`. -->\n",
             f'<flight_control name="{name} (imported)">\n']  # fmt: skip
    for entry in channels:
        file = entry["file"]
        if file not in roots:
            roots[file] = read_xml(file)
        channel = find_channel(roots[file], entry["name"])
        parts.append(f" <!-- {Path(file).name}, line {channel.line} -->\n")
        parts.append(to_xml(channel, " "))
    parts.append("</flight_control>\n")
    return "".join(parts)
