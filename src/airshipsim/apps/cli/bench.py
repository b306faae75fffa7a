"""``airshipsim bench``: a short built-in speed check (single vehicle, RK4), steps/s.

The project's performance figures come from ``bench/single.py`` (medians, baselines,
JSBSim); this command is a quick look at one machine: after one run that compiles, it times
``--repeats`` runs of ``simulate`` and prints the median rate.
"""

from __future__ import annotations

import json
import math
import statistics
import time
from pathlib import Path

import typer

from airshipsim.apps.cli.common import app, check_output_file, fail


@app.command()
def bench(
    vehicle: str = typer.Argument("spheroid", help="Vehicle TOML file or preset name."),
    duration: float = typer.Option(20.0, help="Simulated time per run \\[s]."),
    dt: float = typer.Option(0.01, help="Time step \\[s]."),
    repeats: int = typer.Option(5, help="Timed runs after the compiling one."),
    out: Path = typer.Option(None, help="Write the timings as JSON."),
) -> None:
    """Time RK4 runs of VEHICLE and print the median steps/s and real-time factor.

    Examples:

      airshipsim bench

      airshipsim bench uett --duration 60 --repeats 3 --out bench.json
    """
    import numpy as np

    from airshipsim.build.model import build_model
    from airshipsim.sim.inputs import InitialState
    from airshipsim.sim.simulate import simulate
    from airshipsim.vehicle import SpecError, VehicleFileError, load_vehicle

    if not (math.isfinite(duration) and math.isfinite(dt) and 0 < dt <= duration):
        fail(f"--duration {duration} / --dt {dt}: need finite 0 < dt <= duration")
    steps = round(duration / dt)
    if abs(duration / dt - steps) > 1e-9 * steps:
        fail(f"--duration {duration} / --dt {dt}: the duration must be a whole number of steps")
    if repeats < 1:
        fail(f"--repeats {repeats}: must be at least 1")
    check_output_file(out)
    try:
        model = build_model(load_vehicle(vehicle))
    except (VehicleFileError, SpecError) as exc:
        fail(str(exc))
    initial = InitialState(  # lists: the fields take any 3 numbers (typed tuple)
        position_n=[0.0, 0.0, -100.0],  # type: ignore[arg-type]
        euler=[0.0, 0.17, 0.0],  # type: ignore[arg-type]
        velocity_b=[2.0, 0.0, 0.0],  # type: ignore[arg-type]
    )
    from rich.console import Console
    from rich.progress import Progress

    save_every = 10 if steps % 10 == 0 else 1  # a sample per 10 steps where they divide
    walls = []
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"benchmark {model.name}", total=repeats + 1)
        for k in range(repeats + 1):
            start = time.perf_counter()
            traj = simulate(
                model, duration, dt, initial=initial, save_every=save_every, compile_model=True
            )
            np.asarray(traj.states)
            if k:  # the first run compiles (the model-specialized loop, from the start)
                walls.append(time.perf_counter() - start)
            bar.advance(task)
    median = statistics.median(walls)
    result = {
        "vehicle": model.name,
        "steps": steps,
        "repeats": repeats,
        "median_wall_s": median,
        "steps_per_s": steps / median,
        "real_time_factor": duration / median,
        "status": traj.status.message,
    }
    typer.echo(
        f"{model.name}: {steps} RK4 steps, median of {repeats}: {median * 1e3:.1f} ms = "
        f"{result['steps_per_s']:.4g} steps/s ({result['real_time_factor']:.4g} x real time)"
    )
    if out is not None:
        from airshipsim.atomic import write_text_atomic

        write_text_atomic(out, json.dumps(result, indent=2) + "\n")
    if not traj.status.ok:
        raise typer.Exit(1)
