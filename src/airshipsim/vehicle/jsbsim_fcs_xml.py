"""JSBSim flight-control channels (``<flight_control>``, ``<system>``) to function trees.

A JSBSim flight-control system turns the pilot's normalized commands into surface and
swivel positions through channels of components, run in file order every frame
(FGFCS.cpp). The static components become ``function_tree`` nodes of the properties they
read; the two with motion (``<actuator>``, ``<kinematic>``) become a node for their command
and a first-order lag with a rate limit for their position (the vehicle's actuator states).

Semantics, checked against JSBSim 1.3 in ``tests/test_jsbsim_fcs.py``:

- the component's property is its ``name`` when that holds a ``/``, else ``fcs/`` + the name
  lower-cased with blanks as ``-`` (FGPropertyManager::mkPropertyName); ``<output>`` copies
  the value to further properties. An ``<input>`` is a property, ``-`` before it negates it.
- ``<summer>``: the sum of its inputs plus ``<bias>``; ``<pure_gain>``: ``gain x input``;
  ``<scheduled_gain>``: ``gain x table x input``; ``<aerosurface_scale>``: zero-centered by
  default, ``input x range_max / domain_max`` for ``input >= 0`` and
  ``input x range_min / domain_min`` below (``<zero_centered>0``: the straight line from
  ``(domain_min, range_min)`` to ``(domain_max, range_max)``), then ``x gain`` (FGGain.cpp).
  A negative input of a scale whose domain starts at 0 is ``0/0``: NaN in JSBSim and here.
- ``<clipto>`` of any component: ``min(max(value, min), max)``.
- ``<actuator>``: command ``input + bias``, clipped; position: a lag ``1/<lag>`` [s] with
  ``<rate_limit>`` [unit/s]. Without ``<lag>`` JSBSim moves the position at the rate limit
  until it meets the command; here it is a lag of ``time_constant`` (a named option of
  ``[flight_control]``, default 0.05 s) with that rate limit. The clip is applied to the
  command: the same for a position that starts within the limits.
- ``<kinematic>``: command ``input x the last detent`` (unless ``<noscale/>``), clipped to the
  first and last detents; position: moves at ``detent step / time`` [unit/s] (equal for all
  steps, else refused), as a lag of ``time_constant`` with that rate limit.

Everything else is refused with its file, element and line: another component kind
(``switch``, ``pid``, filters, ``fcs_function``...), an element of a component that would be
ignored (``<delay>``, a cyclic clip, deadband, hysteresis, a one-sided rate limit, failure
flags), a lagged position that another component reads (it would read the command).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass

from airshipsim.forces.aerodynamics.function_tree import (
    Node,
    Operation,
    Property,
    Value,
    property_names,
)
from airshipsim.vehicle.jsbsim_aero_xml import NOTES, parse_number, parse_table
from airshipsim.vehicle.jsbsim_xml import XMLNode, read_xml

__all__ = [
    "FCSComponent",
    "FCSDefinition",
    "COMPONENTS",
    "component_property",
    "parse_channel",
    "find_channel",
    "parse_channels",
]

#: The component kinds imported (module docstring).
COMPONENTS = (
    "summer",
    "pure_gain",
    "scheduled_gain",
    "aerosurface_scale",
    "actuator",
    "kinematic",
)
_COMMON = {"input", "output", "clipto", *NOTES}
_CHILDREN = {
    "summer": {"bias"},
    "pure_gain": {"gain"},
    "scheduled_gain": {"gain", "table"},
    "aerosurface_scale": {"gain", "domain", "range", "zero_centered"},
    "actuator": {"lag", "rate_limit", "bias"},
    "kinematic": {"traverse", "noscale"},
}
_ZERO_ONLY = ("deadband_width", "hysteresis_width")  # an actuator's, accepted only when 0


@dataclass(frozen=True)
class FCSComponent:
    """One component: its property, the properties it also sets, its value and, for an
    actuator or kinematic, its position's lag.

    Attributes
    ----------
    element : the ``XMLNode`` it came from
    name : its property (module docstring)
    outputs : the ``<output>`` properties
    value : its value, or its command for a lagged one, as a node of the properties it reads
    rate_limit : largest rate of the position [unit/s] (``inf`` without one); lagged only
    time_constant : the lag's time constant [s]; ``None``: the ``[flight_control]`` option
    lagged : whether the position follows ``value`` through a lag
    """

    element: XMLNode
    name: str
    outputs: tuple[str, ...]
    value: Node
    rate_limit: float = math.inf
    time_constant: float | None = None
    lagged: bool = False

    @property
    def sets(self) -> tuple[str, ...]:
        """Every property this component sets: its own and its outputs."""
        return (self.name, *self.outputs)


@dataclass(frozen=True)
class FCSDefinition:
    """The components of some channels, in JSBSim's order."""

    components: tuple[FCSComponent, ...]

    def reads(self) -> frozenset[str]:
        """The properties the components read that none of them sets (their inputs)."""
        set_so_far: set[str] = set()
        needed: set[str] = set()
        for c in self.components:
            needed |= property_names(c.value) - set_so_far
            set_so_far |= set(c.sets)
        return frozenset(needed)


