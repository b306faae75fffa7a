"""Seed 002 (UETT): level trim, the modes table beside the paper's, the three input
responses (docs/papers 002.3)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.papers.report.registry import (
    Row,
    SectionResult,
    png,
    section,
    shared_value,
    subplots,
)
from airshipsim.papers.report.seed001 import eigen_figure
from airshipsim.viz.axes import meaningful_panels, zero_note

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from airshipsim.analysis import TrimResult
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment
    from airshipsim.sim.trajectory import Trajectory


def _point(shared: dict[str, Any] | None) -> tuple[Model, Environment, TrimResult]:
    from airshipsim.papers.cases.seed002 import uett_operating_point

    return shared_value({} if shared is None else shared, "uett 8.3", uett_operating_point)


@section("seed002-trim", "002", "UETT level trim at 67 m", "tests/test_uett_modes.py")
def uett_trim(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    model, env, op = _point(shared)
    v = op.variables
    rows = [
        Row("weight W = m g", 273.81, float(model.mass) * 9.8, "N", tolerance="Table 1"),
        Row(
            "buoyancy B = rho g V",
            273.81,
            1.225 * 9.8 * float(model.volume),
            "N",
            tolerance="Table 1",
        ),
        Row(
            "trim airspeed",
            None,
            8.3,
            "m/s",
            note="not stated; 8.3 m/s is what the paper's surge eigenvalue implies (002.3)",
        ),
        Row("pitch angle theta", None, float(np.degrees(v["theta"])), "deg"),
        Row("elevator", None, float(np.degrees(v["elevator"])), "deg"),
        Row("thrust per thruster", None, float(v["thrust"]), "N"),
        Row("trim residual norm", None, float(op.residual_norm), tolerance="< 1e-9"),
    ]
    return SectionResult(
        rows, [], ["; ".join(" ".join(line.split()) for line in op.summary().splitlines())]
    )


@section(
    "seed002-modes",
    "002",
    "UETT modes beside the paper's eigenvalue table",
    "tests/test_uett_modes.py",
)
def uett_modes(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed002 import uett_mode_comparison

    table = uett_mode_comparison(point=_point(shared))
    rows = [
        Row(r.mode, complex(r.paper), complex(r.ours), "1/s", note=r.paper_implies)
        for r in table.itertuples()
    ]
    figure = eigen_figure(
        [(r.mode, r.paper, r.ours) for r in table.itertuples()], "Seed 002: UETT eigenvalues"
    )
    notes = [
        "The preset does not reproduce the paper's modes: the paper's parameter set is "
        "inconsistent (002.4) and it leaves out terms (roll: no added inertia and no M_RB "
        "coupling). The last column gives what the paper's eigenvalue implies (docs/linear.md)."
    ]
    return SectionResult(rows, [("Eigenvalues: paper (x) and airshipsim (o)", figure)], notes)


_FACTS = {
    "elevator pulse": [
        ("peak pitch change [deg]", None, "> 1 deg"),
        ("final pitch change [deg]", "θ returns to its initial value", "|Δθ(end)| < 0.05 deg"),
    ],
    "rudder input": [
        ("heading change at the end [deg]", None, "|Δψ| > 10 deg"),
        ("heading drift over the last 5 s [deg]", "ψ stays at a new value", "< 0.01 deg"),
        ("final yaw rate [deg/s]", "r returns to 0", "|r| < 0.01 deg/s"),
        (
            "bank angle spread late in the input [deg]",
            "constant bank during the input",
            "spread < 10 % of the bank",
        ),
        ("bank angle late in the input [deg]", "banks during the input", "|bank| > 1 deg"),
    ],
    "thrust step": [
        (
            "transient pitch peak [deg]",
            "a pitch (pendulum) swing",
            "nose up, decays by over half; within 5 % of the linearization",
        ),
        ("time of the pitch peak [s]", None, "within 5 % of the linearization"),
        ("pitch change at the end [deg]", None, ""),
    ],
}


_LATERAL = ("phi", "psi", "r")


def response_figure(traj: Trajectory, linear: dict[str, np.ndarray], title: str) -> Figure:
    """theta, phi, psi [deg] and r [deg/s] of the nonlinear run and its linearization.

    A channel that holds only round-off about zero in both (phi, psi and r of a symmetric
    run) is left out and named in the title; no axis is narrower than its floor
    (``viz.axes.meaningful_panels``)."""
    panels = {
        c: (
            {"nonlinear": np.degrees(traj[c]), "linearized": np.degrees(traj[c][0] + linear[c])},
            unit,
        )
        for c, unit in zip(("theta", *_LATERAL), ("deg", "deg", "deg", "deg/s"), strict=True)
    }
    limits, zero = meaningful_panels(panels)
    rows = len(limits)
    fig, axes = subplots(rows, 1, figsize=(6.5, 1.75 * rows + 1.0), sharex=True, squeeze=False)
    for ax, (c, span) in zip(axes[:, 0], limits.items(), strict=True):
        (series, unit) = panels[c]
        ax.plot(traj.time, series["nonlinear"], "C0-", label="nonlinear")
        ax.plot(traj.time, series["linearized"], "C1--", label="linearized")
        if span is not None:
            ax.set_ylim(*span)
        ax.set_ylabel(f"{c} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    why = "symmetric flight" if set(zero) <= set(_LATERAL) else "within the round-off floor"
    note = zero_note(zero, why)
    axes[0, 0].set_title(f"{title}\n{note}" if note else title)
    axes[-1, 0].set_xlabel("time [s]")
    return fig


@section(
    "seed002-responses",
    "002",
    "UETT responses to an elevator pulse, a rudder input and a thrust step",
    "tests/test_seed002_responses.py",
)
def uett_responses(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed002_responses import (
        RESPONSES,
        linear_response,
        response_metrics,
        uett_input_response,
    )

    rows, figures, notes = [], [], []
    point = _point(shared)
    for name in RESPONSES:
        traj, point, spec = uett_input_response(name, point)
        metrics = response_metrics(name, traj, point, spec)
        for key, fact, tolerance in _FACTS[name]:
            linear = metrics.get(f"linear model: {key}")
            note = "" if linear is None else f"linearization: {linear:.4g}"
            rows.append(Row(f"{name}: {key}", fact, metrics[key], tolerance=tolerance, note=note))
        length = "held" if not np.isfinite(spec.length) else f"for {spec.length:g} s"
        amount = spec.amount if spec.group == "thrust" else np.degrees(spec.amount)
        unit = "N per thruster" if spec.group == "thrust" else "deg"
        notes.append(f"{name}: {spec.group} +{amount:g} {unit} from {spec.start:g} s, {length}.")
        linearized = linear_response(name, point, traj.time)
        figures.append((name, png(response_figure(traj, linearized, f"UETT: {name}"))))
    notes.append(
        "The paper's input amplitudes and durations were lost (002.3): these are assumed, and "
        "the paper's facts are qualitative."
    )
    return SectionResult(rows, figures, notes)
