"""The ``airshipsim`` command: simulate a vehicle file and write its trajectory.

Exit codes: 0 success; 1 the run diverged (the truncated trajectory is still written);
2 bad arguments or a bad vehicle file (the message names file, table and key).
"""

from __future__ import annotations

import os
from pathlib import Path

import typer

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="airshipsim: flight dynamics of airships and blimps.",
)

OUTPUT_SUFFIXES = (".parquet", ".csv")


def _enable_compilation_cache():
    """Persistent JAX compilation cache, so repeated CLI runs skip compilation."""
    import jax

    cache = Path(os.environ.get("AIRSHIPSIM_CACHE", Path.home() / ".cache" / "airshipsim" / "jax"))
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError:
        return
    jax.config.update("jax_compilation_cache_dir", str(cache))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)


def _fail(message: str, code: int = 2):
    typer.echo(f"airshipsim: error: {message}", err=True)
    raise typer.Exit(code)


@app.command()
def simulate(
    vehicle: str = typer.Argument(..., help="Vehicle TOML file or bundled preset name."),
    duration: float = typer.Option(60.0, help="Simulated time [s]."),
    dt: float = typer.Option(0.01, help="Time step [s] (output interval for adaptive methods)."),
    out: Path = typer.Option(Path("run.parquet"), help="Output file: .parquet or .csv."),
    method: str = typer.Option("rk4", help="rk4, dopri5 (adaptive), dopri8 or tsit5."),
    altitude: float = typer.Option(100.0, help="Initial altitude of the body origin [m]."),
    speed: float = typer.Option(0.0, help="Initial forward body speed u [m/s]."),
    roll_deg: float = typer.Option(0.0, help="Initial roll [deg]."),
    pitch_deg: float = typer.Option(0.0, help="Initial pitch [deg]."),
    heading_deg: float = typer.Option(0.0, help="Initial heading [deg]."),
    wind: tuple[float, float, float] = typer.Option(
        (0.0, 0.0, 0.0), help="Steady wind the air moves with, north east down [m/s]."
    ),
    save_every: int = typer.Option(1, help="Save one sample every N steps."),
    progress: bool = typer.Option(True, help="Show a progress bar."),
):
    """Simulate VEHICLE and write the trajectory (all channels) to OUT."""
    import numpy as np

    import airshipsim as asim

    if out.suffix not in OUTPUT_SUFFIXES:
        _fail(f"--out {out}: the suffix must be one of {', '.join(OUTPUT_SUFFIXES)}")
    if not out.parent.exists():
        _fail(f"--out {out}: folder {out.parent} does not exist")
    if not (np.isfinite(duration) and duration > 0):
        _fail(f"--duration {duration}: must be a positive number of seconds")
    if not (np.isfinite(dt) and 0 < dt <= duration):
        _fail(f"--dt {dt}: must be positive and at most the duration")
    from airshipsim.simulate import METHODS

    if method not in METHODS:
        _fail(f"--method {method}: choose one of {', '.join(METHODS)}")
    _enable_compilation_cache()
    try:
        model = asim.build_model(asim.load_vehicle(vehicle))
    except (asim.VehicleFileError, asim.SpecError) as exc:
        _fail(str(exc))
    initial = asim.InitialState(
        position_n=[0.0, 0.0, -altitude],
        euler=list(np.deg2rad([roll_deg, pitch_deg, heading_deg])),
        velocity_b=[speed, 0.0, 0.0],
    )
    env = asim.Environment(wind=asim.SteadyWind(list(wind)))
    try:
        traj = _run(asim, model, duration, dt, initial, env, method, save_every, progress)
    except ValueError as exc:
        _fail(str(exc))
    (traj.to_parquet if out.suffix == ".parquet" else traj.to_csv)(out)
    typer.echo(f"{model.name}: {traj.status.message}; {len(traj)} samples written to {out}")
    if not traj.status.ok:
        raise typer.Exit(1)


def _run(asim, model, duration, dt, initial, env, method, save_every, progress):
    import warnings

    kwargs = dict(initial=initial, env=env, method=method, save_every=save_every)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", asim.SimulationDivergedWarning)
        if not progress:
            return asim.simulate(model, duration, dt, **kwargs)
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task(f"simulating {duration:g} s", total=1.0)
            return asim.simulate(
                model, duration, dt, progress=lambda f: bar.update(task, completed=f), **kwargs
            )


