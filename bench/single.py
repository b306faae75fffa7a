"""airshipsim speed benchmark: one vehicle, vmapped batches, cold start, JSBSim reference.

What is measured (all rates are MEDIANS over several timed runs made after compilation)
--------------------------------------------------------------------------------------
1. Single vehicle, RK4, dt = 0.01 s, preset ``spheroid`` from 100 m altitude, pitch 0.17 rad,
   u = 2 m/s: the whole ``asim.simulate(model, duration=60.0, ...)`` call (argument handling,
   the jitted scan, transfer of the history to NumPy, building the ``Trajectory``) ->
   steps/s and real-time factor (simulated s per wall s). The same for the full model, the
   ``uett`` preset (hull_fin + four independent control surfaces + two thrusters, steady
   wind), whose ratio to JSBSim the aerodynamics issue asks to keep at 3x.
2. Batches of B vehicles with ``asim.simulate_batch`` (one jit + vmap), initial states =
   the single-vehicle state with seeded random attitude perturbations (N(0, 0.05 rad) per
   Euler angle), ``save_every`` = all steps (one saved sample, so memory stays small).
   The number of steps is calibrated (compile, time once, rescale) so one run takes about
   ``--target-s`` seconds (default 3). vehicle-steps/s = B * n_steps / wall time of the call.
   CPU/wall = process CPU time / wall time. (Rows "compiled kernel only" appear when the
   call goes through the traced kernels ``_advance_jit`` / ``_batch_jit``; single-model runs
   use the model-specialized kernels and show no such row.)
3. Cold start: a FRESH Python process (persistent compilation cache disabled through
   ``JAX_ENABLE_COMPILATION_CACHE=false``) times ``import airshipsim``, ``build_model`` and
   the first ``simulate`` call (trace + compile + run); median of 3 processes.
4. JSBSim flying its bundled ZLT-NT at dt = 0.01 s (``bench/jsbsim_ref.py``), steps/s, and
   the ratio airshipsim single-vehicle steps/s / JSBSim steps/s.

Targets (project issues): single vehicle and full model >= 3x JSBSim steps/s; 10,000-vehicle batch
>= 2,000,000 vehicle-steps/s; cold start (first ``simulate`` in a fresh process) < 5 s.

How to run::

    python bench/single.py               # full run (a few minutes on 2 CPU cores)
    python bench/single.py --quick       # smoke run: fewer repeats, batches 1/100/1000
    python bench/single.py --json out.json
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from rich.console import Console  # rich is a dependency of airshipsim
from rich.table import Table

DT = 0.01
INITIAL = dict(position_n=[0.0, 0.0, -100.0], euler=[0.0, 0.17, 0.0], velocity_b=[2.0, 0.0, 0.0])
TARGET_JSBSIM_RATIO, TARGET_BATCH_RATE, TARGET_COLD_S = 3.0, 2_000_000.0, 5.0

COLD_CHILD = f"""
import json, time
t0 = time.perf_counter()
import airshipsim as asim, jax
t1 = time.perf_counter()
model = asim.build_model("spheroid")
t2 = time.perf_counter()
traj = asim.simulate(model, duration=60.0, dt={DT}, initial=asim.InitialState(**{INITIAL!r}))
t3 = time.perf_counter()
assert traj.status.ok and traj.states.shape[0] == 6001
print(json.dumps(dict(import_s=t1 - t0, build_s=t2 - t1, first_simulate_s=t3 - t2,
                      cache_enabled=bool(jax.config.jax_enable_compilation_cache))))
"""


def timed(fn, repeats):
    """Wall times [s] of ``repeats`` calls of ``fn`` (already compiled)."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def kernel_seconds(api, name, call, repeats):
    """Median time of the private jitted kernel ``name`` of the module of ``api``, alone.

    ``call()`` runs once with the kernel wrapped to record its arguments (so this follows
    signature changes), then the kernel is re-run with them; None if that fails.
    """
    import jax

    lib = sys.modules[api.__module__]
    kernel, seen = getattr(lib, name), []
    setattr(lib, name, lambda *a, **k: seen.append((a, k)) or kernel(*a, **k))
    try:
        call()
        a, k = seen[-1]
        return statistics.median(timed(lambda: jax.block_until_ready(kernel(*a, **k)), repeats))
    except Exception:  # noqa: BLE001 - a private kernel may change; never fatal
        return None
    finally:
        setattr(lib, name, kernel)


FULL_MODEL = "uett"
FULL_INITIAL = dict(position_n=[0.0, 0.0, -67.0], euler=[0.0, 0.02, 0.0], velocity_b=[8.0, 0, 0])


