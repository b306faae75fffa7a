"""Root-locus plot of a ``mode_sweep`` (matplotlib). No physics here: only the table is drawn."""

from __future__ import annotations

from typing import TYPE_CHECKING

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
    """Eigenvalues in the complex plane, one line per named mode, coloured by airspeed.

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

    data = sweep if include_zero else sweep[~sweep["zero"]]
    data = data.assign(rank=data.groupby(["airspeed", "name"])["natural_frequency"].rank("first"))
    fig, ax = plt.subplots(figsize=(7, 5))
    norm = plt.Normalize(float(sweep["airspeed"].min()), float(sweep["airspeed"].max()))
    for k, ((name, rank), group) in enumerate(data.groupby(["name", "rank"], sort=True)):
        group = group.sort_values("airspeed")
        label = name if rank == 1 else f"{name} ({int(rank)})"
        colour = f"C{k % 10}"
        for sign in (1.0, -1.0) if (group["imag"] != 0).any() else (1.0,):
            ax.plot(
                group["real"],
                sign * group["imag"],
                "-",
                color=colour,
                alpha=0.6,
                label=label if sign > 0 else None,
            )
        points = ax.scatter(
            group["real"],
            group["imag"],
            c=group["airspeed"],
            cmap="viridis",
            norm=norm,
            s=18,
            zorder=3,
        )
        oscillating = group[group["imag"] != 0]
        ax.scatter(
            oscillating["real"],
            -oscillating["imag"],
            c=oscillating["airspeed"],
            cmap="viridis",
            norm=norm,
            s=18,
            zorder=3,
        )
    if len(data):
        fig.colorbar(points, ax=ax, label="airspeed [m/s]")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    ax.set_title(title or "Root locus over airspeed")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig
