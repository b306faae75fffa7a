"""The Verlet neighbour list and the planar half-shell cell list against all pairs.

Tolerances: 1e-12 relative to the largest wrench component, as the paths differ only in the
order of summation (each pair in contact is found exactly once by each).
"""

from __future__ import annotations

import warnings

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.fleet.contacts import FleetContacts
from airshipsim.forces.broad_phase import (
    ContactOverflowError,
    grid_pairs,
    moved_beyond,
    neighbour_pairs,
    skin_exceeded,
)
from airshipsim.forces.contact import ContactParameters, contact_wrenches, wall_candidates
from airshipsim.forces.contact_geometry import (
    as_dcm,
    box,
    make_walls,
    plane,
    room,
    segment,
    sphere_chain,
    sphere_shape,
    stack_shapes,
    world_centres,
)
from airshipsim.papers.cases.seed000 import mission1
from test_fleet_contacts import PLANAR, _planar_sphere

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

RADIUS = 0.4825  # micro_sphere [m]
PARAMS = ContactParameters(mu=0.3, c=1.0)


def planar_fleet(n, seed, spread):
    """``n`` level vehicles of one sphere in a plane, random headings and velocities."""
    rng = np.random.default_rng(seed)
    p = np.c_[rng.uniform(0.0, spread, size=(n, 2)), np.zeros(n)]
    psi = rng.uniform(-np.pi, np.pi, n)
    q = np.c_[np.cos(psi / 2), np.zeros((n, 2)), np.sin(psi / 2)]
    nu = rng.normal(size=(n, 6)) * np.array([1, 1, 0, 0, 0, 1])
    radii = rng.uniform(0.3, 0.5, n)
    offsets = rng.uniform(-0.2, 0.2, size=(n, 3)) * np.array([1, 1, 0])
    shapes = stack_shapes([sphere_shape(r, c) for r, c in zip(radii, offsets, strict=True)])
    return jnp.asarray(p), jnp.asarray(q), jnp.asarray(nu), shapes


@pytest.mark.parametrize(("n", "spread"), [(60, 6.0), (300, 12.0)])
def test_planar_half_shell_and_neighbour_list_equal_all_pairs(n, spread):
    """Dense random planar fleets (many contacts): the half-shell cell list and the neighbour
    list give the all-pairs wrenches to 1e-12, and the list holds only close pairs."""
    p, q, nu, shapes = planar_fleet(n, n, spread)
    ref = np.asarray(contact_wrenches(p, q, nu, shapes, None, PARAMS))
    assert np.count_nonzero(np.abs(ref).sum(1)) > n // 2
    cells, overflow = grid_pairs(p, q, shapes, 16, planar=True)
    assert not bool(overflow)
    got = np.asarray(contact_wrenches(p, q, nu, shapes, None, PARAMS, cells))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    listed, overflow = neighbour_pairs(p, q, shapes, 0.1, 4 * n, 16, planar=True)
    assert not bool(overflow)
    got = np.asarray(contact_wrenches(p, q, nu, shapes, None, PARAMS, listed))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    assert int(listed.valid.sum()) < int(cells.valid.sum())


def test_neighbour_list_on_cell_boundaries_in_3d_and_planar():
    """Centres on multiples of half the cell edge (2 r + skin), on cell faces and corners, in
    two layers: both cell keyings give the all-pairs wrenches to 1e-12."""
    skin, r = 0.2, 0.5
    h = 2 * r + skin
    pts = [[0.5 * h * i, 0.5 * h * j, 0.9 * k] for i in range(6) for j in range(6) for k in (0, 1)]
    p = jnp.asarray(pts)
    n = len(pts)
    q = jnp.tile(jnp.array([1.0, 0.0, 0.0, 0.0]), (n, 1))
    nu = jnp.asarray(np.random.default_rng(2).normal(size=(n, 6)))
    shapes = stack_shapes([sphere_shape(r)] * n)
    ref = np.asarray(contact_wrenches(p, q, nu, shapes, None, PARAMS))
    for planar in (False, True):
        listed, overflow = neighbour_pairs(p, q, shapes, skin, 20 * n, 24, planar=planar)
        assert not bool(overflow)
        got = np.asarray(contact_wrenches(p, q, nu, shapes, None, PARAMS, listed))
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


