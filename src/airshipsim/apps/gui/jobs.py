"""Long runs as Dash background callbacks: progress bar, cancel button, status line.

A background callback runs in its own process (``DiskcacheManager``); ``Cancel`` kills that
process, which stops a compiled JAX run too. The process starts from a fresh interpreter
(``spawn``, set in ``app.create_app``), so the persistent JAX compilation cache is switched on
in each job (``start_job``) and repeated runs skip compilation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from dash import Input, Output, State

if TYPE_CHECKING:
    from typing import TypeAlias

    from dash import Dash

    from airshipsim.core.model import Model
    from airshipsim.environment import Environment
    from airshipsim.sim.inputs import InitialState

    #: ``set_progress`` of a Dash background callback: ``(done, total)`` as text.
    SetProgress: TypeAlias = Callable[[tuple[str, str]], None]

__all__ = [
    "job_options",
    "start_job",
    "field_states",
    "setup_states",
    "setup_from_forms",
    "model_and_setup",
    "request_callback",
    "POLL_MS",
]

POLL_MS = 400  # [ms] how often the page asks a job for its progress and result


def job_options(prefix: str) -> dict[str, Any]:
    """``app.callback`` keywords of a background job driven by the ``prefix`` controls: it
    starts when ``<prefix>-request`` changes (``request_callback``), not at the click."""
    return dict(
        inputs=dict(request=Input(f"{prefix}-request", "data")),
        background=True,
        running=[
            (Output(f"{prefix}-button", "disabled"), True, False),
            (Output(f"{prefix}-cancel", "disabled"), False, True),
            (Output(f"{prefix}-status", "children"), "running...", ""),
        ],
        cancel=[Input(f"{prefix}-cancel", "n_clicks")],
        progress=[Output(f"{prefix}-progress", "value"), Output(f"{prefix}-progress", "max")],
        interval=POLL_MS,
        prevent_initial_call=True,
    )


def start_job(set_progress: SetProgress, done: int = 0, total: int = 100) -> None:
    """Set the bar and switch on the compilation cache in the job's process."""
    from airshipsim.apps.cli.common import enable_compilation_cache

    set_progress((str(done), str(total)))
    enable_compilation_cache()


def field_states(prefix: str, fields: Iterable[str]) -> dict[str, State]:
    """``{key: State("<prefix>-<key>", "value")}`` of a layout field table."""
    return {k: State(f"{prefix}-{k}", "value") for k in fields}


def setup_states() -> dict[str, Any]:
    """States of the vehicle, environment and start forms (``model_and_setup``'s inputs)."""
    from airshipsim.apps.gui.layout import ENV_FIELDS, INITIAL_FIELDS

    return dict(
        vehicle_text=State("vehicle-text", "data"),
        params=State("vehicle-params", "data"),
        env=field_states("env", ENV_FIELDS),
        init=field_states("init", INITIAL_FIELDS),
    )


def setup_from_forms(
    env_form: dict[str, Any], init_form: dict[str, Any], duration: float
) -> tuple[Environment, InitialState]:
    """``(environment, initial state)`` from the environment and start forms (no model)."""
    from airshipsim.apps.gui import forms

    initial = forms.parse_initial(init_form)
    env = forms.parse_environment(
        env_form,
        altitude=-float(initial.position_n[2]),
        duration=duration,
        heading_deg=math.degrees(initial.euler[2]),
    )
    return env, initial


def model_and_setup(
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env_form: dict[str, Any],
    init_form: dict[str, Any],
    duration: float,
) -> tuple[Model, Environment, InitialState]:
    """``(model, environment, initial state)`` from the vehicle, environment and start forms."""
    from airshipsim.apps.gui import forms
    from airshipsim.build.model import build_model

    if not vehicle_text:
        raise forms.FormError("vehicle: choose a preset or upload a vehicle file first")
    spec = forms.edited_spec(vehicle_text, params)
    env, initial = setup_from_forms(env_form, init_form, duration)
    return build_model(spec), env, initial


def request_callback(
    app: Dash,
    prefix: str,
    check: Callable[..., object],
    state: dict[str, Any],
    table: str | None = None,
) -> None:
    """At a click on ``<prefix>-button``, run ``check(**state values)`` in the page's own
    process (milliseconds, no job): a bad field gives its message at once and the job does not
    start; otherwise ``<prefix>-request`` changes and starts it. With ``table``, the row a
    ``FormError`` names is marked in that table (and the mark cleared on success)."""
    from dash import no_update

    from airshipsim.apps.gui.layout import table_style
    from airshipsim.apps.gui.messages import error

    outputs = [
        Output(f"{prefix}-request", "data"),
        Output(f"{prefix}-message", "children", allow_duplicate=True),
    ]
    if table is not None:
        outputs.append(Output(table, "style_data_conditional"))

    @app.callback(
        output=outputs,
        inputs=dict(clicks=Input(f"{prefix}-button", "n_clicks")),
        state=state,
        prevent_initial_call=True,
    )
    def request(clicks: int, **values: Any) -> list[Any]:
        try:
            check(**values)
        except ValueError as exc:
            answer = [no_update, error(str(exc))]
            row = getattr(exc, "row", None)
        else:
            answer, row = [clicks, ""], None
        return answer + ([table_style(row)] if table is not None else [])
