"""Seed 000 (micro-airship fleet): the push and spin fits and mission 1 (docs/papers 000.3)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.papers.report.registry import Row, SectionResult, png, section, subplots

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from airshipsim.analysis.estimation import FitResult
    from airshipsim.fleet.trajectory import FleetTrajectory
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.trajectory import Trajectory


def fitted_flight(
    record_of: Callable[[], FlightRecord], fit: Callable[[], FitResult]
) -> tuple[FlightRecord, FitResult, Trajectory]:
    """``(record, FitResult, trajectory)``: the fit of ``micro_sphere`` to a video record and
    the fitted model flown from the record's first sample with its inputs."""
    from airshipsim.analysis.estimation import set_path
    from airshipsim.build.model import build_model
    from airshipsim.papers.cases.seed000_calibration import PLANAR
    from airshipsim.sim.inputs import InputSchedule
    from airshipsim.sim.simulate import simulate
    from airshipsim.vehicle import load_vehicle

    record, result = record_of(), fit()
    spec = load_vehicle("micro_sphere")
    for name, value in zip(result.names, result.estimate, strict=True):
        spec = set_path(spec, name, float(value))
    model = build_model(spec)
    t = record.time
    schedule = InputSchedule(t, record.inputs(model)) if model.n_inputs else None
    traj = simulate(
        model, float(t[-1]), 0.01, initial=record.initial_state(), inputs=schedule, env=PLANAR()
    )
    return record, result, traj


def overlay_figure(
    record: FlightRecord, traj: Trajectory, channel: str, scale: float, label: str, title: str
) -> Figure:
    """The video record (dots) and the fitted model (line) of ``channel`` times ``scale``.

    A heading is unwrapped in degrees with period 360 deg in both, so that a spin reads as
    the turns it makes (the record's to 720 deg, and the model's with it)."""

    def shown(values: np.ndarray) -> np.ndarray:
        v = scale * np.asarray(values)
        return np.unwrap(v, period=360.0) if channel == "psi" else v

    fig, ax = subplots(figsize=(6.5, 3.4))
    ax.plot(record.time, shown(record[channel]), "ko", ms=4, label="video (paper's data)")
    ax.plot(traj.time, shown(traj[channel]), "C0-", label="airshipsim, fitted")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(label)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


