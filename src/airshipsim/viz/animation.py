"""3-D views of one airship: trajectory with attitude glyphs, GIF and interactive HTML
animations. No physics here: the glyphs are the body axes (or a hull outline) rotated by the
saved attitude ``R_nb(q_nb)`` (``frames.quat_to_dcm``) and drawn at the saved positions.

Display axes: north, east and altitude (up), all in metres, equal scales, so that the
glyphs are not distorted.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.atomic import atomic_path, write_text_atomic
from airshipsim.viz.axes import round_off_floor
from airshipsim.viz.plots import save_figure

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float
    from matplotlib.figure import Figure

    from airshipsim.sim.trajectory import Trajectory

__all__ = [
    "ned_to_display",
    "attitude_dcms",
    "frame_samples",
    "animation_controls",
    "attitude_glyphs",
    "plot_trajectory_3d",
    "animate_gif",
    "animate_html",
]

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # body x, y, z


def ned_to_display(v_n: npt.ArrayLike) -> np.ndarray:
    """NED (or FRD) vectors (..., 3) to display coordinates (north, east, up): ``z`` negated."""
    v = np.asarray(v_n, dtype=float)
    return np.stack([v[..., 0], v[..., 1], -v[..., 2]], axis=-1)


def attitude_dcms(q_nb: npt.ArrayLike) -> Float[np.ndarray, "n 3 3"]:
    """Rotation matrices ``R_nb`` (body to NED, ``frames.quat_to_dcm``) of quaternions (n, 4)."""
    import jax
    import jax.numpy as jnp

    from airshipsim.frames import quat_to_dcm

    return np.asarray(jax.vmap(quat_to_dcm)(jnp.asarray(q_nb, dtype=float)))


def _default_size(traj: Trajectory) -> float:
    p = traj.states[:, 0:3]
    extent = float(np.max(np.ptp(p, axis=0))) if len(p) > 1 else 0.0
    return max(0.08 * extent, 1.0)


def attitude_glyphs(
    traj: Trajectory, every: int, size: float, glyph: str = "axes"
) -> list[tuple[Float[np.ndarray, "k 3"], str]]:
    """Line segments of the glyphs in display coordinates: a list of ``(points (k, 3),
    colour)`` per drawn sample.

    ``glyph="axes"``: the body x (red), y (green) and z (blue) axes, ``size`` [m] long.
    ``glyph="hull"``: two ellipses of length ``size`` and diameter ``size / 3`` in the body
    x-y and x-z planes (a hull outline).
    """
    if glyph not in ("axes", "hull"):
        raise ValueError(f"glyph must be 'axes' or 'hull', got {glyph!r}")
    R = attitude_dcms(traj.states[:, 3:7])
    p = traj.states[:, 0:3]
    out = []
    angle = np.linspace(0.0, 2.0 * np.pi, 37)
    a, b = 0.5 * size, size / 6.0
    outline_xy = np.stack([a * np.cos(angle), b * np.sin(angle), 0 * angle], axis=1)
    outline_xz = np.stack([a * np.cos(angle), 0 * angle, b * np.sin(angle)], axis=1)
    for k in range(0, len(p), max(int(every), 1)):
        if glyph == "axes":
            for axis, colour in enumerate(_AXIS_COLOURS):
                tip = p[k] + size * R[k][:, axis]
                out.append((ned_to_display(np.stack([p[k], tip])), colour))
        else:
            for outline in (outline_xy, outline_xz):
                out.append((ned_to_display(p[k] + outline @ R[k].T), "0.3"))
    return out


def _equal_axes(ax: Any, points: np.ndarray) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    floor = round_off_floor("m", float(np.max(np.abs(points))))
    centre, half = 0.5 * (lo + hi), 0.5 * max(float(np.max(hi - lo)), floor)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def frame_samples(n: int, frames: int) -> np.ndarray:
    """Indices of ``frames`` evenly spaced samples of ``n`` (fewer when ``n < frames``)."""
    return np.unique(np.linspace(0, n - 1, min(frames, n)).astype(int))


def animation_controls(time: npt.ArrayLike, samples: npt.ArrayLike) -> dict[str, list[dict]]:
    """Plotly ``updatemenus`` (a play button) and ``sliders`` (one step per frame, labelled
    with its time [s]) of an animation whose frames are named by their sample index."""
    t = np.asarray(time, dtype=float)
    play = {
        "type": "buttons",
        "buttons": [
            {
                "label": "play",
                "method": "animate",
                "args": [None, {"frame": {"duration": 60, "redraw": True}, "fromcurrent": True}],
            }
        ],
    }
    slider = {
        "steps": [
            {
                "label": f"{t[k]:.1f}",
                "method": "animate",
                "args": [[str(k)], {"mode": "immediate", "frame": {"redraw": True}}],
            }
            for k in np.asarray(samples, dtype=int)
        ],
        "currentvalue": {"prefix": "t [s] = "},
    }
    return {"updatemenus": [play], "sliders": [slider]}


def plot_trajectory_3d(
    traj: Trajectory,
    path: str | os.PathLike[str] | None = None,
    every: int | None = None,
    glyph: str = "axes",
    size: float | None = None,
    title: str | None = None,
) -> Figure:
    """The path in 3-D with attitude glyphs every ``every`` samples (default: 12 glyphs).

    Parameters
    ----------
    traj : Trajectory
    path : where to write the figure (suffix gives the format), atomically; or None to return
        the open figure
    every : samples between glyphs
    glyph : ``"axes"`` (body axes) or ``"hull"`` (hull outline)
    size : glyph length [m]; default 8 % of the largest extent of the path (at least 1 m)
    title : figure title; default the vehicle name. A path that spans less than one glyph
        says so in the title, with its extent [m].

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    size = size or _default_size(traj)
    every = every or max(len(traj.time) // 12, 1)
    points = ned_to_display(traj.states[:, 0:3])
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*points.T, color="k", lw=1.2, label="path")
    segments = attitude_glyphs(traj, every, size, glyph)
    for seg, colour in segments:
        ax.plot(*seg.T, color=colour, lw=1.5)
    if glyph == "axes":
        for name, colour in zip(("body x", "body y", "body z"), _AXIS_COLOURS, strict=True):
            ax.plot([], [], color=colour, label=name)
    _equal_axes(ax, np.concatenate([points] + [s for s, _ in segments]))
    ax.set_xlabel("north [m]")
    ax.set_ylabel("east [m]")
    ax.set_zlabel("altitude [m]")
    ax.legend(loc="upper left", fontsize="small")
    extent = float(np.max(np.ptp(points, axis=0)))
    small = f"\n(the path spans {extent:.3g} m, less than one {size:g} m glyph)"
    ax.set_title(
        (title or f"{traj.model.name}: path and attitude") + (small if extent < size else "")
    )
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def animate_gif(
    traj: Trajectory,
    path: str | os.PathLike[str],
    frames: int = 60,
    fps: float = 15,
    size: float | None = None,
    glyph: str = "axes",
) -> str | os.PathLike[str]:
    """A GIF (matplotlib ``PillowWriter``) of the airship flying its path, written
    atomically; ``frames`` evenly spaced samples."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    size = size or _default_size(traj)
    points = ned_to_display(traj.states[:, 0:3])
    samples = frame_samples(len(traj.time), frames)
    glyphs = attitude_glyphs(traj, 1, size, glyph)
    per_sample = 3 if glyph == "axes" else 2
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    _equal_axes(ax, np.concatenate([points] + [s for s, _ in glyphs]))
    ax.set_xlabel("north [m]")
    ax.set_ylabel("east [m]")
    ax.set_zlabel("altitude [m]")
    (line,) = ax.plot([], [], [], color="k", lw=1.2)
    bodies = [ax.plot([], [], [], color=glyphs[i][1], lw=2.0)[0] for i in range(per_sample)]
    label = ax.set_title("")

    def draw(k):
        line.set_data_3d(*points[: k + 1].T)
        for i, body in enumerate(bodies):
            body.set_data_3d(*glyphs[per_sample * k + i][0].T)
        label.set_text(f"{traj.model.name}, t = {traj.time[k]:.1f} s")
        return [line, *bodies, label]

    anim = FuncAnimation(fig, draw, frames=samples, blit=False)

    def write(p):  # Pillow picks the format from the suffix: save as .gif, then move
        gif = p.with_name(p.name + ".gif")
        try:
            anim.save(gif, writer=PillowWriter(fps=fps), dpi=80)
            os.replace(gif, p)
        finally:
            gif.unlink(missing_ok=True)

    atomic_path(path, write)
    plt.close(fig)
    return path


def animate_html(
    traj: Trajectory,
    path: str | os.PathLike[str],
    frames: int = 60,
    size: float | None = None,
    include_plotlyjs: bool | str = True,
) -> Path:
    """An interactive plotly animation (play button, slider, rotatable 3-D view) as one HTML
    file, written atomically. ``include_plotlyjs=True`` embeds plotly.js (self-contained,
    about 4.5 MB); ``"cdn"`` links it instead."""
    import plotly.graph_objects as go

    size = size or _default_size(traj)
    points = ned_to_display(traj.states[:, 0:3])
    samples = frame_samples(len(traj.time), frames)
    glyphs = attitude_glyphs(traj, 1, size, "axes")
    colours = ("red", "green", "blue")

    def traces(k):
        path_trace = go.Scatter3d(
            x=points[: k + 1, 0],
            y=points[: k + 1, 1],
            z=points[: k + 1, 2],
            mode="lines",
            line={"color": "black", "width": 3},
            name="path",
        )
        axes = [
            go.Scatter3d(
                x=glyphs[3 * k + i][0][:, 0],
                y=glyphs[3 * k + i][0][:, 1],
                z=glyphs[3 * k + i][0][:, 2],
                mode="lines",
                line={"color": colours[i], "width": 6},
                name=f"body {'xyz'[i]}",
            )
            for i in range(3)
        ]
        return [path_trace, *axes]

    lo, hi = points.min(axis=0) - size, points.max(axis=0) + size
    scene = {
        "xaxis": {"title": "north [m]", "range": [lo[0], hi[0]]},
        "yaxis": {"title": "east [m]", "range": [lo[1], hi[1]]},
        "zaxis": {"title": "altitude [m]", "range": [lo[2], hi[2]]},
        "aspectmode": "cube",
    }
    fig = go.Figure(
        data=traces(int(samples[0])),
        frames=[go.Frame(data=traces(int(k)), name=str(k)) for k in samples],
        layout={
            "title": f"{traj.model.name}: path and body axes",
            "scene": scene,
            **animation_controls(traj.time, samples),
        },
    )
    return write_text_atomic(path, fig.to_html(include_plotlyjs=include_plotlyjs, full_html=True))
