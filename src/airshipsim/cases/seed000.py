"""Seed 000's calibration data (video time tables, EQUATIONS.md 000.1) as flight records.

The push test: the sphere is pushed and coasts along a line of floor markers 0.25 ft apart;
the video gives the time at each marker (``Drag.m``). The paper starts its simulation from the
slope of a quadratic fitted to x(t) and tunes C_D; its "2.5" initial velocity is ft/s (0.774
m/s, EQUATIONS.md 000.3 R0-3).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = [
    "PUSH_TIMES",
    "SPIN_TIMES",
    "PLANAR",
    "push_record",
    "fit_push",
    "spin_record",
    "fit_spin",
    "mission1",
    "mission2",
    "mission_summary",
]

FT = 0.3048  # [m]
PUSH_TIMES = (
    4.37,
    4.43,
    4.53,
    4.63,
    4.73,
    4.83,
    4.93,
    5.03,
    5.13,
    5.23,
    5.37,
    5.47,
    5.57,
    5.73,
    5.87,
    6.00,
    6.10,
    6.17,
    6.23,
    6.37,
    6.53,
)  # fmt: skip  [s], one per marker x = 0, 0.25, ..., 5 ft (Drag.m)


# Spin test (Rotation.m): the left thruster at T_max from the first mark for 7.94 s, then off;
# the heading passes a quarter turn at each time (0, pi/2, ... 4 pi: 720 deg in all).
SPIN_TIMES = (8.43, 11.17, 13.17, 14.90, 16.37, 18.0, 20.0, 22.7, 25.73)  # [s]
SPIN_ON = 7.94  # [s] thruster on from the first mark


def PLANAR():
    """Seed 000's air (rho 1.225) with gravity off: its model is planar (EQUATIONS.md 000.4)."""
    import airshipsim as asim

    return asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
    )


def push_record():
    """The push test as a ``FlightRecord``: x [m] at the video times, starting at 0 s.

    The initial speed is the slope at the first sample of the least-squares quadratic through
    x(t), as ``Drag.m`` does (0.774 m/s); the other states start at rest and level.
    """
    from ..io.records import FlightRecord

    t = np.asarray(PUSH_TIMES) - PUSH_TIMES[0]
    x = np.arange(len(t)) * 0.25 * FT
    c2, c1, _ = np.polyfit(t, x, 2)
    data = pd.DataFrame({"time": t, "north": x})
    for c in ("east", "down", "phi", "theta", "psi", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data["u"] = 0.0
    data.loc[0, "u"] = c1  # slope of the quadratic at t = 0
    return FlightRecord("seed000-push", data, "EQUATIONS.md 000.1, Drag.m")


def fit_push(spec=None, start=0.3):
    """C_D of ``micro_sphere`` from the push test (Gauss-Newton on the marker positions)."""
    import airshipsim as asim

    from ..analysis.estimation import Parameter, fit

    spec = spec or asim.load_vehicle("micro_sphere")
    par = Parameter("aerodynamics[0].parameters.drag_coefficient", 0.01, 2.0, start=start)
    return fit(spec, push_record(), [par], env=PLANAR(), channels=("north",), dt=0.01)


def spin_record():
    """The spin test as a record: psi [rad] at the video times (0 at the first mark), the
    left thruster commanded above its limit (so it gives ``T_max``) until 7.94 s, then off."""
    from ..io.records import FlightRecord

    t = np.asarray(SPIN_TIMES) - SPIN_TIMES[0]
    data = pd.DataFrame({"time": t, "psi": np.arange(len(t)) * np.pi / 2})
    for c in ("north", "east", "down", "phi", "theta", "u", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data["input_thrust_left"] = np.where(t < SPIN_ON - 1e-9, 1.0, 0.0)
    return FlightRecord("seed000-spin", data, "EQUATIONS.md 000.1, Rotation.m")


def fit_spin(spec=None, start=(0.03, 0.1)):
    """``T_max`` (both thrusters, equal) and ``C_nr`` of ``micro_sphere`` from the spin test."""
    import airshipsim as asim

    from ..analysis.estimation import Parameter, fit

    spec = spec or asim.load_vehicle("micro_sphere")
    pars = [
        Parameter("thrusters[0].max_thrust", 0.005, 0.2, start=start[0]),
        Parameter("aerodynamics[0].parameters.yaw_damping_coefficient", 0.001, 1.0, start=start[1]),
    ]
    return fit(spec, spin_record(), pars, env=PLANAR(), channels=("psi",), dt=0.01)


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

    from ..fleet_scenario import load_scenario, run_scenario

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
    from ..fleet_summary import fleet_summary

    goal = np.asarray([[waypoint[0], -waypoint[1]]])
    return fleet_summary(fleet, contacts.shapes, contacts.walls, [goal] * fleet.n_vehicles)
