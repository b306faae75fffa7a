"""Seed 000's fleet missions (BLIMPAGE.m, docs/papers 000.2) and, re-exported, its
calibrations (``seed000_calibration``)."""

from __future__ import annotations

import numpy as np

__all__ = ["mission1", "mission2", "mission_summary"]  # and, re-exported, the calibrations


# Mission 1 (BLIMPAGE.m; docs/papers 000.2): five airships at rest in the 5 m hallway, all to
# the waypoint (11, 2.5). The paper is z-up (x along the hallway, y across): north = x,
# east = -y, so the walls are at east = 0 and east = -5.
MISSION1_START = ((-9.5, 4.5), (-9.0, 3.5), (-9.5, 2.5), (-9.0, 1.5), (-9.5, 0.5))  # (x, y) [m]
MISSION1_WAYPOINT = (11.0, 2.5)  # (x, y) [m]
HALLWAY_WIDTH = 5.0  # [m]


def mission1(
    duration=100.0, dt=0.01, law="seed000", coupling="frozen", planar=True, broad_phase="all_pairs"
):
    """Seed 000's mission 1 on the ``micro_sphere``: ``(FleetTrajectory, contacts)``.

    The bundled scenario ``seed000-mission1`` (``airshipsim/scenarios``) with these settings.
    ``planar=False`` flies the full 6-DOF model (gravity off, as the planar air: the preset's
    free lift has no counterpart in the paper's planar model).

    Contacts between the airships and with the two walls with ``law`` (k = 5.95, c = 5.90);
    each airship flies seed 000's PD waypoint law; ``coupling="frozen"`` is the paper's update
    (each airship's RK4 stages see the others at the step start).
    """
    return _mission("seed000-mission1", duration, dt, law, coupling, planar, broad_phase)


def mission2(
    duration=100.0, dt=0.01, law="seed000", coupling="frozen", planar=True, broad_phase="all_pairs"
):
    """Seed 000's mission 2 (five waypoints from x = -1 to 21 m, y chosen: docs/fleet.md)."""
    return _mission("seed000-mission2", duration, dt, law, coupling, planar, broad_phase)


def _mission(name, duration, dt, law, coupling, planar, broad_phase):
    import dataclasses

    from airshipsim.config.fleet import load_scenario, run_scenario

    scenario = load_scenario(name)
    contact = {**scenario.contact, "law": law, "broad_phase": broad_phase}
    scenario = dataclasses.replace(
        scenario, duration=duration, dt=dt, coupling=coupling, planar=planar, contact=contact
    )
    return run_scenario(scenario)


def mission_summary(fleet, contacts, waypoint=MISSION1_WAYPOINT):
    """``fleet_summary`` of a mission run: ``first_contact_time`` [s], ``first_contact_x`` [m]
    (mean x of the airships in the first contact), ``arrival_times`` [s] (first within 1 m of
    the waypoint (x, y), None if never), ``min_wall_clearance`` [m], the number of
    airship-airship contact onsets and each airship's first wall contact."""
    from airshipsim.fleet.summary import fleet_summary

    goal = np.asarray([[waypoint[0], -waypoint[1]]])
    return fleet_summary(fleet, contacts.shapes, contacts.walls, [goal] * fleet.n_vehicles)
