"""Seed 001 (Tri-Turbofan): the printed linear model, the preset's modes, the PI velocity
hold (docs/papers 001.3)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from airshipsim.papers.report.registry import Row, SectionResult, png, section, subplots


def eigen_figure(pairs: Sequence[tuple[str, complex | None, complex | None]], title: str) -> bytes:
    """Paper (crosses) and ours (circles) in the complex plane."""
    fig, ax = subplots(figsize=(7.5, 4.0))
    for k, (name, paper, ours) in enumerate(pairs):
        colour = f"C{k % 10}"
        for z, marker, who in ((paper, "x", "paper"), (ours, "o", "airshipsim")):
            if z is None:
                continue
            z = complex(z)
            ax.scatter(
                [z.real] * 2,
                [z.imag, -z.imag],
                marker=marker,
                color=colour,
                facecolors="none" if marker == "o" else colour,
                s=60,
                label=f"{name} ({who})",
            )
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.margins(x=0.15, y=0.15)
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return png(fig)


@section(
    "seed001-linear",
    "001",
    "Linear longitudinal model: the printed A and the tri_turbofan preset",
    "tests/test_modes.py, tests/test_seed001_preset.py",
)
def linear_model(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.analysis import modes
    from airshipsim.papers.cases.seed001 import (
        PAPER_EIGENVALUES,
        paper_linear_model,
        preset_longitudinal_modes,
    )

    found = {m.name: m.eigenvalue for m in modes(paper_linear_model())}
    rows = [
        Row(
            f"{name} (printed A)",
            paper,
            found.get(name),
            "1/s",
            tolerance="5e-5 (printed digits)",
            note="eigenvalues of the printed matrix, named from the eigenvectors (R1-2)",
        )
        for name, paper in PAPER_EIGENVALUES.items()
    ]
    op, preset = preset_longitudinal_modes()
    pendulum = next(m for m in preset if m.name == "pitch pendulum")
    rows.append(
        Row(
            "pitch pendulum (tri_turbofan preset, hover)",
            PAPER_EIGENVALUES["pitch pendulum"],
            pendulum.eigenvalue,
            "1/s",
            tolerance="real part 0 (no aerodynamics: undamped)",
            note=(
                "the preset has no aerodynamic coefficients (the paper does not print them), "
                f"so nothing damps its pendulum; trimmed at theta = "
                f"{np.degrees(op.variables['theta']):.2f} deg"
            ),
        )
    )
    pairs: list[tuple[str, complex | None, complex | None]] = [
        (n, p, found.get(n)) for n, p in PAPER_EIGENVALUES.items()
    ]
    pairs.append(("preset pendulum", None, pendulum.eigenvalue))
    figure = eigen_figure(pairs, "Seed 001: longitudinal eigenvalues")
    return SectionResult(rows, [("Eigenvalues: paper (x) and airshipsim (o)", figure)])


@section(
    "seed001-velocity-hold",
    "001",
    "PI velocity hold (Fig. 6-7)",
    "tests/test_modes.py",
)
def velocity_hold(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed001 import FIG7_READINGS, PAPER_B, pi_velocity_hold

    t, u, _, _ = pi_velocity_hold()
    rows = [
        Row(
            f"u({time:g} s)",
            value,
            float(np.interp(time, t, u)),
            "in/s",
            tolerance="± 0.05 (Fig. 7 reading)",
            note="thrust in the u equation only (R1-3)",
        )
        for time, value in FIG7_READINGS.items()
    ]
    t_full, u_full, poles, gain = pi_velocity_hold(PAPER_B, duration=15.0)
    unstable = poles[poles.real > 0]
    rows.append(
        Row(
            "unstable pole with the full printed B",
            None,
            complex(unstable[0]) if unstable.size else None,
            "1/s",
            tolerance="0.275 ± 5e-4 (R1-3 port)",
            note=f"the DC gain thrust to u is {gain:.4f}: negative, so the integrator destabilizes",
        )
    )
    fig, ax = subplots(figsize=(6.5, 3.4))
    ax.plot(t, u, "C0-", label="airshipsim, B in the u equation only")
    ax.plot(list(FIG7_READINGS), list(FIG7_READINGS.values()), "ko", label="Fig. 7 readings")
    ax.axhline(3.0, color="k", lw=0.8, ls="--", label="V_ref")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("u [in/s]")
    ax.set_ylim(-0.5, 4.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title("Seed 001: PI velocity hold")
    return SectionResult(rows, [("u(t) of the closed loop beside Fig. 7", png(fig))])
