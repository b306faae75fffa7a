"""Fleet scaling: vehicle-steps per second of ``simulate_fleet`` against N.

What is measured
----------------
The planar ``micro_sphere`` (seed 000) under one ``WaypointPD`` per airship, no interaction,
20 s at dt = 0.01 s (2000 synchronous RK4 steps), for N = 1, 5, 20, 100 airships in a line.
Each N is compiled once (not timed), then run ``REPEATS`` times; the table gives the median
wall time and vehicle-steps/s, and, for comparison in the same run, N separate ``simulate``
calls (each compiled already). The machine is noisy: read the ratios.

Run: ``PYTHONPATH=src python bench/fleet.py``
"""

from __future__ import annotations

import statistics
import time
from functools import partial

import airshipsim as asim
from airshipsim.control import WaypointPD

REPEATS = 5
DURATION, DT = 20.0, 0.01
ENV = asim.Environment(
    gravity=asim.ConstantGravity(0.0), atmosphere=asim.ConstantDensityAtmosphere(1.225)
)


def median_time(run) -> float:
    """Median wall time of ``run()`` over ``REPEATS`` calls after one warm-up call [s]."""
    run()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    steps = round(DURATION / DT)
    print(f"{'N':>5} {'fleet [s]':>10} {'veh-steps/s':>12} {'N x simulate [s]':>17} {'ratio':>6}")
    for n in (1, 5, 20, 100):
        inits = [asim.InitialState(position_n=[0.0, 2.0 * i, 0.0]) for i in range(n)]
        pds = [WaypointPD(model, [20.0, 2.0 * i + 1.0]) for i in range(n)]
        fleet = median_time(partial(asim.simulate_fleet, model, DURATION, DT, inits, pds, ENV))
        single = median_time(partial(separate_runs, model, inits, pds))
        rate = n * steps / fleet
        print(f"{n:>5} {fleet:>10.3f} {rate:>12.3g} {single:>17.3f} {single / fleet:>6.1f}")


def separate_runs(model, inits, pds):
    """One ``simulate`` per airship."""
    for x0, pd in zip(inits, pds, strict=True):
        asim.simulate(model, DURATION, DT, initial=x0, controller=pd, env=ENV)


if __name__ == "__main__":
    main()
