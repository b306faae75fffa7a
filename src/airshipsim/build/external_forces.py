"""``[[external_forces]]`` to ``forces.jsbsim_force.JSBSimForce`` modules and their inputs;
``[[ground_contacts]]`` to one ``forces.ground.GroundContacts``."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from airshipsim.forces.aerodynamics.function_tree import property_names
from airshipsim.forces.ground import GroundContacts
from airshipsim.forces.jsbsim_force import JSBSimForce
from airshipsim.vehicle.jsbsim_aero_xml import parse_function
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError, read_xml_text
from airshipsim.vehicle.mass import rigid_body_properties
from airshipsim.vehicle.validation import SpecError

if TYPE_CHECKING:
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["external_force_modules", "ground_module"]

_METRICS = ("metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft")


def external_force_modules(
    spec: VehicleSpec, origin: np.ndarray, first_input: int = 0
) -> tuple[list[JSBSimForce], tuple[str, ...]]:
    """The force models of ``[[external_forces]]`` and the names of their inputs
    (``force_<name>`` [N] for each force without a magnitude function, in file order, their
    indices from ``first_input``). ``origin``: datum position of the body origin [m]. The air
    data of a function are those of the CG; its ``metrics/*`` are those of the vehicle's
    JSBSim aerodynamics."""
    if not spec.external_forces:
        return [], ()
    cg = rigid_body_properties(spec)[1]
    jsbsim_aero = next((a for a in spec.aerodynamics if getattr(a, "model", "") == "jsbsim"),
                       None)  # fmt: skip
    metrics = (1.0, 1.0, 1.0)
    if jsbsim_aero is not None:
        metrics = (jsbsim_aero.reference_area, jsbsim_aero.span, jsbsim_aero.chord)
    modules: list[JSBSimForce] = []
    names: list[str] = []
    for f in spec.external_forces:
        t = f"external_forces.{f.name}"
        node, index = None, None
        if f.magnitude is None:
            index = first_input + len(names)
            names.append(f"force_{f.name}")
        else:
            try:
                node = parse_function(read_xml_text(f.magnitude, f"[{t}] magnitude"))
            except JSBSimFileError as exc:
                raise SpecError(t, "magnitude", str(exc)) from None
            if jsbsim_aero is None and property_names(node) & set(_METRICS):
                raise SpecError(
                    t, "magnitude", "reads metrics/*, but the vehicle has no JSBSim aerodynamics"
                )
        try:
            module = JSBSimForce(
                direction=f.direction,
                frame=f.frame,
                r=np.asarray(f.position) - origin,
                magnitude=node,
                input_index=index,
                r_cg=cg - origin,
                metrics=metrics,
                constants=f.constants,
                name=f"force_{f.name}",
            )
        except ValueError as exc:
            raise SpecError(t, "magnitude", str(exc)) from None
        modules.append(module)
    return modules, tuple(names)


def ground_module(spec: VehicleSpec, origin: np.ndarray) -> list[GroundContacts]:
    """The vehicle's ground contacts as one force model (none without contacts); ``origin``:
    datum position of the body origin [m]."""
    contacts = spec.ground_contacts
    if not contacts:
        return []
    ground = spec.ground
    roll = [c.friction if c.rolling_friction is None else c.rolling_friction for c in contacts]
    return [
        GroundContacts(
            r=np.array([c.position for c in contacts]) - origin,
            k=[c.spring for c in contacts],
            c=[c.damping for c in contacts],
            mu_roll=roll,
            mu_side=[c.friction for c in contacts],
            ground_altitude=0.0 if ground is None else ground.altitude,
            v_eps=1e-3 if ground is None else ground.slip_speed,
        )
    ]
