"""Vehicle view: preset or uploaded TOML, the key-parameter table and its validation."""

from __future__ import annotations

from typing import TYPE_CHECKING

from dash import Input, Output, State, ctx, no_update

from airshipsim.apps.gui import forms
from airshipsim.apps.gui.messages import error, guarded, ok

if TYPE_CHECKING:
    import plotly.graph_objects as go
    from dash import Dash

    from airshipsim.vehicle import VehicleSpec

__all__ = ["register", "describe", "view"]


def describe(spec: VehicleSpec) -> str:
    """One line about a validated vehicle: name, states, mass [kg], volume [m^3], inputs."""
    from airshipsim.build.model import build_model

    model = build_model(spec)
    parts = [f"{spec.name}: valid", f"{model.n_states} states"]
    parts += [f"mass {float(model.mass):.4g} kg", f"volume {float(model.volume):.4g} m^3"]
    parts.append(f"inputs {', '.join(model.input_names) or 'none'}")
    return "; ".join(parts)


def view(spec: VehicleSpec) -> go.Figure:
    """The vehicle in 3-D (``viz.vehicle_view.vehicle_figure``), 520 px high."""
    from airshipsim.viz.vehicle_view import vehicle_figure

    return vehicle_figure(spec).update_layout(height=520)


def register(app: Dash) -> None:
    """Attach the vehicle callbacks to ``app``."""

    @app.callback(
        Output("vehicle-text", "data"),
        Output("vehicle-params", "data"),
        Output("input-table", "columns"),
        Output("input-table", "data"),
        Output("vehicle-upload", "contents"),
        Output("vehicle-message", "children"),
        Output("vehicle-3d", "figure"),
        Input("vehicle-preset", "value"),
        Input("vehicle-upload", "contents"),
        Input("vehicle-reset", "n_clicks"),
        State("vehicle-upload", "filename"),
    )
    @guarded(7, 5)
    def choose_vehicle(preset, upload, _reset, filename):
        if ctx.triggered_id in ("vehicle-reset", "vehicle-preset"):
            upload = None
        text = forms.vehicle_text(preset, upload, filename)
        spec = forms.load_spec(text, source=filename if upload else f"preset {preset}")
        from airshipsim.build.model import build_model

        names = build_model(spec).input_names
        columns = [{"name": c, "id": c} for c in ("time", *names)]
        rows = [{"time": 0.0, **dict.fromkeys(names, 0.0)}] if names else []
        params = forms.key_parameters(spec)
        return text, params, columns, rows, upload, ok(describe(spec)), view(spec)

    @app.callback(
        Output("vehicle-message", "children", allow_duplicate=True),
        Output("vehicle-3d", "figure", allow_duplicate=True),
        Input("vehicle-params", "data_timestamp"),
        State("vehicle-text", "data"),
        State("vehicle-params", "data"),
        prevent_initial_call=True,
    )
    @guarded(2, 0)
    def validate_edit(_stamp, text, rows):
        if not text:
            return [error("vehicle: choose a preset or upload a vehicle file first"), no_update]
        spec = forms.edited_spec(text, rows)
        return [ok(describe(spec)), view(spec)]

    @app.callback(
        Output("input-table", "data", allow_duplicate=True),
        Input("input-add-row", "n_clicks"),
        State("input-table", "data"),
        State("input-table", "columns"),
        prevent_initial_call=True,
    )
    def add_input_row(_n, rows, columns):
        rows = list(rows or [])
        if not columns or len(columns) < 2:
            return no_update
        last = dict(rows[-1]) if rows else {c["id"]: 0.0 for c in columns}
        try:
            last["time"] = float(last.get("time") or 0.0) + 1.0
        except (TypeError, ValueError):
            last["time"] = ""
        return [*rows, last]
