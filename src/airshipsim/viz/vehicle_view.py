"""3-D views of a vehicle from its file, and flight replays of the vehicle along its path.

No physics here: the parts are those of :func:`airshipsim.viz.vehicle_parts.vehicle_parts`
(body axes about the model's origin), and a replay moves them rigidly to
``p_n + R_nb(q_nb) r_b`` at each sample (``frames.quat_to_dcm``).

Display axes, all in metres with equal scales: a vehicle in its body axes is drawn with
x forward, y starboard and ``-z`` up (the FRD z axis points down); a replay in north, east
and altitude (``-down``). Both put y (starboard, east) on a reversed axis, so that the
picture is not a mirror image: on screen the axes are forward, port and up (north, west
and up), a right-handed set.

Plotly traces carry ``meta = {"part": kind, "name": name, "style": style}`` (``Part``), so
that the drawn geometry can be read back from the figure or the page; the display points
of a part are ``ned_to_display`` of its body points (a replay: of its moved points).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from airshipsim.atomic import write_text_atomic
from airshipsim.viz.animation import (
    animation_controls,
    attitude_dcms,
    frame_samples,
    ned_to_display,
)
from airshipsim.viz.plots import save_figure
from airshipsim.viz.vehicle_parts import Part, vehicle_parts

if TYPE_CHECKING:
    import numpy.typing as npt
    import plotly.graph_objects as go
    from matplotlib.figure import Figure

    from airshipsim.core.model import Model
    from airshipsim.sim.trajectory import Trajectory
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = [
    "BODY_AXIS_TITLES",
    "NED_AXIS_TITLES",
    "vehicle_figure",
    "replay_figure",
    "write_figure_html",
    "plot_vehicle_3d",
    "plot_replay_3d",
]

#: Display axis titles of a vehicle in body axes, and of a replay.
BODY_AXIS_TITLES = ("x forward [m]", "y starboard [m]", "up = -z [m] (z is down)")
NED_AXIS_TITLES = ("north [m]", "east [m]", "altitude = -down [m]")

_LEGEND = {
    "fin": "fin {}",
    "control_surface": "control surface {}",
    "thruster": "thruster {}",
    "rotor": "rotor {}",
    "cg": "CG (centre of gravity)",
    "cb": "CB (centre of buoyancy)",
}
_OPACITY = {"hull": 0.45}
_KIND_LEGEND = {
    "hull": "hull",
    "fin": "fins",
    "control_surface": "control surfaces",
    "gondola": "gondola",
    "thruster": "thrusters",
    "rotor": "rotors",
    "cg": "CG",
    "cb": "CB",
}
_CAMERA = {"x": 1.6, "y": -1.6, "z": 1.0}  # eye: front, starboard, above (y reversed)


def _spec_and_model(vehicle: Any, model: Model | None) -> tuple[VehicleSpec, Model]:
    from airshipsim.build.model import build_model
    from airshipsim.vehicle.io import load_vehicle
    from airshipsim.vehicle.spec import VehicleSpec

    spec = vehicle if isinstance(vehicle, VehicleSpec) else load_vehicle(vehicle)
    return spec, (build_model(spec) if model is None else model)


def _legend_name(part: Part) -> str:
    return _LEGEND.get(part.kind, "{}").format(part.name)


def _trace(part: Part, points: np.ndarray, labels: bool = True) -> go.Mesh3d | go.Scatter3d:
    """The plotly trace of ``part`` drawn at display ``points`` (n, 3) [m]; ``labels``: its
    label as text at its last point, and markers of 6 px (else 3 px, no text)."""
    import plotly.graph_objects as go

    common: dict[str, Any] = dict(
        zip("xyz", points.T, strict=True),
        name=_legend_name(part),
        legendgroup=f"{part.kind}:{part.name}",
        meta={"part": part.kind, "name": part.name, "style": part.style},
    )
    if part.style == "mesh":
        faces = dict(zip("ijk", cast(np.ndarray, part.triangles).T, strict=True))
        arrow_head = part.kind in ("thruster", "rotor", "axis")
        return go.Mesh3d(
            **faces,
            color=part.colour,
            opacity=_OPACITY.get(part.kind, 1.0),
            flatshading=True,
            showlegend=not arrow_head,
            hoverinfo="name",
            **common,
        )
    if labels:
        common.update(text=[""] * (len(points) - 1) + [part.label], textfont={"color": part.colour})
    text = "+text" if labels else ""
    if part.style == "line":
        style: dict[str, Any] = dict(mode="lines" + text, line={"color": part.colour, "width": 6})
    else:
        style = dict(
            mode="markers" + text, marker={"color": part.colour, "size": 6 if labels else 3}
        )
    return go.Scatter3d(**style, **common)


def _moved(part: Part, points: np.ndarray) -> go.Mesh3d | go.Scatter3d:
    """A frame's update of ``part``'s trace: its display ``points`` only (plotly merges a
    frame's data into the trace it updates)."""
    import plotly.graph_objects as go

    kind = go.Mesh3d if part.style == "mesh" else go.Scatter3d
    return kind(dict(zip("xyz", points.T, strict=True)))


def _scene(titles: tuple[str, str, str], points: np.ndarray | None = None) -> dict[str, Any]:
    """Scene with equal scales and y on a reversed axis: ``aspectmode="data"``, or the fixed
    ranges of ``points`` (a replay: the view does not rescale from frame to frame)."""
    axes: list[dict[str, Any]] = [{"title": {"text": text}} for text in titles]
    x, y, z = axes
    eye = {key: (0.8 if points is not None else 1.0) * v for key, v in _CAMERA.items()}
    scene: dict[str, Any] = {"xaxis": x, "yaxis": y, "zaxis": z, "camera": {"eye": eye}}
    if points is None:
        y["autorange"] = "reversed"
        scene["aspectmode"] = "data"
        return scene
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo)) + 1e-9
    lo, hi = lo - pad, hi + pad
    x["range"], y["range"], z["range"] = [lo[0], hi[0]], [hi[1], lo[1]], [lo[2], hi[2]]
    ratio = (hi - lo) / float(np.max(hi - lo))
    scene["aspectmode"] = "manual"
    scene["aspectratio"] = {"x": ratio[0], "y": ratio[1], "z": ratio[2]}
    return scene


