"""Seed 000's fleet missions (BLIMPAGE.m, EQUATIONS.md 000.2) and, re-exported, its
calibrations (``seed000_calibration``)."""

from __future__ import annotations

import numpy as np

from .seed000_calibration import (  # noqa: F401  (re-exported)
    CALIBRATIONS,
    PLANAR,
    calibrate,
    code_added_mass,
    fit_push,
    fit_spin,
    fit_wall,
    push_record,
    spin_record,
    video_table,
    wall_forces,
    wall_problem,
    wall_record,
)

__all__ = ["mission1", "mission_summary"]  # and, re-exported, the calibrations


# Mission 1 (BLIMPAGE.m; EQUATIONS.md 000.2): five airships at rest in the 5 m hallway, all to
# the waypoint (11, 2.5). The paper is z-up (x along the hallway, y across): north = x,
# east = -y, so the walls are at east = 0 and east = -5.
MISSION1_START = ((-9.5, 4.5), (-9.0, 3.5), (-9.5, 2.5), (-9.0, 1.5), (-9.5, 0.5))  # (x, y) [m]
MISSION1_WAYPOINT = (11.0, 2.5)  # (x, y) [m]
HALLWAY_WIDTH = 5.0  # [m]


def mission1(
    duration=100.0, dt=0.01, law="seed000", coupling="frozen", planar=True, broad_phase="all_pairs"
):
    """Seed 000's mission 1 on the ``micro_sphere``: ``(FleetTrajectory, contacts)``.

    ``planar=False`` flies the full 6-DOF model (gravity off, as the planar air: the preset's
    free lift has no counterpart in the paper's planar model).

    Contacts between the airships and with the two walls with ``law`` (k = 5.95, c = 5.90);
    each airship flies seed 000's PD waypoint law; ``coupling="frozen"`` is the paper's update
    (each airship's RK4 stages see the others at the step start).
    """
    import airshipsim as asim

    from ..control import WaypointPD
    from ..forces.contact import ContactParameters, FleetContacts
    from ..forces.contact_geometry import make_walls, plane, sphere_shape, stack_shapes

    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=planar))
    radius = 0.5 * 0.96545  # b/2 [m], 000.2
    walls = make_walls(
        plane((0.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # y = 0 (east = 0): free side east < 0
        plane((0.0, -HALLWAY_WIDTH, 0.0), (0.0, 1.0, 0.0)),  # y = 5
    )
    contacts = FleetContacts(
        stack_shapes([sphere_shape(radius)] * len(MISSION1_START)),
        walls,
        ContactParameters(k=5.95, c=5.90, law=law),
        broad_phase=broad_phase,
    )
    waypoint = (MISSION1_WAYPOINT[0], -MISSION1_WAYPOINT[1])
    controllers = [WaypointPD(model, waypoint, dt=dt) for _ in MISSION1_START]
    initial = [asim.InitialState(position_n=(x, -y, 0.0)) for x, y in MISSION1_START]
    fleet = asim.simulate_fleet(
        model,
        duration,
        dt,
        initial,
        controllers=controllers,
        env=PLANAR(),
        interaction=contacts,
        coupling=coupling,
    )
    return fleet, contacts


def mission_summary(fleet, contacts, waypoint=MISSION1_WAYPOINT, radius=0.5 * 0.96545):
    """``first_contact_time`` [s], ``first_contact_x`` [m] (mean x of the fleet then),
    ``arrival_times`` [s] (first within 1 m of the waypoint, None if never),
    ``min_wall_clearance`` [m] and the number of airship-airship contact onsets."""
    x, y = fleet["north"], -fleet["east"]
    t = fleet.time
    n = x.shape[1]
    gaps = np.stack(
        [
            np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j]) - 2 * radius
            for i in range(n)
            for j in range(i)
        ],
        axis=1,
    )
    touching = (gaps < 0).any(axis=1)
    first = int(np.argmax(touching)) if touching.any() else None
    onsets = int(np.sum((gaps[1:] < 0) & (gaps[:-1] >= 0)))
    dist = np.hypot(x - waypoint[0], y - waypoint[1])
    arrivals = [float(t[np.argmax(d < 1.0)]) if (d < 1.0).any() else None for d in dist.T]
    clearance = float(min((y - radius).min(), (HALLWAY_WIDTH - y - radius).min()))
    return {
        "first_contact_time": None if first is None else float(t[first]),
        "first_contact_x": None if first is None else float(x[first].mean()),
        "arrival_times": arrivals,
        "min_wall_clearance": clearance,
        "contacts": onsets,
    }
