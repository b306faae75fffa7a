"""Force models: each a pure function returning a body-axis wrench ``[X, Y, Z, L, M, N]``
[N, N m] about the body origin."""

from __future__ import annotations

from airshipsim.forces.aerostatics import (
    buoyancy_wrench,
    fluid_acceleration_wrench,
    gravity_wrench,
    heaviness,
)
from airshipsim.forces.broad_phase import (
    ContactOverflowError,
    SpherePairs,
    all_pairs,
    check_overflow,
    grid_pairs,
)
from airshipsim.forces.contact import ContactParameters, WallContact, contact_law, contact_wrenches
from airshipsim.forces.contact_geometry import (
    CollisionShapes,
    Walls,
    box,
    ceiling,
    floor,
    make_walls,
    plane,
    room,
    segment,
    sphere_chain,
    sphere_shape,
    stack_shapes,
)
from airshipsim.forces.context import FlightState, air_velocity_at
from airshipsim.forces.drag import QuadraticDrag
from airshipsim.forces.external import ExternalWrench
from airshipsim.forces.propulsion import PropulsionSet, Rotor, Thruster

__all__ = [
    "ExternalWrench",
    "PropulsionSet",
    "Rotor",
    "Thruster",
    "FlightState",
    "air_velocity_at",
    "QuadraticDrag",
    "buoyancy_wrench",
    "fluid_acceleration_wrench",
    "gravity_wrench",
    "heaviness",
    "CollisionShapes",
    "ContactOverflowError",
    "ContactParameters",
    "SpherePairs",
    "WallContact",
    "Walls",
    "all_pairs",
    "box",
    "ceiling",
    "check_overflow",
    "contact_law",
    "contact_wrenches",
    "floor",
    "grid_pairs",
    "make_walls",
    "plane",
    "room",
    "segment",
    "sphere_chain",
    "sphere_shape",
    "stack_shapes",
]