def vehicle_figure(
    vehicle: VehicleSpec | str | os.PathLike[str],
    model: Model | None = None,
    title: str | None = None,
) -> go.Figure:
    """The vehicle in 3-D, in body axes about its origin (module note): hull, fins, control
    surfaces, gondola, thrusters and rotors (arrows along their thrust), CG, CB, body axes.

    Parameters
    ----------
    vehicle : a ``VehicleSpec``, or a preset name or TOML path for ``load_vehicle``
    model : ``build_model(spec)``, built here when not given
    title : figure title; default the vehicle's name and body origin

    Returns
    -------
    plotly.graph_objects.Figure
        One trace per drawn part, in ``vehicle_parts`` order, each with its ``meta``.
    """
    import plotly.graph_objects as go

    spec, model = _spec_and_model(vehicle, model)
    parts = vehicle_parts(spec, model)
    fig = go.Figure([_trace(p, ned_to_display(p.points_b)) for p in parts])
    fig.update_layout(
        title=title or f"{spec.name}: body axes about the {spec.body.origin.replace('_', ' ')}",
        scene=_scene(BODY_AXIS_TITLES),
        legend={"itemsizing": "constant"},
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
    )
    return fig


def _poses(
    traj: Trajectory | Mapping[str, npt.ArrayLike],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times [s], NED positions (n, 3) [m] and ``R_nb`` (n, 3, 3) of a ``Trajectory`` or of a
    table of channels (``time``, ``north``, ``east``, ``down``, ``q0`` ... ``q3``)."""
    if not isinstance(traj, Mapping) and hasattr(traj, "states"):
        return traj.time, traj.states[:, 0:3], attitude_dcms(traj.states[:, 3:7])
    table = cast("Mapping[str, npt.ArrayLike]", traj)
    column = lambda names: np.column_stack([np.asarray(table[c], dtype=float) for c in names])
    q = column(("q0", "q1", "q2", "q3"))
    return column(("time",))[:, 0], column(("north", "east", "down")), attitude_dcms(q)


def _replayed(
    vehicle: Any, traj: Trajectory | Mapping[str, npt.ArrayLike], model: Model | None
) -> tuple[VehicleSpec, np.ndarray, np.ndarray, np.ndarray, list[Part]]:
    """Spec, times, positions, attitudes and (coarser) parts of a replay; the model is
    ``traj.model`` unless given."""
    if model is None and not isinstance(traj, Mapping):
        model = getattr(traj, "model", None)
    spec, model = _spec_and_model(vehicle, model)
    time, p_n, R = _poses(traj)
    return spec, time, p_n, R, vehicle_parts(spec, model, n_stations=33, n_azimuth=18)


def replay_figure(
    vehicle: VehicleSpec | str | os.PathLike[str],
    traj: Trajectory | Mapping[str, npt.ArrayLike],
    model: Model | None = None,
    frames: int = 60,
    body_scale: float = 1.0,
) -> go.Figure:
    """A flight replay: the vehicle moved along its path with its attitude, one plotly frame
    per sample shown, a play button and a time slider [s]; the path as a line.

    Parameters
    ----------
    vehicle : the vehicle that flew (``VehicleSpec``, preset name or TOML path)
    traj : a ``Trajectory``, or a table of its channels (a DataFrame read from ``simulate
        --out run.parquet``: ``time``, ``north``, ``east``, ``down``, ``q0`` ... ``q3``)
    model : the model that flew; default ``traj.model``, else ``build_model(vehicle)``
    frames : number of frames (evenly spaced samples); frame names are the sample indices
    body_scale : the body is drawn this many times its size about its origin (1: true size)

    Returns
    -------
    plotly.graph_objects.Figure
        Traces as ``vehicle_figure``'s (coarser hull), then the path; frames move the parts.
    """
    import plotly.graph_objects as go

    spec, time, p_n, R, parts = _replayed(vehicle, traj, model)
    samples = frame_samples(len(time), frames)

    def moved(k: int) -> list[np.ndarray]:
        return [ned_to_display(p_n[k] + body_scale * p.points_b @ R[k].T) for p in parts]

    path = ned_to_display(p_n)
    line = {"color": "black", "width": 3}
    path_trace = go.Scatter3d(
        x=path[:, 0],
        y=path[:, 1],
        z=path[:, 2],
        mode="lines",
        line=line,
        name="path",
        meta={"part": "path", "name": "path", "style": "line"},
    )
    shown = {int(k): moved(int(k)) for k in samples}
    first = int(samples[0])
    fig = go.Figure(
        data=[*(_trace(p, x, False) for p, x in zip(parts, shown[first], strict=True)), path_trace],
        frames=[
            go.Frame(
                data=[_moved(p, x) for p, x in zip(parts, shown[k], strict=True)],
                traces=list(range(len(parts))),
                name=str(k),
            )
            for k in shown
        ],
    )
    scale = "" if body_scale == 1.0 else f", body drawn {body_scale:g} x its size"
    everything = np.vstack([path, *(x for xs in shown.values() for x in xs)])
    fig.update_layout(
        title=f"{spec.name}: replay{scale}",
        scene=_scene(NED_AXIS_TITLES, everything),
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
        **animation_controls(time, samples),
    )
    return fig


def write_figure_html(
    fig: go.Figure,
    path: str | os.PathLike[str],
    include_plotlyjs: bool | str = True,
    auto_play: bool = False,
) -> Path:
    """``fig`` as one HTML page, written atomically. ``include_plotlyjs=True`` embeds
    plotly.js (about 4.8 MB), so the page works offline; ``"cdn"`` links it instead. An
    animation starts at its first frame and plays on its play button (``auto_play=False``)."""
    page = fig.to_html(include_plotlyjs=include_plotlyjs, full_html=True, auto_play=auto_play)
    return write_text_atomic(path, page)


def _draw(ax: Any, parts: list[Part], points: list[np.ndarray], labels: bool = True) -> np.ndarray:
    """Draw the parts at display ``points`` on a matplotlib 3-D axes (with their labels, or
    without); returns all the points."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for part, xyz in zip(parts, points, strict=True):
        if part.style == "mesh":
            faces = xyz[cast(np.ndarray, part.triangles)]
            alpha = _OPACITY.get(part.kind, 0.95)
            ax.add_collection3d(
                Poly3DCollection(faces, facecolor=part.colour, edgecolor="none", alpha=alpha)
            )
        elif part.style == "line":
            ax.plot(*xyz.T, color=part.colour, lw=2)
        else:
            ax.scatter(*xyz.T, color=part.colour, s=25, depthshade=False)
        if labels and part.label:
            ax.text(*xyz[-1], f" {part.label}", color=part.colour, fontsize=7)
    return np.vstack(points)


def _finish(
    ax: Any, everything: np.ndarray, parts: list[Part], titles: tuple[str, str, str]
) -> None:
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(hi[1], lo[1])  # reversed y: not a mirror image (module note)
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.maximum(hi - lo, 1e-9))
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel(titles[0])
    ax.set_ylabel(titles[1])
    ax.set_zlabel(titles[2])
    kinds = {p.kind: p.colour for p in parts if p.kind in _KIND_LEGEND}
    for kind, colour in kinds.items():
        ax.plot([], [], color=colour, lw=6, label=_KIND_LEGEND[kind])
    ax.legend(loc="upper left", fontsize="x-small")


