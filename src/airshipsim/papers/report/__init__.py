"""``airshipsim report``: rerun every registered case study of the seed papers and write one
self-contained HTML file with the paper's numbers beside ours (docs/report.md).

Sections live in ``seed000`` ... ``seed003`` and ``vehicles`` and register themselves in
``SECTIONS`` (``registry.section``); ``build_report`` runs them in order and renders
``html.render``.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from airshipsim.papers.report import (  # noqa: F401  (register the sections)
    seed000,
    seed000_more,
    seed001,
    seed002,
    seed003,
    vehicles,
)
from airshipsim.papers.report.registry import SECTIONS, Row, Section, SectionResult, section

__all__ = ["SECTIONS", "Row", "Section", "SectionResult", "section", "build_report"]


def build_report(
    path: Path | str,
    fast: bool = False,
    only: Iterable[str] | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run the case studies and write the HTML report to ``path`` atomically.

    Parameters
    ----------
    path : output file (its folder must exist)
    fast : shorter simulations where a section allows (every section still runs)
    only : keys of the sections to run (default all, in registration order)
    progress : ``progress(key, index, total)`` called before each section

    Returns
    -------
    list of dict
        Per section: ``section``, ``result`` (``SectionResult`` or None), ``error`` (the
        exception text or None), ``seconds``. A failing section is reported in the file,
        not raised.
    """
    import warnings

    from airshipsim.atomic import write_text_atomic
    from airshipsim.papers.report.html import render
    from airshipsim.sim.simulate import SimulationDivergedWarning

    keys = list(SECTIONS) if only is None else list(only)
    unknown = [k for k in keys if k not in SECTIONS]
    if unknown:
        raise KeyError(f"no report section {unknown}; the sections are {list(SECTIONS)}")
    done: list[dict[str, Any]]
    shared: dict[str, Any]
    done, shared = [], {}
    for i, key in enumerate(keys):
        if progress is not None:
            progress(key, i, len(keys))
        start = time.perf_counter()
        result: SectionResult | None
        error: str | None
        result, error = None, None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SimulationDivergedWarning)
                result = SECTIONS[key].run(fast=fast, shared=shared)
        except Exception as exc:  # a failing case study is shown in the report
            error = f"{type(exc).__name__}: {exc}"
            traceback.print_exc()
        done.append(
            {
                "section": SECTIONS[key],
                "result": result,
                "error": error,
                "seconds": time.perf_counter() - start,
            }
        )
    from importlib.metadata import PackageNotFoundError, version

    try:
        ver = version("airshipsim")
    except PackageNotFoundError:
        ver = "(not installed)"
    write_text_atomic(path, render(done, fast, ver))
    return done
