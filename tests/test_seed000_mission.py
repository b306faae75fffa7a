"""Seed 000 mission 1: five airships, one waypoint, a 5 m hallway, contacts (issue [F])."""

from __future__ import annotations

import numpy as np
import pytest

from airshipsim.papers.cases.seed000 import HALLWAY_WIDTH, mission1, mission_summary

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.fixture(scope="module")
def run():
    fleet, contacts = mission1()
    return fleet, mission_summary(fleet, contacts)


def test_mission1_matches_the_papers_timeline(run):
    """docs/papers 000.3 R0-8: first contact at 18.3 +- 2 s with the airships near x = -5 m;
    first arrivals within 1 m between 50 and 60 s (port of the code: 53.1-57.1 s); all
    eventually reach the waypoint (the port's last, B5, at 95 s of the 100)."""
    fleet, summary = run
    assert fleet.status.ok
    assert abs(summary["first_contact_time"] - 18.3) < 2.0
    assert abs(summary["first_contact_x"] - (-5.0)) < 1.0
    assert None not in summary["arrival_times"], summary["arrival_times"]
    assert 50.0 <= min(summary["arrival_times"]) <= 60.0
    assert summary["contacts"] > 5  # they jostle on the way


def test_walls_hold(run):
    """Every centre stays inside the hallway; the spring walls let a sphere in by at most a
    few cm (measured 1 cm at the closing speeds of the mission)."""
    fleet, summary = run
    y = -fleet["east"]
    assert np.all((y > 0.0) & (y < HALLWAY_WIDTH))
    assert summary["min_wall_clearance"] > -0.05


def test_mission1_in_full_6dof_gives_the_same_story():
    """The same mission on the 6-DOF model (gravity off): contact near 18 s at x ~ -5 m,
    arrivals in the same window, the same walls."""
    fleet, contacts = mission1(planar=False)
    summary = mission_summary(fleet, contacts)
    assert fleet.status.ok
    assert abs(summary["first_contact_time"] - 18.3) < 2.0
    arrivals = [t for t in summary["arrival_times"] if t is not None]
    assert 50.0 <= min(arrivals) <= 60.0
    assert summary["min_wall_clearance"] > -0.05


def test_grid_broad_phase_flies_the_mission_like_all_pairs():
    """The cell list in the loop gives the all-pairs run to 1e-12 over the first contacts."""
    exact, _ = mission1(duration=30.0)
    grid, contacts = mission1(duration=30.0, broad_phase="grid")
    contacts.check(grid)  # no cell overflowed
    np.testing.assert_allclose(grid.states, exact.states, atol=1e-12)
