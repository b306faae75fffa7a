"""Batch and cluster throughput of the UETT (seed 002), full hull-fin model, RK4.

1. ``simulate_batch`` of B = 1 .. 100,000 UETT vehicles (one ``jit`` + ``vmap``, chunks of
   100): vehicle-steps per second and the scaling against B = 1.
2. ``scale.run_sweep`` of dispersed UETT runs (the test sweep: speed, heading, thrust; 2 s at
   dt 0.1) with the local backend and with a Dask ``LocalCluster`` of 2 worker processes
   (1 thread each), both warm (compiled, workers started) before timing.

Run::

    python bench/batch.py            # full: B up to 100,000; 20,000-run sweeps
    python bench/batch.py --quick    # B up to 10,000; 4,000-run sweeps

Medians of ``--repeats`` runs. The machine is shared: read the ratios, not absolute times.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from single import FULL_INITIAL, timed  # noqa: E402

DT = 0.05


def bench_batches(asim, sizes, n_steps, repeats):
    model = asim.build_model("uett")
    x_base = np.asarray(asim.InitialState(**FULL_INITIAL).to_state(model))
    rows = []
    for size in sizes:
        x0 = np.tile(x_base, (size, 1))
        x0[:, 7] += np.random.default_rng(0).normal(0.0, 0.2, size)  # forward speed [m/s]

        def run(x0=x0):
            out = asim.simulate_batch(
                model, duration=n_steps * DT, dt=DT, initial=x0, save_every=n_steps
            )
            assert np.all(np.isfinite(out.final_states))

        run()  # compile
        med = statistics.median(timed(run, repeats))
        rows.append(
            dict(batch=size, steps=n_steps, s=med, vehicle_steps_per_s=size * n_steps / med)
        )
    base = rows[0]["vehicle_steps_per_s"]
    for r in rows:
        r["speedup_vs_B1"] = r["vehicle_steps_per_s"] / base
    return rows


def bench_backends(runs, repeats):
    from dask.distributed import Client, LocalCluster

    from airshipsim import scale
    from test_scale import uett_sweep

    sweep = uett_sweep(runs=runs, chunk_size=1000)
    steps = int(round(sweep.scenario.duration / sweep.scenario.dt))

    def timed_sweep(backend):
        times = []
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                result = scale.run_sweep(sweep, out, backend)
                times.append(time.perf_counter() - t0)
                assert result.ok and len(result.table) == runs
        return statistics.median(times)

    warm = uett_sweep(runs=1000, chunk_size=1000)  # compiles the same kernel (vmap 100)
    with tempfile.TemporaryDirectory() as out:
        scale.run_sweep(warm, out)
    local = timed_sweep("local")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:  # fmt: skip
        for _ in range(2):  # each worker compiles once
            with tempfile.TemporaryDirectory() as out:
                scale.run_sweep(uett_sweep(runs=2000, chunk_size=1000), out, client)
        dask = timed_sweep(client)
    out = []
    for name, s in (("local", local), ("dask LocalCluster 2 workers", dask)):
        out.append(dict(backend=name, runs=runs, s=s, runs_per_s=runs / s,
                        vehicle_steps_per_s=runs * steps / s))  # fmt: skip
    out[1]["ratio_vs_local"] = local / dask
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    args = parser.parse_args(argv)
    import airshipsim as asim

    sizes = [1, 10, 100, 1000, 10_000] + ([] if args.quick else [100_000])
    report = {
        "batch": bench_batches(asim, sizes, 40, args.repeats),
        "backends": bench_backends(4000 if args.quick else 20_000, args.repeats),
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print("simulate_batch, uett, RK4 dt 0.05, 40 steps")
    for r in report["batch"]:
        print(f"  B={r['batch']:>7,}  {r['vehicle_steps_per_s']:>14,.0f} vehicle-steps/s"
              f"  x{r['speedup_vs_B1']:,.0f} vs B=1")  # fmt: skip
    print("run_sweep, dispersed uett, 2 s at dt 0.1, chunks of 1000")
    for r in report["backends"]:
        ratio = f"  {r['ratio_vs_local']:.2f}x local" if "ratio_vs_local" in r else ""
        print(f"  {r['backend']:<28} {r['runs_per_s']:>10,.0f} runs/s"
              f"  {r['vehicle_steps_per_s']:>12,.0f} vehicle-steps/s{ratio}")  # fmt: skip


if __name__ == "__main__":
    main()