def component_property(element: XMLNode) -> str:
    """A component's property: its name when it holds a ``/``, else ``fcs/<name>``
    lower-cased with blanks as ``-``."""
    name = element.attrib.get("name", "").strip()
    if not name:
        raise element.error("a flight-control component needs a name")
    if "/" in name:
        return name
    return "fcs/" + "".join("-" if c.isspace() else c.lower() for c in name)


def _signed(node: XMLNode, text: str) -> Node:
    """A property (``-`` before it negates it) or a number."""
    text = text.strip()
    if not text or any(c.isspace() for c in text):
        raise node.error(f"needs one property name or number, got {node.text!r}")
    try:
        return Value(parse_number(node, text, "a number"))
    except ValueError:
        pass
    if text.startswith("-"):
        return Operation("product", (Value(-1.0), Property(text[1:])))
    return Property(text)


def _one(element: XMLNode, tag: str) -> XMLNode | None:
    found = element.find_all(tag)
    if len(found) > 1:
        raise found[1].error(f"a second <{tag}> (JSBSim reads one)")
    return found[0] if found else None


def _clip(element: XMLNode, value: Node) -> Node:
    clip = _one(element, "clipto")
    if clip is None:
        return value
    if clip.attrib.get("type", "").strip():
        raise clip.error(f"clipto type {clip.attrib['type']!r} is not supported")
    low, high = clip.require("min"), clip.require("max")
    return Operation(
        "min", (Operation("max", (value, _signed(low, low.text))), _signed(high, high.text))
    )


def _scale(element: XMLNode, value: Node) -> Node:
    domain, range_ = element.find("domain"), element.require("range")
    in_min, in_max = -1.0, 1.0
    if domain is not None:
        in_min = parse_number(domain, domain.require("min").text, "domain min")
        in_max = parse_number(domain, domain.require("max").text, "domain max")
    out_min = parse_number(range_, range_.require("min").text, "range min")
    out_max = parse_number(range_, range_.require("max").text, "range max")
    centred = element.find("zero_centered")
    if centred is None or parse_number(centred, centred.text, "zero_centered") != 0.0:
        positive = Operation(
            "product", (value, Operation("quotient", (Value(out_max), Value(in_max))))
        )
        negative = Operation(
            "product", (value, Operation("quotient", (Value(out_min), Value(in_min))))
        )
        lower = Operation("lt", (value, Value(0.0)))
        return Operation("ifthen", (lower, negative, positive))
    slope = (out_max - out_min) / (in_max - in_min)
    shifted = Operation("difference", (value, Value(in_min)))
    return Operation("sum", (Value(out_min), Operation("product", (shifted, Value(slope)))))


def _gain(element: XMLNode) -> Node:
    gain = _one(element, "gain")
    return Value(1.0) if gain is None else _signed(gain, gain.text)


def _plain_rate(element: XMLNode) -> float:
    rate = _one(element, "rate_limit")
    if rate is None:
        return math.inf
    if rate.attrib:
        raise rate.error("a one-sided rate limit (sense=) is not supported")
    value = parse_number(rate, rate.text, "a rate limit (a property is not supported)")
    if value <= 0.0:
        raise rate.error(f"a rate limit must be positive, got {value:g}")
    return value


def _detents(element: XMLNode) -> tuple[float, float, float]:
    """``(first, last, rate)`` of a kinematic's ``<traverse>``."""
    settings = element.require("traverse").find_all("setting")
    if len(settings) < 2:
        raise element.error("a kinematic needs at least two <setting> detents")
    positions = [parse_number(s, s.require("position").text, "position") for s in settings]
    times = [parse_number(s, s.require("time").text, "time") for s in settings]
    rates = {
        (b - a) / t if t > 0.0 else math.inf
        for a, b, t in zip(positions, positions[1:], times[1:], strict=False)
    }
    if len(rates) != 1:
        raise element.error(
            "the detent steps move at different rates; only one rate can be imported"
        )
    return positions[0], positions[-1], abs(rates.pop())


