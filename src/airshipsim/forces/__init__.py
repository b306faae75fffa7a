"""Force models: each a pure function returning a body-axis wrench ``[X, Y, Z, L, M, N]``
[N, N m] about the body origin."""

from .aerostatics import buoyancy_wrench, fluid_acceleration_wrench, gravity_wrench, heaviness
from .broad_phase import ContactOverflowError, SpherePairs, all_pairs, check_overflow, grid_pairs
from .contact import ContactParameters, WallContact, contact_law, contact_wrenches
from .contact_geometry import (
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
from .context import FlightState, air_velocity_at
from .drag import QuadraticDrag
from .external import ExternalWrench
from .fleet_contacts import FleetContacts
from .propulsion import PropulsionSet, Rotor, Thruster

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
    "FleetContacts",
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
