"""Trim unknowns: inputs, groups of inputs moving together, extra states, with bounds."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.analysis.limits import input_limits
from airshipsim.sim.units import input_unit

if TYPE_CHECKING:
    from collections.abc import Iterable

    from airshipsim.core.model import Model

__all__ = [
    "TrimVariable",
    "default_trim_variables",
    "flight_control_groups",
    "input_groups",
    "surface_trim_groups",
    "trim_variables",
    "variable_unit",
]

ATTITUDE = ("theta", "phi", "alpha", "beta")


def variable_unit(name: str) -> str:
    """SI unit of a trim unknown or input: ``rad`` for attitudes, surfaces and swivels, ``N``
    for thrust, ``rad/s`` for rotor speeds, ``""`` when unknown (``sim.units.input_unit``)."""
    return "rad" if name in ATTITUDE else input_unit(name)


@dataclasses.dataclass(frozen=True)
class TrimVariable:
    """A trim unknown: inputs (or extra states) that move together, ``value * gain`` each.

    Attributes
    ----------
    name : str
    members : mapping of input or extra-state name to gain [-]
    """

    name: str
    members: Mapping

    def __post_init__(self) -> None:
        object.__setattr__(self, "members", dict(self.members))


def default_trim_variables(model: Model, kind: str = "level") -> list[TrimVariable | str]:
    """The usual free inputs: thrust (all thrusters together), the surfaces, rotor speeds.

    Each rotor is a variable of its own: with the pitch and roll angles, four rotors balance
    the six hover equations (a CG off the rotors' centre needs unequal speeds).

    Mixed surfaces give ``elevator`` and ``rudder``; individual surfaces the same groups, with
    the gains of the mixed mode from each fin's normal ``n`` (``delta_i = n_z delta_e - n_y
    delta_r + delta_a``). The aileron is left out: in symmetric flight it and the roll angle
    only balance the rolling moment together, so the trim would not be unique (free it, e.g.
    ``TrimVariable("aileron", ...)`` from ``surface_trim_groups``, for asymmetric cases).
    Without a rudder each thruster is a variable of its own (a differential pair then trims
    the yaw too). In a turn
    the sideslip ``beta`` is free: a neutrally buoyant airship gets its centripetal force from
    the hull's side force, not from banking. In hover the vectoring angles join as one group.
    """

    names = model.input_names
    out: list[TrimVariable | str | None] = []
    thrust = [n for n in names if n.startswith("thrust_")]
    if thrust:
        out.append(TrimVariable("thrust", dict.fromkeys(thrust, 1.0)))
    commanded = flight_control_groups(model)
    for surface in ("elevator", "rudder"):
        if surface in names:
            out.append(TrimVariable(surface, {surface: 1.0}))
        elif surface in commanded:
            out.append(commanded[surface])
    out.extend(v for v in surface_trim_groups(model) if v.name != "aileron")
    rudder = "rudder" in names or "rudder" in commanded
    if thrust and not rudder and not any(n.startswith("surface_") for n in names):
        out[0] = None  # no rudder: each thruster on its own, the pair also trims the yaw
        out.extend(TrimVariable(n, {n: 1.0}) for n in thrust)
    rotors = [n for n in names if n.startswith("speed_")]
    out.extend(TrimVariable(n, {n: 1.0}) for n in rotors)
    vector = [n for n in names if n.startswith("vector_")]
    if vector and kind == "hover":
        out.append(TrimVariable("vector", dict.fromkeys(vector, 1.0)))
    if kind == "turn":
        out.append("beta")
    return [v for v in out if v is not None]


def flight_control_groups(model: Model) -> dict[str, TrimVariable]:
    """``{surface: TrimVariable}`` for the ``elevator`` and ``rudder`` of a vehicle whose
    flight control sets them (positions so named, or the surfaces of those groups): the
    command that moves them (one whose name holds ``trim`` when several do, as a pilot trims
    with the trim command), named after itself."""
    fcs = model.flight_control
    if fcs is None:
        return {}
    set_by_fcs = {n for n, (kind, _) in zip(fcs.position_names, fcs.positions, strict=True)
                  if kind == "property"}  # fmt: skip
    targets: dict[str, list[str]] = {s: [s] for s in ("elevator", "rudder") if s in set_by_fcs}
    for group in _surface_groups(model):
        if group.name in ("elevator", "rudder") and set(group.members) <= set_by_fcs:
            targets[group.name] = list(group.members)
    u0 = jnp.zeros(model.n_inputs)
    jacobian = np.asarray(jax.jacfwd(model.positions)(u0))
    out: dict[str, TrimVariable] = {}
    for surface, members in targets.items():
        rows = jacobian[[fcs.position_names.index(m) for m in members]]
        moving = [model.input_names[k] for k, prop in enumerate(fcs.commands)
                  if prop is not None and np.any(rows[:, k] != 0.0)]  # fmt: skip
        if moving:
            chosen = next((n for n in moving if "trim" in n), moving[0])
            out[surface] = TrimVariable(chosen, {chosen: 1.0})
    return out


def surface_trim_groups(model: Model) -> list[TrimVariable]:
    """``elevator``, ``rudder``, ``aileron`` groups of individually commanded surfaces (those
    that are inputs: not set by a flight control)."""
    inputs = set(model.input_names)
    return [g for g in _surface_groups(model) if set(g.members) <= inputs]


def _surface_groups(model: Model) -> list[TrimVariable]:
    """The surface groups over the force models' positions."""
    from airshipsim.forces.aerodynamics.hull_fin import SurfaceAero

    names = model.position_names  # the force models' indices are positions
    out = []
    for f in model.forces:
        if not isinstance(f, SurfaceAero) or not names[f.input_slice[0]].startswith("surface_"):
            continue
        normal = np.asarray(f.normal)
        members = [names[i] for i in range(*f.input_slice)]
        gains = {
            "elevator": normal[:, 2],
            "rudder": -normal[:, 1],
            "aileron": np.ones(len(members)),
        }
        for group, g in gains.items():
            used = {m: float(k) for m, k in zip(members, g, strict=True) if abs(k) > 1e-12}
            if used:
                out.append(TrimVariable(group, used))
    return out


