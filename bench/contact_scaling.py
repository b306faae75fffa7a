"""Contact broad phase scaling: all pairs against the cell list, as the fleet grows.

What is measured
----------------
Wall-clock time of one jitted ``contact_wrenches`` evaluation (plus ``grid_pairs`` for the
cell-list path) for M single-sphere vehicles of radius 0.5 m at a fixed density (one per
2 m x 2 m of floor, in a 2 m thick layer), Kelvin-Voigt law with friction, a floor plane.
Compilation is excluded; the median of ``--repeats`` runs is printed with the grid/all-pairs
ratio. The machine is noisy: compare ratios, not absolute times.

Run: ``python bench/contact_scaling.py --sizes 100 400 1600``
"""

from __future__ import annotations

import argparse
import time

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces import (
    ContactParameters,
    check_overflow,
    contact_wrenches,
    floor,
    grid_pairs,
    make_walls,
    sphere_shape,
    stack_shapes,
)


def fleet(m, seed=0):
    """M spheres of 0.5 m at one per 4 m^2 of floor, random velocities."""
    rng = np.random.default_rng(seed)
    side = 2.0 * np.sqrt(m)
    p = np.column_stack([rng.uniform(0, side, (m, 2)), rng.uniform(-2.5, -0.5, m)])
    nu = rng.normal(size=(m, 6))
    R = np.broadcast_to(np.eye(3), (m, 3, 3))
    return jnp.asarray(p), jnp.asarray(R), jnp.asarray(nu), stack_shapes([sphere_shape(0.5)] * m)


def median_time(f, repeats):
    jax.block_until_ready(f())
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        jax.block_until_ready(f())
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def time_size(m, walls, params, cap, repeats):
    """(all pairs, grid) median times [s] of one evaluation for M spheres."""
    p, R, nu, shapes = fleet(m)
    brute = jax.jit(lambda p, R, nu: contact_wrenches(p, R, nu, shapes, walls, params))

    @jax.jit
    def grid(p, R, nu):
        pairs, overflow = grid_pairs(p, R, shapes, cap)
        return contact_wrenches(p, R, nu, shapes, walls, params, pairs), overflow

    check_overflow(grid(p, R, nu)[1], cap)
    return median_time(lambda: brute(p, R, nu), repeats), median_time(
        lambda: grid(p, R, nu), repeats
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 400, 1600])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--max-per-cell", type=int, default=8)
    args = parser.parse_args()
    walls = make_walls(floor(0.0))
    params = ContactParameters(mu=0.3)
    print(f"{'spheres':>8} {'all pairs [ms]':>15} {'grid [ms]':>10} {'grid/all':>9}")
    for m in args.sizes:
        t_all, t_grid = time_size(m, walls, params, args.max_per_cell, args.repeats)
        print(f"{m:>8} {1e3 * t_all:>15.2f} {1e3 * t_grid:>10.2f} {t_grid / t_all:>9.2f}")


if __name__ == "__main__":
    main()
