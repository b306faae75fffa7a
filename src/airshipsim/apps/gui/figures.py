"""Plotly figures of the GUI: time histories, 3-D path, record comparison, fleet animation.

Each function takes a result of the public API (``Trajectory``, ``Comparison``,
``FleetTrajectory``) and returns a ``plotly.graph_objects.Figure``; no physics here. Angles
are shown in degrees, heights as altitude (``-down``); the fleet's plan view is in the axes
of the CLI's top-down view (x = north to the right, y = -east up, ``fleet.plots``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, cast

import numpy as np
import plotly.graph_objects as go
from plotly.colors import qualitative
from plotly.subplots import make_subplots

from airshipsim.viz.axes import (
    DISPLAY_UNITS,
    axis_span_floor,
    meaningful_channels,
    meaningful_panels,
    zero_note,
)

if TYPE_CHECKING:
    from airshipsim.analysis.compare import Comparison
    from airshipsim.analysis.modes import Mode
    from airshipsim.fleet.trajectory import FleetTrajectory
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.trajectory import Trajectory

__all__ = [
    "PANELS",
    "COLOURS",
    "time_histories",
    "trajectory_3d",
    "comparison_figure",
    "fleet_animation",
    "empty_figure",
    "modes_rows",
]

COLOURS = tuple(qualitative.Plotly)  # one per channel of a panel, per airship of a fleet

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
    """Altitude, body velocities, Euler angles, rates and the inputs against time.

    Each panel has its own legend beside it, its channels in distinct colours. A channel
    that holds only round-off about zero is left out and named in the panel's title, and no
    axis is narrower than its floor (``viz.axes.meaningful_channels``)."""
    inputs = [f"input_{n}" for n in traj.model.input_names if f"input_{n}" in traj.names]
    panels = list(PANELS) + ([("inputs", tuple(inputs), "input units", 1.0)] if inputs else [])
    shown = [{c: traj[c] * scale for c in channels} for _, channels, _, scale in panels]
    checks = [
        meaningful_channels(v, unit) for v, (_, _, unit, _) in zip(shown, panels, strict=True)
    ]
    titles = [
        f"{name}; {check.note()}" if check.zero else name
        for (name, *_), check in zip(panels, checks, strict=True)
    ]
    fig = make_subplots(
        rows=len(panels), cols=1, shared_xaxes=True, vertical_spacing=0.05, subplot_titles=titles
    )
    for row, ((_, channels, unit, _), values, check) in enumerate(
        zip(panels, shown, checks, strict=True), start=1
    ):
        legend = "legend" if row == 1 else f"legend{row}"
        for k, c in enumerate(channels):
            if c in check.kept:
                line = dict(color=COLOURS[k % len(COLOURS)])
                trace = go.Scatter(x=traj.time, y=values[c], name=c, mode="lines", line=line)
                fig.add_trace(trace.update(legend=legend), row=row, col=1)
        fig.update_yaxes(title_text=f"[{unit}]", row=row, col=1)
        if check.limits is not None:
            fig.update_yaxes(range=list(check.limits), row=row, col=1)
        top = fig.layout[f"yaxis{'' if row == 1 else row}"].domain[1]
        fig.update_layout({legend: dict(x=1.02, y=top, yanchor="top", xanchor="left")})
    fig.update_xaxes(title_text="time [s]", row=len(panels), col=1)
    fig.update_layout(height=190 * len(panels) + 80, margin=dict(t=40, l=60, r=20, b=40))
    return fig


def trajectory_3d(traj: Trajectory) -> go.Figure:
    """Path of the body origin in 3-D (north, east, altitude), coloured by time.

    No axis spans less than 10 % of the path's largest extent or the round-off floor
    (``viz.axes.axis_span_floor``), so a straight or level path is not drawn on a 1e-16 m
    axis."""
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
    east, north, up = (np.asarray(traj[c]) for c in ("east", "north", "altitude"))
    extent = max(float(np.ptp(v)) for v in (east, north, up))
    scene: dict = dict(aspectmode="auto")
    for axis, values, title in (("x", east, "east"), ("y", north, "north"), ("z", up, "altitude")):
        span = axis_span_floor(values, "m", min_span=0.1 * extent)
        scene[f"{axis}axis"] = dict(
            title=f"{title} [m]", **({} if span is None else {"range": span})
        )
    fig.update_layout(
        scene=scene,
        height=520,
        showlegend=False,
        margin=dict(t=30, l=0, r=0, b=0),
    )
    return fig


def comparison_figure(
    result: Comparison, channels: Sequence[str] = ("north", "east", "down", "u", "v", "w")
) -> go.Figure:
    """Record against model, one panel per channel present in both, titled with its unit
    (angles and rates in degrees); channels that are zero in both are left out and named
    (``viz.axes.meaningful_panels``)."""
    # Comparison types both as object
    traj = cast("Trajectory", result.trajectory)
    record = cast("FlightRecord", result.record)
    n = len(traj.time)
    units = {c: DISPLAY_UNITS.get(c, ("-", 1.0)) for c in channels}
    series = {
        c: ({"record": f * record[c][:n], "model": f * traj[c]}, unit)
        for c, (unit, f) in units.items()
        if c in record.data and c in traj.names
    }
    limits, zero = meaningful_panels(series)
    titles = [f"{c} [{series[c][1]}]" for c in limits]
    if zero:
        titles[-1] += f"; {zero_note(zero, 'record and model')}"
    fig = make_subplots(rows=max(len(limits), 1), cols=1, shared_xaxes=True, subplot_titles=titles)
    for row, (c, span) in enumerate(limits.items(), start=1):
        values, unit = series[c]
        fig.add_trace(
            go.Scatter(
                x=record.time[:n], y=values["record"], name=f"{c} record", line=dict(color="black")
            ),
            row=row,
            col=1,
        )
        fig.add_trace(
            go.Scatter(
                x=traj.time + record.time[0],
                y=values["model"],
                name=f"{c} model",
                line=dict(color="crimson", dash="dash"),
            ),
            row=row,
            col=1,
        )
        fig.update_yaxes(title_text=f"[{unit}]", row=row, col=1)
        if span is not None:
            fig.update_yaxes(range=list(span), row=row, col=1)
    fig.update_xaxes(title_text="time [s]", row=max(len(limits), 1), col=1)
    fig.update_layout(height=150 * len(limits) + 80, margin=dict(t=40, l=60, r=20, b=40))
    return fig


def fleet_animation(
    fleet: FleetTrajectory,
    walls_east: Iterable[float] = (),
    waypoint_ne: tuple[float, float] | None = None,
    frames: int = 60,
) -> go.Figure:
    """Top-down animation of a fleet, with a play button, in the axes of the CLI's top-down
    view (``fleet.plots``: x = north to the right, y = -east up, seed 000's figures).

    Each airship's trail and marker have the same colour.

    Parameters
    ----------
    fleet : FleetTrajectory
    walls_east : east coordinates of walls parallel to north [m]
    waypoint_ne : (north, east) of a common waypoint [m], optional
    frames : number of animation frames (evenly spaced samples)
    """
    x, y, t = fleet["north"], -fleet["east"], fleet.time
    k = np.unique(np.linspace(0, len(t) - 1, frames).round().astype(int))
    n = x.shape[1]
    names = [f"airship {i + 1}" for i in range(n)]
    colours = [COLOURS[i % len(COLOURS)] for i in range(n)]

    def markers(j: int) -> go.Scatter:
        return go.Scatter(
            x=x[j],
            y=y[j],
            mode="markers+text",
            text=[str(i + 1) for i in range(n)],
            marker=dict(size=14, color=colours),
            name="fleet",
        )

    paths = [
        go.Scatter(
            x=x[:, i], y=y[:, i], mode="lines", name=names[i], opacity=0.35, line=dict(color=c)
        )
        for i, c in enumerate(colours)
    ]
    fig = go.Figure(data=[*paths, markers(k[0])])
    fig.frames = [go.Frame(data=[markers(j)], traces=[n], name=f"{t[j]:.2f}") for j in k]
    for w in walls_east:
        fig.add_hline(y=-w, line=dict(color="grey", width=3))
    if waypoint_ne is not None:
        fig.add_trace(
            go.Scatter(
                x=[waypoint_ne[0]],
                y=[-waypoint_ne[1]],
                mode="markers",
                marker=dict(symbol="x", size=14, color="black"),
                name="waypoint",
            )
        )
    step = dict(frame=dict(duration=80, redraw=False), transition=dict(duration=0))
    fig.update_layout(
        xaxis=dict(title="x = north [m]", scaleanchor="y"),
        yaxis=dict(title="y = -east [m]"),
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
            "imag [rad/s]": shown(m.eigenvalue.imag),
            "damping [-]": shown(m.damping_ratio),
            "omega_n [rad/s]": shown(m.natural_frequency),
            "period [s]": shown(m.period),
            "time constant [s]": None if m.zero else shown(m.time_constant),
            "dominant": m.dominant,
        }
        for m in mode_list
    ]
