"""``airshipsim sweep``: run a Monte Carlo / parameter sweep file (or a bundled one by name)."""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, cast

import typer

from airshipsim.apps.cli.common import (
    allow_option,
    app,
    enable_compilation_cache,
    fail,
    make_folder,
)

if TYPE_CHECKING:
    import pandas as pd

    from airshipsim.scale import LocalBackend, Sweep, SweepResult


@app.command()
def sweep(
    source: str = typer.Argument(..., help="Sweep TOML file or bundled name (uett-dispersion)."),
    scheduler: str = typer.Option(
        None, help="Dask scheduler address tcp://host:port; default: this process."
    ),
    out: Path = typer.Option(None, help="Results folder (default ./<sweep name>)."),
    runs: int = typer.Option(None, help="Runs per grid point, instead of \\[sweep] runs."),
    processes: int = typer.Option(0, help="Local process pool size (0: batched in-process)."),
    retries: int = typer.Option(2, help="Further tries of a failed chunk."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    progress: bool = typer.Option(True, help="Show a progress bar (on stderr)."),
    allow: list[Path] = allow_option(),
) -> None:
    """Run the sweep SOURCE, write one Parquet file per chunk to OUT and print statistics.

    Rerunning into the same OUT resumes: finished chunks are kept, the rest are run.
    """
    from airshipsim import scale
    from airshipsim.config.sweep import load_sweep
    from airshipsim.config.tables import ScenarioError

    if runs is not None and runs < 1:
        fail(f"--runs {runs}: must be at least 1")
    if processes < 0 or retries < 0:
        fail("--processes and --retries must be >= 0")
    if scheduler is not None and "://" not in scheduler:
        fail(f"--scheduler {scheduler}: give an address like tcp://host:8786")
    enable_compilation_cache()
    try:
        definition = load_sweep(source, runs=runs, allow=allow)
    except ScenarioError as exc:
        fail(str(exc))
    out = out if out is not None else Path(definition.name)
    make_folder(out)
    backend = scheduler if scheduler is not None else scale.LocalBackend(processes)
    try:
        result = _run(scale, definition, out, backend, retries, progress)
    except ValueError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"--scheduler {scheduler}: {exc}" if scheduler else str(exc))
    summary = result.summary()
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
    else:
        _print_table(result, definition)
    if not result.ok:
        raise typer.Exit(1)


def _run(
    scale: ModuleType,
    definition: Sweep,
    out: Path,
    backend: str | LocalBackend,
    retries: int,
    progress: bool,
) -> SweepResult:
    if not progress:
        return scale.run_sweep(definition, out, backend, retries=retries)
    from rich.console import Console
    from rich.progress import Progress

    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"{definition.name}: {definition.plan.n_total:,} runs", total=None)
        return scale.run_sweep(
            definition,
            out,
            backend,
            retries=retries,
            progress=lambda done, total: bar.update(task, completed=done, total=total),
        )


def _print_table(result: SweepResult, definition: Sweep) -> None:
    from rich.console import Console
    from rich.table import Table

    # SweepResult types its tables as object
    table = Table(title=f"{definition.name}: {len(cast('pd.DataFrame', result.table)):,} runs")
    for name in ("metric", "mean", "std", "sem", "q05", "q50", "q95"):
        table.add_column(name, justify="left" if name == "metric" else "right", no_wrap=True)
    for name, row in cast("pd.DataFrame", result.statistics).iterrows():
        table.add_row(name, *(f"{row[c]:.6g}" for c in ("mean", "std", "sem", "q05", "q50", "q95")))
    console = Console()
    if not console.is_terminal:  # piped or redirected: no terminal width to fit, never cut
        console = Console(width=240)
    console.print(table)
    if result.failed:
        console.print(f"failed chunks (rerun to retry): {sorted(result.failed)}")
        reasons: dict[str, list[int]] = {}
        for chunk, message in sorted(result.failed.items()):
            reasons.setdefault(message, []).append(chunk)
        for message, chunks in reasons.items():
            console.print(f"  chunks {chunks}: {message}", markup=False)
    console.print(f"results: {result.out}")
