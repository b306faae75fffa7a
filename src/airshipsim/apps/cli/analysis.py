"""``airshipsim trim``, ``linearize`` and ``modes``: steady flight, linear models, named modes.

All three trim first (``--kind``, ``--airspeed``, ``--altitude``, ...); an impossible trim
exits 1 with the ``TrimError`` message (the limit reached, the largest trimmable airspeed).
"""

from __future__ import annotations

import inspect
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import typer

from airshipsim.apps.cli.common import (
    allow_option,
    app,
    check_output_file,
    enable_compilation_cache,
    fail,
    figure_suffix_problem,
    table_text,
)
from airshipsim.apps.cli.scenario import spinner

if TYPE_CHECKING:
    from airshipsim.analysis import LinearModel, TrimResult
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment

_Command = TypeVar("_Command", bound=Callable[..., Any])

KIND = typer.Option("level", help="level, climb, turn or hover.")
AIRSPEED = typer.Option(
    None,
    help="Air-relative speed \\[m/s] (not for hover); default the vehicle's cruise airspeed, "
    "half the largest at which it trims in level flight.",
)
ALTITUDE = typer.Option(0.0, help="Altitude of the body origin \\[m].")
GAMMA = typer.Option(0.0, help="Flight-path angle \\[deg] (climb).")
TURN_RATE = typer.Option(0.0, help="Turn rate \\[deg/s] (turn, > 0 to the right).")
DENSITY = typer.Option(None, help="Constant air density \\[kg/m^3] (default US 1976).")
GRAVITY = typer.Option(None, help="Constant gravity \\[m/s^2] (default standard).")
PROGRESS = typer.Option(True, help="Show a spinner while computing.")
TRIM_OPTIONS = [
    inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default, annotation=kind)
    for name, kind, default in (
        ("vehicle", str, typer.Argument(..., help="Vehicle TOML file or preset name.")),
        ("kind", str, KIND),
        ("airspeed", float | None, AIRSPEED),
        ("altitude", float, ALTITUDE),
        ("gamma_deg", float, GAMMA),
        ("turn_rate_deg", float, TURN_RATE),
        ("density", float, DENSITY),
        ("gravity", float, GRAVITY),
        ("allow", list[Path], allow_option()),
    )
]


def with_trim_options(command: _Command) -> _Command:
    """Give ``command(own options, **options)`` the shared trim options first (typer reads
    the signature): ``options`` then holds them, by name, for ``trimmed``."""
    own = [p for p in inspect.signature(command).parameters.values() if p.kind != p.VAR_KEYWORD]
    own = [p.replace(kind=inspect.Parameter.KEYWORD_ONLY) for p in own]
    command.__signature__ = inspect.Signature(TRIM_OPTIONS + own)  # type: ignore[attr-defined]
    return command


def options_environment(density: float | None, gravity: float | None) -> Environment:
    from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment

    kwargs: dict[str, Any] = {}
    if density is not None:
        if not (math.isfinite(density) and density > 0):
            fail(f"--density {density}: must be a positive number")
        kwargs["atmosphere"] = ConstantDensityAtmosphere(density)
    if gravity is not None:
        if not (math.isfinite(gravity) and gravity >= 0):
            fail(f"--gravity {gravity}: must be a number >= 0 [m/s^2]")
        kwargs["gravity"] = ConstantGravity(gravity)
    return Environment(**kwargs)


