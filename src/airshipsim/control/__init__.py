"""Controllers that run inside the compiled simulation, each owning its state.

Every controller is an ``equinox.Module`` implementing the ``Controller`` interface
(``dt``, ``init(x0) -> state``, ``step(state, t, x) -> (state, u)``, pure and traceable),
so ``simulate(..., controller=...)`` runs it in the same ``jit``/``lax.scan`` as the plant
and ``integrate`` can be ``vmap``ped over initial states or controller parameters.
See docs/control.md.

- ``pid``: ``PID`` (discrete, limits, anti-windup, filtered derivative) and ``PIDState``;
- ``autopilots``: ``VelocityHold``, ``HeadingHold``, ``AltitudeHold`` and ``Autopilot``;
- ``waypoint``: ``WaypointPD``, seed 000's PD waypoint law (docs/papers 000.1 eq. 12);
- ``function``: ``FunctionController`` for a user's pure function;
- ``lqr``: ``lqr_gain``, ``euler_state``, ``LQRController``, ``ScheduledLQR``.
"""

from __future__ import annotations

from airshipsim.control.autopilots import AltitudeHold, Autopilot, HeadingHold, Hold, VelocityHold
from airshipsim.control.common import AirVelocity, input_gains, input_indices, wrap_angle
from airshipsim.control.function import FunctionController
from airshipsim.control.lqr import (
    EULER_STATE_NAMES,
    LQRController,
    ScheduledLQR,
    euler_error,
    euler_state,
    lqr_gain,
)
from airshipsim.control.pid import ANTI_WINDUP, PID, PIDState
from airshipsim.control.waypoint import SEED_000_GAINS, WaypointPD

__all__ = [
    "ANTI_WINDUP",
    "EULER_STATE_NAMES",
    "SEED_000_GAINS",
    "AirVelocity",
    "AltitudeHold",
    "Autopilot",
    "FunctionController",
    "HeadingHold",
    "Hold",
    "LQRController",
    "PID",
    "PIDState",
    "ScheduledLQR",
    "VelocityHold",
    "WaypointPD",
    "euler_error",
    "euler_state",
    "input_gains",
    "input_indices",
    "lqr_gain",
    "wrap_angle",
]
