"""``airshipsim fleet``: bundled fleet scenarios."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import app, enable_compilation_cache, fail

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
        fail(f"no fleet scenario {scenario!r}; the bundled ones are {list(FLEET_SCENARIOS)}")
    if not duration > 0:
        fail(f"--duration must be > 0, got {duration}")
    from ..cases.seed000 import mission1, mission_summary
    from ..io.atomic import write_text_atomic

    enable_compilation_cache()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        fail(f"cannot create {out}: {exc.strerror}")
    run, contacts = mission1(duration=duration)
    summary = {"scenario": scenario, "status": run.status.message, **mission_summary(run, contacts)}
    for i in range(run.n_vehicles):
        run.to_parquet(out / f"airship_{i + 1}.parquet", vehicle=i)
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    typer.echo(json.dumps(summary))
    if not run.status.ok:
        raise typer.Exit(1)