def parse_component(element: XMLNode) -> FCSComponent:
    """One component element (``COMPONENTS``) as an ``FCSComponent``."""
    kind = element.tag
    if kind not in COMPONENTS:
        raise element.error(
            f"flight-control component <{kind}> is not imported (imported: {', '.join(COMPONENTS)})"
        )
    for child in element.children:
        if child.tag in _ZERO_ONLY and kind == "actuator":
            if parse_number(child, child.text, child.tag) != 0.0:
                raise child.error(f"a nonzero {child.tag} is not imported")
        elif child.tag not in _COMMON | _CHILDREN[kind]:
            raise child.error(f"<{child.tag}> of a <{kind}> is not imported")
    inputs = element.find_all("input")
    if not inputs or (kind != "summer" and len(inputs) > 1):
        raise element.error(
            f"a <{kind}> takes {'one or more inputs' if kind == 'summer' else 'one input'}"
        )
    signals = [_signed(i, i.text) for i in inputs]
    lagged, rate, tau = False, math.inf, None
    if kind == "summer":
        bias = _one(element, "bias")
        if bias is not None:
            signals.append(Value(parse_number(bias, bias.text, "bias")))
        value: Node = Operation("sum", tuple(signals))
    elif kind == "pure_gain":
        value = Operation("product", (_gain(element), signals[0]))
    elif kind == "scheduled_gain":
        value = Operation(
            "product", (_gain(element), parse_table(element.require("table")), signals[0])
        )
    elif kind == "aerosurface_scale":
        value = Operation("product", (_scale(element, signals[0]), _gain(element)))
    elif kind == "actuator":
        bias = _one(element, "bias")
        value = signals[0]
        if bias is not None:
            value = Operation("sum", (value, Value(parse_number(bias, bias.text, "bias"))))
        lag = _one(element, "lag")
        if lag is not None:
            a = parse_number(lag, lag.text, "a lag (a property is not supported)")
            if a <= 0.0:
                raise lag.error(f"a lag must be positive, got {a:g}")
            tau = 1.0 / a
        lagged, rate = True, _plain_rate(element)
    else:
        first, last, rate = _detents(element)
        value = signals[0]
        if element.find("noscale") is None:
            value = Operation("product", (value, Value(last)))
        value = Operation("min", (Operation("max", (value, Value(first))), Value(last)))
        lagged = True
    outputs = tuple(o.text.strip() for o in element.find_all("output"))
    return FCSComponent(
        element=element,
        name=component_property(element),
        outputs=outputs,
        value=_clip(element, value),
        rate_limit=rate,
        time_constant=tau,
        lagged=lagged,
    )


def parse_channel(channel: XMLNode) -> tuple[FCSComponent, ...]:
    """The components of one ``<channel>``, in order."""
    return tuple(parse_component(c) for c in channel.children if c.tag not in NOTES)


def find_channel(root: XMLNode, name: str) -> XMLNode:
    """The one ``<channel name=name>`` anywhere in ``root``."""
    found = [n for n in root.walk() if n.tag == "channel" and n.attrib.get("name") == name]
    if len(found) != 1:
        where = "no" if not found else f"{len(found)}"
        raise root.error(f"{where} <channel name={name!r}> in {root.file.name} (needs one)")
    return found[0]


def parse_channels(channels: Iterable[tuple[str | os.PathLike[str], str]]) -> FCSDefinition:
    """The components of the channels ``[(file, channel name)]``, in that order (JSBSim runs
    its systems' and flight control's channels in the order it loads them). A component
    that reads the lagged position of another is refused."""
    roots: dict[str, XMLNode] = {}
    components: list[FCSComponent] = []
    for file, name in channels:
        key = os.fspath(file)
        if key not in roots:
            roots[key] = read_xml(key)
        components.extend(parse_channel(find_channel(roots[key], name)))
    _check_lagged_reads(components)
    return FCSDefinition(tuple(components))


def _check_lagged_reads(components: list[FCSComponent]) -> None:
    lagged = {name: c for c in components if c.lagged for name in c.sets}
    for c in components:
        for name in property_names(c.value) & set(lagged):
            raise c.element.error(
                f"reads {name!r}, the position of the lagged <{lagged[name].element.tag}> of "
                f"line {lagged[name].element.line}: here it would read its command"
            )
