"""Issue [E]: an LQR designed on the UETT linear model holds airspeed and heading on the
nonlinear model through a 2 m/s 1 - cos gust (cases/uett_lqr.py)."""

from __future__ import annotations

import numpy as np
import pytest

from airshipsim.papers.cases.uett_lqr import fly_uett_gust

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.fixture(scope="module")
def flights():
    return {c: fly_uett_gust(controlled=c, duration=60.0) for c in (True, False)}


def _deviations(traj, op):
    V0 = np.linalg.norm(op.x[7:10])
    return traj["airspeed"] - V0, np.degrees(np.unwrap(traj["psi"]))


def test_lqr_holds_heading_and_airspeed_through_the_gust(flights):
    (held, op), (free, _) = flights[True], flights[False]
    assert held.status.ok and free.status.ok
    dV, dpsi = _deviations(held, op)
    dV_free, dpsi_free = _deviations(free, op)
    # The gust does reach the airship: 2 m/s, half of it along the flight path.
    assert np.abs(dV_free).max() > 0.8
    # Without the autopilot the heading is left 2.6 deg off after a 14 deg swing; with it the
    # swing stays under 2.5 deg and the heading returns (LQR weight: 0.02 rad ~ 1.1 deg).
    assert np.abs(dpsi_free).max() > 10.0 and abs(dpsi_free[-1]) > 2.0
    assert np.abs(dpsi).max() < 2.5
    assert abs(dpsi[-1]) < 0.05
    # Thrust works against the gust: the airspeed swing is halved (measured 0.48 against
    # 1.07 m/s) and the airspeed is back on the trim within 1 cm/s (measured 7e-14 at 60 s). Had the
    # operating point followed the measured airspeed (no reference_airspeed), the speed-up
    # would have moved the reference with it and the airspeed would drift up instead.
    assert np.abs(dV).max() < 0.6 * np.abs(dV_free).max()
    assert abs(dV[-1]) < 0.01
    thrust = held["input_thrust_port"] + held["input_thrust_starboard"]
    assert thrust[np.argmax(dV)] < thrust[0]  # faster than trim: less thrust
    # Inputs stay within their limits (the controller clips to them).
    surfaces = [n for n in held.model.input_names if n.startswith("surface_")]
    for name in surfaces:
        assert np.abs(held[f"input_{name}"]).max() <= np.radians(25.0) + 1e-12
