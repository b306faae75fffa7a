"""Run view: simulate the vehicle with the inputs or the autopilot; time histories and 3-D."""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any

from dash import Input, Output, State

from airshipsim.apps.gui import figures, forms
from airshipsim.apps.gui.jobs import (
    field_states,
    job_options,
    model_and_setup,
    setup_states,
    start_job,
)
from airshipsim.apps.gui.layout import AUTOPILOT_FIELDS
from airshipsim.apps.gui.messages import error, guarded, ok

if TYPE_CHECKING:
    import plotly.graph_objects as go
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress

__all__ = ["register", "run_simulation", "MAX_SAMPLES"]

MAX_SAMPLES = 20_000  # largest number of samples a GUI run may ask for [-]


def run_simulation(
    set_progress: SetProgress,
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env: dict[str, Any],
    init: dict[str, Any],
    autopilot: dict[str, Any],
    table: list[dict[str, Any]] | None,
    run: dict[str, Any],
) -> tuple[go.Figure, go.Figure, html.Div, str]:
    """Build the run from the forms and simulate it, reporting progress (0..100)."""
    from airshipsim.sim.simulate import SimulationDivergedWarning, simulate

    start_job(set_progress)
    duration = forms.number(run["duration"], "duration [s]", low=0.0, low_open=True)
    dt = forms.number(run["dt"], "time step [s]", low=0.0, low_open=True, high=duration)
    if duration / dt > MAX_SAMPLES:
        raise forms.FormError(
            f"duration / time step = {duration / dt:.0f} samples; the GUI shows at most "
            f"{MAX_SAMPLES}: use a larger step"
        )
    model, environment, initial = model_and_setup(vehicle_text, params, env, init, duration)
    controller = forms.parse_autopilot(autopilot, model, environment, dt)
    inputs = None if controller else forms.parse_schedule(table, model.input_names)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SimulationDivergedWarning)
        traj = simulate(
            model,
            duration,
            dt,
            initial=initial,
            inputs=inputs,
            controller=controller,
            env=environment,
            method=run["method"],
            progress=lambda f: set_progress((str(round(100 * f)), "100")),
        )
    mode = "autopilot" if controller else ("input table" if inputs else "no inputs")
    summary = f"{len(traj)} samples, final time {traj.time[-1]:.3f} s"
    status = ok if traj.status.ok else error
    message = status(f"{model.name} ({mode}): {traj.status.message}")
    return figures.time_histories(traj), figures.trajectory_3d(traj), message, summary


def register(app: Dash) -> None:
    """Attach the run callback to ``app``."""

    @app.callback(
        output=[
            Output("run-histories", "figure"),
            Output("run-3d", "figure"),
            Output("run-message", "children"),
            Output("run-summary", "children"),
        ],
        inputs=dict(clicks=Input("run-button", "n_clicks")),
        state=dict(
            **setup_states(),
            autopilot=field_states("ap", AUTOPILOT_FIELDS),
            table=State("input-table", "data"),
            run={k: State(f"run-{k}", "value") for k in ("duration", "dt", "method")},
        ),
        **job_options("run"),
    )
    @guarded(4, 2)
    def run(set_progress, clicks, **forms_):
        return run_simulation(set_progress, **forms_)
