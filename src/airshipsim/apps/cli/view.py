"""``airshipsim view``: the vehicle in 3-D from its file, or a replay of a run, as one HTML page."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from airshipsim.apps.cli.common import allow_option, app, check_output_file, fail

if TYPE_CHECKING:
    import pandas as pd

_PAGE_SUFFIXES = (".html", ".htm")
_POSE_CHANNELS = ("time", "north", "east", "down", "q0", "q1", "q2", "q3")


def _read_run(path: Path) -> pd.DataFrame:
    """The channels of a run written by ``simulate --out`` (Parquet or CSV), or fail."""
    import pandas as pd

    suffix = path.suffix.lower()
    if suffix not in (".parquet", ".csv"):
        fail(f"--trajectory {path}: the suffix must be .parquet or .csv")
    try:
        table = pd.read_parquet(path) if suffix == ".parquet" else pd.read_csv(path)
    except FileNotFoundError:
        fail(f"--trajectory {path}: no such file")
    except (OSError, ValueError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        fail(f"--trajectory {path}: not a run written by `airshipsim simulate` ({first})")
    from airshipsim.io.records import split_unit

    table = table.rename(columns=lambda c: split_unit(str(c))[0])  # CSV headers "name [unit]"
    missing = [c for c in _POSE_CHANNELS if c not in table.columns]
    if missing:
        fail(f"--trajectory {path}: no channel {', '.join(missing)} (simulate --out writes them)")
    if len(table) == 0:
        fail(f"--trajectory {path}: has no samples")
    return table


@app.command()
def view(
    vehicle: str = typer.Argument(..., help="Vehicle TOML file or preset name."),
    out: Path = typer.Option(..., "--out", help="The HTML page to write [.html]."),
    trajectory: Path | None = typer.Option(
        None,
        "--trajectory",
        metavar="RUN",
        help="A run of VEHICLE written by `airshipsim simulate --out RUN.parquet` (or .csv): "
        "write its 3-D replay (time slider [s]) instead.",
    ),
    frames: int = typer.Option(60, "--frames", min=1, help="Frames of the replay [-]."),
    body_scale: float = typer.Option(
        1.0,
        "--body-scale",
        min=1e-3,
        help="Replay: draw the body this many times "
        "its size about its origin, to see it on a long path [-].",
    ),
    allow: list[Path] = allow_option(),
) -> None:
    """Draw VEHICLE in 3-D from its file: hull, fins, control surfaces, gondola, thrusters and
    rotors along their thrust, CG, CB and body axes [m], as one HTML page that works offline
    (plotly.js inside, about 5 MB)."""
    if out.suffix.lower() not in _PAGE_SUFFIXES:
        fail(f"--out {out}: the suffix must be .html")
    check_output_file(out)
    from airshipsim.build import check_vehicle
    from airshipsim.vehicle import VehicleFileError, load_vehicle
    from airshipsim.viz.vehicle_view import replay_figure, vehicle_figure, write_figure_html

    try:
        spec = load_vehicle(vehicle, allow=allow)
        model = check_vehicle(spec, source=vehicle)
    except VehicleFileError as exc:
        fail(str(exc))
    if trajectory is None:
        write_figure_html(vehicle_figure(spec, model), out)
        typer.echo(f"wrote {out}: {spec.name} in 3-D (body axes [m])")
        return
    table = _read_run(trajectory)
    fig = replay_figure(spec, table, model=model, frames=frames, body_scale=body_scale)
    write_figure_html(fig, out)
    span = f"{float(table['time'].iloc[0]):g} to {float(table['time'].iloc[-1]):g} s"
    typer.echo(f"wrote {out}: replay of {spec.name}, {span}, {min(frames, len(table))} frames")
