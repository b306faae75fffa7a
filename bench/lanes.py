"""The batching choice: ``jax.vmap`` against ``lane_vmap`` on the CPU, in one run.

Each row times the same function batched both ways (``airshipsim.lanes.batch_map`` with
``batching="vmap"`` and ``"lanes"``), compiled first, then ``--repeats`` interleaved rounds of
``--calls`` calls each; it prints the median time per vehicle (or environment, or fleet step)
of each and the median of the rounds' ratios. Rows (docs/performance.md):

- ``derivatives`` / ``derivatives light``: the UETT right-hand side of ``--vehicles``
  vehicles near level trim, in calm air and in the gym task's light Dryden turbulence;
- ``gym calm`` / ``gym light``: one step of ``AirshipVectorEnv`` (station keeping, 2 RK4
  substeps) of ``--vehicles`` environments, calm and in light Dryden turbulence;
- ``fleet``: one RK4 step of ``bench/fleet.py``'s room fleet of ``--vehicles`` planar micro
  airships (neighbour-list contacts, walls, a waypoint controller each), measured as there:
  ``(t(20 steps) - t(10 steps)) / 10``.

Run::

    python bench/lanes.py [--vehicles 1000] [--repeats 7] [--calls 20] [--rows derivatives gym]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

import airshipsim as asim
from airshipsim.apps.gym import AirshipVectorEnv, Task
from airshipsim.lanes import batch_map

sys.path.insert(0, str(Path(__file__).resolve().parent))

ROWS = ("derivatives", "derivatives light", "gym calm", "gym light", "fleet")


def _derivatives(
    n: int, batching: str, turbulence: str | None = None
) -> tuple[Callable[[], object], str]:
    from airshipsim.apps.gym.task import task_dynamics

    dyn = task_dynamics(Task(turbulence=turbulence))  # UETT trimmed at 8.3 m/s, 67 m
    model, env = dyn.model, dyn.env
    op = asim.trim(model, "level", airspeed=8.3, altitude=67.0)
    rng = np.random.default_rng(0)
    X = jnp.asarray(np.asarray(op.x) + 1e-3 * rng.standard_normal((n, np.size(op.x))))
    U = jnp.broadcast_to(jnp.asarray(op.u), (n, model.n_inputs))
    f = jax.jit(batch_map(lambda x, u: asim.derivatives(0.0, x, u, model, env), batching=batching))
    return lambda: f(X, U).block_until_ready(), "vehicle"


def _gym(n: int, batching: str, turbulence: str | None) -> tuple[Callable[[], object], str]:
    env = AirshipVectorEnv(n, Task(turbulence=turbulence), batching=batching)
    env.reset(seed=0)
    actions = np.zeros((n, env.single_action_space.shape[0]))
    return lambda: env.step(actions), "env"


def _fleet(n: int, batching: str) -> tuple[Callable[[], object], str]:
    """10 RK4 steps of ``bench/fleet.py``'s room fleet (neighbour lists, walls, waypoints)."""
    from fleet import DT, ENV, RADIUS, room_fleet

    from airshipsim.fleet.contacts import FleetContacts
    from airshipsim.forces.contact import ContactParameters
    from airshipsim.forces.contact_geometry import sphere_shape, stack_shapes

    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    X0, controllers, walls, _ = room_fleet(model, n)
    shapes = stack_shapes([sphere_shape(RADIUS)] * n)
    interaction = FleetContacts(
        shapes,
        walls,
        ContactParameters(k=5.95, c=5.90),
        broad_phase="neighbour_list",
        planar=True,
        batching=batching,
    )

    def run(steps: int) -> float:
        t0 = time.perf_counter()
        asim.simulate_fleet(
            model, steps * DT, DT, X0, controllers, ENV, interaction, steps, batching=batching
        )
        return time.perf_counter() - t0

    # as bench/fleet.py: (t(20 steps) - t(10 steps)) / 10, the per-call set-up excluded
    return lambda: (run(20) - run(10)) / 10, "fleet step"


def _build(row: str, n: int, batching: str) -> tuple[Callable[[], object], str]:
    if row == "derivatives":
        return _derivatives(n, batching)
    if row == "derivatives light":
        return _derivatives(n, batching, "light")
    if row == "gym calm":
        return _gym(n, batching, None)
    if row == "gym light":
        return _gym(n, batching, "light")
    return _fleet(n, batching)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicles", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=7, help="interleaved rounds")
    parser.add_argument("--calls", type=int, default=20, help="calls per round, median kept")
    parser.add_argument("--rows", nargs="+", default=list(ROWS), choices=ROWS)
    args = parser.parse_args(argv)
    print(f"jax {jax.__version__}, backend {jax.default_backend()}, n = {args.vehicles:,}")
    print(f"{'row':<18} {'vmap':>14} {'lanes':>14} {'vmap / lanes':>13}  per")
    for row in args.rows:
        built = {}
        for batching in ("vmap", "lanes"):
            t0 = time.perf_counter()
            call, unit = _build(row, args.vehicles, batching)
            call()
            built[batching] = call
            print(f"  ({row}, {batching}: built and compiled in {time.perf_counter() - t0:.1f} s)")
        per = 1 if row == "fleet" else args.vehicles
        times: dict[str, list[float]] = {"vmap": [], "lanes": []}
        ratios = []
        for _ in range(args.repeats):
            round_times = {}
            for batching, call in built.items():
                samples = []
                for _ in range(args.calls):
                    if row == "fleet":  # the call measures its own step time
                        samples.append(float(call()))  # type: ignore[arg-type]
                        continue
                    t0 = time.perf_counter()
                    call()
                    samples.append(time.perf_counter() - t0)
                round_times[batching] = statistics.median(samples) / per
                times[batching].append(round_times[batching])
            ratios.append(round_times["vmap"] / round_times["lanes"])
        scale, label = (1e3, "ms") if row == "fleet" else (1e6, "us")
        v, lanes = (statistics.median(times[b]) * scale for b in ("vmap", "lanes"))
        ratio = statistics.median(ratios)
        print(f"{row:<18} {v:>11.3f} {label} {lanes:>11.3f} {label} {ratio:>12.2f}x  {unit}")


if __name__ == "__main__":
    main()
