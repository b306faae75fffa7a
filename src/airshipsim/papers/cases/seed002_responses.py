"""Seed 002's three input responses of the UETT (docs/papers 002.3, "qualitative time-response
facts"): an elevator pulse, a rudder input held and removed, a thrust step.

The paper's amplitudes and durations were lost in extraction, so they are **assumed** here
(``RESPONSES``): small enough to stay near the linear model, long enough to see the modes. Each
run starts from the level trim at 8.3 m/s (``uett_operating_point``) and adds the input to the
trimmed controls, through the mixing groups of the trim (``surface_trim_groups``). The facts
checked (and shown by the report):

1. elevator pulse: theta returns to its initial value once the input is removed;
2. rudder: psi stays at a new constant value and r returns to 0 after the input; the airship
   banks to a constant roll angle during it;
3. thrust step: a pitch pendulum swing (thrust line below the CB, CG below the CB): the nose
   pitches up in a transient peak that decays (the pendulum is well damped, zeta 0.56, so
   there is no visible second swing) while the faster flight settles to a new trim pitch;
   the peak and its time are compared with the linearization at the same trim (a second
   method, ``linear_response``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from airshipsim.papers.cases.seed002 import uett_operating_point

if TYPE_CHECKING:
    from airshipsim.analysis import TrimResult
    from airshipsim.analysis.trim_variables import TrimVariable
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment
    from airshipsim.sim.trajectory import Trajectory

__all__ = [
    "Response",
    "RESPONSES",
    "uett_input_response",
    "response_metrics",
    "linear_response",
]


@dataclass(frozen=True)
class Response:
    """One input: ``group`` (trim variable), ``amount`` [rad or N] added from ``start`` for
    ``length`` [s] (``math.inf``: held), simulated for ``duration`` [s]."""

    group: str
    amount: float
    start: float
    length: float
    duration: float


RESPONSES = {
    "elevator pulse": Response("elevator", math.radians(5.0), 1.0, 2.0, 40.0),
    "rudder input": Response("rudder", math.radians(10.0), 1.0, 10.0, 40.0),
    "thrust step": Response("thrust", 3.0, 1.0, math.inf, 40.0),
}


def _gains(model: Model, group: str) -> np.ndarray:
    from airshipsim.analysis.trim_variables import default_trim_variables, surface_trim_groups

    # no "beta" (a str) among the default variables but in a turn
    for v in cast(
        "tuple[TrimVariable, ...]", (*default_trim_variables(model), *surface_trim_groups(model))
    ):
        if v.name == group:
            return np.array([v.members.get(n, 0.0) for n in model.input_names])
    raise ValueError(f"uett: no input group {group!r}")


def uett_input_response(
    name: str, point: tuple[Model, Environment, TrimResult] | None = None, dt: float = 0.01
) -> tuple[Trajectory, tuple[Model, Environment, TrimResult], Response]:
    """``(trajectory, point, Response)`` of the UETT for the input ``name`` of ``RESPONSES``;
    ``point`` is ``uett_operating_point()`` (computed if not given: pass it on to share one
    trim between the responses)."""
    from airshipsim.sim.inputs import InputSchedule
    from airshipsim.sim.simulate import simulate

    spec = RESPONSES[name]
    point = point or uett_operating_point()
    model, env, op = point
    u0 = np.asarray(op.u)
    step = spec.amount * _gains(model, spec.group)
    end = spec.start + spec.length if math.isfinite(spec.length) else spec.duration
    # three rows for every input (one compiled kernel for the three runs)
    schedule = InputSchedule(
        [0.0, spec.start, end], np.stack([u0, u0 + step, u0 if end < spec.duration else u0 + step])
    )
    traj = simulate(
        model, spec.duration, dt, initial=op.initial_state(model), inputs=schedule, env=env
    )
    return traj, point, spec


def response_metrics(
    name: str, traj: Trajectory, point: tuple[Model, Environment, TrimResult], spec: Response
) -> dict[str, float]:
    """The numbers that carry each fact (angles in deg, rates in deg/s, times in s)."""
    t = traj.time
    theta, psi, phi, r = (np.degrees(traj[c]) for c in ("theta", "psi", "phi", "r"))
    theta0, psi0 = theta[0], psi[0]
    if name == "elevator pulse":
        return {
            "peak pitch change [deg]": float(np.max(np.abs(theta - theta0))),
            "final pitch change [deg]": float(theta[-1] - theta0),
        }
    if name == "rudder input":
        end = spec.start + spec.length
        during = (t > end - 3.0) & (t <= end)  # the last 3 s of the input
        after = t > t[-1] - 5.0  # the last 5 s of the run
        return {
            "heading change at the end [deg]": float(psi[-1] - psi0),
            "heading drift over the last 5 s [deg]": float(np.ptp(psi[after])),
            "final yaw rate [deg/s]": float(r[-1]),
            "bank angle late in the input [deg]": float(np.mean(phi[during])),
            "bank angle spread late in the input [deg]": float(np.ptp(phi[during])),
        }
    linear = np.degrees(linear_response(name, point, t)["theta"])
    early = np.nonzero((t > spec.start) & (t < spec.start + 10.0))[0]  # the first swing
    k = early[np.argmax(np.abs(theta[early] - theta0))]
    k_lin = early[np.argmax(np.abs(linear[early]))]
    return {
        "transient pitch peak [deg]": float(theta[k] - theta0),
        "linear model: transient pitch peak [deg]": float(linear[k_lin]),
        "time of the pitch peak [s]": float(t[k]),
        "linear model: time of the pitch peak [s]": float(t[k_lin]),
        "pitch change at the end [deg]": float(theta[-1] - theta0),
    }


def linear_response(
    name: str, point: tuple[Model, Environment, TrimResult], t: np.ndarray
) -> dict[str, np.ndarray]:
    """The same input through the Euler-form linearization at the trim ``point``:
    ``{state: deviation}`` [SI] at the times ``t`` (a second method for small inputs)."""
    from airshipsim.analysis import linearize

    model, env, op = point
    spec = RESPONSES[name]
    lin = linearize(model, op, env=env)
    on = (t >= spec.start) & (t < spec.start + spec.length)
    U = on[:, None] * (spec.amount * _gains(model, spec.group))[None, :]
    z, _ = lin.simulate(t - t[0], u=U)
    return {n: z[:, i] for i, n in enumerate(cast("Sequence[str]", lin.state_names))}
