"""Contacts inside a fleet (forces/fleet_contacts.py: FleetContacts as the interaction)."""

from __future__ import annotations

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.fleet.contacts import FleetContacts
from airshipsim.forces.contact import ContactParameters, WallContact
from airshipsim.forces.contact_geometry import make_walls, plane, sphere_shape, stack_shapes

PLANAR = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
)
RADIUS = 0.4825  # micro_sphere [m]


def _planar_sphere():
    return asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))


@pytest.mark.slow
def test_head_on_collision_in_a_fleet_conserves_momentum_and_separates():
    """Two micro_spheres 3 m apart closing at 0.5 m/s each, clean law (k = 5.95, c = 1): they
    touch, compress a little, rebound, and the pair's centre of mass does not move."""
    model = _planar_sphere()
    shapes = stack_shapes([sphere_shape(RADIUS), sphere_shape(RADIUS)])
    contacts = FleetContacts(shapes, None, ContactParameters(k=5.95, c=1.0))
    initial = [
        asim.InitialState(position_n=(-1.5, 0.0, 0.0), velocity_b=(0.5, 0.0, 0.0)),
        asim.InitialState(
            position_n=(1.5, 0.0, 0.0), euler=(0.0, 0.0, np.pi), velocity_b=(0.5, 0.0, 0.0)
        ),
    ]
    fleet = asim.simulate_fleet(model, 12.0, 0.01, initial, env=PLANAR, interaction=contacts)
    north = fleet["north"]
    gap = north[:, 1] - north[:, 0] - 2 * RADIUS
    assert gap.min() < 0.0 and gap.min() > -0.3  # they touch and compress a little
    assert gap[-1] > gap[np.argmin(gap)] + 0.2  # and come apart
    # Equal and opposite contact forces on equal bodies: the motion stays mirror-symmetric,
    # so the centre of mass stays at 0 (momentum (m + A)(u1 - u2) ... = 0, to round-off).
    np.testing.assert_allclose(north[:, 0] + north[:, 1], 0.0, atol=1e-12)
    assert fleet["u"][-1, 0] < 0.0  # vehicle 1 moves back south after the rebound


@pytest.mark.slow
def test_one_vehicle_fleet_against_a_wall_equals_the_wall_force_model():
    """The interaction route and the WallContact force model give the same run (1e-12)."""
    model = _planar_sphere()
    walls = make_walls(plane((2.0, 0.0, 0.0), (-1.0, 0.0, 0.0)))
    params = ContactParameters(k=5.95, c=5.90)
    initial = asim.InitialState(velocity_b=(1.0, 0.0, 0.0))
    fleet = asim.simulate_fleet(
        model, 5.0, 0.01, [initial], env=PLANAR,
        interaction=FleetContacts(stack_shapes([sphere_shape(RADIUS)]), walls, params),
    )  # fmt: skip
    forced = asim.build_model(
        "micro_sphere",
        options=asim.ModelOptions(planar=True),
        extra_forces=[WallContact(stack_shapes([sphere_shape(RADIUS)]), walls, params)],
    )
    single = asim.simulate(forced, 5.0, 0.01, initial=initial, env=PLANAR)
    np.testing.assert_allclose(fleet["north"][:, 0], single["north"], atol=1e-12)
    assert single["north"].max() > 2.0 - RADIUS  # it reached the wall
    assert single["u"][-1] < 0.0  # and rebounded


@pytest.mark.slow
def test_grid_overflow_stops_the_run_and_is_named():
    """Capacity 1 with two spheres in one cell: the wrenches turn NaN (the run stops as
    diverged instead of losing the contact) and check() names the time."""
    import warnings

    import pytest

    from airshipsim.forces.broad_phase import ContactOverflowError

    model = _planar_sphere()
    shapes = stack_shapes([sphere_shape(RADIUS), sphere_shape(RADIUS)])
    contacts = FleetContacts(shapes, None, ContactParameters(), broad_phase="grid", max_per_cell=1)
    initial = [
        asim.InitialState(position_n=(0.0, 0.0, 0.0)),
        asim.InitialState(position_n=(0.3, 0.0, 0.0)),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fleet = asim.simulate_fleet(model, 1.0, 0.01, initial, env=PLANAR, interaction=contacts)
    assert not fleet.status.ok
    with pytest.raises(ContactOverflowError, match=r"more than 1 spheres at t = 0 s"):
        contacts.check(fleet)
