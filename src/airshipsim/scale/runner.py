"""``run_sweep``: run the chunks a folder lacks, stream each to Parquet, summarize.

Files in ``out``: ``sweep.json`` (the sweep's fingerprint, run and chunk counts) and one
``chunk-KKKKK.parquet`` per finished chunk, each written atomically (``io.atomic``): a file
is there complete or not at all. Running again into the same folder (after an interrupt, a
crash or failed chunks) runs only the chunks without a file, so finished runs are neither
redone nor lost and no run appears twice. A folder holding another sweep's results is
refused.

Statistics (over the runs that finished, ``ok``): mean, standard deviation ``s`` (ddof 1),
standard error of the mean ``s / sqrt(n)`` and the 5, 50 and 95 % quantiles.
"""

from __future__ import annotations

import io
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from airshipsim.atomic import write_bytes_atomic, write_text_atomic
from airshipsim.scale.backends import as_backend
from airshipsim.scale.sweep import Sweep

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Sequence

    import pandas as pd
    from dask.distributed import Client

    from airshipsim.scale.backends import DaskBackend, LocalBackend

__all__ = ["run_sweep", "SweepResult", "statistics", "read_results", "QUANTILES"]

QUANTILES = (0.05, 0.5, 0.95)


@dataclass
class SweepResult:
    """What ``run_sweep`` did and found.

    Attributes
    ----------
    out : folder of the results
    table : pandas.DataFrame, one row per finished run, sorted by ``run``
    statistics : pandas.DataFrame, one row per metric (``statistics``)
    completed : chunks computed by this call
    resumed : chunks found already written
    failed : ``{chunk: last error message}`` of chunks that failed every try
    retried : number of chunk retries
    seconds : wall time of this call [s]
    """

    out: Path
    table: object
    statistics: object
    completed: list = field(default_factory=list)
    resumed: list = field(default_factory=list)
    failed: dict = field(default_factory=dict)
    retried: int = 0
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.failed

    def summary(self) -> dict[str, Any]:
        """JSON-ready report."""
        stats = cast("pd.DataFrame", self.statistics)  # declared as objects
        table = cast("pd.DataFrame", self.table)
        return {
            "out": str(self.out),
            "runs": int(len(table)),
            "diverged": int((~table["ok"]).sum()) if len(table) else 0,
            "chunks_completed": len(self.completed),
            "chunks_resumed": len(self.resumed),
            "chunks_failed": {str(k): v for k, v in self.failed.items()},
            "retries": self.retried,
            "seconds": round(self.seconds, 3),
            "statistics": {
                name: {k: _json_number(v) for k, v in row.items()}
                for name, row in stats.to_dict(orient="index").items()
            },
        }


def _json_number(v: float) -> float | None:
    v = float(v)
    return v if np.isfinite(v) else None


def _chunk_path(out: str | Path, k: int) -> Path:
    return Path(out) / f"chunk-{k:05d}.parquet"


def _manifest(sweep: Sweep) -> dict[str, Any]:
    return {
        "name": sweep.name,
        "fingerprint": sweep.fingerprint(),
        "runs": sweep.plan.n_total,
        "chunk_size": sweep.chunk_size,
        "chunks": sweep.n_chunks,
        "parameters": list(sweep.plan.paths),
        "metrics": [m.name for m in sweep.metrics],
    }


def _prepare(sweep: Sweep, out: str | Path) -> Path:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    manifest = _manifest(sweep)
    path = out / "sweep.json"
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not a sweep manifest ({exc})") from None
        if old.get("fingerprint") != manifest["fingerprint"]:
            raise ValueError(
                f"{out} holds results of another sweep ({old.get('name')!r}, fingerprint "
                f"{old.get('fingerprint')}); use a new folder"
            )
    else:
        write_text_atomic(path, json.dumps(manifest, indent=2))
    return out


