"""Seed 003 (MC500): hover on the rotors and the rotor yaw manoeuvre, against analytic answers
and the linearization (the paper has structural tests only, docs/papers 003.3). The report
shows the same numbers (airshipsim.papers.report.seed003)."""

from __future__ import annotations

import numpy as np
import pytest

from airshipsim.papers.cases.seed003 import mc500_hover, mc500_yaw_manoeuvre

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.fixture(scope="module")
def hover():
    return mc500_hover()


def test_hover_rotors_lift_the_excess_weight_and_carry_the_cg_moment(hover):
    """Sum of f_i = (m(h) - rho(h) V) g to the trim tolerance (1e-9 relative); the front-back
    difference is m g (x_g - x_b) / l to the relative size of the attitude tilt terms (1e-3,
    as tests/test_trim.py); left and right equal (symmetric vehicle)."""
    _, op, n = hover
    assert op.success
    assert n["excess weight [N]"] > 0
    np.testing.assert_allclose(n["total rotor thrust [N]"], n["excess weight [N]"], rtol=1e-9)
    np.testing.assert_allclose(n["front - back thrust [N]"], n["CG moment share [N]"], rtol=1e-3)
    speeds = n["rotor speeds [rad/s]"]
    np.testing.assert_allclose(speeds["left"], speeds["right"], rtol=1e-6)


def test_yaw_manoeuvre_follows_the_linearization_and_coriolis_does_no_work(hover):
    """The reaction torque is linear in the speed offset (4 omega_0 delta per rotor pair), so
    the nonlinear heading stays within 2 % of the linear model's over 30 s (measured 0.08 %
    over 60 s); the turn goes the way of the faster (front/back, spin +1) rotors' reaction.
    nu . C(nu) nu is zero to rounding (1e-12 relative; Fossen 2021 Thm 3.2)."""
    traj, n = mc500_yaw_manoeuvre(duration=30.0, hover=hover)
    assert traj.status.ok
    assert abs(n["heading change [deg]"]) > 0.05
    np.testing.assert_allclose(
        n["heading change [deg]"], n["linear model: heading change [deg]"], rtol=0.02
    )
    assert n["largest relative Coriolis power"] < 1e-12
