"""Flight-record view: upload a CSV (with a column map) or a C3D file, replay it, compare."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from dash import Input, Output, State

from airshipsim.apps.gui import figures, forms
from airshipsim.apps.gui.jobs import (
    field_states,
    job_options,
    model_and_setup,
    request_callback,
    setup_states,
    start_job,
)
from airshipsim.apps.gui.messages import guarded, ok

if TYPE_CHECKING:
    import plotly.graph_objects as go
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress
    from airshipsim.io.records import FlightRecord

__all__ = ["register", "read_upload", "check_upload", "compare_record"]

_RECORD_STATES = dict(
    contents=State("record-upload", "contents"),
    filename=State("record-upload", "filename"),
    record=field_states("record", ("columns", "units", "frame", "time", "rate", "markers")),
)

_RATES = ("u", "v", "w", "p", "q", "r")


def read_upload(contents: str | None, filename: str | None, record: dict[str, Any]) -> FlightRecord:
    """The uploaded file as a uniformly sampled ``FlightRecord`` with velocities and rates."""
    from airshipsim.io import c3d, records

    check_upload(contents, filename, record)
    suffix = Path(cast(str, filename)).suffix.lower()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / Path(cast(str, filename)).name  # it has a suffix: a name
        path.write_bytes(forms.decode_upload(cast(str, contents), filename))
        if suffix == ".csv":
            cmap = forms.parse_column_map(
                record["columns"],
                record["units"],
                record["frame"],
                record["time"],
                record["rate"],
            )
            rec = records.read_record(path, cmap)
        else:
            rec = c3d.read_c3d(path, forms.parse_markers(record["markers"]), record["frame"])
    steps = np.diff(rec.time)
    if np.ptp(steps) > 1e-6 * np.median(steps):
        rec = records.resample(rec, float(np.median(steps)))
    if not set(_RATES) <= set(rec.data):
        rec = records.derive_rates(rec)
    return rec


def check_upload(contents: str | None, filename: str | None, record: dict[str, Any]) -> None:
    """What ``compare_record`` checks without a model, at the click: the file's presence and
    suffix, and the column map."""
    if not contents:
        raise forms.FormError("flight record: upload a CSV or C3D file first")
    if Path(filename or "").suffix.lower() == ".csv":
        forms.parse_column_map(
            record["columns"], record["units"], record["frame"], record["time"], record["rate"]
        )
    elif Path(filename or "").suffix.lower() != ".c3d":
        raise forms.FormError(f"flight record {filename!r}: the file must end in .csv or .c3d")


def compare_record(
    set_progress: SetProgress,
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env: dict[str, Any],
    init: dict[str, Any],
    contents: str | None,
    filename: str | None,
    record: dict[str, Any],
) -> tuple[list[dict[str, Any]], go.Figure, html.Div]:
    """``(table rows, figure, message)`` of the vehicle replaying the uploaded record."""
    from airshipsim.analysis.compare import compare

    start_job(set_progress, 0, 2)
    rec = read_upload(contents, filename, record)
    duration = float(rec.time[-1] - rec.time[0])
    model, environment, _ = model_and_setup(vehicle_text, params, env, init, duration)
    set_progress(("1", "2"))
    result = compare(model, rec, env=environment)
    set_progress(("2", "2"))

    def shown(x: float) -> float | None:
        return None if not math.isfinite(x) else float(f"{x:.4g}")

    rows = [
        {
            "channel": c,
            "rmse": shown(r.rmse),
            "max error": shown(r.max_error),
            "threshold": shown(r.threshold),
            "time to diverge [s]": shown(r.time_to_diverge),
        }
        for c, r in result.table.iterrows()
    ]
    message = ok(
        f"{rec.name}: {len(rec.time)} samples over {duration:.3f} s replayed with {model.name}"
    )
    return rows, figures.comparison_figure(result), message


def register(app: Dash) -> None:
    """Attach the record callbacks to ``app``."""

    @app.callback(Output("record-filename", "children"), Input("record-upload", "filename"))
    def show_filename(filename):
        return f"record: {filename}" if filename else "no record uploaded"

    @app.callback(
        output=[
            Output("compare-table", "data"),
            Output("compare-figure", "figure"),
            Output("compare-message", "children"),
        ],
        state=dict(**setup_states(), **_RECORD_STATES),
        **job_options("compare"),
    )
    @guarded(3, 2, job=True)
    def run_compare(set_progress, request, **forms_):
        return compare_record(set_progress, **forms_)

    request_callback(app, "compare", check_upload, _RECORD_STATES)