WALLS = make_walls(
    room((0.0, 0.0, -5.0), (12.0, 12.0, 5.0)),  # six planes
    segment((4.0, 2.0), (4.0, 10.0)),  # one-sided, front towards -north
    segment((8.0, 10.0), (8.0, 2.0), two_sided=True),
    box((5.5, 5.5, -1.0), (6.5, 6.5, 1.0)),
)


def test_wall_list_equals_every_sphere_against_every_wall():
    """Spheres in a room with one- and two-sided segments and a box, many touching, some
    behind the one-sided wall: the (sphere, wall) list within the skin gives the wrenches of
    every sphere against every primitive to 1e-12, at the positions it was built and after
    every sphere moved by just under half the skin, including across the one-sided wall's
    line from behind (listed from both sides for that reason)."""
    skin = 0.2
    p, q, nu, shapes = planar_fleet(150, 7, 12.0)
    radii = shapes.radii.reshape(-1)
    centres = world_centres(p, as_dcm(q), shapes)
    listed, overflow = wall_candidates(centres, radii, WALLS, skin, 150)
    assert not bool(overflow)
    assert sum(int(v.sum()) for _, _, v in listed) < 150  # far fewer than 150 x 10
    moves = np.random.default_rng(8).normal(size=(150, 3)) * np.array([1.0, 1.0, 0.0])
    moves = 0.49 * skin * moves / np.linalg.norm(moves, axis=1, keepdims=True)
    for shift in (np.zeros((150, 3)), moves):
        args = (p + shift, q, nu, shapes, WALLS, PARAMS, None)
        ref = np.asarray(contact_wrenches(*args))
        assert np.count_nonzero(np.abs(ref).sum(1)) > 20
        got = np.asarray(contact_wrenches(*args, listed))
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    # a sphere just behind the one-sided wall, moved through it: listed, so it is pushed out
    p1 = jnp.array([[4.0 + 0.5 * RADIUS, 6.0, 0.0]])  # behind: invisible, no force
    one = stack_shapes([sphere_shape(RADIUS)])
    q1, nu1 = jnp.array([[1.0, 0.0, 0.0, 0.0]]), jnp.zeros((1, 6))
    listed1, _ = wall_candidates(world_centres(p1, as_dcm(q1), one), one.radii[0], WALLS, skin, 4)
    crossed = p1.at[0, 0].add(-0.5 * RADIUS - 0.01)  # now 1 cm in front of the line
    ref = np.asarray(contact_wrenches(crossed, q1, nu1, one, WALLS, PARAMS))
    assert ref[0, 0] < 0.0  # pushed towards -north, out of the wall's front side
    got = np.asarray(contact_wrenches(crossed, q1, nu1, one, WALLS, PARAMS, None, listed1))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_wall_list_with_sphere_chains_and_padding():
    """Vehicles of 1 to 3 spheres (padded to 3) against the same walls: the listed wrenches
    equal every sphere against every wall to 1e-12, and no padding sphere is listed."""
    rng = np.random.default_rng(11)
    n = 40
    chains = [sphere_chain(1.2, 0.5, int(k)) for k in rng.integers(1, 4, n)]
    shapes = stack_shapes(chains)
    p = jnp.asarray(np.c_[rng.uniform(0.2, 11.8, (n, 2)), np.zeros(n)])
    psi = rng.uniform(-np.pi, np.pi, n)
    q = jnp.asarray(np.c_[np.cos(psi / 2), np.zeros((n, 2)), np.sin(psi / 2)])
    nu = jnp.asarray(rng.normal(size=(n, 6)) * np.array([1, 1, 0, 0, 0, 1]))
    radii = shapes.radii.reshape(-1)
    assert int(np.sum(np.asarray(radii) == 0.0)) > 10  # padding present
    centres = world_centres(p, as_dcm(q), shapes)
    listed, overflow = wall_candidates(centres, radii, WALLS, 0.2, radii.shape[0])
    assert not bool(overflow)
    for sphere, _, valid in listed:
        assert np.all(np.asarray(radii)[np.asarray(sphere)[np.asarray(valid)]] > 0.0)
    ref = np.asarray(contact_wrenches(p, q, nu, shapes, WALLS, PARAMS))
    assert np.count_nonzero(np.abs(ref).sum(1)) > 5
    got = np.asarray(contact_wrenches(p, q, nu, shapes, WALLS, PARAMS, None, listed))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_wall_list_overflow_is_flagged():
    """Three spheres on one plane with two slots per wall kind: overflow; with three: none."""
    p = jnp.asarray([[0.3, 1.0 * k + 1.0, 0.0] for k in range(3)])
    q = jnp.tile(jnp.array([1.0, 0.0, 0.0, 0.0]), (3, 1))
    shapes = stack_shapes([sphere_shape(0.4)] * 3)
    walls = make_walls(plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)))
    c = world_centres(p, as_dcm(q), shapes)
    assert bool(wall_candidates(c, shapes.radii[:, 0], walls, 0.1, 2)[1])
    assert not bool(wall_candidates(c, shapes.radii[:, 0], walls, 0.1, 3)[1])


