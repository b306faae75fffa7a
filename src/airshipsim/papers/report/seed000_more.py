"""Seed 000: the wall calibration (contact k, c) and mission 2 (docs/papers 000.3 R0-4, R0-9)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.papers.report.registry import Row, SectionResult, png, section, subplots

if TYPE_CHECKING:
    from airshipsim.analysis.estimation import GridResult


@section(
    "seed000-wall",
    "000",
    "Wall test: contact stiffness k and damping c from the calibration collision",
    "tests/test_calibration.py",
)
def wall_test(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed000_calibration import calibrate

    fitted, _ = calibrate("seed000-wall", "gradient")
    rows = []
    notes = [
        "The paper code's cost (forward Euler at 0.01 s, its apparent mass 0.29996 kg, squared "
        "position errors at the 16 video marks, docs/papers 000.3 R0-4); k and c are "
        f"correlated ({fitted.correlation[0, 1]:+.2f}), so the optimum is shallow."
    ]
    figures = []
    if fast:
        notes.append("Fast report: the gradient fit only (the grid search takes about 40 s).")
    else:
        fitted_grid, grid = calibrate("seed000-wall", "grid")
        k, c = (float(v) for v in fitted_grid.estimate)
        rows += [
            Row("k, grid [5, 7]² step 0.05", 5.95, k, "N/m", tolerance="exactly 5.95"),
            Row("c, grid [5, 7]² step 0.05", 5.90, c, "N s/m", tolerance="exactly 5.90"),
        ]
        figures.append(("Cost over the grid (the paper's search)", _cost_figure(grid)))
    for name, paper, unit, value, (lo, hi) in zip(
        ("k", "c"), (5.95, 5.90), ("N/m", "N s/m"), fitted.estimate, fitted.interval, strict=True
    ):
        rows.append(
            Row(
                f"{name}, gradient fit from (6, 6)",
                paper,
                float(value),
                unit,
                tolerance="in the grid optimum's cell (± 0.05)",
                note=f"95 % interval {lo:.2f} to {hi:.2f}",
            )
        )
    return SectionResult(rows, figures, notes)


def _cost_figure(grid: GridResult) -> bytes:
    fig, ax = subplots(figsize=(5.5, 4.2))
    k, c = (np.asarray(v) for v in grid.grids)
    cost = np.asarray(grid.cost)
    mesh = ax.pcolormesh(c, k, np.log10(cost), shading="auto", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="log10 cost [m²]")
    i, j = np.unravel_index(np.argmin(cost), cost.shape)
    ax.plot(c[j], k[i], "r+", ms=14, mew=2, label=f"optimum k = {k[i]:.2f}, c = {c[j]:.2f}")
    ax.set_xlabel("c [N s/m]")
    ax.set_ylabel("k [N/m]")
    ax.legend(loc="upper right", fontsize="small")
    return png(fig)


@section(
    "seed000-mission2",
    "000",
    "Mission 2: five airships to five waypoints from x = -1 to 21 m (y chosen: docs/fleet.md)",
    "tests/test_fleet_scenarios.py",
)
def mission_2(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.config.fleet import load_scenario
    from airshipsim.fleet.plots import plot_fleet_top_down
    from airshipsim.fleet.summary import contact_events, fleet_summary
    from airshipsim.papers.cases.seed000 import mission2

    fleet, contacts = mission2()
    waypoints = load_scenario("seed000-mission2").waypoints
    summary = fleet_summary(fleet, contacts.shapes, contacts.walls, waypoints)
    walls = [np.inf if t is None else t for t in summary["wall_contacts"]]
    events = contact_events(fleet, contacts.shapes)
    dt = float(fleet.time[1] - fleet.time[0])
    in_contact = [dt * sum(any(i in p for p in e) for e in events) for i in range(5)]
    first_b2 = next((fleet.time[k] for k, e in enumerate(events) if any(1 in p for p in e)), None)
    rows = [
        Row(
            "first airship to touch a wall",
            "B1 (top wall)",
            f"B{int(np.argmin(walls)) + 1}",
            tolerance="B1, the top wall",
        ),
        Row(
            "B1's first wall contact",
            20.0,
            summary["wall_contacts"][0],
            "s",
            note="'about 20 s'; depends on the lost waypoint y-values",
        ),  # fmt: skip
        Row(
            "B2's first airship contact",
            40.0,
            None if first_b2 is None else float(first_b2),
            "s",
            note="'about 40 s'",
        ),  # fmt: skip
        Row("B4 time in contact", None, in_contact[3], "s", tolerance="< 1 ('hardly collide')"),
        Row("B5 time in contact", None, in_contact[4], "s", tolerance="< 1 ('hardly collide')"),
        Row("smallest wall clearance", None, summary["min_wall_clearance"], "m"),
    ]
    figure = plot_fleet_top_down(fleet, contacts.walls, waypoints, contacts)
    arrivals = ", ".join("never" if a is None else f"{a:.2f}" for a in summary["arrival_times"])
    notes = [f"Arrival within 1 m of each airship's waypoint, B1 to B5 [s]: {arrivals}."]
    return SectionResult(rows, [("Top-down view (contacts marked)", png(figure))], notes)
