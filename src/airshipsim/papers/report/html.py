"""The report as ONE self-contained HTML file: inline CSS, figures as base64 PNG, no links
that need the network."""

from __future__ import annotations

import base64
import html
import platform
import time
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from airshipsim.papers.report.registry import Row

__all__ = ["render"]

_STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; color: #222; }
h1 { border-bottom: 2px solid #444; } h2 { margin-top: 2em; border-bottom: 1px solid #aaa; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eee; } td.num { font-family: monospace; white-space: nowrap; }
.error { color: #a00; font-weight: bold; } .meta { color: #666; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; } figcaption { font-size: 0.85em; color: #444; }
img { max-width: 100%; }
"""

_HEADER = ("quantity", "paper", "airshipsim", "difference", "what the tests check", "note")


def _table(rows: Iterable[Row]) -> str:
    out = ["<table><tr>" + "".join(f"<th>{h}</th>" for h in _HEADER) + "</tr>"]
    for row in rows:
        cells = row.cells()
        tds = [
            f"<td{' class=num' if 1 <= i <= 3 else ''}>{html.escape(str(c))}</td>"
            for i, c in enumerate(cells)
        ]
        out.append("<tr>" + "".join(tds) + "</tr>")
    return "\n".join(out + ["</table>"])


def _section(done: dict[str, Any]) -> str:
    sec = done["section"]
    parts = [
        f'<h2 id="{sec.key}">Seed {sec.seed}: {html.escape(sec.title)}</h2>',
        f'<p class="meta">section <code>{sec.key}</code>, rerun in {done["seconds"]:.1f} s; '
        f"the same numbers are checked by {html.escape(sec.tests)}</p>",
    ]
    if done["error"]:
        parts.append(f'<p class="error">failed: {html.escape(done["error"])}</p>')
        return "\n".join(parts)
    result = done["result"]
    if result.rows:
        parts.append(_table(result.rows))
    for note in result.notes:
        parts.append(f"<p>{html.escape(note)}</p>")
    for caption, data in result.figures:
        encoded = base64.b64encode(data).decode("ascii")
        parts.append(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{encoded}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    return "\n".join(parts)


def render(done: list[dict[str, Any]], fast: bool, version: str) -> str:
    """HTML text of the report from the list of finished sections (dicts with ``section``,
    ``result``, ``error``, ``seconds``)."""
    total = sum(d["seconds"] for d in done)
    failed = [d["section"].key for d in done if d["error"]]
    index = "".join(
        f'<li><a href="#{d["section"].key}">Seed {d["section"].seed}: '
        f"{html.escape(d['section'].title)}</a>{' (failed)' if d['error'] else ''}</li>"
        for d in done
    )
    status = (
        f'<p class="error">{len(failed)} section(s) failed: {", ".join(failed)}</p>'
        if failed
        else "<p>Every case study ran.</p>"
    )
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>airshipsim: the seed papers reproduced</title><style>{_STYLE}</style></head>
<body>
<h1>airshipsim: the seed papers reproduced</h1>
<p class="meta">airshipsim {version}, Python {platform.python_version()}, built {when}
in {total:.0f} s{" (fast: shorter runs)" if fast else ""}. Paper numbers and their readings:
the project's notes on the seed papers (docs/papers). "difference" is airshipsim minus paper.</p>
{status}
<ul>{index}</ul>
{"".join(_section(d) for d in done)}
</body></html>
"""
