"""Page layout: one tab per view, fields named by the ids the callbacks use.

Number fields are text inputs on purpose: what the user typed reaches the server, which
checks it (``forms``) and shows the message next to the button, instead of a browser
silently dropping a bad number.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from dash import dash_table, dcc, html

from airshipsim.apps.gui.figures import empty_figure

if TYPE_CHECKING:
    from dash.development.base_component import Component

__all__ = [
    "ENV_FIELDS",
    "INITIAL_FIELDS",
    "AUTOPILOT_FIELDS",
    "RGBLIMP_COLUMNS",
    "make_layout",
    "table_style",
]

# id suffix -> (label, default); ids are "env-<key>", "init-<key>", "ap-<key>".
ENV_FIELDS: dict[str, tuple[str, str | bool]] = {
    "wind_n": ("steady wind north [m/s]", "0"),
    "wind_e": ("steady wind east [m/s]", "0"),
    "wind_d": ("steady wind down [m/s]", "0"),
    "gust": ("1-cos gust (MIL-F-8785C)", False),
    "gust_amplitude": ("gust amplitude [m/s]", "2"),
    "gust_length": ("gust build-up length [m]", "20"),
    "gust_direction_n": ("gust direction north", "0"),
    "gust_direction_e": ("gust direction east", "0"),
    "gust_direction_d": ("gust direction down", "-1"),
    "gust_start_n": ("gust front at north [m]", "10"),
    "dryden": ("Dryden turbulence (frozen field)", False),
    "dryden_severity": ("turbulence severity", "moderate"),
    "dryden_seed": ("turbulence seed", "0"),
    "dryden_speed": ("flight speed through the field [m/s]", "5"),
}
INITIAL_FIELDS: dict[str, tuple[str, str | bool]] = {
    "altitude": ("initial altitude [m]", "100"),
    "speed": ("initial speed u [m/s]", "0"),
    "roll_deg": ("roll [deg]", "0"),
    "pitch_deg": ("pitch [deg]", "0"),
    "heading_deg": ("heading [deg]", "0"),
}
_HOLDS = {
    "velocity": ("velocity hold: reference speed [m/s]", "2", "0.5", "0.05", "0"),
    "heading": ("heading hold: reference heading [deg]", "30", "1", "0", "0.5"),
    "altitude": ("altitude hold: reference altitude [m]", "100", "1", "0", "0"),
}
AUTOPILOT_FIELDS: dict[str, tuple[str, str | bool]] = {}
for _hold, (_label, _ref, _kp, _ki, _kd) in _HOLDS.items():
    AUTOPILOT_FIELDS[_hold] = (_label.split(":")[0], False)
    AUTOPILOT_FIELDS[f"{_hold}_reference"] = (_label.split(": ")[1], _ref)
    AUTOPILOT_FIELDS[f"{_hold}_kp"] = ("kp", _kp)
    AUTOPILOT_FIELDS[f"{_hold}_ki"] = ("ki", _ki)
    AUTOPILOT_FIELDS[f"{_hold}_kd"] = ("kd", _kd)
    AUTOPILOT_FIELDS[f"{_hold}_inputs"] = ("driven inputs (name: gain, ...)", "")

# The RGBlimp files (data/reference/rgblimp): channel = column, inputs as input_<name>.
RGBLIMP_COLUMNS = """\
north = p_1
east = p_2
down = p_3
phi = e_1
theta = e_2
psi = e_3
u = vb_1
v = vb_2
w = vb_3
p = wb_1
q = wb_2
r = wb_3
input_thrust_left = Fl_series
input_thrust_right = Fr_series
"""


def _field(prefix: str, key: str, label: str, default: str | bool) -> html.Div:
    ident = f"{prefix}-{key}"
    if isinstance(default, bool):
        box = dcc.Checklist(id=ident, options=[{"label": " " + label, "value": "on"}], value=[])
        return html.Div(box, className="field")
    control: dcc.Dropdown | dcc.Input
    if key == "dryden_severity":
        control = dcc.Dropdown(
            id=ident, options=["light", "moderate", "severe"], value=default, clearable=False
        )
    else:
        control = dcc.Input(id=ident, type="text", value=default, debounce=True)
    return html.Div([html.Label(label, htmlFor=ident), control], className="field")


def _fields(prefix: str, fields: Mapping[str, tuple[str, str | bool]]) -> list[html.Div]:
    return [_field(prefix, k, label, default) for k, (label, default) in fields.items()]


def _message(ident: str) -> html.Div:
    return html.Div(id=ident, className="message", role="status")


def _progress(prefix: str, label: str) -> html.Div:
    return html.Div(
        [
            html.Button(label, id=f"{prefix}-button", className="run"),
            dcc.Store(id=f"{prefix}-request"),
            html.Button("Cancel", id=f"{prefix}-cancel", disabled=True),
            html.Progress(id=f"{prefix}-progress", value="0", max="100"),
            html.Span(id=f"{prefix}-status", className="status"),
        ],
        className="controls",
    )


_CELL_STATES = [
    {"if": {"state": state}, "backgroundColor": "#e8f0fe", "border": "1px solid #1a73e8"}
    for state in ("active", "selected")
]


def table_style(bad_row: int | None = None) -> list[dict[str, Any]]:
    """``style_data_conditional`` of a table: the cell being edited in blue (not Dash's pink,
    which reads as an error), and the row a message names, if any, in red."""
    if bad_row is None:
        return list(_CELL_STATES)
    mark = {"if": {"row_index": bad_row}, "backgroundColor": "#fde2e1", "color": "#a50e0e"}
    return [mark, *_CELL_STATES]


def _table(ident: str, columns: Iterable[str] = (), editable: bool = False, **kw: Any) -> Component:
    return dash_table.DataTable(  # type: ignore[attr-defined]  # untyped dash_table
        id=ident,
        columns=[{"name": c, "id": c} for c in columns],
        data=[],
        editable=editable,
        style_data_conditional=table_style(),
        style_table={"overflowX": "auto"},
        style_cell={"fontFamily": "monospace", "fontSize": 13, "padding": "2px 6px"},
        **kw,
    )


def _tab(label: str, value: str, children: list[Any]) -> dcc.Tab:
    return dcc.Tab(label=label, value=value, children=children)


def vehicle_tab(presets: Sequence[str]) -> dcc.Tab:
    return _tab(
        "Vehicle",
        "vehicle",
        [
            html.Div(
                [
                    html.Label("preset", htmlFor="vehicle-preset"),
                    dcc.Dropdown(
                        id="vehicle-preset", options=presets, value="spheroid", clearable=False
                    ),
                ],
                className="field",
            ),
            dcc.Upload(
                id="vehicle-upload",
                children=html.Div("or drop / choose a vehicle TOML file"),
                className="upload",
                accept=".toml",
            ),
            html.Button("Use preset (discard upload)", id="vehicle-reset"),
            _message("vehicle-message"),
            html.H4("key parameters (edit the value column)"),
            _table("vehicle-params", ("parameter", "value"), editable=True),
            html.H4("the vehicle in 3-D (body axes [m]; drag to turn)"),
            dcc.Graph(id="vehicle-3d", figure=empty_figure("choose a vehicle")),
            dcc.Store(id="vehicle-text"),
        ],
    )


def setup_tab() -> dcc.Tab:
    return _tab(
        "Environment & start",
        "setup",
        [
            html.H4("environment (US 1976 atmosphere, standard gravity)"),
            html.Div(_fields("env", ENV_FIELDS), className="grid"),
            html.H4("initial state"),
            html.Div(_fields("init", INITIAL_FIELDS), className="grid"),
        ],
    )


def inputs_tab() -> dcc.Tab:
    return _tab(
        "Inputs & autopilot",
        "inputs",
        [
            html.H4("open-loop input table (held from each time on; ignored with an autopilot)"),
            _table("input-table", ("time",), editable=True, row_deletable=True),
            html.Button("Add row", id="input-add-row"),
            html.H4("autopilot (PID holds summed on zero trim inputs)"),
            html.Div(_fields("ap", AUTOPILOT_FIELDS), className="grid"),
        ],
    )


def run_tab() -> dcc.Tab:
    return _tab(
        "Run",
        "run",
        [
            html.Div(
                [
                    _field("run", "duration", "duration [s]", "10"),
                    _field("run", "dt", "time step [s]", "0.05"),
                    html.Div(
                        [
                            html.Label("method", htmlFor="run-method"),
                            dcc.Dropdown(
                                id="run-method",
                                options=["rk4", "dopri5", "tsit5"],
                                value="rk4",
                                clearable=False,
                            ),
                        ],
                        className="field",
                    ),
                ],
                className="grid",
            ),
            _progress("run", "Run"),
            _message("run-message"),
            html.Div(id="run-summary", className="summary"),
            dcc.Graph(id="run-histories", figure=empty_figure("press Run")),
            dcc.Graph(id="run-3d", figure=empty_figure()),
            dcc.Graph(id="run-replay", figure=empty_figure()),
        ],
    )


def trim_tab() -> dcc.Tab:
    return _tab(
        "Trim & modes",
        "trim",
        [
            html.Div(
                [
                    html.Div(
                        [
                            html.Label("condition", htmlFor="trim-kind"),
                            dcc.Dropdown(
                                id="trim-kind",
                                options=["level", "climb", "turn", "hover"],
                                value="level",
                                clearable=False,
                            ),
                        ],
                        className="field",
                    ),
                    _field("trim", "airspeed", "airspeed [m/s] (not hover; empty: cruise)", ""),
                    _field("trim", "altitude", "altitude [m]", "100"),
                    _field("trim", "gamma_deg", "flight-path angle [deg] (climb, turn)", "0"),
                    _field("trim", "turn_rate_deg", "turn rate [deg/s] (turn)", "0"),
                ],
                className="grid",
            ),
            _progress("trim", "Trim and find the modes"),
            _message("trim-message"),
            html.Pre(id="trim-summary"),
            html.H4("modes of the linear model (Euler-angle form)"),
            _table(
                "modes-table",
                (
                    "mode",
                    "real [1/s]",
                    "imag [rad/s]",
                    "damping [-]",
                    "omega_n [rad/s]",
                    "period [s]",
                    "time constant [s]",
                    "dominant",
                ),
            ),
        ],
    )


def record_tab() -> dcc.Tab:
    return _tab(
        "Flight record",
        "record",
        [
            dcc.Upload(
                id="record-upload",
                className="upload",
                accept=".csv,.c3d",
                children=html.Div("drop / choose a flight record (CSV or C3D)"),
            ),
            html.Div(id="record-filename"),
            html.Div(
                [
                    html.Div(
                        [
                            html.Label(
                                "CSV column map: channel = column", htmlFor="record-columns"
                            ),
                            dcc.Textarea(id="record-columns", value=RGBLIMP_COLUMNS, rows=14),
                        ],
                        className="field",
                    ),
                    html.Div(
                        [
                            html.Label(
                                "CSV units: channel = unit (default SI)", htmlFor="record-units"
                            ),
                            dcc.Textarea(id="record-units", value="", rows=4),
                            html.Label(
                                "C3D markers: label x y z (body FRD [m])", htmlFor="record-markers"
                            ),
                            dcc.Textarea(id="record-markers", value="", rows=4),
                        ],
                        className="field",
                    ),
                    html.Div(
                        [
                            html.Label("frame of the file", htmlFor="record-frame"),
                            dcc.Dropdown(
                                id="record-frame",
                                options=["ned", "enu", "nwu"],
                                value="ned",
                                clearable=False,
                            ),
                            _field("record", "time", "CSV time column (empty: use the rate)", ""),
                            _field("record", "rate", "sample rate [Hz]", "60"),
                        ],
                        className="field",
                    ),
                ],
                className="grid",
            ),
            _progress("compare", "Compare"),
            _message("compare-message"),
            _table(
                "compare-table",
                ("channel", "rmse", "max error", "threshold", "time to diverge [s]"),
            ),
            dcc.Graph(id="compare-figure", figure=empty_figure("upload a record and press Run")),
        ],
    )


def fleet_tab() -> dcc.Tab:
    return _tab(
        "Fleet",
        "fleet",
        [
            html.P(
                "Seed 000 mission 1: five micro_sphere airships in the 5 m hallway fly to the "
                "waypoint (11, 2.5) m with the PD waypoint law, contacts k = 5.95 N/m, "
                "c = 5.90 N s/m."
            ),
            html.Div([_field("fleet", "duration", "duration [s]", "20")], className="grid"),
            _progress("fleet", "Fly the mission"),
            _message("fleet-message"),
            dcc.Graph(id="fleet-figure", figure=empty_figure("press Fly the mission")),
        ],
    )


def make_layout(presets: Sequence[str]) -> html.Div:
    """The whole page."""
    return html.Div(
        [
            html.H2("airshipsim"),
            dcc.Tabs(
                id="tabs",
                value="vehicle",
                children=[
                    vehicle_tab(presets),
                    setup_tab(),
                    inputs_tab(),
                    run_tab(),
                    trim_tab(),
                    record_tab(),
                    fleet_tab(),
                ],
            ),
        ],
        className="page",
    )