@app.command()
def presets():
    """List the bundled vehicles."""
    import airshipsim as asim

    for name in asim.preset_names():
        typer.echo(name)


@app.command()
def check(vehicle: str = typer.Argument(..., help="Vehicle TOML file or preset name.")):
    """Validate VEHICLE and print its mass properties about the body origin."""
    _describe(vehicle, sources=False)


@app.command()
def describe(vehicle: str = typer.Argument(..., help="Vehicle TOML file or preset name.")):
    """Mass, volume, buoyancy, heaviness, CG, inertia, added mass, inputs and sources."""
    _describe(vehicle, sources=True)


def _describe(vehicle, sources):
    import numpy as np

    import airshipsim as asim

    try:
        spec = asim.load_vehicle(vehicle)
        model = asim.build_model(spec)
    except (asim.VehicleFileError, asim.SpecError) as exc:
        _fail(str(exc))
    rho0 = float(asim.isa(0.0).density)
    np.set_printoptions(precision=5, suppress=True)
    typer.echo(f"{spec.name}: origin {spec.body.origin}")
    typer.echo(f"  mass {float(model.mass):.6g} kg, CG {np.asarray(model.r_g)} m from the origin")
    typer.echo(
        f"  volume {float(model.volume):.6g} m^3, sea-level buoyancy "
        f"{rho0 * float(model.volume):.6g} kg"
    )
    if sources:
        for h in (0.0, 500.0, 1000.0):
            typer.echo(f"  heaviness W - B at {h:g} m: {float(asim.heaviness(model, h)):.6g} N")
        typer.echo(f"  inertia about the CG [kg m^2]:\n{np.asarray(model.inertia_g)}")
        typer.echo(f"  added mass M_A [kg, kg m, kg m^2]:\n{np.asarray(model.M_A)}")
    forces = ", ".join(f.name for f in model.forces) or "none"
    typer.echo(f"  force models: {forces}; inputs: {', '.join(model.input_names) or 'none'}")
    extra = model.layout.names[13:]
    if extra:
        values = np.asarray(model.initial_extra)
        shown = ", ".join(f"{n} = {v:.6g}" for n, v in zip(extra, values, strict=True))
        typer.echo(f"  extra states (initial): {shown}")
    typer.echo(f"  M_RB + M_A [kg, kg m, kg m^2]:\n{np.asarray(model.mass_matrix)}")
    if sources:
        for key, value in (spec.source or {"source": "none given"}).items():
            typer.echo(f"  source.{key}: {value}")


FLEET_SCENARIOS = ("seed000-mission1",)


@app.command()
def fleet(
    scenario: str = typer.Argument(..., help=f"Bundled scenario: {', '.join(FLEET_SCENARIOS)}."),
    out: Path = typer.Option(Path("fleet"), help="Output folder (created)."),
    duration: float = typer.Option(100.0, help="Simulated time [s]."),
):
    """Run a bundled fleet scenario; write each airship's trajectory and summary.json.

    Example: airshipsim fleet seed000-mission1 --out runs/m1
    """
    import json

    if scenario not in FLEET_SCENARIOS:
        _fail(f"no fleet scenario {scenario!r}; the bundled ones are {list(FLEET_SCENARIOS)}")
    if not duration > 0:
        _fail(f"--duration must be > 0, got {duration}")
    from .cases.seed000 import mission1, mission_summary
    from .io.atomic import write_text_atomic

    _enable_compilation_cache()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        _fail(f"cannot create {out}: {exc.strerror}")
    run, contacts = mission1(duration=duration)
    summary = {"scenario": scenario, "status": run.status.message, **mission_summary(run, contacts)}
    for i in range(run.n_vehicles):
        run.to_parquet(out / f"airship_{i + 1}.parquet", vehicle=i)
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    typer.echo(json.dumps(summary))
    if not run.status.ok:
        raise typer.Exit(1)


def main():
    """Entry point of the ``airshipsim`` console script."""
    app()


if __name__ == "__main__":
    main()