def trimmed(
    vehicle: str,
    kind: str,
    airspeed: float | None,
    altitude: float,
    gamma_deg: float,
    turn_rate_deg: float,
    density: float | None,
    gravity: float | None,
    progress: bool,
    allow: list[Path] | None = None,
) -> tuple[Model, Environment, TrimResult, float]:
    """``(model, env, TrimResult, airspeed [m/s])``, or exit with the reason (2: bad input,
    1: no trim). Without an airspeed, flight is trimmed at the vehicle's cruise airspeed."""
    from airshipsim.analysis import TrimError, cruise_airspeed, trim
    from airshipsim.analysis.trim import KINDS
    from airshipsim.build.model import build_model
    from airshipsim.vehicle import SpecError, VehicleFileError, load_vehicle

    if kind not in KINDS:
        fail(f"--kind {kind}: trim: kind must be one of {', '.join(KINDS)}")
    for name, value in (("airspeed", airspeed or 0.0), ("altitude", altitude),
                        ("gamma-deg", gamma_deg), ("turn-rate-deg", turn_rate_deg)):  # fmt: skip
        if not math.isfinite(value):
            fail(f"--{name} {value}: must be a finite number")
    if not -2000.0 <= altitude <= 86_000.0:
        fail(f"--altitude {altitude}: outside the US 1976 atmosphere (-2,000 to 86,000 m)")
    enable_compilation_cache()
    env = options_environment(density, gravity)
    try:
        model = build_model(load_vehicle(vehicle, allow=allow or ()))
    except (VehicleFileError, SpecError) as exc:
        fail(str(exc))
    if airspeed is None and kind == "hover":
        airspeed = 0.0
    if airspeed is None:
        try:
            with spinner(f"finding the cruise airspeed of {model.name}", progress):
                airspeed = cruise_airspeed(model, env, altitude)
        except ValueError as exc:
            fail(f"{exc} (--airspeed)", code=1)
        typer.echo(
            f"{model.name}: cruise airspeed {airspeed:g} m/s (half the largest level-trim "
            "airspeed; --airspeed to choose another)",
            err=True,
        )
    try:
        with spinner(f"trimming {model.name} ({kind})", progress):
            op = trim(
                model,
                kind,
                airspeed=airspeed,
                altitude=altitude,
                gamma=math.radians(gamma_deg),
                turn_rate=math.radians(turn_rate_deg),
                env=env,
            )
    except TrimError as exc:
        fail(f"{model.name}: {exc}", code=1)
    except ValueError as exc:
        fail(str(exc))
    return model, env, op, airspeed


def _write_json(path: Path | None, data: dict[str, Any]) -> None:
    from airshipsim.atomic import write_text_atomic

    if path is None:
        return
    write_text_atomic(path, json.dumps(data, indent=2) + "\n")
    typer.echo(f"wrote {path}")


@app.command()
@with_trim_options
def trim(
    out: Path = typer.Option(None, help="Write the operating point as JSON."),
    progress: bool = PROGRESS,
    **options: Any,  # typer evaluates this annotation: Any is imported at run time
) -> None:
    """Find the steady flight of VEHICLE and print its unknowns and residual.

    Examples:

      airshipsim trim uett --airspeed 8.3 --altitude 67 --density 1.225 --gravity 9.8

      airshipsim trim mc500 --kind hover --altitude 1000 --out hover.json
    """
    check_output_file(out)
    model, _, op, _ = trimmed(progress=progress, **options)
    typer.echo(op.summary())
    _write_json(
        out,
        {
            "vehicle": model.name,
            "kind": op.kind,
            "variables": {k: float(v) for k, v in op.variables.items()},
            "inputs": dict(zip(model.input_names, map(float, op.u), strict=True)),
            "state": dict(zip(model.layout.names, map(float, op.x), strict=True)),
            "residual_norm": float(op.residual_norm),
            "active": op.active,
        },
    )


def _linear(
    form: str, subsystem: str, progress: bool, **options: Any
) -> tuple[Model, TrimResult, LinearModel, float]:
    from airshipsim.analysis import linearize

    if subsystem not in ("all", "longitudinal", "lateral"):
        fail(f"--subsystem {subsystem}: choose all, longitudinal or lateral")
    if form not in ("euler", "quaternion", "full"):
        fail(f"--form {form}: choose euler, quaternion or full")
    model, env, op, airspeed = trimmed(progress=progress, **options)
    try:
        with spinner(f"linearizing {model.name}", progress):
            lin = linearize(model, op, env=env, form=form)
    except ValueError as exc:
        fail(str(exc))
    if subsystem != "all":
        lin = getattr(lin, subsystem)()
    return model, op, lin, airspeed