def _axes_3d(file_only: bool) -> tuple[Figure, Any]:
    """A figure with one 3-D axes; on the file-only Agg backend when ``file_only``."""
    import matplotlib

    if file_only:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(7, 5))
    return fig, fig.add_subplot(projection="3d")


def plot_vehicle_3d(
    vehicle: VehicleSpec | str | os.PathLike[str],
    model: Model | None = None,
    path: str | os.PathLike[str] | None = None,
    title: str | None = None,
) -> Figure:
    """``vehicle_figure``'s view as a static matplotlib figure (for PNG files and the report);
    written to ``path`` (suffix gives the format) atomically when given."""
    spec, model = _spec_and_model(vehicle, model)
    parts = vehicle_parts(spec, model)
    fig, ax = _axes_3d(path is not None)
    ax.view_init(elev=20, azim=-50)
    everything = _draw(ax, parts, [ned_to_display(p.points_b) for p in parts])
    _finish(ax, everything, parts, BODY_AXIS_TITLES)
    origin = spec.body.origin.replace("_", " ")
    ax.set_title(title or f"{spec.name}: body axes about the {origin}", fontsize=9)
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_replay_3d(
    vehicle: VehicleSpec | str | os.PathLike[str],
    traj: Trajectory | Mapping[str, npt.ArrayLike],
    *,
    model: Model | None = None,
    bodies: int = 5,
    body_scale: float = 1.0,
    path: str | os.PathLike[str] | None = None,
    title: str | None = None,
) -> Figure:
    """A static replay: the path and the vehicle at ``bodies`` evenly spaced samples with
    their attitude (labelled with their time [s]), drawn ``body_scale`` times its size."""
    spec, time, p_n, R, parts = _replayed(vehicle, traj, model)
    fig, ax = _axes_3d(path is not None)
    track = ned_to_display(p_n)
    ax.plot(*track.T, color="k", lw=1, label="path")
    clouds = [track]
    for k in frame_samples(len(time), bodies):
        moved = [ned_to_display(p_n[k] + body_scale * p.points_b @ R[k].T) for p in parts]
        clouds.append(_draw(ax, parts, moved, labels=False))
        ax.text(*track[k], f"  {time[k]:.0f} s", fontsize=7)
    _finish(ax, np.vstack(clouds), parts, NED_AXIS_TITLES)
    scale = "" if body_scale == 1.0 else f", body drawn {body_scale:g} x its size"
    ax.set_title(title or f"{spec.name}: replay{scale}", fontsize=9)
    if path is not None:
        save_figure(fig, path)
    return fig
