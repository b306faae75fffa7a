"""``airshipsim simulate``: simulate a vehicle file or a scenario file and write its trajectory.

``VEHICLE`` is a preset name, a vehicle file, or a scenario file (TOML with a top-level
``vehicle`` key: ``airshipsim.config.run``), whose own duration, environment, initial state,
inputs or controller and outputs then apply.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from airshipsim.apps.cli.common import (
    OUTPUT_SUFFIXES,
    allow_option,
    app,
    enable_compilation_cache,
    fail,
    run_with_progress,
)

#: Options that describe the run of a vehicle; a scenario file sets these itself.
VEHICLE_RUN_OPTIONS = (
    "duration", "dt", "method", "altitude", "speed", "roll_deg", "pitch_deg", "heading_deg",
    "wind", "save_every",
)  # fmt: skip


@app.command()
def simulate(
    ctx: typer.Context,
    vehicle: str = typer.Argument(
        ..., help="Vehicle TOML file, bundled preset name, or scenario TOML file."
    ),
    duration: float = typer.Option(60.0, help="Simulated time \\[s]."),
    dt: float = typer.Option(0.01, help="Time step \\[s] (output interval for adaptive methods)."),
    out: Path = typer.Option(
        None, help="Output file: .parquet or .csv (default run.parquet, or the scenario's)."
    ),
    method: str = typer.Option("rk4", help="rk4, dopri5 (adaptive), dopri8 or tsit5."),
    altitude: float = typer.Option(100.0, help="Initial altitude of the body origin \\[m]."),
    speed: float = typer.Option(0.0, help="Initial forward body speed u \\[m/s]."),
    roll_deg: float = typer.Option(0.0, help="Initial roll \\[deg]."),
    pitch_deg: float = typer.Option(0.0, help="Initial pitch \\[deg]."),
    heading_deg: float = typer.Option(0.0, help="Initial heading \\[deg]."),
    wind: tuple[float, float, float] = typer.Option(
        (0.0, 0.0, 0.0), help="Steady wind the air moves with, north east down \\[m/s]."
    ),
    save_every: int = typer.Option(1, help="Save one sample every N steps."),
    progress: bool = typer.Option(True, help="Show a progress bar."),
    allow: list[Path] = allow_option(),
) -> None:
    """Simulate VEHICLE and write the trajectory (all channels) to OUT.

    Examples:

      airshipsim simulate spheroid --duration 60 --pitch-deg 10 --out run.parquet

      airshipsim simulate examples/uett_elevator.toml
    """
    import numpy as np

    from airshipsim.apps.cli.scenario import is_scenario, simulate_scenario
    from airshipsim.build.model import build_model
    from airshipsim.environment import Environment, SteadyWind
    from airshipsim.sim.inputs import InitialState
    from airshipsim.sim.simulate import simulate as simulate_model
    from airshipsim.vehicle import SpecError, VehicleFileError, load_vehicle

    if is_scenario(vehicle):
        given = [
            "--" + name.replace("_", "-")
            for name in VEHICLE_RUN_OPTIONS
            if getattr(ctx.get_parameter_source(name), "name", "DEFAULT") == "COMMANDLINE"
        ]
        if given:
            fail(
                f"{', '.join(given)}: {vehicle} is a scenario file, which sets the duration, "
                "step, method, initial state, wind and sampling itself (edit the file); "
                "only --out, --allow and --progress apply"
            )
        simulate_scenario(Path(vehicle), out, progress, allow)
        return
    out = out or Path("run.parquet")
    if out.suffix not in OUTPUT_SUFFIXES:
        fail(f"--out {out}: the suffix must be one of {', '.join(OUTPUT_SUFFIXES)}")
    if not out.parent.exists():
        fail(f"--out {out}: folder {out.parent} does not exist")
    if not (np.isfinite(duration) and duration > 0):
        fail(f"--duration {duration}: must be a positive number of seconds")
    if not (np.isfinite(dt) and 0 < dt <= duration):
        fail(f"--dt {dt}: must be positive and at most the duration")
    steps = duration / dt
    if save_every < 1 or (abs(steps - round(steps)) <= 1e-9 * steps and round(steps) % save_every):
        fail(
            f"--save-every {save_every}: must be a positive integer dividing the "
            f"{round(steps)} steps of --duration {duration:g} at --dt {dt:g}"
        )
    from airshipsim.sim.simulate import METHODS

    if method not in METHODS:
        fail(f"--method {method}: choose one of {', '.join(METHODS)}")
    for name, value in (("altitude", altitude), ("speed", speed), ("roll-deg", roll_deg),
                        ("pitch-deg", pitch_deg), ("heading-deg", heading_deg)):  # fmt: skip
        if not np.isfinite(value):
            fail(f"--{name} {value}: must be a finite number")
    if not -2000.0 <= altitude <= 86_000.0:  # the run's air is US 1976's, as trim's
        fail(f"--altitude {altitude}: outside the US 1976 atmosphere (-2,000 to 86,000 m)")
    if not np.all(np.isfinite(wind)):
        fail(f"--wind {' '.join(map(str, wind))}: must be three finite numbers")
    if out.is_dir():
        fail(f"--out {out}: is a folder; give a file name")
    enable_compilation_cache()
    try:
        model = build_model(load_vehicle(vehicle, allow=allow))
    except (VehicleFileError, SpecError) as exc:
        fail(str(exc))
    initial = InitialState(  # lists: the fields take any 3 numbers (typed tuple)
        position_n=[0.0, 0.0, -altitude],  # type: ignore[arg-type]
        euler=list(np.deg2rad([roll_deg, pitch_deg, heading_deg])),  # type: ignore[arg-type]
        velocity_b=[speed, 0.0, 0.0],  # type: ignore[arg-type]
    )
    env = Environment(wind=SteadyWind(list(wind)))
    try:
        kwargs: dict[str, Any] = dict(
            initial=initial, env=env, method=method, save_every=save_every
        )
        traj = run_with_progress(
            lambda bar: simulate_model(model, duration, dt, progress=bar, **kwargs),
            duration,
            progress,
        )
    except ValueError as exc:
        fail(str(exc))
    (traj.to_parquet if out.suffix == ".parquet" else traj.to_csv)(out)
    typer.echo(f"{model.name}: {traj.status.message}; {len(traj)} samples written to {out}")
    if not traj.status.ok:
        fail(f"{model.name}: {traj.status.message} (what was computed is written)", code=1)
