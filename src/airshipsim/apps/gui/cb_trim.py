"""Trim & modes view: trim the vehicle, linearize about the trim, tabulate the modes."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from dash import Output

from airshipsim.apps.gui import figures, forms
from airshipsim.apps.gui.jobs import (
    field_states,
    job_options,
    model_and_setup,
    request_callback,
    setup_from_forms,
    setup_states,
    start_job,
)
from airshipsim.apps.gui.messages import guarded, ok

if TYPE_CHECKING:
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress

__all__ = ["register", "trim_and_modes", "trim_settings", "check_trim"]

_TRIM_STATES = field_states("trim", ("kind", "airspeed", "altitude", "gamma_deg", "turn_rate_deg"))


def trim_and_modes(
    set_progress: SetProgress,
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env: dict[str, Any],
    init: dict[str, Any],
    trim: dict[str, Any],
) -> tuple[str, list[dict], html.Div]:
    """``(summary, modes rows, message)`` of the trim asked for in the ``trim`` form."""
    from airshipsim.analysis import cruise_airspeed, linearize, modes
    from airshipsim.analysis import trim as trim_model
    from airshipsim.analysis.trim import CONDITIONS

    start_job(set_progress, 0, 3)
    kind, altitude, conditions = trim_settings(trim)
    model, environment, _ = model_and_setup(vehicle_text, params, env, init, 1.0)
    set_progress(("1", "3"))
    cruise = ""
    if "airspeed" in CONDITIONS[kind] and conditions["airspeed"] is None:
        conditions["airspeed"] = cruise_airspeed(model, environment, altitude)
        cruise = f" at the cruise airspeed {conditions['airspeed']:g} m/s"
    op = trim_model(model, kind, altitude=altitude, env=environment, **conditions)
    set_progress(("2", "3"))
    mode_list = modes(linearize(model, op, env=environment))
    set_progress(("3", "3"))
    message = ok(f"{model.name}: {op.message}{cruise}; {len(mode_list)} modes")
    return op.summary(), figures.modes_rows(mode_list), message


def trim_settings(trim: dict[str, Any]) -> tuple[str, float, dict[str, Any]]:
    """``(kind, altitude [m], conditions)`` of the trim form, checked: the conditions the
    kind uses (the fields are labelled with their kinds), in SI units; an empty airspeed is
    None (the vehicle's cruise airspeed)."""
    from airshipsim.analysis.trim import CONDITIONS

    kind = trim["kind"]
    airspeed = forms.number(
        trim["airspeed"], "airspeed [m/s]", low=0.0, low_open=True, high=300.0, allow_none=True
    )
    altitude = forms.number(trim["altitude"], "altitude [m]", low=0.0, high=80_000.0)
    gamma_deg = forms.number(trim["gamma_deg"], "flight-path angle [deg]", low=-90, high=90)
    turn_deg = forms.number(trim["turn_rate_deg"], "turn rate [deg/s]", low=-90, high=90)
    given = {
        "airspeed": airspeed,
        "gamma": math.radians(gamma_deg),
        "turn_rate": math.radians(turn_deg),
    }
    return kind, altitude, {k: v for k, v in given.items() if k in CONDITIONS[kind]}


def check_trim(env: dict[str, Any], init: dict[str, Any], trim: dict[str, Any]) -> None:
    """What ``trim_and_modes`` checks without a model, at the click."""
    trim_settings(trim)
    setup_from_forms(env, init, 1.0)


def register(app: Dash) -> None:
    """Attach the trim callback to ``app``."""

    @app.callback(
        output=[
            Output("trim-summary", "children"),
            Output("modes-table", "data"),
            Output("trim-message", "children"),
        ],
        state=dict(**setup_states(), trim=_TRIM_STATES),
        **job_options("trim"),
    )
    @guarded(3, 2, job=True)
    def run_trim(set_progress, request, **forms_):
        return trim_and_modes(set_progress, **forms_)

    setup = setup_states()
    request_callback(app, "trim", check_trim, dict(env=setup["env"], init=setup["init"],
                                                    trim=_TRIM_STATES))  # fmt: skip