def bench_single(
    asim, repeats, vehicle="spheroid", initial=None, wind=(0.0, 0.0, 0.0), save_every=1
):
    """Single-vehicle RK4 rate; ``vehicle`` a preset or TOML, ``wind`` steady NED [m/s]."""
    model = asim.build_model(asim.load_vehicle(vehicle))
    initial = asim.InitialState(**(initial or INITIAL))
    env = asim.Environment(wind=asim.SteadyWind(list(wind)))
    n_steps = int(round(60.0 / DT))

    def run():
        traj = asim.simulate(
            model,
            duration=60.0,
            dt=DT,
            initial=initial,
            env=env,
            compile_model=True,
            save_every=save_every,
        )
        assert traj.status.ok and traj.states.shape == (n_steps // save_every + 1, model.n_states)

    run()  # compile
    times = timed(run, repeats)
    med = statistics.median(times)
    kt = kernel_seconds(asim.simulate, "advance_jit", run, repeats)
    return dict(
        steps=n_steps,
        times_s=times,
        steps_per_s=n_steps / med,
        realtime_factor=60.0 / med,
        kernel_steps_per_s=n_steps / kt if kt else None,
    )


def batch_initial(asim, model, size, seed=0):
    """(size, n_x) states: the single-vehicle state with random attitude perturbations."""
    import jax

    x0 = np.asarray(asim.InitialState(**INITIAL).to_state(model))
    euler = np.asarray(INITIAL["euler"]) + np.random.default_rng(seed).normal(0, 0.05, (size, 3))
    q = np.asarray(jax.vmap(asim.frames.euler_to_quat)(*euler.T))
    x = np.tile(x0, (size, 1))
    x[:, model.layout.slice("q_nb")] = q
    return x  # (size, n_x)


def bench_batch(asim, size, repeats, target_s):
    model = asim.build_model("spheroid")
    x0 = batch_initial(asim, model, size)

    def run(n):
        out = asim.simulate_batch(model, duration=n * DT, dt=DT, initial=x0, save_every=n)
        assert all(s.ok for s in out.statuses) and np.all(np.isfinite(out.final_states))

    n_steps = 100  # calibrate: compile a length, time it once, rescale (3 tries at most)
    for attempt in range(3):
        run(n_steps)
        seconds = timed(lambda n=n_steps: run(n), 1)[0]
        if seconds > target_s / 2 or attempt == 2:
            break
        n_steps = int(round(n_steps * target_s / seconds / 100)) * 100
    cpu0, times = time.process_time(), timed(lambda: run(n_steps), repeats)
    med, cpu = statistics.median(times), time.process_time() - cpu0
    kt = kernel_seconds(asim.simulate_batch, "_batch_jit", lambda: run(n_steps), repeats)
    return dict(
        batch=size,
        steps=n_steps,
        times_s=times,
        s_per_run=med,
        cpu_per_wall=cpu / sum(times),
        vehicle_steps_per_s=size * n_steps / med,
        kernel_vehicle_steps_per_s=size * n_steps / kt if kt else None,
        wrapper_s=med - kt if kt else None,
    )


def bench_cold(n):
    env = dict(os.environ, JAX_ENABLE_COMPILATION_CACHE="false")
    env.pop("JAX_COMPILATION_CACHE_DIR", None)
    runs = []
    for _ in range(n):
        out = subprocess.run(
            [sys.executable, "-c", COLD_CHILD], env=env, check=True, capture_output=True, text=True
        )
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    med = {k: statistics.median(r[k] for r in runs) for k in runs[0] if k != "cache_enabled"}
    return dict(runs=runs, **med, cache_enabled=any(r["cache_enabled"] for r in runs))


def bench_jsbsim(sim_seconds, repeats):
    path = Path(__file__).with_name("jsbsim_ref.py")  # imported by path: bench/ is no package
    spec = importlib.util.spec_from_file_location("jsbsim_ref", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.jsbsim_zltnt_steps_per_second(sim_seconds=sim_seconds, dt=DT, repeats=repeats)


def machine_facts():
    import jax

    return dict(
        platform=platform.platform(),
        python=platform.python_version(),
        cpu_count=os.cpu_count(),
        cpus_usable=len(os.sched_getaffinity(0)),
        jax=jax.__version__,
        backend=jax.default_backend(),
        devices=str(jax.devices()),
        XLA_FLAGS=os.environ.get("XLA_FLAGS", ""),
        loadavg_start=os.getloadavg()[0],
    )


def print_report(r):
    fmt = lambda v: f"{v:,.0f}"
    print("machine: " + "; ".join(f"{k}={v}" for k, v in r["machine"].items()))
    s, c, j = r["single"], r["cold"], r["jsbsim"]
    rows = [
        (
            "single vehicle: simulate(60 s)",
            "steps/s",
            fmt(s["steps_per_s"]),
            f"real-time x{s['realtime_factor']:,.0f}",
        )
    ]
    if s["kernel_steps_per_s"]:
        rows.append(
            (
                "  compiled loop only (_advance_jit)",
                "steps/s",
                fmt(s["kernel_steps_per_s"]),
                "no Python wrapper",
            )
        )
    for b in r["batch"]:
        rows.append(
            (
                f"simulate_batch B={b['batch']:,}",
                "vehicle-steps/s",
                fmt(b["vehicle_steps_per_s"]),
                f"{b['steps']} steps, {b['s_per_run']:.2f} s/run, CPU/wall {b['cpu_per_wall']:.2f}",
            )
        )
        if b["kernel_vehicle_steps_per_s"]:
            rows.append(
                (
                    "  compiled kernel only (_batch_jit)",
                    "vehicle-steps/s",
                    fmt(b["kernel_vehicle_steps_per_s"]),
                    f"wrapper: {b['wrapper_s']:+.3f} s/run = "
                    f"{b['wrapper_s'] / b['batch'] * 1e6:+,.0f} us/vehicle",
                )
            )
    rows += [
        ("cold start, fresh process", "import airshipsim", f"{c['import_s']:.2f} s", ""),
        ("cold start, fresh process", "build_model", f"{c['build_s']:.2f} s", ""),
        (
            "cold start, fresh process",
            "first simulate",
            f"{c['first_simulate_s']:.2f} s",
            "compilation cache " + ("ON (!)" if c["cache_enabled"] else "off"),
        ),
        (
            f"JSBSim {j['jsbsim_version']} {j['model']}",
            "steps/s",
            fmt(j["steps_per_second_median"]),
            f"real-time x{j['realtime_factor_median']:,.0f}",
        ),
        ("airshipsim / JSBSim", "ratio", f"{r['ratio_vs_jsbsim']:.2f}x", ""),
        (
            "full model: uett preset, wind",
            "steps/s",
            fmt(r["full"]["steps_per_s"]),
            "hull_fin + surfaces + strip-theory M_A",
        ),
        ("full model / JSBSim", "ratio", f"{r['full_ratio_vs_jsbsim']:.2f}x", ""),
        (
            "full model, output every 0.1 s",
            "steps/s",
            fmt(r["full_sparse"]["steps_per_s"]),
            f"save_every=10: {r['full_sparse_ratio']:.2f}x JSBSim",
        ),
    ]
    rows += [("TARGET " + name, "", verdict, detail) for name, verdict, detail in r["targets"]]
    table = Table(title="airshipsim benchmark (medians after compilation, dt = 0.01 s, RK4)")
    for col in ("what", "quantity", "value", "note"):
        table.add_column(col, justify="right" if col == "value" else "left")
    for row in rows:
        table.add_row(*row)
    Console(width=max(120, Console().width)).print(table)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smoke run: fewer repeats, B <= 1000")
    parser.add_argument("--json", metavar="PATH", help="also write the results as JSON")
    parser.add_argument("--target-s", type=float, help="s per batch run (default 3, quick 0.5)")
    args = parser.parse_args(argv)
    quick, repeats = args.quick, 3 if args.quick else 5
    target_s = args.target_s or (0.5 if quick else 3.0)

    import airshipsim as asim

    r = dict(machine=machine_facts(), quick=quick)
    r["single"] = bench_single(asim, 3 * repeats)  # JSBSim right after: same machine load
    r["jsbsim"] = bench_jsbsim(10.0 if quick else 60.0, 3 * repeats)
    r["full"] = bench_single(asim, 3 * repeats, FULL_MODEL, FULL_INITIAL, wind=(2.0, 1.0, 0.0))
    r["full_sparse"] = bench_single(
        asim, 3 * repeats, FULL_MODEL, FULL_INITIAL, wind=(2.0, 1.0, 0.0), save_every=10
    )
    r["batch"] = [
        bench_batch(asim, b, repeats, target_s)
        for b in ((1, 100, 1000) if quick else (1, 100, 10_000))
    ]
    r["cold"] = bench_cold(1 if quick else 3)
    r["machine"]["loadavg_end"] = os.getloadavg()[0]
    ratio = r["single"]["steps_per_s"] / r["jsbsim"]["steps_per_second_median"]
    r["ratio_vs_jsbsim"] = ratio
    full_ratio = r["full"]["steps_per_s"] / r["jsbsim"]["steps_per_second_median"]
    r["full_ratio_vs_jsbsim"] = full_ratio
    r["full_sparse_ratio"] = (
        r["full_sparse"]["steps_per_s"] / r["jsbsim"]["steps_per_second_median"]
    )
    big, cold = r["batch"][-1], r["cold"]["first_simulate_s"]
    verdict = lambda ok: "PASS" if ok else "FAIL"
    r["targets"] = [
        ("single >= 3x JSBSim", verdict(ratio >= TARGET_JSBSIM_RATIO), f"{ratio:.2f}x"),
        (
            "full model >= 3x JSBSim",
            verdict(full_ratio >= TARGET_JSBSIM_RATIO),
            f"{full_ratio:.2f}x",
        ),
        (
            "B=10,000 >= 2,000,000 veh-steps/s",
            verdict(big["vehicle_steps_per_s"] >= TARGET_BATCH_RATE)
            if big["batch"] >= 10_000
            else "SKIP",
            f"B={big['batch']:,}: {big['vehicle_steps_per_s']:,.0f}",
        ),
        ("cold start < 5 s", verdict(cold < TARGET_COLD_S), f"first simulate {cold:.2f} s"),
    ]
    print_report(r)
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=2, default=str))


if __name__ == "__main__":
    main()
