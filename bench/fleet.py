"""Fleet scaling: planar fleets of 10 to 10,000 airships in a room with contacts.

What is measured
----------------
``N`` planar ``micro_sphere`` airships (seed 000), one ``WaypointPD`` each (seed 000's law) to
a waypoint drawn uniformly in the room (seed 0), start on a 2 m grid in a square room of side
``2 ceil(sqrt N) + 2`` m (four walls, ``kelvin_voigt`` contacts k = 5.95, c = 5.90), RK4 at
dt = 0.01 s, one saved sample per run (``save_every`` = all steps). Each configuration runs
``k`` and ``2 k`` steps, each compiled once (not timed), then ``REPEATS`` pairs of runs, the
``k`` and the ``2 k`` run of a pair back to back; the cost per step is the median over the
pairs of ``(t_2k - t_k) / k`` (what a long run pays per step, without the fixed per-call
set-up). The two runs of a pair meet the same load, so a slow spell of the shared machine
moves a pair, not only one of the two medians (a difference of separate medians once gave
0.24 ms per step in a run whose neighbours gave 0.56-1.56 ms). The table gives it, the range
over the pairs, steps/s, the real-time factor ``steps/s * dt`` and, from N = 1,000 to
10,000, the growth exponent ``log(t_10000 / t_1000) / log 10`` of the cost per step.

Two contact paths in the same run:

- ``neighbour_list`` (``FleetContacts(..., broad_phase="neighbour_list", planar=True)``): a
  planar cell list searched only when a sphere has moved a quarter of the 0.2 m skin, and the
  contact law evaluated on the listed pairs only (the default for big fleets);
- ``grid`` (the baseline): the 3-D cell list of 27 cells rebuilt in every RK4 stage.

The machine is shared and noisy: read the ratios of one run. The neighbour list runs 1,000 and
2,000 steps (N <= 1,000; 100 and 200 at 10,000), the slow baseline 10 and 20 (the cost per
step is what is compared).

Run: ``PYTHONPATH=src python bench/fleet.py [--sizes 10 100 1000 10000] [--baseline-max 1000]``
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import airshipsim as asim
from airshipsim.control import WaypointPD
from airshipsim.fleet.contacts import FleetContacts
from airshipsim.forces.contact import ContactParameters
from airshipsim.forces.contact_geometry import make_walls, plane, sphere_shape, stack_shapes

sys.path.insert(0, str(Path(__file__).resolve().parent))
from single import timed  # noqa: E402

REPEATS = 5
DT = 0.01
RADIUS = 0.5 * 0.96545  # micro_sphere, b / 2 [m]
ENV = asim.Environment(
    gravity=asim.ConstantGravity(0.0), atmosphere=asim.ConstantDensityAtmosphere(1.225)
)


def room_fleet(model, n: int, seed: int = 0):
    """``(X0 (N, 13), controllers, walls, side [m])`` of the benchmark room."""
    per_row = math.ceil(math.sqrt(n))
    side = 2.0 * per_row + 2.0
    k = np.arange(n)
    X0 = np.tile(np.asarray(asim.InitialState().to_state(model)), (n, 1))
    X0[:, 0] = 2.0 + 2.0 * (k % per_row)
    X0[:, 1] = 2.0 + 2.0 * (k // per_row)
    goals = np.random.default_rng(seed).uniform(1.0, side - 1.0, size=(n, 2))
    controllers = [WaypointPD(model, g, dt=DT) for g in goals]
    walls = make_walls(
        plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
        plane((side, 0.0, 0.0), (-1.0, 0.0, 0.0)),
        plane((0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
        plane((0.0, side, 0.0), (0.0, -1.0, 0.0)),
    )
    return X0, controllers, walls, side


def contacts(path: str, n: int, walls):
    shapes = stack_shapes([sphere_shape(RADIUS)] * n)
    params = ContactParameters(k=5.95, c=5.90)
    if path == "grid":
        return FleetContacts(shapes, walls, params, broad_phase="grid")
    return FleetContacts(shapes, walls, params, broad_phase="neighbour_list", planar=True)


def time_per_step(model, n: int, path: str, steps: int) -> tuple[float, float, float]:
    """Wall time of one RK4 step of the whole fleet [s]: the median over ``REPEATS`` pairs of
    back-to-back runs of ``(t(2 steps) - t(steps)) / steps``, and the least and greatest
    pair (compile and the per-call set-up, which a long run pays once, excluded)."""
    X0, controllers, walls, _ = room_fleet(model, n)
    interaction = contacts(path, n, walls)

    def run(k):
        fleet = asim.simulate_fleet(model, k * DT, DT, X0, controllers, ENV, interaction, k)
        if not fleet.status.ok:
            raise RuntimeError(f"N = {n}, {path}: {fleet.status.message}")

    def seconds(k):
        return timed(lambda: run(k), 1)[0]

    run(steps), run(2 * steps)  # compile both
    per_step = [(seconds(2 * steps) - seconds(steps)) / steps for _ in range(REPEATS)]
    return statistics.median(per_step), min(per_step), max(per_step)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    parser.add_argument("--baseline-max", type=int, default=1000, help="largest N for 'grid'")
    parser.add_argument("--steps", type=int, default=1000, help="steps per run (N <= 1000)")
    args = parser.parse_args()
    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    print(
        f"{'N':>6} {'path':>15} {'s/step':>10} {'pairs min-max':>19} {'steps/s':>9} "
        f"{'x real time':>11}"
    )
    cost = {}
    for n in args.sizes:
        for path in ("neighbour_list", "grid"):
            if path == "grid" and n > args.baseline_max:
                continue
            steps = args.steps if n <= 1000 else max(args.steps // 10, 10)
            steps = steps if path == "neighbour_list" else max(args.steps // 100, 10)
            t, low, high = time_per_step(model, n, path, steps)
            cost[n, path] = t
            spread = f"{low:.3g}-{high:.3g}"
            print(
                f"{n:>6} {path:>15} {t:>10.3g} {spread:>19} {1 / t:>9.4g} {DT / t:>11.3g}",
                flush=True,
            )
    for path in ("neighbour_list", "grid"):
        if (1000, path) in cost and (10000, path) in cost:
            slope = math.log(cost[10000, path] / cost[1000, path]) / math.log(10.0)
            print(f"growth exponent 1,000 -> 10,000 ({path}): {slope:.2f}")
    for n in args.sizes:
        if (n, "grid") in cost:
            print(f"speed-up at N = {n}: {cost[n, 'grid'] / cost[n, 'neighbour_list']:.1f}x")
    print(time.strftime("%Y-%m-%d %H:%M:%S"), f"dt {DT} s, {REPEATS} pairs of runs per row")


if __name__ == "__main__":
    main()
