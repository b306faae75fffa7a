"""Seed 002's qualitative time-response facts (docs/papers 002.3) on the UETT, with the
assumed inputs of airshipsim.papers.cases.seed002_responses (the report shows the same numbers)."""

from __future__ import annotations

import numpy as np
import pytest

from airshipsim.papers.cases.seed002 import uett_operating_point
from airshipsim.papers.cases.seed002_responses import (
    RESPONSES,
    linear_response,
    response_metrics,
    uett_input_response,
)

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.fixture(scope="module")
def point():
    return uett_operating_point()


@pytest.fixture(scope="module")
def runs(point):
    return {name: uett_input_response(name, point)[0] for name in RESPONSES}


@pytest.fixture(params=list(RESPONSES))
def response(request, runs, point):
    name = request.param
    return name, runs[name], response_metrics(name, runs[name], point, RESPONSES[name])


def test_facts_of_the_paper(response):
    """1. elevator pulse: theta back to its initial value (0.05 deg, 35 s after the input:
    the slowest longitudinal mode, surge -0.086 1/s, has decayed by e^-3);
    3./4. rudder: psi constant (0.01 deg over the last 5 s) and r = 0 (0.01 deg/s) after the
    input, a constant bank during it (spread under 10 % of the bank over its last 3 s);
    6. thrust step: a pitch swing (the thrusters 1.4 m below the CB pitch the nose up), which
    decays by over half (measured 0.60 deg at the peak, -0.3 deg at the end as the faster
    flight trims differently); peak and peak time within 5 % of the linearization (3 N on
    5.4 N trim thrust: measured 1 % and 0 %)."""
    name, traj, m = response
    assert traj.status.ok
    if name == "elevator pulse":
        assert m["peak pitch change [deg]"] > 1.0  # the pulse does pitch the airship
        assert abs(m["final pitch change [deg]"]) < 0.05
    elif name == "rudder input":
        assert abs(m["heading change at the end [deg]"]) > 10.0
        assert m["heading drift over the last 5 s [deg]"] < 0.01
        assert abs(m["final yaw rate [deg/s]"]) < 0.01
        bank = abs(m["bank angle late in the input [deg]"])
        assert bank > 1.0 and m["bank angle spread late in the input [deg]"] < 0.1 * bank
    else:
        peak = m["transient pitch peak [deg]"]
        assert peak > 0.1
        assert abs(m["pitch change at the end [deg]"] - peak) > 0.5 * peak
        for key in ("transient pitch peak [deg]", "time of the pitch peak [s]"):
            np.testing.assert_allclose(m[key], m[f"linear model: {key}"], rtol=0.05)


def test_rudder_turns_the_way_the_linear_model_does(runs, point):
    """Second method: the heading change of the nonlinear run and of the linearization have
    the same sign, and the linear one is within 30 % (10 deg of rudder is not small: the
    paper's fact 5, nonlinear growth of psi for large deflection)."""
    traj = runs["rudder input"]
    linear = np.degrees(linear_response("rudder input", point, traj.time)["psi"][-1])
    ours = np.degrees(traj["psi"][-1] - traj["psi"][0])
    assert np.sign(linear) == np.sign(ours)
    assert linear == pytest.approx(ours, rel=0.3)
