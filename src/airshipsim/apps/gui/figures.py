"""Plotly figures of the GUI: time histories, 3-D path, record comparison, fleet animation.

Each function takes a result of the public API (``Trajectory``, ``Comparison``,
``FleetTrajectory``) and returns a ``plotly.graph_objects.Figure``; no physics here. Angles
are shown in degrees, heights as altitude (``-down``), plan views with north up and east
to the right (NED seen from above).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, cast

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

if TYPE_CHECKING:
    from airshipsim.analysis.compare import Comparison
    from airshipsim.analysis.modes import Mode
    from airshipsim.fleet.trajectory import FleetTrajectory
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.trajectory import Trajectory

__all__ = [
    "PANELS",
    "time_histories",
    "trajectory_3d",
    "comparison_figure",
    "fleet_animation",
    "empty_figure",
    "modes_rows",
]

# (panel title, channels, unit, to display unit)
PANELS = (
    ("altitude", ("altitude",), "m", 1.0),
    ("body velocity", ("u", "v", "w"), "m/s", 1.0),
    ("attitude", ("phi", "theta", "psi"), "deg", 180.0 / np.pi),
    ("body rates", ("p", "q", "r"), "deg/s", 180.0 / np.pi),
)


def empty_figure(text: str = "") -> go.Figure:
    """A blank figure with a centred note (before the first run)."""
    fig = go.Figure()
    fig.add_annotation(text=text, showarrow=False, x=0.5, y=0.5, xref="paper", yref="paper")
    fig.update_layout(xaxis_visible=False, yaxis_visible=False, height=300)
    return fig


def time_histories(traj: Trajectory) -> go.Figure:
    """Altitude, body velocities, Euler angles, rates and the inputs against time."""
    inputs = [f"input_{n}" for n in traj.model.input_names if f"input_{n}" in traj.names]
    panels = list(PANELS) + ([("inputs", tuple(inputs), "input units", 1.0)] if inputs else [])
    fig = make_subplots(
        rows=len(panels),
        cols=1,
        shared_xaxes=True,
        vertical_spacing=0.03,
        subplot_titles=[p[0] for p in panels],
    )
    for row, (_, channels, unit, scale) in enumerate(panels, start=1):
        for c in channels:
            fig.add_trace(
                go.Scatter(x=traj.time, y=traj[c] * scale, name=c, mode="lines"), row=row, col=1
            )
        fig.update_yaxes(title_text=unit, row=row, col=1)
    fig.update_xaxes(title_text="time [s]", row=len(panels), col=1)
    fig.update_layout(height=170 * len(panels) + 80, margin=dict(t=40, l=60, r=20, b=40))
    return fig


def trajectory_3d(traj: Trajectory) -> go.Figure:
    """Path of the body origin in 3-D (north, east, altitude), coloured by time."""
    fig = go.Figure(
        go.Scatter3d(
            x=traj["east"],
            y=traj["north"],
            z=traj["altitude"],
            mode="lines",
            line=dict(color=traj.time, colorscale="Viridis", width=5, colorbar=dict(title="t [s]")),
            name="path",
        )
    )
    fig.add_trace(
        go.Scatter3d(
            x=traj["east"][[0, -1]],
            y=traj["north"][[0, -1]],
            z=traj["altitude"][[0, -1]],
            mode="markers+text",
            text=["start", "end"],
            marker=dict(size=4),
            name="start/end",
        )
    )
    fig.update_layout(
        scene=dict(
            xaxis_title="east [m]",
            yaxis_title="north [m]",
            zaxis_title="altitude [m]",
            aspectmode="auto",
        ),
        height=520,
        showlegend=False,
        margin=dict(t=30, l=0, r=0, b=0),
    )
    return fig


def comparison_figure(
    result: Comparison, channels: Sequence[str] = ("north", "east", "down", "u", "v", "w")
) -> go.Figure:
    """Record against model, one panel per channel present in both."""
    # Comparison types both as object
    traj = cast("Trajectory", result.trajectory)
    record = cast("FlightRecord", result.record)
    shown = [c for c in channels if c in record.data and c in traj.names]
    fig = make_subplots(rows=len(shown), cols=1, shared_xaxes=True, subplot_titles=shown)
    n = len(traj.time)
    for row, c in enumerate(shown, start=1):
        fig.add_trace(
            go.Scatter(
                x=record.time[:n], y=record[c][:n], name=f"{c} record", line=dict(color="black")
            ),
            row=row,
            col=1,
        )
        fig.add_trace(
            go.Scatter(
                x=traj.time + record.time[0],
                y=traj[c],
                name=f"{c} model",
                line=dict(color="crimson", dash="dash"),
            ),
            row=row,
            col=1,
        )
    fig.update_xaxes(title_text="time [s]", row=len(shown), col=1)
    fig.update_layout(height=150 * len(shown) + 80, margin=dict(t=40, l=60, r=20, b=40))
    return fig


def fleet_animation(
    fleet: FleetTrajectory,
    walls_east: Iterable[float] = (),
    waypoint_ne: tuple[float, float] | None = None,
    frames: int = 60,
) -> go.Figure:
    """Top-down animation of a fleet (east right, north up), with a play button.

    Parameters
    ----------
    fleet : FleetTrajectory
    walls_east : east coordinates of walls parallel to north [m]
    waypoint_ne : (north, east) of a common waypoint [m], optional
    frames : number of animation frames (evenly spaced samples)
    """
    north, east, t = fleet["north"], fleet["east"], fleet.time
    k = np.unique(np.linspace(0, len(t) - 1, frames).round().astype(int))
    n = north.shape[1]
    names = [f"airship {i + 1}" for i in range(n)]

    def markers(j: int) -> go.Scatter:
        return go.Scatter(
            x=east[j],
            y=north[j],
            mode="markers+text",
            text=[str(i + 1) for i in range(n)],
            marker=dict(size=14, color=list(range(n)), colorscale="Turbo"),
            name="fleet",
        )

    paths = [
        go.Scatter(x=east[:, i], y=north[:, i], mode="lines", name=names[i], opacity=0.35)
        for i in range(n)
    ]
    fig = go.Figure(data=[*paths, markers(k[0])])
    fig.frames = [go.Frame(data=[markers(j)], traces=[n], name=f"{t[j]:.2f}") for j in k]
    for w in walls_east:
        fig.add_vline(x=w, line=dict(color="grey", width=3))
    if waypoint_ne is not None:
        fig.add_trace(
            go.Scatter(
                x=[waypoint_ne[1]],
                y=[waypoint_ne[0]],
                mode="markers",
                marker=dict(symbol="x", size=14, color="black"),
                name="waypoint",
            )
        )
    step = dict(frame=dict(duration=80, redraw=False), transition=dict(duration=0))
    fig.update_layout(
        xaxis=dict(title="east [m]", scaleanchor="y"),
        yaxis=dict(title="north [m]"),
        height=600,
        margin=dict(t=40, l=60, r=20, b=40),
        updatemenus=[
            dict(
                type="buttons",
                x=0.0,
                y=1.08,
                direction="left",
                buttons=[
                    dict(label="play", method="animate", args=[None, dict(step, fromcurrent=True)]),
                    dict(
                        label="pause",
                        method="animate",
                        args=[[None], dict(mode="immediate", frame=dict(duration=0))],
                    ),
                ],
            )
        ],
        sliders=[
            dict(
                currentvalue=dict(prefix="t = ", suffix=" s"),
                steps=[
                    dict(
                        label=f.name,
                        method="animate",
                        args=[[f.name], dict(step, mode="immediate")],
                    )
                    for f in fig.frames
                ],
            )
        ],
    )
    return fig


def modes_rows(mode_list: Iterable[Mode]) -> list[dict]:
    """Rows of the modes table: name, eigenvalue, damping, frequency, period, time constant."""

    def shown(x: float) -> float | None:
        return None if not np.isfinite(x) else float(f"{x:.4g}")

    return [
        {
            "mode": m.name,
            "real [1/s]": shown(m.eigenvalue.real),
            "imag [1/s]": shown(m.eigenvalue.imag),
            "damping [-]": shown(m.damping_ratio),
            "omega_n [rad/s]": shown(m.natural_frequency),
            "period [s]": shown(m.period),
            "time constant [s]": None if m.zero else shown(m.time_constant),
            "dominant": m.dominant,
        }
        for m in mode_list
    ]
