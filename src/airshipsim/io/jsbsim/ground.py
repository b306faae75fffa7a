"""``<ground_reactions>``: JSBSim's contact points as ``[[ground_contacts]]``.

A ``BOGEY`` (a wheel) or ``STRUCTURE`` contact at its location with its linear spring and
damper (FGLGear). Friction (``forces/ground.py``): a structure point slides with its
``dynamic_friction``; a castering wheel (``max_steer`` 360 deg, as the ZLT-NT's) rolls into any
direction with its ``rolling_friction``; a fixed wheel (``max_steer`` 0) rolls along the body
x axis with ``rolling_friction`` and slides across with ``dynamic_friction``. Refused, each as
``ground_reactions:NAME`` with the reason: a steerable wheel (its steering input), a
retractable gear, a rebound damping unlike the compression's, a square-law spring or damper,
filters and any other element. Noted in ``[source]``: the brake groups (no brake inputs: the
wheels roll freely) and the static friction (no sticking here).
"""

from __future__ import annotations

from typing import Any

from airshipsim.io.jsbsim.parts import datum_position
from airshipsim.io.jsbsim.refusals import Refusals
from airshipsim.vehicle.jsbsim_xml import XMLNode, number

__all__ = ["ground_contact_tables"]

_READ = {"location", "static_friction", "dynamic_friction", "rolling_friction", "spring_coeff",
         "damping_coeff", "damping_coeff_rebound", "max_steer", "brake_group", "retractable",
         "documentation", "description"}  # fmt: skip


def _value(contact: XMLNode, tag: str, kind: str | None = None, unit: str = "") -> float:
    """The number of ``<tag>`` (0 without one), in SI units for a ``kind``."""
    node = contact.find(tag)
    if node is None:
        return 0.0
    return _plain(node) if kind is None else number(node, kind, unit)


def _plain(node: XMLNode) -> float:
    try:
        return float(node.text)
    except ValueError:
        raise node.error(f"{node.text!r} is not a number") from None


def _why_not(contact: XMLNode) -> str | None:
    """Why a contact cannot be imported, or None."""
    kind = contact.attrib.get("type", "").upper()
    if kind not in ("BOGEY", "STRUCTURE"):
        return f"contact type {kind!r} (BOGEY and STRUCTURE are imported)"
    for child in contact.children:
        if child.tag not in _READ:
            return f"<{child.tag}> is not imported"
        if child.tag in ("spring_coeff", "damping_coeff", "damping_coeff_rebound") and (
            child.attrib.get("type", "LINEAR").upper() != "LINEAR"
        ):
            return f"a {child.attrib['type']} <{child.tag}> (linear ones are imported)"
    rebound = contact.find("damping_coeff_rebound")
    if rebound is not None:
        same = number(rebound, "damping", "LBS/FT/SEC") == _value(
            contact, "damping_coeff", "damping", "LBS/FT/SEC"
        )
        if not same:
            return "a rebound damping unlike the compression's"
    if contact.find("retractable") is not None and _value(contact, "retractable") != 0.0:
        return "a retractable gear (its position is not imported)"
    steer = abs(_value(contact, "max_steer"))  # [deg], as JSBSim reads it
    if kind == "BOGEY" and steer not in (0.0, 360.0):
        return f"a steerable wheel (max_steer {steer:g} deg: no steering input)"
    return None


def ground_contact_tables(node: XMLNode, refuse: Refusals) -> list[dict[str, Any]]:
    """The ``[[ground_contacts]]`` of a ``<ground_reactions>`` element (module docstring)."""
    tables: list[dict[str, Any]] = []
    brakes: list[str] = []
    sticking: list[str] = []
    for contact in node.find_all("contact"):
        name = contact.attrib.get("name", f"contact{len(tables)}")
        token = f"ground_reactions:{name}"
        why = _why_not(contact)
        if why is not None:
            refuse.why[token] = why
            refuse(contact, token)
            continue
        table: dict[str, Any] = {
            "name": name.lower().replace("-", "_"),
            "position": list(datum_position(contact.require("location"))),
            "spring": number(contact.require("spring_coeff"), "stiffness", "LBS/FT"),
            "damping": _value(contact, "damping_coeff", "damping", "LBS/FT/SEC"),
        }
        dynamic, rolling = _value(contact, "dynamic_friction"), _value(contact, "rolling_friction")
        if contact.attrib["type"].upper() == "STRUCTURE":
            table["friction"] = dynamic
        elif contact.find("max_steer") is not None and _value(contact, "max_steer") != 0.0:
            table["friction"] = rolling  # castering: it turns into the slip
        else:
            table["friction"], table["rolling_friction"] = dynamic, rolling
        group = contact.find("brake_group")
        if group is not None and group.text.strip().upper() not in ("", "NONE"):
            brakes.append(f"{name} ({group.text.strip()})")
        if _value(contact, "static_friction") > 0.0:
            sticking.append(name)
        tables.append(table)
    if brakes:
        refuse.notes["brakes"] = (
            f"brake groups of {', '.join(brakes)} not imported: the wheels roll freely"
        )
    if sticking:
        refuse.notes["static_friction"] = (
            f"static friction of {', '.join(sticking)} not imported: no sticking, friction is "
            "viscous below [ground] slip_speed (forces/ground.py)"
        )
    return tables
