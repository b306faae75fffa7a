"""Simulation against a flight record: replay from its first sample, errors per channel, plots.

``compare(model, record)`` simulates the record open loop from its initial state with its
inputs (zero-order hold at the samples) and reports, per channel, the RMS and largest error
and the first time the error passes a threshold (the "time to diverge" of seed 001's
flight-test comparison, where x and u parted after 4 s, y and v after 3 s, z and w after 1 s).
Angle errors are wrapped to [-pi, pi].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.trajectory import Trajectory

__all__ = ["Comparison", "compare", "plot_comparison", "DEFAULT_THRESHOLDS"]

# Errors beyond which a channel counts as diverged [m, rad, m/s, rad/s].
DEFAULT_THRESHOLDS = {
    **dict.fromkeys(("north", "east", "down"), 0.1),
    **dict.fromkeys(("phi", "theta", "psi"), math.radians(5.0)),
    **dict.fromkeys(("u", "v", "w"), 0.05),
    **dict.fromkeys(("p", "q", "r"), math.radians(5.0)),
}
_ANGLES = ("phi", "theta", "psi")


@dataclass(frozen=True)
class Comparison:
    """Result of ``compare``: ``table`` (one row per channel) and the simulated trajectory."""

    table: pd.DataFrame
    trajectory: object
    record: object

    def rmse(self, channel: str) -> float:
        """RMS error of a channel over the record [SI]."""
        return float(self.table.loc[channel, "rmse"])


def _error(channel: str, sim: np.ndarray, meas: np.ndarray) -> np.ndarray:
    e = sim - meas
    return (e + np.pi) % (2 * np.pi) - np.pi if channel in _ANGLES else e


def compare(
    model: Model,
    record: FlightRecord,
    env: Environment | None = None,
    channels: Sequence[str] | None = None,
    thresholds: Mapping[str, float] | None = None,
    substeps: int = 1,
    method: str = "rk4",
) -> Comparison:
    """Replay ``record`` with ``model`` and tabulate the errors.

    Parameters
    ----------
    model : Model
    record : FlightRecord (uniformly sampled, with velocities and rates: ``derive_rates``)
    env : Environment, optional
    channels : channels to compare; default those of ``DEFAULT_THRESHOLDS`` in the record
    thresholds : ``{channel: error}`` overriding ``DEFAULT_THRESHOLDS`` [SI]
    substeps : integration steps per sample
    method : integrator

    Returns
    -------
    Comparison
        ``table`` indexed by channel: ``rmse``, ``max_error``, ``threshold``,
        ``time_to_diverge`` [s] (NaN if never).
    """
    from airshipsim.sim.inputs import InputSchedule
    from airshipsim.sim.simulate import simulate

    t = record.time
    dt = float(np.median(np.diff(t)))
    if np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        raise ValueError(f"{record.name}: compare needs uniformly sampled time")
    schedule = InputSchedule(t - t[0], record.inputs(model)) if model.n_inputs else None
    traj = simulate(
        model,
        duration=(len(t) - 1) * dt,
        dt=dt / substeps,
        initial=record.initial_state(),
        inputs=schedule,
        env=env,
        method=method,
        save_every=substeps,
        t0=0.0,
    )
    n = len(traj.time)
    limits = {**DEFAULT_THRESHOLDS, **(thresholds or {})}
    names = channels or [c for c in DEFAULT_THRESHOLDS if c in record.data]
    rows = {}
    for c in names:
        e = _error(c, traj[c], record[c][:n])
        over = np.nonzero(np.abs(e) > limits.get(c, np.inf))[0]
        rows[c] = {
            "rmse": float(np.sqrt(np.mean(e**2))),
            "max_error": float(np.max(np.abs(e))),
            "threshold": limits.get(c, np.inf),
            "time_to_diverge": float(traj.time[over[0]]) if over.size else math.nan,
        }
    return Comparison(pd.DataFrame.from_dict(rows, orient="index"), traj, record)


def plot_comparison(
    result: Comparison,
    path: str | Path,
    channels: Sequence[str] = ("north", "east", "down", "u", "v", "w"),
) -> Path:
    """Flight against model, one panel per channel (as seed 001's figures 3-5), written
    atomically to ``path`` (format from the suffix).

    Each axis is titled with its channel and unit (angles and rates in degrees). A channel
    that holds only round-off about zero in both flight and model is left out and named in
    the figure title, and no axis is narrower than its floor (``viz.axes``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from airshipsim.viz.axes import DISPLAY_UNITS, meaningful_panels, zero_note
    from airshipsim.viz.plots import save_figure

    # Comparison declares its trajectory and record as objects
    traj, record = cast("Trajectory", result.trajectory), cast("FlightRecord", result.record)
    units = {c: DISPLAY_UNITS.get(c, ("-", 1.0)) for c in channels}
    series = {
        c: ({"flight": f * record[c], "model": f * traj[c]}, unit) for c, (unit, f) in units.items()
    }
    limits, zero = meaningful_panels(series)
    rows = max(len(limits), 1)
    fig, axes = plt.subplots(rows, 1, figsize=(7, 1.8 * rows + 0.4), sharex=True, squeeze=False)
    for ax, (c, span) in zip(axes[:, 0], limits.items(), strict=False):
        shown, unit = series[c]
        ax.plot(record.time - record.time[0], shown["flight"], "k.", ms=2, label="flight")
        ax.plot(traj.time, shown["model"], "C0-", label="model")
        if span is not None:
            ax.set_ylim(*span)
        ax.set_ylabel(f"{c} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    note = zero_note(zero, "flight and model, within the round-off floor")
    fig.suptitle(f"flight and model{'; ' + note if note else ''}", fontsize="medium")
    fig.tight_layout()
    return save_figure(fig, path, dpi=110)
