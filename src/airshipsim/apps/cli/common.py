"""Shared pieces of the ``airshipsim`` command: the typer app, error exit, compilation cache.

Exit codes of every command: 0 success; 1 the run diverged or failed its own check (what was
computed is still written); 2 bad arguments or a bad input file (the message names file, table
and key).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn, TypeVar

import typer

if TYPE_CHECKING:
    import pandas as pd

_T = TypeVar("_T")

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="airshipsim: flight dynamics of airships and blimps.",
)


_MIN_COMPILE_TIME_VARIABLE = "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS"


def compilation_cache_dir() -> Path:
    """Folder of the persistent JAX compilation cache: ``AIRSHIPSIM_CACHE``, else
    ``$XDG_CACHE_HOME/airshipsim/jax`` (``~/.cache/airshipsim/jax``). It lives outside any
    checkout, so a fresh clone, the CLI, the GUI and the tests all reuse what was compiled."""
    if "AIRSHIPSIM_CACHE" in os.environ:
        return Path(os.environ["AIRSHIPSIM_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "airshipsim" / "jax"


def enable_compilation_cache(min_compile_time_s: float | None = None) -> None:
    """Persistent JAX compilation cache, so repeated runs skip compilation.

    Programs that took at least ``min_compile_time_s`` [s] to compile are kept (default: the
    ``JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS`` environment variable, else 0.5 s); the
    folder is :func:`compilation_cache_dir` (it grows as new programs are compiled; delete
    it to start afresh). A folder that cannot be created leaves the cache off."""
    import jax

    cache = compilation_cache_dir()
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError:
        return
    if min_compile_time_s is None:
        min_compile_time_s = float(os.environ.get(_MIN_COMPILE_TIME_VARIABLE, 0.5))
    jax.config.update("jax_compilation_cache_dir", str(cache))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", min_compile_time_s)
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)


def allow_option() -> list[Path]:
    """The ``--allow DIR`` option (repeatable): a further folder that the files named inside
    a vehicle, scenario, sweep, fleet or fit file may lie in (airshipsim.paths)."""
    default: list[Path] = typer.Option(
        [],
        "--allow",
        metavar="DIR",
        help="A further folder the files named inside the given file may be in (vehicle, "
        "tables, records, outputs); by default only that file's own folder. Repeatable.",
    )
    return default


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``airshipsim: error: MESSAGE`` on stderr and exit with ``code``."""
    typer.echo(f"airshipsim: error: {message}", err=True)
    raise typer.Exit(code)


def make_folder(path: Path, option: str = "--out") -> None:
    """Create the output folder ``path`` (and its parents) or fail naming ``option``."""
    if path.exists() and not path.is_dir():
        fail(f"{option} {path}: is a file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        fail(f"{option} {path}: cannot create the folder ({exc.strerror or exc})")


def check_output_file(path: Path | None, option: str = "--out") -> None:
    """Fail before any computation if ``path`` cannot be written: a missing or unwritable
    folder, or a folder where the file goes."""
    if path is None:
        return
    if not path.parent.exists():
        fail(f"{option} {path}: folder {path.parent} does not exist")
    if path.is_dir():
        fail(f"{option} {path}: is a folder; give a file name")
    if not os.access(path.parent, os.W_OK):
        fail(f"{option} {path}: cannot write in {path.parent}")


def figure_suffix_problem(path: Path | str) -> str | None:
    """Why matplotlib cannot write a figure to ``path`` (its suffix), or None: checked before
    the computation, so that a typo in a plot name does not cost the run."""
    from matplotlib.figure import Figure

    formats = Figure().canvas.get_supported_filetypes()
    suffix = Path(path).suffix.lstrip(".").lower()
    if suffix in formats:
        return None
    return f"the suffix must be one of {', '.join('.' + f for f in sorted(formats))}"


OUTPUT_SUFFIXES = (".parquet", ".csv")  # trajectory files the CLI writes


def table_text(frame: pd.DataFrame, index: bool = True) -> str:
    """A table for the terminal: four significant digits, ``-`` where there is no value
    (NaN: a time constant of an oscillation, a channel that never diverged)."""
    return frame.to_string(index=index, float_format=lambda v: f"{v:.4g}", na_rep="-")


def run_with_progress(
    run: Callable[[Callable[[float], None] | None], _T], duration: float, progress: bool
) -> _T:
    """``run(callback)`` with a rich progress bar (or ``run(None)``), divergence warnings
    silenced: the status says it."""
    import warnings

    from airshipsim.sim.simulate import SimulationDivergedWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SimulationDivergedWarning)
        if not progress:
            return run(None)
        with progress_reporter(f"simulating {duration:g} s", 1.0) as update:
            return run(lambda f: update(f, None))


@contextlib.contextmanager
def progress_reporter(
    description: str, total: float
) -> Iterator[Callable[[float, str | None], None]]:
    """Yield ``update(completed, description or None)``: a rich bar on stderr when it is a
    terminal; otherwise (piped, ``make demo > log 2>&1``) a plain line on stderr at each new
    description and every tenth of the way, so that a log shows the run is alive."""
    import sys

    if sys.stderr.isatty():
        from rich.console import Console
        from rich.progress import Progress

        with Progress(console=Console(stderr=True), transient=True) as bar:
            task = bar.add_task(description, total=total)

            def update_bar(completed: float, text: str | None) -> None:
                bar.update(task, completed=completed, description=text or description)

            yield update_bar
        return
    shown = {"tenth": -1, "text": ""}

    def update_line(completed: float, text: str | None) -> None:
        tenth = int(10 * completed / total) if total else 10
        label = text or description
        if tenth != shown["tenth"] or label != shown["text"]:
            shown.update(tenth=tenth, text=label)
            print(f"{label}: {100 * completed / total:.0f} %", file=sys.stderr, flush=True)

    yield update_line
