"""Seed 003 (MC500): hover on the rotors and a rotor yaw manoeuvre (docs/papers 003.3)."""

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

if TYPE_CHECKING:
    from airshipsim.analysis import TrimResult
    from airshipsim.core.model import Model


def _hover(shared: dict[str, Any] | None) -> tuple[Model, TrimResult, dict[str, Any]]:
    from airshipsim.papers.cases.seed003 import mc500_hover

    return shared_value({} if shared is None else shared, "mc500 hover", mc500_hover)


@section("seed003-hover", "003", "MC500 hover at 1000 m on four rotors", "tests/test_seed003.py")
def hover(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    _, op, n = _hover(shared)
    rows = [
        Row(
            "total rotor thrust",
            "(m(h) − ρ(h) V) g",
            n["total rotor thrust [N]"],
            "N",
            tolerance="1e-9 relative",
            note=f"analytic excess weight {n['excess weight [N]']:.6g} N",
        ),
        Row(
            "front − back rotor thrust",
            "m g (x_g − x_b) / l",
            n["front - back thrust [N]"],
            "N",
            tolerance="1e-3 relative",
            note=f"CG moment share {n['CG moment share [N]']:.6g} N (eq 26, l = 9 m)",
        ),
    ]
    speeds = n["rotor speeds [rad/s]"]
    fig, ax = subplots(figsize=(5.0, 3.0))
    ax.bar(list(speeds), list(speeds.values()), color="C0")
    ax.set_ylabel("rotor speed [rad/s]")
    ax.set_title("MC500 hover: rotor speeds")
    ax.grid(alpha=0.3, axis="y")
    notes = [
        "The paper gives no numbers (003.3: structural tests only) and no dimensions; the "
        "preset is sized by assumption (docs/presets.md), so the comparisons are with "
        "analytic answers. Fuel burn and helium leak are off so that the hover is steady.",
        "; ".join(" ".join(line.split()) for line in op.summary().splitlines()),
    ]
    return SectionResult(rows, [("Rotor speeds in the hover", png(fig))], notes)


@section(
    "seed003-manoeuvre",
    "003",
    "MC500 rotor yaw manoeuvre from the hover",
    "tests/test_seed003.py",
)
def manoeuvre(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed003 import mc500_yaw_manoeuvre
    from airshipsim.viz.animation import plot_trajectory_3d
    from airshipsim.viz.plots import plot_trajectory

    traj, n = mc500_yaw_manoeuvre(duration=30.0 if fast else 60.0, hover=_hover(shared))
    rows = [
        Row(
            "heading change",
            None,
            n["heading change [deg]"],
            "deg",
            tolerance="within 2 % of the linearization",
            note=f"linearization: {n['linear model: heading change [deg]']:.5g} deg",
        ),
        Row(
            "ν · C(ν) ν / (|ν| |C(ν) ν|)",
            0.0,
            n["largest relative Coriolis power"],
            tolerance="< 1e-12 (eq 17: Coriolis terms do no work)",
        ),
    ]
    panels = (
        ("Attitude", ("phi", "theta", "psi"), "deg", np.degrees),
        ("Body rates", ("p", "q", "r"), "deg/s", np.degrees),
        (
            "Rotor speeds",
            tuple(f"input_speed_{r}" for r in ("front", "left", "back", "right")),
            "rad/s",
            None,
        ),
    )
    history = png(plot_trajectory(traj, panels=panels, title="MC500: rotor yaw manoeuvre"))
    view = png(plot_trajectory_3d(traj, glyph="hull", size=16.0, title="MC500: path and hull"))
    extent = float(np.max(np.ptp(traj.states[:, 0:3], axis=0)))
    close = plot_trajectory_3d(
        traj,
        glyph="axes",
        size=0.2 * extent,
        title=f"MC500: the path close up ({extent:.3g} m across)",
    )
    notes = [
        "Front and back rotors +2 rad/s, left and right −2 rad/s from 1 s: the reaction "
        "torque N = (k_q/k_f)(f1 − f2 + f3 − f4) turns the airship. The preset's rotors do not "
        "tilt (the paper's vectorable rotors are not modelled, docs/presets.md), so this is "
        "the manoeuvre the fixed quad layout offers."
    ]
    if fast:
        notes.append("Fast report: 30 s simulated instead of 60 s.")
    figures = [("Time histories", history), ("3-D path", view), ("3-D path, close up", png(close))]
    return SectionResult(rows, figures, notes)