def test_list_overflow_and_skin_are_reported():
    """More close pairs than slots sets the overflow flag; moving a sphere by half the skin
    (and not by less) is reported by skin_exceeded."""
    p = jnp.asarray([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0], [0.8, 0.0, 0.0]])
    q = jnp.tile(jnp.array([1.0, 0.0, 0.0, 0.0]), (3, 1))
    shapes = stack_shapes([sphere_shape(0.4)] * 3)
    _, overflow = neighbour_pairs(p, q, shapes, 0.1, 3, 8, planar=True)
    assert not bool(overflow)
    _, overflow = neighbour_pairs(p, q, shapes, 0.1, 2, 8, planar=True)  # 3 pairs, 2 slots
    assert bool(overflow)
    moved = p.at[1, 0].add(0.0499)
    assert not bool(skin_exceeded(moved, q, p, q, shapes, 0.1))
    assert bool(skin_exceeded(moved.at[1, 0].add(0.0002), q, p, q, shapes, 0.1))
    radii = shapes.radii.reshape(-1)  # the same on centres (what FleetContacts checks)
    assert not bool(moved_beyond(moved, p, radii, 0.05))
    assert bool(moved_beyond(moved.at[1, 0].add(0.0002), p, radii, 0.05))
    assert not bool(moved_beyond(moved.at[1, 0].add(1.0), p, radii.at[1].set(0.0), 0.05))


def test_neighbour_list_flies_mission1_like_all_pairs():
    """The list kept over many steps (rebuilt every skin/4) gives the all-pairs run of
    mission 1 to 1e-12 over the first contacts (first contact at 18.13 s)."""
    exact, _ = mission1(duration=20.0)
    listed, contacts = mission1(duration=20.0, broad_phase="neighbour_list")
    contacts.check(listed)
    assert listed.status.ok
    np.testing.assert_allclose(listed.states, exact.states, rtol=0, atol=1e-12)


def test_too_fast_for_the_skin_stops_the_run():
    """A sphere crossing half the skin within one step (8 m/s, dt 0.01 s, skin 0.1 m): the
    wrenches turn NaN and the run stops as diverged instead of missing contacts."""
    model, env = _planar_sphere(), PLANAR
    walls = make_walls(plane((5.0, 0.0, 0.0), (-1.0, 0.0, 0.0)))
    contacts = FleetContacts(
        stack_shapes([sphere_shape(RADIUS)] * 2), walls, ContactParameters(),
        broad_phase="neighbour_list", skin=0.1, planar=True,
    )  # fmt: skip
    initial = [
        asim.InitialState(position_n=(0.0, 0.0, 0.0), velocity_b=(8.0, 0.0, 0.0)),
        asim.InitialState(position_n=(0.0, 3.0, 0.0)),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fleet = asim.simulate_fleet(model, 1.0, 0.01, initial, env=env, interaction=contacts)
    assert not fleet.status.ok
    slow = [asim.InitialState(position_n=(0.0, 0.0, 0.0)), initial[1]]
    fleet = asim.simulate_fleet(model, 1.0, 0.01, slow, env=env, interaction=contacts)
    assert fleet.status.ok


def test_max_pairs_overflow_is_named_by_check():
    """Three spheres touching pairwise with one list slot: the run stops and check() says
    the list overflowed at t = 0."""
    model, env = _planar_sphere(), PLANAR
    contacts = FleetContacts(
        stack_shapes([sphere_shape(RADIUS)] * 3), None, ContactParameters(),
        broad_phase="neighbour_list", max_pairs=1, planar=True,
    )  # fmt: skip
    initial = [asim.InitialState(position_n=(0.9 * k, 0.0, 0.0)) for k in range(3)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fleet = asim.simulate_fleet(model, 0.5, 0.01, initial, env=env, interaction=contacts)
    assert not fleet.status.ok
    with pytest.raises(ContactOverflowError, match=r"more than 1 pairs .* t = 0 s"):
        contacts.check(fleet)
