"""Fleet view: seed 000's mission 1 (five airships, hallway, waypoint), animated top-down."""

from __future__ import annotations

from typing import TYPE_CHECKING

from dash import Output, State

from airshipsim.apps.gui import figures, forms
from airshipsim.apps.gui.jobs import job_options, request_callback, start_job
from airshipsim.apps.gui.messages import guarded, ok

if TYPE_CHECKING:
    import plotly.graph_objects as go
    from dash import Dash, html

    from airshipsim.apps.gui.jobs import SetProgress

__all__ = ["register", "run_mission", "fleet_duration"]

MAX_DURATION = 200.0  # [s] longest mission the GUI runs (the paper's run is 100 s)


def fleet_duration(duration: str | float | None) -> float:
    """The fleet form's duration [s], checked (also at the click, before the job)."""
    return forms.number(duration, "fleet duration [s]", low=0.0, low_open=True, high=MAX_DURATION)


def run_mission(
    set_progress: SetProgress, duration: str | float | None
) -> tuple[go.Figure, html.Div]:
    """``(figure, message)`` of mission 1 flown for ``duration`` [s]."""
    from airshipsim.papers.cases import seed000

    start_job(set_progress, 0, 2)
    duration = fleet_duration(duration)
    fleet, contacts = seed000.mission1(duration=duration)
    set_progress(("1", "2"))
    summary = seed000.mission_summary(fleet, contacts)
    waypoint = seed000.MISSION1_WAYPOINT
    figure = figures.fleet_animation(
        fleet, walls_east=(0.0, -seed000.HALLWAY_WIDTH), waypoint_ne=(waypoint[0], -waypoint[1])
    )
    set_progress(("2", "2"))
    arrived = sum(t is not None for t in summary["arrival_times"])
    first = summary["first_contact_time"]
    contact = "no contact" if first is None else f"first contact at {first:.2f} s"
    message = ok(
        f"mission 1, {fleet.n_vehicles} airships, {duration:g} s: {contact}, "
        f"{summary['contacts']} airship-airship contacts, {arrived} of {fleet.n_vehicles} "
        f"within 1 m of the waypoint, closest to a wall {summary['min_wall_clearance']:.3f} m"
    )
    return figure, message


def register(app: Dash) -> None:
    """Attach the fleet callback to ``app``."""

    @app.callback(
        output=[Output("fleet-figure", "figure"), Output("fleet-message", "children")],
        state=dict(duration=State("fleet-duration", "value")),
        **job_options("fleet"),
    )
    @guarded(2, 1, job=True)
    def run_fleet(set_progress, request, duration):
        return run_mission(set_progress, duration)

    request_callback(app, "fleet", fleet_duration, dict(duration=State("fleet-duration", "value")))
