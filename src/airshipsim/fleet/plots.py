"""Plots of fleet runs: the top-down view, speeds against time, and an animation (GIF).

Seed 000's figures 11-12 in the paper's axes: ``x = north`` to the right and ``y = -east`` up
(the paper is z-up with y to the left of x; a rotation of the map, not a mirror). No physics
here: only saved states, the walls and the contacts found by ``fleet_summary`` are drawn.

- ``plot_fleet_top_down(run, walls, waypoints, contacts, path)``: trajectories, walls,
  waypoints (crosses), airship-airship contact onsets (dots, midway between the pair) and each
  airship's first wall contact (squares);
- ``plot_fleet_speeds(run, path)``: total velocity ``|v| = sqrt(u^2 + v^2 + w^2)`` [m/s] per
  airship against time;
- ``animate_fleet(run, walls, path)``: the airships as circles of their collision radius
  (GIF through matplotlib's ``PillowWriter``);
- ``write_fleet_plots(run, contacts, waypoints, folder)``: all three, as the CLI's ``--plots``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.atomic import write_bytes_atomic
from airshipsim.viz.plots import save_figure

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt
    from matplotlib.figure import Figure

    from airshipsim.fleet.contacts import FleetContacts
    from airshipsim.fleet.trajectory import FleetTrajectory
    from airshipsim.forces.contact_geometry import Walls

__all__ = ["animate_fleet", "plot_fleet_speeds", "plot_fleet_top_down", "write_fleet_plots"]


def _plt(path):
    import matplotlib

    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _xy(run):
    """Paper axes of every airship: ``x = north``, ``y = -east`` [m], each (T, N)."""
    return run["north"], -run["east"]


def _draw_walls(ax, walls, span):
    """Walls in the paper axes; ``span`` = (x0, x1, y0, y1) of the drawing [m]."""
    from matplotlib.patches import Rectangle

    if walls is None:
        return
    x0, x1, y0, y1 = span
    style = {"color": "0.2", "lw": 2.0}
    for point, normal in zip(np.asarray(walls.plane_points), np.asarray(walls.plane_normals),
                             strict=True):  # fmt: skip
        if abs(normal[2]) > 0.99:  # floor or ceiling: not seen from above
            continue
        # the line {p : (p - point) . normal = 0} in (north, east), drawn as (x, y = -east)
        t = np.array([-normal[1], normal[0]])
        ends = point[:2] + np.outer([-1e3, 1e3], t)
        ax.plot(ends[:, 0], -ends[:, 1], **style)
    for a, b in zip(np.asarray(walls.seg_a), np.asarray(walls.seg_b), strict=True):
        ax.plot([a[0], b[0]], [-a[1], -b[1]], **style)
    for lo, hi in zip(np.asarray(walls.box_lo), np.asarray(walls.box_hi), strict=True):
        ax.add_patch(Rectangle((lo[0], -hi[1]), hi[0] - lo[0], hi[1] - lo[1], color="0.6"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def _span(x, y, waypoints, margin=1.0):
    goals = np.concatenate([np.asarray(w) for w in waypoints]) if waypoints else np.zeros((0, 2))
    xs = np.concatenate([x.ravel(), goals[:, 0]])
    ys = np.concatenate([y.ravel(), -goals[:, 1]])
    return xs.min() - margin, xs.max() + margin, ys.min() - margin, ys.max() + margin


def plot_fleet_top_down(
    run: FleetTrajectory,
    walls: Walls | None,
    waypoints: Sequence[npt.ArrayLike] | None,
    contacts: FleetContacts | None = None,
    path: str | Path | None = None,
    title: str | None = None,
) -> Figure:
    """Top-down view of a fleet run (module docstring); returns the figure.

    Parameters
    ----------
    run : FleetTrajectory
    walls : Walls or None
    waypoints : per airship a (K, 2) array of (north, east) [m], or None
    contacts : FleetContacts (its shapes find the contacts), or None for no contact marks
    path : where to write the figure (atomic, format from the suffix); None returns it open
    """
    from airshipsim.fleet.summary import contact_events, wall_depths

    plt = _plt(path)
    x, y = _xy(run)
    n = run.n_vehicles
    fig, ax = plt.subplots(figsize=(10, 4.5 if n <= 10 else 8))
    colours = plt.cm.tab10(np.arange(n) % 10)
    for i in range(n):
        label = f"B{i + 1}" if n <= 10 else None
        ax.plot(x[:, i], y[:, i], color=colours[i], lw=1.0 if n <= 10 else 0.3, label=label)
    if waypoints is not None:
        for i, w in enumerate(waypoints):
            w = np.asarray(w)
            ax.plot(w[:, 0], -w[:, 1], "x", color=colours[i], ms=8 if n <= 10 else 2)
    if contacts is not None:
        events = contact_events(run, contacts.shapes)
        marks = [
            (0.5 * (x[k, a] + x[k, b]), 0.5 * (y[k, a] + y[k, b]))
            for k, (before, now) in enumerate(zip([set()] + events[:-1], events, strict=True))
            for a, b in now - before
        ]
        if marks:
            ax.plot(*np.asarray(marks).T, "o", color="k", ms=4, label="airship contact")
        if contacts.walls is not None:
            touched = wall_depths(run, contacts.shapes, contacts.walls) > 0.0
            first = [(int(np.argmax(col)), i) for i, col in enumerate(touched.T) if col.any()]
            if first:
                pts = np.asarray([(x[k, i], y[k, i]) for k, i in first])
                ax.plot(*pts.T, "s", mfc="none", color="r", ms=6, label="first wall contact")
    _draw_walls(ax, walls, _span(x, y, waypoints))
    ax.set_aspect("equal")
    ax.set_xlabel("x = north [m]")
    ax.set_ylabel("y = -east [m]")
    ax.set_title(title or f"{n} airships, {run.time[-1]:.0f} s: {run.status.message}")
    if n <= 10 or contacts is not None:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.3), fontsize="small", ncol=8)
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_fleet_speeds(
    run: FleetTrajectory, path: str | Path | None = None, title: str | None = None
) -> Figure:
    """Total velocity ``|v|`` [m/s] of each airship against time; returns the figure."""
    plt = _plt(path)
    speed = np.sqrt(run["u"] ** 2 + run["v"] ** 2 + run["w"] ** 2)
    n = run.n_vehicles
    fig, ax = plt.subplots(figsize=(9, 4))
    if n <= 10:
        for i in range(n):
            ax.plot(run.time, speed[:, i], lw=1.0, label=f"B{i + 1}")
        ax.legend(loc="upper right", fontsize="small", ncol=5)
    else:
        lo, mid, hi = np.percentile(speed, [5, 50, 95], axis=1)
        ax.fill_between(run.time, lo, hi, alpha=0.3, label="5-95 %")
        ax.plot(run.time, mid, label="median")
        ax.legend(loc="upper right", fontsize="small")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("total velocity [m/s]")
    ax.grid(True, alpha=0.3)
    ax.set_title(title or f"{n} airships: speed")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def animate_fleet(
    run: FleetTrajectory,
    walls: Walls | None,
    path: str | Path,
    radii: npt.ArrayLike | None = None,
    frames: int = 100,
    fps: int = 10,
    dpi: int = 80,
) -> Path:
    """GIF of the fleet from above: circles of the collision ``radii`` [m] (default 0.5 m)
    at ``frames`` instants evenly spread over the run, written atomically; returns ``path``."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.collections import EllipseCollection

    plt = _plt(path)
    x, y = _xy(run)
    n = run.n_vehicles
    radii = np.full(n, 0.5) if radii is None else np.asarray(radii, dtype=float)
    picks = np.unique(np.linspace(0, len(run.time) - 1, min(frames, len(run.time))).astype(int))
    fig, ax = plt.subplots(figsize=(8, 4 if n <= 10 else 6))
    _draw_walls(ax, walls, _span(x, y, None))
    ax.set_aspect("equal")
    ax.set_xlabel("x = north [m]")
    ax.set_ylabel("y = -east [m]")
    colours = plt.cm.tab10(np.arange(n) % 10)
    circles = EllipseCollection(
        2 * radii, 2 * radii, np.zeros(n), units="xy", offsets=np.c_[x[0], y[0]],
        offset_transform=ax.transData, facecolors=colours, alpha=0.7,
    )  # fmt: skip
    ax.add_collection(circles)
    label = ax.set_title("")

    def draw(k):
        circles.set_offsets(np.c_[x[k], y[k]])
        label.set_text(f"t = {run.time[k]:.1f} s")
        return circles, label

    animation = FuncAnimation(fig, draw, frames=picks, blit=False)
    with tempfile.TemporaryDirectory() as scratch:  # Pillow picks the format from ".gif"
        gif = Path(scratch) / "fleet.gif"
        animation.save(gif, writer=PillowWriter(fps=fps), dpi=dpi)
        plt.close(fig)
        return write_bytes_atomic(path, gif.read_bytes())


def write_fleet_plots(
    run: FleetTrajectory,
    contacts: FleetContacts | None,
    waypoints: Sequence[npt.ArrayLike] | None,
    folder: str | Path,
) -> list[Path]:
    """``top_down.png``, ``speeds.png`` and ``fleet.gif`` of a run in ``folder``."""
    folder = Path(folder)
    walls = None if contacts is None else contacts.walls
    plot_fleet_top_down(run, walls, waypoints, contacts, folder / "top_down.png")
    plot_fleet_speeds(run, folder / "speeds.png")
    radii = None if contacts is None else np.asarray(contacts.shapes.radii).max(axis=1)
    animate_fleet(run, walls, folder / "fleet.gif", radii=radii)
    return [folder / name for name in ("top_down.png", "speeds.png", "fleet.gif")]
