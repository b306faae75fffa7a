"""``airshipsim fleet``: run a fleet scenario (bundled name or TOML file)."""

from __future__ import annotations

from pathlib import Path

import typer

from airshipsim.apps.cli.common import (
    allow_option,
    app,
    enable_compilation_cache,
    fail,
    make_folder,
)


@app.command()
def fleet(
    scenario: str = typer.Argument(
        ..., help="Bundled scenario (seed000-mission1, seed000-mission2, room-1000) or a TOML file."
    ),
    out: Path = typer.Option(Path("fleet"), help="Output folder (created)."),
    duration: float = typer.Option(None, help="Simulated time \\[s]; default the scenario's."),
    plots: bool = typer.Option(False, help="Also write top-down and speed plots and a GIF."),
    allow: list[Path] = allow_option(),
) -> None:
    """Run a fleet scenario; write each airship's trajectory (Parquet) and summary.json.

    Example: airshipsim fleet seed000-mission1 --out runs/m1 --plots
    """
    import dataclasses
    import json

    from airshipsim.atomic import write_text_atomic
    from airshipsim.config.fleet import load_scenario, run_scenario
    from airshipsim.config.tables import ScenarioError
    from airshipsim.fleet.summary import fleet_summary

    try:
        spec = load_scenario(scenario, allow=allow)
    except ScenarioError as exc:
        fail(str(exc))
    if duration is not None:
        steps = round(duration / spec.dt) if 0 < duration < float("inf") else 0
        if (
            steps < 1
            or abs(steps * spec.dt - duration) > 1e-9 * duration
            or steps % spec.save_every
        ):
            fail(f"--duration must be > 0 and a whole number of saved steps, got {duration}")
        spec = dataclasses.replace(spec, duration=float(duration))
    enable_compilation_cache()
    make_folder(out)
    run, contacts = run_scenario(spec)
    summary = fleet_summary(run, contacts.shapes, contacts.walls, spec.waypoints)
    summary = {"scenario": spec.name, "status": run.status.message, **summary}
    for i in range(run.n_vehicles):
        run.to_parquet(out / f"airship_{i + 1}.parquet", vehicle=i)
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    if plots:
        from airshipsim.fleet.plots import write_fleet_plots

        write_fleet_plots(run, contacts, spec.waypoints, out)
    brief = {k: v for k, v in summary.items() if k not in ("arrival_times", "wall_contacts")}
    typer.echo(json.dumps(brief))
    if not run.status.ok:
        raise typer.Exit(1)