def input_groups(model: Model) -> dict[str, TrimVariable]:
    """The named groups of inputs that move together, ``{name: TrimVariable}``: ``thrust``
    (all thrusters), ``elevator``, ``rudder``, ``aileron`` (individual surfaces, gains from
    their normals), the vectoring angles. One vocabulary: what ``trim`` solves for and prints
    is what a scenario's ``[inputs]`` and the GUI may set (each member ``value * gain``)."""
    groups = {
        v.name: v for v in default_trim_variables(model, "hover") if isinstance(v, TrimVariable)
    }
    groups.update({v.name: v for v in surface_trim_groups(model)})
    return {name: v for name, v in groups.items() if name not in model.input_names}


def trim_variables(
    model: Model, free: Iterable[str | TrimVariable], fixed: Mapping[str, float]
) -> tuple[list[TrimVariable], np.ndarray, np.ndarray, list[tuple[float, float]]]:
    """Trim variables, their gains on inputs ``G_u`` and extra states ``G_x``, their bounds.

    ``free`` holds input or extra-state names, group names of ``default_trim_variables`` and
    ``surface_trim_groups`` (``thrust``, ``elevator`` ...), ``TrimVariable`` objects and the
    attitude names (skipped here).
    """
    names = model.input_names
    extra_names = model.layout.names[13:]
    limits = input_limits(model)
    groups = input_groups(model)
    variables = []
    for item in free:
        if isinstance(item, TrimVariable):
            variables.append(item)
        elif item in ATTITUDE:
            continue
        elif item in groups and item not in names:
            variables.append(groups[item])
        else:
            variables.append(TrimVariable(item, {item: 1.0}))
    G_u = np.zeros((len(variables), len(names)))
    G_x = np.zeros((len(variables), len(extra_names)))
    bounds = []
    shared = {
        m
        for i, v in enumerate(variables)
        for w in variables[i + 1 :]
        for m in v.members
        if m in w.members
    }
    for k, var in enumerate(variables):
        lo, hi = -math.inf, math.inf
        for member, gain in var.members.items():
            if member in fixed:
                raise ValueError(f"trim: {member!r} is both fixed and free (in {var.name!r})")
            if member in names:
                G_u[k, names.index(member)] = gain
                a, b = limits[member]
            elif member in extra_names:
                G_x[k, extra_names.index(member)] = gain
                a, b = (
                    (0.0, math.inf)
                    if member.startswith(("air_", "mass_", "gas_"))
                    else (
                        -math.inf,
                        math.inf,
                    )
                )
            else:
                raise ValueError(
                    f"trim: {member!r} is neither an input {list(names)} nor an extra state "
                    f"{list(extra_names)}"
                )
            if gain == 0:
                continue
            a, b = (a / gain, b / gain) if gain > 0 else (b / gain, a / gain)
            lo, hi = max(lo, a), min(hi, b)
        if not lo <= hi:
            raise ValueError(f"trim: the limits of {var.name!r}'s members leave no value")
        # Box bounds are exact only for variables that share no input; the others rely on the
        # force models' own saturation (the limits are checked on the inputs afterwards).
        bounds.append(
            (lo, hi) if shared.isdisjoint(var.members) and lo < hi else (-math.inf, math.inf)
        )
    return variables, G_u, G_x, bounds
