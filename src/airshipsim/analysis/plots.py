"""Root-locus plot of a ``mode_sweep`` (matplotlib). No physics here: only the table is drawn."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from airshipsim.viz.plots import save_figure

if TYPE_CHECKING:
    from pathlib import Path

    import pandas as pd
    from matplotlib.figure import Figure

__all__ = ["plot_root_locus"]


def plot_root_locus(
    sweep: pd.DataFrame,
    path: str | Path | None = None,
    title: str | None = None,
    include_zero: bool = False,
) -> Figure:
    """Eigenvalues in the complex plane, one colour per named mode.

    Over several airspeeds each mode is a line through its roots, the markers filled by
    airspeed (with a colorbar); at one airspeed the roots are markers of the mode's colour
    and there is no colorbar. The legend, below the axes, shows each mode's marker.

    Parameters
    ----------
    sweep : pandas.DataFrame
        Result of ``mode_sweep`` (columns ``airspeed``, ``name``, ``real``, ``imag``,
        ``zero``).
    path : str or Path, optional
        Where to write the figure (format from the suffix, e.g. ``.png``); written
        atomically. Without a path the figure is returned open.
    title : str, optional
        Figure title.
    include_zero : bool
        Also draw the zero modes (all at the origin).

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    A complex pair is drawn with its conjugate. Modes that share a name at one airspeed
    (two pitch subsidences of an overdamped pendulum, say) are told apart by their rank in
    natural frequency, so each line follows one root.
    """
    import matplotlib

    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    data = sweep if include_zero else sweep[~sweep["zero"]]
    data = data.assign(rank=data.groupby(["airspeed", "name"])["natural_frequency"].rank("first"))
    sweeping = sweep["airspeed"].nunique() > 1
    fig, ax = plt.subplots(figsize=(7, 5.5))
    norm = plt.Normalize(float(sweep["airspeed"].min()), float(sweep["airspeed"].max()))
    handles = []
    points = None
    for k, ((name, rank), group) in enumerate(data.groupby(["name", "rank"], sort=True)):
        group = group.sort_values("airspeed")
        label = name if rank == 1 else f"{name} ({int(rank)})"
        colour = f"C{k % 10}"
        oscillating = group[group["imag"] != 0]
        real = np.concatenate([group["real"], oscillating["real"]])
        imag = np.concatenate([group["imag"], -oscillating["imag"]])
        if sweeping:
            for sign in (1.0, -1.0) if len(oscillating) else (1.0,):
                ax.plot(group["real"], sign * group["imag"], "-", color=colour, alpha=0.6)
            speeds = np.concatenate([group["airspeed"], oscillating["airspeed"]])
            points = ax.scatter(
                real, imag, c=speeds, cmap="viridis", norm=norm, s=24, zorder=3, edgecolors=colour
            )
            handles.append(
                Line2D([], [], color=colour, marker="o", mfc="white", mec=colour, label=label)
            )
        else:
            ax.scatter(real, imag, color=colour, s=30, zorder=3)
            handles.append(Line2D([], [], color=colour, marker="o", linestyle="none", label=label))
    if sweeping and points is not None:
        fig.colorbar(points, ax=ax, label="airspeed [m/s] (marker fill)")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.grid(True, alpha=0.3)
    if handles:
        ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.13),
            ncol=3,
            fontsize="small",
        )
    ax.set_title(title or ("Root locus over airspeed" if sweeping else "Modes"))
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig
