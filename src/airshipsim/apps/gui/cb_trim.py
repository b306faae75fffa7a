"""Trim & modes view: trim the vehicle, linearize about the trim, tabulate the modes."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from dash import Input, Output

from airshipsim.apps.gui import figures, forms
from airshipsim.apps.gui.jobs import (
    field_states,
    job_options,
    model_and_setup,
    setup_states,
    start_job,
)
from airshipsim.apps.gui.messages import guarded, ok

if TYPE_CHECKING:
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress

__all__ = ["register", "trim_and_modes"]


def trim_and_modes(
    set_progress: SetProgress,
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env: dict[str, Any],
    init: dict[str, Any],
    trim: dict[str, Any],
) -> tuple[str, list[dict], html.Div]:
    """``(summary, modes rows, message)`` of the trim asked for in the ``trim`` form."""
    from airshipsim.analysis import linearize, modes
    from airshipsim.analysis import trim as trim_model
    from airshipsim.analysis.trim import CONDITIONS

    start_job(set_progress, 0, 3)
    kind = trim["kind"]
    airspeed = forms.number(trim["airspeed"], "airspeed [m/s]", low=0.0, high=300.0)
    altitude = forms.number(trim["altitude"], "altitude [m]", low=0.0, high=80_000.0)
    gamma_deg = forms.number(trim["gamma_deg"], "flight-path angle [deg]", low=-90, high=90)
    turn_deg = forms.number(trim["turn_rate_deg"], "turn rate [deg/s]", low=-90, high=90)
    model, environment, _ = model_and_setup(vehicle_text, params, env, init, 1.0)
    set_progress(("1", "3"))
    given = {
        "airspeed": airspeed,
        "gamma": math.radians(gamma_deg),
        "turn_rate": math.radians(turn_deg),
    }
    # the form's fields are labelled with the kinds that use them: pass those only
    conditions: dict[str, Any] = {k: v for k, v in given.items() if k in CONDITIONS[kind]}
    op = trim_model(model, kind, altitude=altitude, env=environment, **conditions)
    set_progress(("2", "3"))
    mode_list = modes(linearize(model, op, env=environment))
    set_progress(("3", "3"))
    message = ok(f"{model.name}: {op.message}; {len(mode_list)} modes")
    return op.summary(), figures.modes_rows(mode_list), message


def register(app: Dash) -> None:
    """Attach the trim callback to ``app``."""

    @app.callback(
        output=[
            Output("trim-summary", "children"),
            Output("modes-table", "data"),
            Output("trim-message", "children"),
        ],
        inputs=dict(clicks=Input("trim-button", "n_clicks")),
        state=dict(
            **setup_states(),
            trim=field_states(
                "trim", ("kind", "airspeed", "altitude", "gamma_deg", "turn_rate_deg")
            ),
        ),
        **job_options("trim"),
    )
    @guarded(3, 2)
    def run_trim(set_progress, clicks, **forms_):
        return trim_and_modes(set_progress, **forms_)
