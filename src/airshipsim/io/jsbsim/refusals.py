"""What the JSBSim importer cannot map: refused all at once, or left out when skipped."""

from __future__ import annotations

import shlex
from collections.abc import Iterable

from airshipsim.vehicle.jsbsim_xml import XMLNode

__all__ = ["Refusals"]


class Refusals:
    """What the importer cannot map: left out when ``skip`` names it, else refused, all at
    once (one line: the first element's file and line, and every name to skip)."""

    def __init__(self, skip: Iterable[str]) -> None:
        """``skip``: the names (element tags or labels) the caller leaves out."""
        self.skip = set(skip)
        self.skipped: list[str] = []
        self.refused: list[tuple[XMLNode, str]] = []
        self.run_time: list[str] = []  # mass properties that a left-out system sets in flight
        self.needed: list[tuple[XMLNode, str]] = []  # properties nothing imported computes
        self.notes: dict[str, str] = {}  # for the vehicle file's [source]
        self.why: dict[str, str] = {}  # why a refused name cannot be imported, when not plain

    def __call__(self, node: XMLNode, what: str) -> None:
        """Refuse ``node`` under the label ``what``, or note it as left out when skipped."""
        if node.tag in self.skip or what in self.skip:
            self.skipped.append(f"{what} ({node.file.name}:{node.line})")
        else:
            self.refused.append((node, what))

    def outputs(self, body: XMLNode, label: str) -> None:
        """Note the mass properties that a left-out element sets in flight."""
        for output in (n for n in body.walk() if n.tag == "output"):
            prefixes = ("inertia/", "propulsion/tank", "buoyant_forces/", "external_reactions/")
            if output.text.startswith(prefixes):
                self.run_time.append(f"{output.text} (set by {label})")

    def check(self) -> None:
        """Raise one ``JSBSimFileError`` listing everything refused and every value needed."""
        parts, first = [], None
        if self.refused:
            first = self.refused[0][0]
            names = list(dict.fromkeys(what for _, what in self.refused))
            parts.append(
                f"not imported: {', '.join(names)}; to leave them out pass skip={names} "
                f"(CLI: {' '.join('--skip ' + shlex.quote(n) for n in names)})"
            )
            parts.extend(f"{n}: {self.why[n]}" for n in names if n in self.why)
        if self.needed:
            first = first or self.needed[0][0]
            names = list(dict.fromkeys(name for _, name in self.needed))
            parts.append(
                f"{', '.join(names)} are read (by the aerodynamics, the added mass or an "
                "external force) but nothing imported computes them; "
                f"give their values in JSBSim's units: given={{{names[0]!r}: ...}} "
                f"(CLI: {' '.join('--given ' + n + '=VALUE' for n in names)})"
            )
        if first is not None:
            raise first.error("; ".join(parts))
