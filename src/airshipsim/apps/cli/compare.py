"""``airshipsim compare``: a flight record against a vehicle model, metrics JSON and overlay."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, cast

import typer

from airshipsim.apps.cli.common import (
    app,
    enable_compilation_cache,
    fail,
    figure_suffix_problem,
    table_text,
)
from airshipsim.apps.cli.scenario import spinner

if TYPE_CHECKING:
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.trajectory import Trajectory

_CHANNELS = (
    "north",
    "east",
    "down",
    "phi",
    "theta",
    "psi",
    "q0",
    "q1",
    "q2",
    "q3",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
)


def load_record_csv(path: Path) -> FlightRecord:
    """A CSV in airshipsim's channel names and SI units (``time``, ``north`` ... ``r``,
    ``input_<name>``; what ``simulate --out run.csv`` writes) as a uniformly sampled
    ``FlightRecord`` with velocities and rates (derived if absent)."""
    import numpy as np
    import pandas as pd

    from airshipsim.io import records
    from airshipsim.io.records import ColumnMap, derive_rates, read_record, resample, split_unit

    try:
        header = pd.read_csv(path, nrows=0).columns
    except FileNotFoundError:
        fail(f"{path}: no such file")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        fail(f"{path}: not a CSV file ({exc})")
    named = {split_unit(c)[0]: (c, split_unit(c)[1]) for c in header}
    columns = {n: c for n, (c, _) in named.items() if n in _CHANNELS or n.startswith("input_")}
    units = {n: u for n, (_, u) in named.items() if n in columns and u is not None}
    unknown = sorted(f"{n} [{u}]" for n, u in units.items() if u not in records.UNITS)
    if unknown:
        fail(f"{path}: unknown units in {', '.join(unknown)} (known: {', '.join(records.UNITS)})")
    missing = [c for c in ("time", *records.POSITION) if c not in named]
    if not (set(records.EULER) <= set(columns) or set(records.QUATERNION) <= set(columns)):
        missing.append("phi, theta, psi (or q0, q1, q2, q3)")
    if missing:
        fail(
            f"{path}: lacks the columns {', '.join(missing)}; a record needs time [s], north, "
            f"east, down [m] and an attitude [rad] (the file has {', '.join(header) or 'none'})"
        )
    if {"phi", "theta", "psi"} <= set(columns):
        for c in ("q0", "q1", "q2", "q3"):
            columns.pop(c, None)
    try:
        time, time_unit = named["time"][0], named["time"][1] or "s"
        columns.pop("time", None)
        units.pop("time", None)
        record = read_record(path, ColumnMap(columns, units=units, time=time, time_unit=time_unit))
    except ValueError as exc:
        fail(str(exc) if str(exc).startswith(str(path)) else f"{path}: {exc}")
    t = record.time
    dt = float(np.median(np.diff(t)))
    if np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        record = resample(record, dt)
    if not {"u", "v", "w", "p", "q", "r"} <= set(record.data.columns):
        record = derive_rates(record)
    return record


@app.command()
def compare(
    record: Path = typer.Argument(..., help="Flight record CSV (airshipsim channel names)."),
    vehicle: str = typer.Argument(..., help="Vehicle TOML file or preset name."),
    out: Path = typer.Option(Path("compare.json"), help="Metrics JSON."),
    plot: Path = typer.Option(None, help="Overlay plot of flight and model (PNG, PDF ...)."),
    density: float = typer.Option(None, help="Constant air density \\[kg/m^3]."),
    gravity: float = typer.Option(None, help="Constant gravity \\[m/s^2]."),
    substeps: int = typer.Option(1, help="Integration steps per record sample."),
    progress: bool = typer.Option(True, help="Show a spinner while simulating."),
) -> None:
    """Replay RECORD with VEHICLE from its first sample and its inputs; write per-channel RMS
    and largest errors and the time each channel diverges.

    Examples:

      airshipsim compare flight.csv uett --out metrics.json --plot overlay.png

      airshipsim compare run.csv spheroid --plot overlay.png
    """
    from airshipsim.analysis import compare as run_compare
    from airshipsim.analysis import plot_comparison
    from airshipsim.apps.cli.analysis import options_environment
    from airshipsim.atomic import write_text_atomic
    from airshipsim.build.model import build_model
    from airshipsim.sim.units import channel_unit
    from airshipsim.vehicle import SpecError, VehicleFileError, load_vehicle

    for path in (out, plot):
        if path is not None and not path.parent.exists():
            fail(f"{path}: folder {path.parent} does not exist")
    if plot is not None and figure_suffix_problem(plot):
        fail(f"--plot {plot}: {figure_suffix_problem(plot)}")
    if substeps < 1:
        fail(f"--substeps {substeps}: must be an integer >= 1")
    enable_compilation_cache()
    flight = load_record_csv(record)
    try:
        model = build_model(load_vehicle(vehicle))
    except (VehicleFileError, SpecError) as exc:
        fail(str(exc))
    env = options_environment(density, gravity)
    try:
        with spinner(f"replaying {record.name} with {model.name}", progress):
            result = run_compare(model, flight, env=env, substeps=substeps)
    except ValueError as exc:
        fail(f"{record}: {exc}")

    def clean(value: float) -> float | None:
        return None if not math.isfinite(value) else float(value)

    metrics = {
        "record": str(record),
        "vehicle": model.name,
        "samples": len(flight.time),
        "status": cast("Trajectory", result.trajectory).status.message,  # typed object
        "channels": {
            c: {k: clean(v) for k, v in row.items()} for c, row in result.table.iterrows()
        },
    }
    write_text_atomic(out, json.dumps(metrics, indent=2) + "\n")
    shown = result.table.rename(columns={"time_to_diverge": "time_to_diverge [s]"})
    shown.insert(0, "unit", [channel_unit(c) for c in shown.index])
    typer.echo(table_text(shown))
    typer.echo(f"wrote {out}")
    if plot is not None:
        plot_comparison(result, plot)
        typer.echo(f"wrote {plot}")
    if not cast("Trajectory", result.trajectory).status.ok:
        raise typer.Exit(1)
