"""Run view: simulate the vehicle with the inputs or the autopilot; time histories and 3-D."""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any

from dash import Output, State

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
from airshipsim.apps.gui.layout import AUTOPILOT_FIELDS
from airshipsim.apps.gui.messages import error, guarded, ok

if TYPE_CHECKING:
    import plotly.graph_objects as go
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress

__all__ = ["register", "run_simulation", "MAX_SAMPLES"]

MAX_SAMPLES = 20_000  # largest number of samples a GUI run may ask for [-]
REPLAY_FRAMES = 40  # frames of the replay of a run [-]
_RUN_STATES = {k: State(f"run-{k}", "value") for k in ("duration", "dt", "method")}


def run_settings(run: dict[str, Any]) -> tuple[float, float]:
    """``(duration, time step)`` [s] of the run form, checked."""
    duration = forms.number(run["duration"], "duration [s]", low=0.0, low_open=True)
    dt = forms.number(run["dt"], "time step [s]", low=0.0, low_open=True, high=duration)
    if duration / dt > MAX_SAMPLES:
        raise forms.FormError(
            f"duration / time step = {duration / dt:.0f} samples; the GUI shows at most "
            f"{MAX_SAMPLES}: use a larger step"
        )
    return duration, dt


def check_run(
    env: dict[str, Any],
    init: dict[str, Any],
    table: list[dict[str, Any]] | None,
    run: dict[str, Any],
) -> None:
    """What ``run_simulation`` checks without a model, at the click: the run, environment
    and start forms and the numbers of the input table."""
    duration, _ = run_settings(run)
    setup_from_forms(env, init, duration)
    forms.parse_schedule(table, sorted({k for row in table or [] for k in row} - {"time"}))


def run_simulation(
    set_progress: SetProgress,
    vehicle_text: str | None,
    params: list[dict[str, Any]] | None,
    env: dict[str, Any],
    init: dict[str, Any],
    autopilot: dict[str, Any],
    table: list[dict[str, Any]] | None,
    run: dict[str, Any],
) -> tuple[go.Figure, go.Figure, html.Div, str, go.Figure]:
    """Build the run from the forms and simulate it, reporting progress (0..100); the
    figures are the time histories, the path in 3-D and the replay of the vehicle."""
    from airshipsim.sim.simulate import SimulationDivergedWarning, simulate
    from airshipsim.viz.vehicle_view import replay_figure

    start_job(set_progress)
    duration, dt = run_settings(run)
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
    spec = forms.edited_spec(vehicle_text or "", params)
    replay = replay_figure(spec, traj, model=model, frames=REPLAY_FRAMES).update_layout(height=560)
    return figures.time_histories(traj), figures.trajectory_3d(traj), message, summary, replay


def register(app: Dash) -> None:
    """Attach the run callback to ``app``."""

    @app.callback(
        output=[
            Output("run-histories", "figure"),
            Output("run-3d", "figure"),
            Output("run-message", "children"),
            Output("run-summary", "children"),
            Output("run-replay", "figure"),
        ],
        state=dict(
            **setup_states(),
            autopilot=field_states("ap", AUTOPILOT_FIELDS),
            table=State("input-table", "data"),
            run=_RUN_STATES,
        ),
        **job_options("run"),
    )
    @guarded(5, 2, job=True)
    def run(set_progress, request, **forms_):
        return run_simulation(set_progress, **forms_)

    setup = setup_states()
    checked = dict(env=setup["env"], init=setup["init"], table=State("input-table", "data"))
    request_callback(app, "run", check_run, dict(**checked, run=_RUN_STATES), "input-table")
