"""``airshipsim report``: rerun the seed papers' case studies into one HTML file."""

from __future__ import annotations

from pathlib import Path

import typer

from airshipsim.apps.cli.common import app, enable_compilation_cache, fail, progress_reporter


@app.command()
def report(
    out: Path = typer.Option(Path("out/report.html"), help="HTML file (its folder is created)."),
    fast: bool = typer.Option(False, help="Shorter simulations; every section still runs."),
    only: list[str] = typer.Option(None, help="Run only this section (repeatable)."),
    list_sections: bool = typer.Option(False, "--list", help="List the sections and exit."),
) -> None:
    """Rerun every case study of the seed papers and write ONE self-contained HTML report
    (figures embedded) with the paper's numbers beside ours.

    Examples:

      airshipsim report --out out/report.html

      airshipsim report --fast --only seed002-modes --only seed001-linear --out quick.html
    """
    from airshipsim.papers.report import SECTIONS, build_report

    if list_sections:
        for key, sec in SECTIONS.items():
            typer.echo(f"{key}: seed {sec.seed}, {sec.title}")
        return
    unknown = [k for k in only or [] if k not in SECTIONS]
    if unknown:
        fail(f"--only {', '.join(unknown)}: no such section; the sections are {list(SECTIONS)}")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        fail(f"--out {out}: cannot create {out.parent}: {exc.strerror}")
    enable_compilation_cache()
    keys = list(only) if only else list(SECTIONS)
    with progress_reporter("report", len(keys)) as update:

        def step(key: str, index: int, total: int) -> None:
            update(index, f"report: {key} ({index + 1} of {total} sections)")

        done = build_report(out, fast=fast, only=keys, progress=step)
    failed = [d["section"].key for d in done if d["error"]]
    total = sum(d["seconds"] for d in done)
    typer.echo(f"wrote {out}: {len(done)} sections in {total:.0f} s")
    if failed:
        fail(f"{len(failed)} section(s) failed: {', '.join(failed)} (see {out})", code=1)
