"""An estimation's report: a table of estimates and figures (fit overlays, residuals, cost).

``write_report(result, out_dir, grid=None)`` writes ``estimates.csv`` (estimate, standard
error, 95 % interval per parameter), ``correlation.csv``, ``summary.json`` and the figures
``fit.png`` (every record's measured and simulated channels), ``residuals.png`` (the weighted
residuals against time) and, for a grid search, ``cost.png`` (the cost over one or two grid
parameters). It returns the figure paths and a dict of the numbers, for the CLI
(``airshipsim fit ... --report DIR``) and the HTML report.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from airshipsim.analysis.estimation import FitResult, GridResult

__all__ = ["write_report", "report_numbers"]


def report_numbers(result: FitResult, grid: GridResult | None = None) -> dict[str, Any]:
    """The report's numbers: ``result.as_dict()``, with the grid's shape and best point."""
    out = result.as_dict()
    if grid is not None:
        out["grid"] = {
            "names": list(grid.names),
            "shape": list(grid.cost.shape),
            "best": [float(b) for b in grid.best],
            "ranges": [[float(g[0]), float(g[-1])] for g in grid.grids],
        }
    return out


def _fit_figure(result):
    import matplotlib.pyplot as plt

    problem = result.problem
    ys = problem.predictions(result.estimate)
    n_rec, n_ch = len(problem.records), len(problem.channels)
    fig, axes = plt.subplots(n_ch, n_rec, figsize=(4.5 * n_rec, 2.6 * n_ch), squeeze=False)
    for j, (record, y, meas) in enumerate(zip(problem.records, ys, problem.measured, strict=True)):
        t = record.time - record.time[0]
        for k, c in enumerate(problem.channels):
            ax = axes[k, j]
            ax.plot(t, meas[:, k], "o", ms=3, label="measured")
            ax.plot(t, y[:, k], "-", label="fitted model")
            ax.set_ylabel(c)
            ax.grid(alpha=0.3)
        axes[0, j].set_title(record.name)
        axes[-1, j].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def _residual_figure(result):
    import matplotlib.pyplot as plt

    problem = result.problem
    r = problem.residuals(result.estimate)
    fig, ax = plt.subplots(figsize=(7, 3))
    start = 0
    for record in problem.records:
        n = len(record.time) * len(problem.channels)
        t = np.repeat(record.time - record.time[0], len(problem.channels))
        ax.plot(t, r[start : start + n], ".", label=record.name)
        start += n
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("residual / sigma")
    ax.set_title(f"residuals at the estimate, cost {result.cost:.4g}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _cost_figure(grid):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    best = grid.best
    if len(grid.grids) == 1:
        ax.semilogy(grid.grids[0], grid.cost, "-")
        ax.axvline(best[0], color="r", lw=0.8)
        ax.set_xlabel(grid.names[0])
        ax.set_ylabel("cost")
    else:
        # first two parameters, the others at their best grid value
        index = np.unravel_index(np.argmin(grid.cost), grid.cost.shape)
        plane = grid.cost[(slice(None), slice(None), *index[2:])]
        c = ax.contourf(grid.grids[1], grid.grids[0], np.log10(plane), levels=30)
        fig.colorbar(c, ax=ax, label="log10 cost")
        ax.plot(best[1], best[0], "r+", ms=12)
        ax.set_xlabel(grid.names[1])
        ax.set_ylabel(grid.names[0])
    ax.set_title(f"grid cost, best {', '.join(f'{b:g}' for b in best)}")
    fig.tight_layout()
    return fig


def write_report(
    result: FitResult, out_dir: str | Path, grid: GridResult | None = None
) -> tuple[dict[str, Path], dict[str, Any]]:
    """Write the tables and figures of ``result`` (a ``FitResult`` with its problem) to
    ``out_dir`` (created). Returns ``(figure paths {name: Path}, numbers dict)``."""
    from airshipsim.atomic import atomic_path, write_text_atomic
    from airshipsim.viz.plots import save_figure

    if result.problem is None:
        raise ValueError("write_report: the FitResult carries no problem (made by fit/summarize)")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame(
        {
            "parameter": result.names,
            "estimate": result.estimate,
            "std_error": result.std_error,
            "ci95_low": result.interval[:, 0],
            "ci95_high": result.interval[:, 1],
        }
    )
    atomic_path(out / "estimates.csv", lambda p: table.to_csv(p, index=False))
    corr = pd.DataFrame(result.correlation, index=result.names, columns=result.names)
    atomic_path(out / "correlation.csv", lambda p: corr.to_csv(p))
    numbers = report_numbers(result, grid)
    write_text_atomic(out / "summary.json", json.dumps(numbers, indent=2) + "\n")
    figures = {
        "fit": save_figure(_fit_figure(result), out / "fit.png"),
        "residuals": save_figure(_residual_figure(result), out / "residuals.png"),
    }
    if grid is not None:
        figures["cost"] = save_figure(_cost_figure(grid), out / "cost.png")
    return {k: Path(v) for k, v in figures.items()}, numbers
