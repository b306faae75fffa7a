"""Contact broad phase: the cell list gives the all-pairs wrenches, and reports overflow.

Tolerances: 1e-12 relative to the largest wrench component, as the two paths differ only in
the order of summation (each pair is found exactly once by both).
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from airshipsim.forces.broad_phase import (
    ContactOverflowError,
    all_pairs,
    check_overflow,
    grid_pairs,
)
from airshipsim.forces.contact import ContactParameters, contact_wrenches
from airshipsim.forces.contact_geometry import (
    floor,
    make_walls,
    segment,
    sphere_chain,
    sphere_shape,
    stack_shapes,
)
from test_contact import EYE, random_fleet

# --- cell list against all pairs -------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(("n_veh", "spread"), [(25, 6.0), (120, 12.0), (200, 12.0)])
def test_grid_equals_all_pairs_on_random_fleets(n_veh, spread):
    """Cell list and all pairs give the same wrenches to 1e-12 (relative to the largest) on
    dense random fleets of 50-500 spheres (summation order is the only difference)."""
    p, q, nu, shapes = random_fleet(n_veh, seed=n_veh, spread=spread)
    walls = make_walls(floor(-0.5), segment((0.0, 0.0), (0.0, spread)))
    params = ContactParameters(mu=0.3, c=1.0)
    ref = np.asarray(contact_wrenches(p, q, nu, shapes, walls, params))
    pairs, overflow = jax.jit(grid_pairs, static_argnums=3)(p, q, shapes, 16)
    assert not bool(overflow)
    got = np.asarray(jax.jit(contact_wrenches)(p, q, nu, shapes, walls, params, pairs))
    assert np.count_nonzero(np.abs(ref).sum(1)) > n_veh // 2  # many contacts
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.slow
def test_grid_on_cell_boundaries_and_overflow_reported():
    """Spheres on cell faces, edges and a corner (cell h = 1.1 m, centres at multiples of h/2,
    overlapping across the faces) give the all-pairs wrenches to 1e-12; a crowded cell sets
    the overflow flag and check_overflow raises."""
    h = 1.1
    grid = np.array([[0.5 * h * i, 0.5 * h * j, 0.0] for i in range(6) for j in range(6)])
    grid = np.vstack([grid, [[2 * h, 2 * h, 0.3]]])  # on a cell corner, off the plane
    shapes = stack_shapes([sphere_shape(0.5 + 0.02 * (k % 3)) for k in range(len(grid))])
    R = jnp.broadcast_to(EYE, (len(grid), 3, 3))
    nu = jnp.asarray(np.random.default_rng(1).normal(size=(len(grid), 6)))
    params = ContactParameters(c=0.5, mu=0.2)
    ref = np.asarray(contact_wrenches(grid, R, nu, shapes, None, params))
    pairs, overflow = grid_pairs(grid, R, shapes, 8, cell_size=h)
    assert not bool(overflow)
    got = np.asarray(contact_wrenches(grid, R, nu, shapes, None, params, pairs))
    assert np.all(np.abs(ref[:, :3]).sum(1) > 0)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    check_overflow(overflow)
    crowd = np.zeros((6, 3)) + 0.01 * np.arange(6)[:, None]
    shapes6 = stack_shapes([sphere_shape(0.5)] * 6)
    R6 = jnp.broadcast_to(EYE, (6, 3, 3))
    _, overflow = grid_pairs(crowd, R6, shapes6, 4)
    assert bool(overflow)
    with pytest.raises(ContactOverflowError, match="max_per_cell = 4"):
        check_overflow(overflow, 4)
    _, small = grid_pairs(crowd, R6, shapes6, 8, cell_size=0.5)  # below 2 r_max
    assert bool(small)


@pytest.mark.slow
def test_grid_pairs_vmaps_over_fleets():
    """vmap of the cell list over three fleets equals one call per fleet (1e-12 relative)."""
    p, q, nu, shapes = random_fleet(30, seed=7, spread=5.0)
    params = ContactParameters(c=1.0)

    def f(pp):
        pairs, overflow = grid_pairs(pp, q, shapes, 16)
        return contact_wrenches(pp, q, nu, shapes, None, params, pairs), overflow

    batch = jnp.stack([p, p * 0.9, p * 1.1])
    W, overflow = jax.jit(jax.vmap(f))(batch)
    assert not bool(jnp.any(overflow))
    ref = np.stack([np.asarray(contact_wrenches(b, q, nu, shapes, None, params)) for b in batch])
    np.testing.assert_allclose(np.asarray(W), ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_all_pairs_skips_own_spheres_and_padding():
    """A vehicle never collides with itself; padded spheres are never valid pairs."""
    shapes = stack_shapes([sphere_chain(3.0, 1.0, 3), sphere_shape(0.5)])
    pairs = all_pairs(shapes)
    i, j, ok = (np.asarray(a) for a in pairs)
    assert np.all(i // 3 != j // 3)
    assert set(zip(i[ok], j[ok], strict=True)) == {(0, 3), (1, 3), (2, 3)}
