"""Static plots of trajectories (matplotlib). No physics here: only channels are drawn."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.atomic import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from airshipsim.sim.trajectory import Trajectory

__all__ = ["plot_trajectory", "save_figure", "DEFAULT_PANELS"]

# (title, channels, unit, scale) per panel; angles and rates are shown in degrees.
DEFAULT_PANELS = (
    ("Attitude", ("phi", "theta", "psi"), "deg", np.degrees),
    ("Body rates", ("p", "q", "r"), "deg/s", np.degrees),
    ("Body velocity", ("u", "v", "w"), "m/s", None),
    ("Altitude", ("altitude",), "m", None),
)


def plot_trajectory(
    traj: Trajectory,
    path: str | os.PathLike[str] | None = None,
    panels: Sequence[
        tuple[str, Sequence[str], str, Callable[[np.ndarray], np.ndarray] | None]
    ] = DEFAULT_PANELS,
    title: str | None = None,
) -> Figure:
    """Plot a trajectory as a column of panels sharing the time axis.

    Parameters
    ----------
    traj : Trajectory
        Result of ``simulate``.
    path : str or Path, optional
        Where to write the figure (format from the suffix, e.g. ``.png``, ``.pdf``);
        written atomically. Without a path the figure is returned open.
    panels : sequence of (title, channels, unit, scale)
        What to draw; ``scale`` converts the SI channel for display (or None).
    title : str, optional
        Figure title; default the vehicle name and the run status.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.2 * len(panels)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (name, channels, unit, scale) in zip(axes, panels, strict=True):
        for channel in channels:
            values = traj[channel]
            ax.plot(traj.time, scale(values) if scale else values, label=channel)
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(True, alpha=0.3)
        if len(channels) > 1:
            ax.legend(loc="upper right", fontsize="small", ncol=len(channels))
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title or f"{traj.model.name}: {traj.status.message}")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: float = 120) -> Path:
    """Write a matplotlib figure atomically (format from the suffix) and close it."""
    import matplotlib.pyplot as plt

    suffix = str(path).rsplit(".", 1)[-1]
    out = atomic_path(path, lambda p: fig.savefig(p, dpi=dpi, format=suffix))
    plt.close(fig)
    return out
