"""Seed 000's fleet missions (BLIMPAGE.m, docs/papers 000.2); its calibrations are in
``seed000_calibration``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from airshipsim.fleet.contacts import FleetContacts
    from airshipsim.fleet.trajectory import FleetTrajectory

__all__ = ["mission1", "mission2", "mission_summary"]


# Mission 1 (BLIMPAGE.m; docs/papers 000.2): five airships at rest in the 5 m hallway, all to
# the waypoint (11, 2.5). The paper is z-up (x along the hallway, y across): north = x,
# east = -y, so the walls are at east = 0 and east = -5.
MISSION1_START = ((-9.5, 4.5), (-9.0, 3.5), (-9.5, 2.5), (-9.0, 1.5), (-9.5, 0.5))  # (x, y) [m]
MISSION1_WAYPOINT = (11.0, 2.5)  # (x, y) [m]
HALLWAY_WIDTH = 5.0  # [m]


def mission1(
    duration: float = 100.0,
    dt: float = 0.01,
    law: str = "seed000",
    coupling: str = "frozen",
    planar: bool = True,
    broad_phase: str = "all_pairs",
) -> tuple[FleetTrajectory, FleetContacts]:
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
    duration: float = 100.0,
    dt: float = 0.01,
    law: str = "seed000",
    coupling: str = "frozen",
    planar: bool = True,
    broad_phase: str = "all_pairs",
) -> tuple[FleetTrajectory, FleetContacts]:
    """Seed 000's mission 2 (five waypoints from x = -1 to 21 m, y chosen: docs/fleet.md)."""
    return _mission("seed000-mission2", duration, dt, law, coupling, planar, broad_phase)


def _mission(
    name: str,
    duration: float,
    dt: float,
    law: str,
    coupling: str,
    planar: bool,
    broad_phase: str,
) -> tuple[FleetTrajectory, FleetContacts]:
    import dataclasses

    from airshipsim.config.fleet import load_scenario, run_scenario

    scenario = load_scenario(name)
    contact = {**scenario.contact, "law": law, "broad_phase": broad_phase}
    scenario = dataclasses.replace(
        scenario, duration=duration, dt=dt, coupling=coupling, planar=planar, contact=contact
    )
    return run_scenario(scenario)


def mission_summary(
    fleet: FleetTrajectory,
    contacts: FleetContacts,
    waypoint: tuple[float, float] = MISSION1_WAYPOINT,
) -> dict[str, Any]:
    """``fleet_summary`` of a mission run: ``first_contact_time`` [s], ``first_contact_x`` [m]
    (mean x of the airships in the first contact), ``arrival_times`` [s] (first within 1 m of
    the waypoint (x, y), None if never), ``min_wall_clearance`` [m], the number of
    airship-airship contact onsets and each airship's first wall contact."""
    from airshipsim.fleet.summary import fleet_summary

    goal = np.asarray([[waypoint[0], -waypoint[1]]])
    return fleet_summary(fleet, contacts.shapes, contacts.walls, [goal] * fleet.n_vehicles)
