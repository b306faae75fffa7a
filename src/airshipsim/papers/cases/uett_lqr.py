"""An LQR autopilot for the UETT, designed on ``linearize``, flown through a 1 - cos gust.

Design: at 6, 8.3 and 11 m/s the ``uett`` preset is trimmed in level flight (seed 002's 67 m,
rho 1.225, g 9.8), linearized in the Euler form, and an LQR gain computed on the attitude,
velocity and rate states (position and altitude left free) with Bryson's weights (the inverse
squares of the largest acceptable deviations below). ``ScheduledLQR`` interpolates the gains
over airspeed. The nonlinear model then flies north at 8.3 m/s into a frozen 1 - cos gust
(MIL-F-8785C, "full" shape: up and back to zero) of 2 m/s blowing from the north-west, with and
without the autopilot.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.papers.cases.seed002 import uett_environment, uett_operating_point

if TYPE_CHECKING:
    from airshipsim.analysis import TrimResult
    from airshipsim.control import ScheduledLQR
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment
    from airshipsim.sim.trajectory import Trajectory

__all__ = ["FEEDBACK_STATES", "design_uett_lqr", "uett_gust_environment", "fly_uett_gust"]

FEEDBACK_STATES = ("phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
# Bryson's rule: largest acceptable deviation of each state [rad, m/s, rad/s] and input.
_STATE_SCALE = {"phi": 0.1, "theta": 0.1, "psi": 0.02, "u": 0.2, "v": 0.5, "w": 0.5}
_RATE_SCALE = 0.2
_SURFACE_SCALE = 0.2  # [rad]
_THRUST_SCALE = 5.0  # [N]


def design_uett_lqr(
    airspeeds: Sequence[float] = (6.0, 8.3, 11.0),
    dt: float = 0.01,
    air_data: Environment | None = None,
    hold: float = 8.3,
) -> tuple[Model, ScheduledLQR, TrimResult]:
    """``(model, ScheduledLQR, operating point at the middle airspeed)``.

    ``air_data`` is the environment the controller measures its airspeed in (its air-data
    sensor: the one the airship flies in); the design itself is in calm air. ``hold`` is the
    airspeed held [m/s]; the gains follow the measured airspeed.
    """
    from airshipsim.analysis import input_limits, linearize
    from airshipsim.build.model import build_model
    from airshipsim.control import ScheduledLQR, lqr_gain

    model = build_model("uett")
    env = uett_environment()
    gains, z_ops, u_ops, ops = [], [], [], []
    for V in airspeeds:
        _, _, op = uett_operating_point(V, model)
        lin = linearize(model, op, env=env)
        sub = lin.subsystem(list(FEEDBACK_STATES))
        Q = np.diag([1.0 / _STATE_SCALE.get(n, _RATE_SCALE) ** 2 for n in FEEDBACK_STATES])
        R = np.diag(
            [
                1.0 / (_THRUST_SCALE if n.startswith("thrust_") else _SURFACE_SCALE) ** 2
                for n in model.input_names
            ]
        )
        gains.append(lqr_gain(sub.A, sub.B, Q, R))
        z_ops.append(lin.z0)
        u_ops.append(op.u)
        ops.append(op)
    limits = input_limits(model)
    bounds = np.array(
        [[limits[n][0] for n in model.input_names], [limits[n][1] for n in model.input_names]]
    )
    controller = ScheduledLQR(
        np.asarray(airspeeds),
        np.asarray(gains),
        np.asarray(z_ops),
        np.asarray(u_ops),
        input_limits=bounds,
        state_indices=FEEDBACK_STATES,
        model=model,
        env=air_data if air_data is not None else env,
        dt=dt,
        reference_airspeed=hold,
    )
    return model, controller, ops[len(ops) // 2]


def uett_gust_environment(
    amplitude: float = 2.0, length: float = 25.0, start_north: float = 40.0
) -> Environment:
    """Seed 002's air with a frozen 1 - cos gust of ``amplitude`` [m/s] from the north-west."""
    from airshipsim.environment import DiscreteGust, Environment

    base = uett_environment()
    gust = DiscreteGust(
        amplitude,
        length,
        direction=(-1.0, 1.0, 0.0),  # air moving south-east: a head- and crosswind
        shape="full",
        travel_direction=(1.0, 0.0, 0.0),
        start=(start_north, 0.0, 0.0),
    )
    return Environment(atmosphere=base.atmosphere, gravity=base.gravity, wind=gust)


def fly_uett_gust(
    controlled: bool = True, duration: float = 60.0, dt: float = 0.01
) -> tuple[Trajectory, TrimResult]:
    """``(trajectory, operating point)`` of the UETT flying north through the gust."""
    from airshipsim.sim.simulate import simulate

    env = uett_gust_environment()
    model, controller, op = design_uett_lqr(dt=dt, air_data=env)
    initial = op.initial_state(model)
    if controlled:
        traj = simulate(model, duration, dt, initial=initial, controller=controller, env=env)
    else:
        traj = simulate(model, duration, dt, initial=initial, inputs=op.u, env=env)
    return traj, op