@section(
    "seed000-push",
    "000",
    "Push test: drag coefficient C_D from the coasting sphere",
    "tests/test_estimation.py",
)
def push_test(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed000_calibration import fit_push, push_record

    record, result, traj = fitted_flight(push_record, fit_push)
    (lo, hi) = result.interval[0]
    rows = [
        Row(
            "C_D",
            0.125,
            float(result.estimate[0]),
            tolerance="within 0.015; 95 % interval contains 0.125",
            note=f"95 % interval {lo:.3f} to {hi:.3f}",
        ),
        Row(
            "initial speed (slope of the quadratic fit)",
            2.5 * 0.3048,
            float(record["u"][0]),
            "m/s",
            tolerance="1e-4 (R0-3 port: 0.7741)",
            note="the paper's '2.5 m/s' is 2.5 ft/s (000.4 item 2)",
        ),
    ]
    figure = png(
        overlay_figure(record, traj, "north", 1.0, "x [m]", "Push test: position along the markers")
    )
    return SectionResult(rows, [("x(t): video markers and the fitted model", figure)])


@section(
    "seed000-spin",
    "000",
    "Spin test: thrust T_max and yaw damping C_nr from the spinning sphere",
    "tests/test_estimation.py",
)
def spin_test(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed000_calibration import fit_spin, spin_record

    record, result, traj = fitted_flight(spin_record, fit_spin)
    (t_lo, t_hi), (c_lo, c_hi) = result.interval
    rows = [
        Row(
            "T_max",
            0.045,
            float(result.estimate[0]),
            "N",
            tolerance="95 % interval contains 0.045; 0.035 to 0.05",
            note=f"95 % interval {t_lo:.4f} to {t_hi:.4f}",
        ),
        Row(
            "C_nr",
            0.23,
            float(result.estimate[1]),
            tolerance="0.015 to 0.025 (R0-2 grid optimum 0.020)",
            note=(
                f"95 % interval {c_lo:.4f} to {c_hi:.4f}; the printed 0.23 is a typo for the "
                "code's 0.023 (000.4 item 1): its cost is over 100 times larger"
            ),
        ),
    ]
    figure = png(
        overlay_figure(
            record, traj, "psi", 180.0 / np.pi, "heading [deg]", "Spin test: quarter turns"
        )
    )
    return SectionResult(rows, [("psi(t): video quarter turns and the fitted model", figure)])


def _mission_figure(fleet: FleetTrajectory, waypoint: tuple[float, float], radius: float) -> bytes:
    x, y, t = fleet["north"], -fleet["east"], fleet.time
    fig, (a1, a2) = subplots(2, 1, figsize=(6.5, 5.0), sharex=True)
    for i in range(x.shape[1]):
        a1.plot(t, np.hypot(x[:, i] - waypoint[0], y[:, i] - waypoint[1]), label=f"B{i + 1}")
    a1.axhline(1.0, color="k", lw=0.8, ls="--")
    a1.set_ylabel("distance to waypoint [m]")
    a1.legend(ncol=5, fontsize="small")
    gaps = [
        np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j]) - 2 * radius
        for i in range(x.shape[1])
        for j in range(i)
    ]
    a2.plot(t, np.min(gaps, axis=0), "C3-")
    a2.axhline(0.0, color="k", lw=0.8)
    a2.set_ylabel("smallest gap [m]")
    a2.set_xlabel("time [s]")
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    return png(fig)


@section(
    "seed000-mission1",
    "000",
    "Mission 1: five airships to one waypoint in a 5 m hallway, with contacts",
    "tests/test_seed000_mission.py",
)
def mission_1(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed000 import MISSION1_WAYPOINT, mission1, mission_summary

    fleet, contacts = mission1(duration=60.0 if fast else 100.0)
    summary = mission_summary(fleet, contacts)
    arrivals = [a for a in summary["arrival_times"] if a is not None]
    rows = [
        Row(
            "first airship-airship contact",
            20.0,
            summary["first_contact_time"],
            "s",
            tolerance="18.3 ± 2 (R0-8 port of the code)",
            note="the paper: 'first collisions around 20 s'",
        ),
        Row(
            "fleet x at the first contact",
            -5.0,
            summary["first_contact_x"],
            "m",
            tolerance="± 1",
            note="the paper: 'unperturbed until x ≈ −5 m'",
        ),
        Row(
            "first arrival within 1 m",
            60.0,
            min(arrivals) if arrivals else None,
            "s",
            tolerance="50 to 60 (port: 53.1 to 57.1)",
            note="the paper: 'convergence and large collisions around 60 s'",
        ),
        Row(
            "airships within 1 m of the waypoint by the end",
            5.0,
            float(len(arrivals)),
            note="the paper: 'all eventually reach the waypoint'"
            + (" (the fast report stops at 60 s)" if fast else ""),
        ),
        Row(
            "smallest wall clearance",
            None,
            summary["min_wall_clearance"],
            "m",
            tolerance="> −0.05 (walls hold)",
        ),
        Row("contact onsets", None, float(summary["contacts"]), tolerance="> 5"),
    ]
    notes = [f"Arrival times [s]: {summary['arrival_times']} (None: not within 1 m by the end)."]
    if fast:
        notes.append("Fast report: 60 s simulated instead of 100 s.")
    figure = _mission_figure(fleet, MISSION1_WAYPOINT, 0.5 * 0.96545)
    return SectionResult(rows, [("Distances to the waypoint and the smallest gap", figure)], notes)
