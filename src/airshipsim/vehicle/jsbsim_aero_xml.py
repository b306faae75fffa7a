"""JSBSim ``<aerodynamics>`` XML to the function trees of ``forces/aerodynamics``.

``parse_function`` turns a ``<function>`` element into a ``function_tree.Node``;
``parse_aerodynamics`` reads a whole ``<aerodynamics>`` element (a file holding one, an
``<fdm_config>`` with one inline, or one that includes its file with ``file=``) into an
``AeroDefinition``: the functions in JSBSim's evaluation order (FGAerodynamics.cpp,
FGModelFunctions.cpp), the axis frames, and the properties it declares with a value.

Everything is refused that cannot be imported exactly, with a ``JSBSimFileError`` naming the
file, the element and its line: an unknown element or axis, a mix of axis systems, the
wrong number of arguments, an empty or non-numeric value, a table whose rows have the
wrong number of values or whose breakpoints are not strictly increasing (FGTable.cpp
refuses those too), a function that reads another function JSBSim evaluates after it (JSBSim
would read the previous step's value), and, in ``AeroDefinition.check_properties``, a
property that nothing computes.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from airshipsim.forces.aerodynamics.function_tree import (
    OPERATIONS,
    Node,
    Operation,
    Property,
    Table,
    Table3,
    Value,
    arity,
)
from airshipsim.forces.aerodynamics.jsbsim_aero import AXES
from airshipsim.paths import FileScope, OutsideScopeError
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError, XMLNode, read_xml

__all__ = [
    "AeroFunction",
    "AeroDefinition",
    "NOTES",
    "parse_function",
    "parse_aerodynamics",
    "parse_number",
    "parse_table",
]

#: Elements that only document (skipped wherever they appear).
NOTES = frozenset({"description", "documentation", "limitation", "note"})
_FRAMES = {"": "body", "BODY": "body", "STABILITY": "stability", "WIND": "wind"}


@dataclass(frozen=True)
class AeroFunction:
    """One function of an aerodynamics section.

    Attributes
    ----------
    name : its property name, or None
    node : the function tree
    axis : ``AXES`` index 0-5, or -1 outside the axes (a pre-function)
    at_cg : ``apply_at_cg="true"``: a force acting at the CG
    element : the ``<function>`` element (for messages)
    """

    name: str | None
    node: Node
    axis: int
    at_cg: bool
    element: XMLNode


@dataclass(frozen=True)
class AeroDefinition:
    """A parsed ``<aerodynamics>`` element.

    Attributes
    ----------
    file : the file it was read from
    functions : in JSBSim's evaluation order: pre-functions in file order, then the axis
        functions by axis (DRAG/X/AXIAL, SIDE/Y, LIFT/Z/NORMAL, ROLL, PITCH, YAW), each
        axis's ``apply_at_cg`` forces after its other functions
    force_frame : ``"wind"`` (LIFT, DRAG, SIDE or X, Y, Z frame="WIND"), ``"stability"``,
        ``"axial_normal"`` (AXIAL, SIDE, NORMAL) or ``"body"`` (X, Y, Z)
    moment_frame : ``"body"``, ``"stability"`` or ``"wind"``
    declared : ``{property: value}`` of its ``<property value="...">`` elements (unit of
        the property)
    """

    file: Path
    functions: tuple[AeroFunction, ...]
    force_frame: str
    moment_frame: str
    declared: dict[str, float]

    def steps(self) -> list[tuple[str | None, Node, int, bool]]:
        """The ``steps`` argument of ``JSBSimAero``."""
        return [(f.name, f.node, f.axis, f.at_cg) for f in self.functions]

    def unknown_properties(self, known: Iterable[str]) -> dict[str, XMLNode]:
        """``{name: first element reading it}`` of the properties read that are neither in
        ``known`` nor declared nor a function of this file, in file order."""
        names = set(known) | set(self.declared) | {f.name for f in self.functions if f.name}
        found: dict[str, XMLNode] = {}
        for f in self.functions:
            for element in _reads(f.element):
                name = element.text.strip()
                if name not in names:
                    found.setdefault(name, element)
        return found

    def check_properties(self, known: Iterable[str]) -> None:
        """Raise ``JSBSimFileError`` at the first ``<property>`` or ``<independentVar>``
        that reads a name outside ``known``, the declared properties and the functions."""
        for name, element in self.unknown_properties(known).items():
            raise element.error(
                f"unknown property {name!r}: it is no property airshipsim computes "
                "(forces/aerodynamics/jsbsim_aero.py PROPERTIES), no function or "
                "declared property of this file; map it to an input (controls) or "
                "give its value (constants)"
            )


def _reads(element: XMLNode) -> list[XMLNode]:
    return [e for e in element.walk() if e.tag in ("property", "p", "independentVar")]


def parse_number(node: XMLNode, text: str, what: str) -> float:
    """``text`` (read from ``node``) as a finite number; ``what`` names it in the error."""
    try:
        value = float(text)
    except ValueError:
        raise node.error(f"{text!r} is not a number ({what})") from None
    if not math.isfinite(value):
        raise node.error(f"{text!r} is not a finite number ({what})")
    return value


def _property_name(node: XMLNode) -> str:
    name = node.text.strip()
    if not name or any(c.isspace() for c in name):
        raise node.error(f"needs one property name, got {node.text!r}")
    for attribute in node.attrib:
        if attribute != "lookup" or node.tag != "independentVar":
            raise node.error(f"attribute {attribute!r} is not supported")
    if "#" in name:
        raise node.error("the '#' placeholder of templates is not supported")
    return name


def _parse(node: XMLNode) -> Node:
    tag = node.tag
    if tag in ("property", "p"):
        return Property(_property_name(node))
    if tag in ("value", "v"):
        return Value(parse_number(node, node.text, "a <value>"))
    if tag == "pi":
        return Value(math.pi)
    if tag in ("table", "t"):
        return parse_table(node)
    if tag in OPERATIONS:
        args = tuple(_parse(c) for c in node.children if c.tag not in NOTES)
        least, most, _ = OPERATIONS[tag]
        if len(args) < least or (most is not None and len(args) > most):
            raise node.error(f"takes {arity(least, most)} arguments, got {len(args)}")
        return Operation(tag, args)
    supported = ", ".join(sorted({*OPERATIONS, "property", "value", "pi", "table"}))
    raise node.error(f"unsupported element (supported in a function: {supported})")


def parse_function(node: XMLNode) -> Node:
    """The function tree of a ``<function>`` element (its one operation or value)."""
    if node.tag != "function":
        raise node.error("expected a <function> element")
    body = [c for c in node.children if c.tag not in NOTES]
    if len(body) != 1:
        raise node.error(f"a function holds exactly one element, got {len(body)}")
    return _parse(body[0])


def _data_lines(node: XMLNode) -> list[tuple[int, list[str]]]:
    """The non-empty lines of a ``<tableData>`` with their line numbers in the file."""
    lines = [line.split() for line in node.text.splitlines()]
    first = " ".join(lines[0]) if lines and lines[0] else ""
    offset = 0
    try:
        with open(node.file, encoding="utf-8", errors="replace") as stream:
            source = stream.read().splitlines()
        for k in range(node.line - 1, len(source)):
            text = source[k].split(">", 1)[-1] if k == node.line - 1 else source[k]
            if " ".join(text.split()).startswith(first):
                offset = k - (node.line - 1)
                break
    except OSError:
        pass
    return [(node.line + offset + j, words) for j, words in enumerate(lines) if words]


def _increasing(node: XMLNode, line: int, values: list[float], what: str) -> None:
    for a, b in zip(values, values[1:], strict=False):
        if not b > a:
            raise JSBSimFileError(
                node.file,
                line,
                node.tag,
                f"{what} breakpoints must be strictly increasing, got {a:g} then {b:g}",
            )


def _grid_2d(node: XMLNode) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lines = _data_lines(node)
    if len(lines) < 3:
        raise node.error("a 2-D table needs a line of column breakpoints and two rows or more")
    line0, header = lines[0]
    columns = [parse_number(node, w, f"line {line0}") for w in header]
    if len(columns) < 2:
        raise JSBSimFileError(node.file, line0, node.tag, "a 2-D table needs two columns or more")
    _increasing(node, line0, columns, "column")
    rows, data = [], []
    for line, words in lines[1:]:
        if len(words) != len(columns) + 1:
            raise JSBSimFileError(
                node.file,
                line,
                node.tag,
                f"a row holds its breakpoint and {len(columns)} values, got {len(words)} numbers",
            )
        numbers = [parse_number(node, w, f"line {line}") for w in words]
        rows.append(numbers[0])
        data.append(numbers[1:])
        _increasing(node, line, rows[-2:], "row")
    return np.array(rows), np.array(columns), np.array(data)


def parse_table(node: XMLNode) -> Node:
    """A ``<table>`` (1, 2 or 3 dimensions, FGTable's layout) as a ``Table`` or ``Table3``."""
    for attribute in node.attrib:
        if attribute != "name":
            raise node.error(f"attribute {attribute!r} of a table is not supported")
    keys: dict[str, str] = {}
    for var in node.find_all("independentVar"):
        lookup = var.attrib.get("lookup", "row")
        if lookup not in ("row", "column", "table"):
            raise var.error(f"lookup must be row, column or table, got {lookup!r}")
        if lookup in keys:
            raise var.error(f"a second {lookup} lookup")
        keys[lookup] = _property_name(var)
    for child in node.children:
        if child.tag not in ("independentVar", "tableData", *NOTES):
            raise child.error("unsupported element in a <table>")
    blocks = node.find_all("tableData")
    need = {1: ("row",), 2: ("row", "column"), 3: ("row", "column", "table")}.get(len(keys))
    if need is None or set(keys) != set(need):
        raise node.error(
            f"needs independentVar lookups row, row+column or row+column+table, got {sorted(keys)}"
        )
    if not blocks:
        raise node.error("needs a <tableData> element")
    if len(keys) < 3 and len(blocks) != 1:
        raise blocks[1].error(f"a {len(keys)}-D table holds one <tableData>")
    if len(keys) == 1:
        rows, data = [], []
        for line, words in _data_lines(blocks[0]):
            if len(words) != 2:
                raise JSBSimFileError(
                    blocks[0].file,
                    line,
                    "tableData",
                    f"a 1-D table row holds a breakpoint and a value, got {len(words)} numbers",
                )
            rows.append(parse_number(blocks[0], words[0], f"line {line}"))
            data.append(parse_number(blocks[0], words[1], f"line {line}"))
            _increasing(blocks[0], line, rows[-2:], "row")
        if not rows:
            raise blocks[0].error("an empty table")
        return Table((keys["row"],), (jnp.asarray(rows),), jnp.asarray(data))
    subtables, breakpoints = [], []
    for block in blocks:
        rows_, columns, data_ = _grid_2d(block)
        subtables.append(
            Table(
                (keys["row"], keys["column"]),
                (jnp.asarray(rows_), jnp.asarray(columns)),
                jnp.asarray(data_),
            )
        )
        if len(keys) == 3:
            if "breakPoint" not in block.attrib:
                raise block.error("each <tableData> of a 3-D table needs a breakPoint attribute")
            breakpoints.append(parse_number(block, block.attrib["breakPoint"], "breakPoint"))
            _increasing(block, block.line, breakpoints[-2:], "table")
    if len(keys) == 2:
        return subtables[0]
    return Table3(keys["table"], jnp.asarray(breakpoints), tuple(subtables))


def _function(element: XMLNode, axis: int) -> AeroFunction:
    at_cg = element.attrib.get("apply_at_cg", "false")
    if at_cg not in ("true", "false") or (at_cg == "true" and not 0 <= axis <= 2):
        raise element.error("apply_at_cg is 'true' or 'false', and only on a force axis")
    for attribute in element.attrib:
        if attribute not in ("name", "apply_at_cg"):
            raise element.error(f"attribute {attribute!r} of a function is not supported")
    name = element.attrib.get("name", "").strip() or None
    return AeroFunction(name, parse_function(element), axis, at_cg == "true", element)


def _frames(axes: list[XMLNode]) -> tuple[str, str]:
    force, moment = None, None
    for element in axes:
        name, frame = element.attrib.get("name", ""), element.attrib.get("frame", "")
        if name not in AXES:
            raise element.error(f"unknown axis {name!r} (known: {', '.join(AXES)})")
        if frame not in _FRAMES:
            raise element.error(f"unknown axis frame {frame!r} (BODY, STABILITY or WIND)")
        if name in ("ROLL", "PITCH", "YAW"):
            this, slot = _FRAMES[frame], "moment"
        elif name in ("X", "Y", "Z"):
            this, slot = _FRAMES[frame], "force"
        elif frame:
            raise element.error(f"axis {name} takes no frame attribute")
        else:
            this = {
                "LIFT": "wind",
                "DRAG": "wind",
                "AXIAL": "axial_normal",
                "NORMAL": "axial_normal",
            }.get(name, "")
            slot = "force"
        if slot == "moment":
            if moment not in (None, this):
                raise element.error(f"mixed moment axis frames ({moment} and {this})")
            moment = this
        elif this:
            if force not in (None, this):
                raise element.error(f"mixed force axis systems ({force} and {this})")
            force = this
    return force or "wind", moment or "body"


def _include(node: XMLNode) -> XMLNode:
    """The element itself, or the file its ``file=`` attribute names (``.xml`` appended as
    JSBSim does), which must lie in this file's folder or below (``paths.FileScope``: a
    vehicle's aerodynamics cannot read files elsewhere)."""
    name = node.attrib.get("file")
    if name is None:
        return node
    try:
        path = FileScope.of(node.file.parent).resolve(
            name if name.endswith(".xml") else f"{name}.xml"
        )
    except OutsideScopeError as exc:
        raise node.error(str(exc)) from None
    if not path.is_file():
        raise node.error(f"the included file {path} does not exist")
    root = read_xml(path)
    if root.tag != "aerodynamics":
        raise root.error(f"{path.name} holds <{root.tag}>, not <aerodynamics>")
    return root


def parse_aerodynamics(source: XMLNode | str | os.PathLike[str]) -> AeroDefinition:
    """Parse an ``<aerodynamics>`` element, or a file whose root is one (or an
    ``<fdm_config>`` holding one; a ``file=`` attribute includes the file it names).

    Raises
    ------
    JSBSimFileError
        Anything that cannot be imported exactly (module docstring): file, element, line.
    """
    root = source if isinstance(source, XMLNode) else read_xml(source)
    if root.tag == "fdm_config":
        root = root.require("aerodynamics")
    if root.tag != "aerodynamics":
        raise root.error("expected <aerodynamics> (or <fdm_config> holding one)")
    root = _include(root)
    pre: list[AeroFunction] = []
    declared: dict[str, float] = {}
    axes: dict[int, XMLNode] = {}
    for child in root.children:
        if child.tag == "function":
            if child.attrib.get("type", "pre") != "pre":
                raise child.error("only pre-functions (no type, or type='pre') are supported")
            pre.append(_function(child, -1))
        elif child.tag == "property":
            name = _property_name(XMLNode(child.tag, {}, child.text, (), child.file, child.line))
            text = child.attrib.get("value", "0")
            declared[name] = parse_number(child, text, "the value attribute")
        elif child.tag == "axis":
            name = child.attrib.get("name", "")
            if name not in AXES:
                raise child.error(f"unknown axis {name!r} (known: {', '.join(AXES)})")
            if AXES[name] in axes:
                first = axes[AXES[name]]
                raise child.error(
                    f"axis {name} repeats axis {first.attrib['name']} of line {first.line} "
                    "(JSBSim keeps only the last)"
                )
            axes[AXES[name]] = child
        elif child.tag not in NOTES:
            raise child.error("unsupported element in <aerodynamics> (function, property, axis)")
    force, moment = _frames(list(axes.values()))
    ordered = list(pre)
    for index in sorted(axes):
        element = axes[index]
        for child in element.children:
            if child.tag not in ("function", *NOTES):
                raise child.error("unsupported element in an <axis> (function)")
        functions = [_function(c, index) for c in element.find_all("function")]
        ordered += [f for f in functions if not f.at_cg] + [f for f in functions if f.at_cg]
    _check_order(ordered, declared)
    return AeroDefinition(root.file, tuple(ordered), force, moment, declared)


def _check_order(functions: list[AeroFunction], declared: dict[str, float]) -> None:
    """Refuse a function read before JSBSim evaluates it, and a name given twice."""
    position = {}
    for k, f in enumerate(functions):
        if f.name is None:
            continue
        if f.name in position or f.name in declared:
            raise f.element.error(f"the property {f.name!r} is defined twice")
        position[f.name] = k
    for k, f in enumerate(functions):
        for element in _reads(f.element):
            name = element.text.strip()
            if position.get(name, -1) >= k:
                later = functions[position[name]].element
                raise element.error(
                    f"reads {name!r}, which JSBSim evaluates at or after this function "
                    f"(line {later.line}): it would read the previous step's value"
                )
