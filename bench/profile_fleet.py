"""Where the time of a fleet step goes: XLA kernel time per phase, from a profiler trace.

Runs the room of ``bench/fleet.py`` (planar ``micro_sphere`` airships, neighbour-list
contacts, seed 000's waypoint law, RK4 at dt = 0.01 s) for ``--steps`` steps under
``jax.profiler.trace`` and maps every XLA CPU kernel of the trace to its phase through the
``jax.named_scope`` names that the library puts on the ops (their ``op_name`` in the
optimized HLO, dumped by ``--xla_dump_to``):

- ``controller``: the waypoint laws (once per step);
- ``neighbour_list``: the step-start check of the lists and their rebuild when stale;
- ``skin_check``: the check in every RK4 stage that no sphere has moved half the skin;
- ``contact_kinematics``: rotations, sphere centres and NED velocities per vehicle;
- ``pair_contacts`` and ``wall_contacts``: the contact laws of the listed slots and the sums;
- ``contact_to_body``: the rotation of each vehicle's summed wrench to body axes;
- ``vehicle_dynamics``: ``derivatives`` of every vehicle (``lane_vmap``);
- ``other``: the RK4 combinations, quaternion normalization and loop bookkeeping.

Kernel times are exclusive (a kernel inside a ``cond`` is not also counted in the ``cond``)
and summed over XLA's threads, so their total exceeds the wall time when kernels run side by
side; the shares, not the absolute figures, are what compares between runs of a shared
machine. The wall time per step of the traced run (with the profiler on) is printed too.

Run::

    PYTHONPATH=src python bench/profile_fleet.py [--n 1000] [--steps 500]
"""

from __future__ import annotations

import argparse
import collections
import glob
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

PHASES = (
    "controller",
    "neighbour_list",
    "skin_check",
    "contact_kinematics",
    "pair_contacts",
    "wall_contacts",
    "contact_to_body",
    "vehicle_dynamics",
)


def op_phases(hlo_text: str) -> dict[str, str]:
    """Instruction name -> phase (the innermost phase scope in its ``op_name``)."""
    phases = {}
    pattern = re.compile(r'^\s+%(\S+) = .*?op_name="([^"]*)"', re.M)
    for name, op_name in pattern.findall(hlo_text):
        found = [p for p in op_name.split("/") if p in PHASES]
        phases[name] = found[-1] if found else "other"
    return phases


def exclusive_kernel_times(profile) -> tuple[collections.Counter, collections.Counter]:
    """``(ns, count)`` per kernel name over XLA's worker threads, nested events excluded."""
    ns, count = collections.Counter(), collections.Counter()
    for plane in profile.planes:
        for line in plane.lines:
            if "Eigen" not in line.name:  # XLA's intra-op worker threads
                continue
            events = [e for e in line.events if not e.name.startswith("ThunkExecutor")]
            events.sort(key=lambda e: (e.start_ns, -e.duration_ns))
            open_events = []
            for e in events:
                while open_events and open_events[-1][1] <= e.start_ns:
                    open_events.pop()
                if open_events:
                    ns[open_events[-1][0]] -= e.duration_ns
                name = e.name.removeprefix("end: ")  # a kernel's part on another thread
                ns[name] += e.duration_ns
                count[name] += name == e.name
                open_events.append((name, e.start_ns + e.duration_ns))
    return ns, count


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="airships")
    parser.add_argument("--steps", type=int, default=500)
    args = parser.parse_args(argv)
    if "jax" in sys.modules:
        raise SystemExit("profile_fleet: run as a script (it sets XLA_FLAGS before JAX starts)")
    dump = tempfile.mkdtemp(prefix="airshipsim-hlo-")
    os.environ["XLA_FLAGS"] = (
        os.environ.get("XLA_FLAGS", "")
        + f" --xla_dump_to={dump} --xla_dump_hlo_as_text --xla_dump_hlo_module_re=.*fleet_loop.*"
    )
    import jax

    import airshipsim as asim

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import fleet as bench_fleet

    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    X0, controllers, walls, _ = bench_fleet.room_fleet(model, args.n)
    interaction = bench_fleet.contacts("neighbour_list", args.n, walls)
    dt = bench_fleet.DT

    def run():
        fleet = asim.simulate_fleet(
            model, args.steps * dt, dt, X0, controllers, bench_fleet.ENV, interaction, args.steps
        )
        if not fleet.status.ok:
            raise SystemExit(f"profile_fleet: the run failed: {fleet.status.message}")

    run()  # compile (and dump the HLO)
    trace = tempfile.mkdtemp(prefix="airshipsim-trace-")
    with jax.profiler.trace(trace):
        start = time.perf_counter()
        run()
        wall = (time.perf_counter() - start) / args.steps
    (xplane,) = glob.glob(f"{trace}/**/*.xplane.pb", recursive=True)
    ns, count = exclusive_kernel_times(jax.profiler.ProfileData.from_file(xplane))
    hlo = sorted(glob.glob(f"{dump}/*jit__fleet_loop.cpu_after_optimizations.txt"))
    if not hlo:
        raise SystemExit(f"profile_fleet: no optimized HLO of the fleet loop in {dump}")
    phases = op_phases(Path(hlo[-1]).read_text())
    shutil.rmtree(dump), shutil.rmtree(trace)
    per_phase, kernels = collections.Counter(), collections.Counter()
    for name, t in ns.items():
        phase = phases.get(name, "other")
        per_phase[phase] += t
        kernels[phase] += count[name]
    total = sum(per_phase.values())
    steps = args.steps
    print(f"N = {args.n}, {steps} steps; traced wall time {wall * 1e3:.3f} ms per step")
    print(f"{'phase':>20} {'kernel us/step':>15} {'share':>6} {'kernels/step':>13}")
    for phase in (*PHASES, "other"):
        t = per_phase.get(phase, 0)
        print(
            f"{phase:>20} {t / 1e3 / steps:>15.1f} {t / total:>6.1%} "
            f"{kernels.get(phase, 0) / steps:>13.1f}"
        )
    print(
        f"{'all':>20} {total / 1e3 / steps:>15.1f} {1:>6.0%} {sum(kernels.values()) / steps:>13.1f}"
    )
    print(time.strftime("%Y-%m-%d %H:%M:%S"), "(kernel times summed over XLA's threads)")


if __name__ == "__main__":
    main()