def _finished(sweep: Sweep, out: Path) -> list[int]:
    """Chunks whose file is complete (the right runs, read back)."""
    import pyarrow.parquet as pq

    done = []
    for k in range(sweep.n_chunks):
        path = _chunk_path(out, k)
        if not path.exists():
            continue
        runs = pq.read_table(path, columns=["run"]).column("run").to_numpy()
        if np.array_equal(runs, np.asarray(sweep.chunk_runs(k))):
            done.append(k)
    return done


def _write_chunk(out: Path, k: int, frame: pd.DataFrame) -> None:
    buffer = io.BytesIO()
    frame.to_parquet(buffer, index=False)
    write_bytes_atomic(_chunk_path(out, k), buffer.getvalue())


def read_results(out: str | Path) -> pd.DataFrame:
    """All chunk files of ``out`` as one DataFrame sorted by ``run``."""
    import pandas as pd

    files = sorted(Path(out).glob("chunk-*.parquet"))
    if not files:
        return pd.DataFrame()
    table = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)
    return table.sort_values("run", ignore_index=True)


def statistics(
    table: pd.DataFrame, columns: Iterable[str], quantiles: Sequence[float] = QUANTILES
) -> pd.DataFrame:
    """Per column: ``count``, ``mean``, ``std`` (ddof 1), ``sem`` = std / sqrt(count), and
    the quantiles (``q05``, ``q50``, ``q95``) over the rows with ``ok``."""
    import pandas as pd

    rows = table[table["ok"]] if "ok" in table and len(table) else table
    out: dict[str, dict[str, float]] = {}
    for c in columns:
        y = np.asarray(rows[c], dtype=float) if len(rows) else np.zeros(0)
        n = y.size
        std = float(np.std(y, ddof=1)) if n > 1 else np.nan
        entry = {"count": n, "mean": float(np.mean(y)) if n else np.nan, "std": std}
        entry["sem"] = std / np.sqrt(n) if n > 1 else np.nan
        for q in quantiles:
            entry[f"q{round(100 * q):02d}"] = float(np.quantile(y, q)) if n else np.nan
        out[c] = entry
    return pd.DataFrame.from_dict(out, orient="index")


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    backend: LocalBackend | DaskBackend | Client | str | None = None,
    *,
    retries: int = 2,
    progress: Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Run ``sweep`` into folder ``out`` (resuming what is there) and summarize it.

    Parameters
    ----------
    sweep : Sweep
    out : str or Path
        Results folder (created); see the module notes for its files.
    backend : None, "local", LocalBackend, DaskBackend, dask Client or "tcp://host:port"
        Where the chunks run; the results are the same on all (``Sweep.run_chunk``).
    retries : int
        Further tries of a failed chunk; chunks failing them all are in ``failed`` (their
        runs are missing from the table; run again to retry them).
    progress : callable, optional
        ``progress(done_runs, total_runs)`` after every chunk written.

    Returns
    -------
    SweepResult
    """
    start = time.perf_counter()
    out = _prepare(sweep, out)
    resumed = _finished(sweep, out)
    todo = [k for k in range(sweep.n_chunks) if k not in set(resumed)]
    done_runs = sum(len(sweep.chunk_runs(k)) for k in resumed)
    if progress is not None:
        progress(done_runs, sweep.plan.n_total)
    runner = as_backend(backend)
    completed, failed, tries, retried = [], {}, dict.fromkeys(todo, 0), 0
    try:
        while todo:
            again = []
            for k, result in runner.map(sweep, todo):
                if isinstance(result, BaseException):
                    tries[k] += 1
                    if tries[k] <= retries:
                        again.append(k)
                        retried += 1
                    else:
                        failed[k] = f"{type(result).__name__}: {result}"
                    continue
                _write_chunk(out, k, result)
                completed.append(k)
                done_runs += len(result)
                if progress is not None:
                    progress(done_runs, sweep.plan.n_total)
            todo = again
    finally:
        if hasattr(runner, "close"):
            runner.close()
    table = read_results(out)
    stats = statistics(table, [m.name for m in sweep.metrics])
    return SweepResult(
        out, table, stats, sorted(completed), resumed, failed, retried, time.perf_counter() - start
    )
