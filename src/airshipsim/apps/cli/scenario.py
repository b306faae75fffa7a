"""``airshipsim simulate SCENARIO.toml``: run a scenario file and write what it asks for."""

from __future__ import annotations

import tomllib
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, cast

import typer

from airshipsim.apps.cli.common import (
    OUTPUT_SUFFIXES,
    enable_compilation_cache,
    fail,
    figure_suffix_problem,
    run_with_progress,
)

if TYPE_CHECKING:
    from airshipsim.core.model import Model
    from airshipsim.sim.trajectory import Trajectory

__all__ = ["is_scenario", "simulate_scenario", "spinner"]


def is_scenario(argument: str) -> bool:
    """A ``.toml`` file whose top level has a ``vehicle`` string (vehicle files have none).
    A missing or unreadable file, or invalid TOML, is no scenario: loading it as a vehicle
    reports the real problem, with the file name (not a complaint about run options)."""
    path = Path(argument)
    if path.suffix != ".toml":
        return False
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
    return isinstance(data.get("vehicle"), str)


@contextmanager
def spinner(text: str, enabled: bool = True) -> Iterator[None]:
    """A rich spinner on stderr while a step of unknown length runs."""
    if not enabled:
        yield
        return
    from rich.console import Console

    with Console(stderr=True).status(text):
        yield


def _write_outputs(traj: Trajectory, outputs: Mapping[str, Path]) -> None:
    from airshipsim.viz.animation import animate_gif, animate_html, plot_trajectory_3d
    from airshipsim.viz.plots import plot_trajectory

    writers = {
        "path": lambda p: (traj.to_parquet if p.suffix == ".parquet" else traj.to_csv)(p),
        "plot": lambda p: plot_trajectory(traj, p),
        "view": lambda p: plot_trajectory_3d(traj, p),
        "gif": lambda p: animate_gif(traj, p),
        "html": lambda p: animate_html(traj, p),
    }
    for key, target in outputs.items():
        writers[key](target)
        typer.echo(f"  {key}: {target}")


def simulate_scenario(
    path: Path, out: Path | None, progress: bool, allow: Sequence[Path] = ()
) -> None:
    """Load, simulate and write a scenario (``out`` overrides its ``[output] path``; the
    files it names may lie in its folder or in a folder of ``allow``)."""
    from airshipsim.analysis import TrimError
    from airshipsim.config.run import ScenarioError, load_scenario, run_scenario
    from airshipsim.vehicle import SpecError, VehicleFileError

    enable_compilation_cache()
    try:
        with spinner(f"building {path.name}", progress):
            scenario = load_scenario(path, allow=allow)
    except TrimError as exc:  # the file is fine, the flight condition has no trim
        fail(f"{path}: [initial] trim: {exc}", code=1)
    except (ScenarioError, VehicleFileError, SpecError) as exc:
        fail(str(exc))
    except ValueError as exc:
        fail(f"{path}: {exc}")
    outputs = dict(scenario.outputs)
    if out is not None:
        outputs["path"] = out
    outputs.setdefault("path", path.with_suffix(".parquet"))
    for key, target in outputs.items():
        if key == "path" and target.suffix not in OUTPUT_SUFFIXES:
            fail(f"{path}: output path {target}: the suffix must be one of .parquet, .csv")
        if key in ("plot", "view") and figure_suffix_problem(target):
            fail(f"{path}: [output] {key} {target}: {figure_suffix_problem(target)}")
        if key in ("gif", "html") and target.suffix != f".{key}":
            fail(f"{path}: [output] {key} {target}: the suffix must be .{key}")
        if target.is_dir():  # found before the run, not after it
            fail(f"{path}: [output] {key} {target}: cannot write: it is a folder")
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            fail(f"{path}: output {key} {target}: cannot create {target.parent}: {exc.strerror}")
    try:
        traj = run_with_progress(
            lambda bar: run_scenario(scenario, progress=bar), scenario.duration, progress
        )
    except ValueError as exc:
        fail(f"{path}: {exc}")
    name = cast("Model", scenario.model).name  # Scenario.model is typed object
    typer.echo(f"{name} ({path.name}): {traj.status.message}; {len(traj)} samples")
    _write_outputs(traj, outputs)
    if not traj.status.ok:
        fail(f"{path}: {traj.status.message} (what was computed is written)", code=1)