FORM = typer.Option("euler", help="State form: euler, quaternion or full (docs/linear.md).")
SUBSYSTEM = typer.Option("all", help="all, longitudinal or lateral.")


def _print_linear(lin: LinearModel, airspeed: float, out: Path | None, plot: Path | None) -> None:
    import numpy as np

    np.set_printoptions(precision=4, suppress=True, linewidth=140)
    # the names are typed Optional (what LinearModel takes) but are always set
    typer.echo(f"states {list(lin.state_names)}\ninputs {list(lin.input_names)}")  # type: ignore[arg-type]
    typer.echo(f"A =\n{lin.A}\nB =\n{lin.B}")
    _write_json(
        out,
        {
            "form": lin.form,
            "state_names": list(lin.state_names),  # type: ignore[arg-type]
            "input_names": list(lin.input_names),  # type: ignore[arg-type]
            "output_names": list(lin.output_names),  # type: ignore[arg-type]
            **{k: np.asarray(getattr(lin, k)).tolist() for k in ("A", "B", "C", "D")},
        },
    )
    _plot_modes(lin, airspeed, plot)


def _print_modes(lin: LinearModel, airspeed: float, out: Path | None, plot: Path | None) -> None:
    import pandas as pd

    from airshipsim.analysis import modes, modes_table

    table = modes_table(modes(lin), participation=False, units=True)
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        typer.echo(table_text(table, index=False))
    if out is not None:
        from airshipsim.atomic import atomic_path

        atomic_path(out, lambda p: table.to_csv(p, index=False))
        typer.echo(f"wrote {out}")
    _plot_modes(lin, airspeed, plot)


def _plot_modes(lin: LinearModel, airspeed: float, plot: Path | None) -> None:
    if plot is None:
        return
    from airshipsim.analysis import mode_sweep, plot_root_locus

    plot_root_locus(mode_sweep([lin], [airspeed]), plot, title=f"modes at {airspeed:g} m/s")
    typer.echo(f"wrote {plot}")


def _linear_command(
    show: Callable[[LinearModel, float, Path | None, Path | None], None],
) -> Callable[..., None]:
    """A command that trims, linearizes and hands the ``LinearModel`` to ``show``."""

    @with_trim_options
    def command(
        form: str = FORM,
        subsystem: str = SUBSYSTEM,
        out: Path = typer.Option(None, help="Write the result (JSON: A, B, C, D; CSV: modes)."),
        plot: Path = typer.Option(None, help="Draw the eigenvalues in the complex plane."),
        progress: bool = PROGRESS,
        **options: Any,
    ) -> None:
        check_output_file(out)
        check_output_file(plot, "--plot")
        if plot is not None and figure_suffix_problem(plot):
            fail(f"--plot {plot}: {figure_suffix_problem(plot)}")
        _, _, lin, airspeed = _linear(form, subsystem, progress, **options)
        show(lin, airspeed, out, plot)

    return command


app.command(
    "linearize",
    help="""Trim VEHICLE, linearize it there and print (or write as JSON) A and B.

    Examples:

      airshipsim linearize uett --airspeed 8.3 --altitude 67 --subsystem longitudinal

      airshipsim linearize tri_turbofan --kind hover --out tri.json
    """,
)(_linear_command(_print_linear))

app.command(
    "modes",
    help="""Trim and linearize VEHICLE and print its named modes (CSV with --out).

    Examples:

      airshipsim modes uett --airspeed 8.3 --altitude 67 --density 1.225 --gravity 9.8

      airshipsim modes mc500 --kind hover --altitude 1000 --plot modes.png --out modes.csv
    """,
)(_linear_command(_print_modes))
