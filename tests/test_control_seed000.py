"""Seed 000's PD waypoint controller on the micro_sphere preset (docs/papers 000.1 eq. 12).

The targets are docs/papers 000.3 R0-5 to R0-7, with the figures of the Python port of the
paper's code quoted there; docs/control.md tabulates the measured values
(``docs/scripts/seed000_control.py``). Every test names its source and tolerance.
"""

import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.control import WaypointPD
from airshipsim.forces.propulsion import Thruster
from test_control import ENV_000


@pytest.fixture(scope="module")
def sphere(micro_sphere_model):
    return micro_sphere_model


def paper_yaw_deg(traj):
    """Unwrapped yaw of the z-up paper frame [deg]: psi_p = -psi (waypoint.py docstring)."""
    return -np.degrees(np.unwrap(traj["psi"]))


def test_waypoint_pd_law_hand_values(sphere):
    # Eq. 12 in NED at one state, by hand: dpsi = +30 deg (heading right of the waypoint),
    # r = 0.1 rad/s, u = 0.2 m/s; T_N = k_pN dpsi + k_dN r,
    # T_base = (pi - |dpsi|)/pi k_p (u_c - u), T_left/right = T_base +- T_N / d, clipped.
    pd = WaypointPD(sphere, [10.0, 0.0])
    assert float(pd.arm) == pytest.approx(0.127033, abs=1e-12)  # from the preset's thrusters
    assert float(pd.t_max) == 0.045
    dpsi, r, u = math.radians(30.0), 0.1, 0.2
    t_n = -0.009 * dpsi - 0.014 * r
    t_base = (math.pi - dpsi) / math.pi * 0.008 * (1.0 - u)
    left, right = pd.thrusts(jnp.zeros(2), dpsi, u, r, jnp.array([10.0, 0.0]))
    assert float(left) == pytest.approx(max(t_base + t_n / 0.127033, 0.0), abs=1e-15)
    assert float(right) == pytest.approx(min(t_base - t_n / 0.127033, 0.045), rel=1e-14)
    assert float(left) == 0.0  # the lower clip is active: the left thruster is off


def test_gains_can_be_traced_for_tuning(sphere):
    """A controller built inside ``jax.grad`` (tuning a gain; the gains are NumPy scalars only
    when concrete): facing the waypoint (dpsi = 0, r = 0) eq. 12 gives T_left = k_p (u_c - u)
    unclipped, so dT_left/dk_p = u_c - u = 0.5 at u = 0.5 m/s (exact, to rounding)."""

    def left(k_p):
        pd = WaypointPD(sphere, [10.0, 0.0], k_p=k_p)
        return pd.thrusts(jnp.zeros(2), 0.0, 0.5, 0.0, jnp.array([10.0, 0.0]))[0]

    assert float(jax.grad(left)(0.008)) == pytest.approx(0.5, rel=1e-12)
    assert isinstance(WaypointPD(sphere, [10.0, 0.0]).k_p, np.ndarray)


def without_lower_clip(model):
    """``model`` with its thrusters reversible and unbounded below (``Controller_Tuning.m``)."""
    idx = [i for i, f in enumerate(model.forces) if isinstance(f, Thruster)]
    leaves = lambda m: (
        [m.forces[i].min_thrust for i in idx] + [m.forces[i].reverse_gain for i in idx]
    )
    return eqx.tree_at(leaves, model, [jnp.asarray(-jnp.inf)] * 2 + [jnp.asarray(1.0)] * 2)


@pytest.mark.slow
def test_r0_5_pure_yaw_step_to_45_deg(sphere):
    # R0-5: "almost critically damped, reaches the command in about 10 s"; test
    # overshoot < 5 deg and |psi(10 s) - 45 deg| < 0.5 deg. No translation: k_p = 0 and a
    # waypoint 1e5 m away at a paper bearing of +45 deg (NED -45 deg), whose bearing moves by
    # < 1e-5 rad while the sphere drifts (yaw is decoupled from translation for a sphere).
    # The port of the paper's code (docs/papers 000.3) reports 4.4 deg overshoot with the
    # [0, T_max] clip and 44.58 deg
    # at 10 s, 98 % at 3.7-3.9 s; without the lower clip (Controller_Tuning.m) 0.56 deg and
    # 44.99 deg. The yaw dynamics (I, C_nr, d, T_max) are the paper's, so both variants are
    # reproduced to the port's printed digits (tolerance: half a unit of the last digit,
    # 0.02 deg on psi(10 s) for the sampled, held control against the port's continuous one).
    far = 1e5 * np.array([math.cos(math.radians(-45.0)), math.sin(math.radians(-45.0))])
    for model, t_min, overshoot_port, psi10_port in (
        (sphere, 0.0, 4.4, 44.58),
        (without_lower_clip(sphere), -np.inf, 0.56, 44.99),
    ):
        pd = WaypointPD(model, far, k_p=0.0, t_min=t_min)
        traj = asim.simulate(model, 20.0, 0.01, controller=pd, env=ENV_000)
        psi = paper_yaw_deg(traj)
        overshoot = psi.max() - 45.0
        assert overshoot < 5.0
        assert abs(psi[1000] - 45.0) < 0.5
        assert overshoot == pytest.approx(overshoot_port, abs=0.05 if t_min == 0 else 0.01)
        assert psi[1000] == pytest.approx(psi10_port, abs=0.02)
        assert 3.7 <= traj.time[np.argmax(psi > 0.98 * 45.0)] <= 3.9
        np.testing.assert_allclose(traj["p"], 0.0, atol=1e-12)  # planar: no roll or pitch
        np.testing.assert_allclose(traj["q"], 0.0, atol=1e-12)
    assert traj.inputs.min() < -0.045  # the unclipped variant does command reverse thrust


def _distance(traj, waypoint):
    return np.hypot(traj["north"] - waypoint[0], traj["east"] - waypoint[1])


@pytest.mark.slow
def test_r0_6_waypoint_10_m_ahead_and_the_steady_speed(sphere):
    # R0-6: within 1 m after 30.7 +- 2 s. The preset's added mass is the potential-flow
    # 1/2 rho Vol = 0.2886 kg (000.4 item 3); the paper's code uses (8/3)(b/2)^3 = 0.29996.
    # With the paper's value the port's 30.7 s and 32.8 s (< 0.1 m) come back to 0.05 s.
    traj = asim.simulate(
        sphere, 40.0, 0.01, controller=WaypointPD(sphere, [10.0, 0.0]), env=ENV_000
    )
    d = _distance(traj, (10.0, 0.0))
    assert 28.7 <= traj.time[np.argmax(d < 1.0)] <= 32.7
    a_paper = 8 / 3 * (0.965447154 / 2) ** 3
    papers = sphere.replace(M_A=jnp.diag(jnp.array([a_paper] * 3 + [0.0] * 3)))
    traj = asim.simulate(
        papers, 40.0, 0.01, controller=WaypointPD(papers, [10.0, 0.0]), env=ENV_000
    )
    d = _distance(traj, (10.0, 0.0))
    assert traj.time[np.argmax(d < 1.0)] == pytest.approx(30.7, abs=0.05)
    assert traj.time[np.argmax(d < 0.1)] == pytest.approx(32.8, abs=0.05)
    # Steady speed: facing the waypoint (dpsi = 0, scale 1) each thruster gives
    # T_base = k_p (u_c - u), below T_max, so 2 k_p (u_c - u) = 1/2 rho Vol^(2/3) C_D u^2:
    # u_ss = 0.4397 m/s. A waypoint 1 km ahead, 150 s (time constants 30 s at rest, 8 s
    # near u_ss): rel 1e-6.
    c = 0.5 * 1.225 * float(sphere.volume) ** (2 / 3) * 0.125
    u_ss = (-0.016 + math.sqrt(0.016**2 + 4 * c * 0.016)) / (2 * c)
    assert u_ss == pytest.approx(0.4397, abs=5e-5)
    traj = asim.simulate(
        sphere, 150.0, 0.01, controller=WaypointPD(sphere, [1e3, 0.0]), env=ENV_000
    )
    assert traj["u"][-1] == pytest.approx(u_ss, rel=1e-6)
    np.testing.assert_allclose(traj.inputs[-1], 0.008 * (1.0 - u_ss), rtol=1e-6)
    assert traj.inputs[-1][0] < 0.045  # not saturated


@pytest.mark.slow
def test_r0_7_waypoint_10_10_is_passed_then_circled(sphere):
    # R0-7: paper waypoint (10, 10) (y to the left) is NED (10, -10). The paper gets within
    # ~0.5 m, the port 0.77 m at 42.7 s (with A = 0.29996); target 0.5-0.9 m. Then the
    # airship turns back ("commanded to ~270 deg") and circles the waypoint: the paper yaw
    # keeps growing and the distance stays bounded.
    waypoint = (10.0, -10.0)
    traj = asim.simulate(sphere, 200.0, 0.01, controller=WaypointPD(sphere, waypoint), env=ENV_000)
    d = _distance(traj, waypoint)
    k = int(np.argmin(d[:6000]))
    assert 0.5 <= d[k] <= 0.9
    assert traj.time[k] == pytest.approx(42.7, abs=1.0)
    psi = paper_yaw_deg(traj)
    assert psi[500] == pytest.approx(45.0, abs=3.0)  # first the turn to 45 deg (R0-5)
    assert 225.0 <= psi[6000] <= 285.0  # "turns toward ~270 deg" (port: 230-255 by 50-60 s)
    after = psi[k + 500 :: 500]
    assert np.all(np.diff(after) > 0)  # circling: the yaw keeps growing
    assert psi[-1] - psi[6000] > 2 * 360.0
    assert d[k:].max() < 4.0


@pytest.mark.slow
def test_controllers_vmap_through_integrate(sphere):
    # simulate_batch takes no controller; integrate is the traceable core, so a batch of
    # closed-loop runs is jax.vmap over initial states, equal to single runs (atol 1e-12).
    pd = WaypointPD(sphere, [[5.0, 0.0], [5.0, 5.0]])
    inits = [asim.InitialState(euler=[0.0, 0.0, yaw]) for yaw in (0.0, 1.0, -2.0)]
    x0 = jnp.stack([s.to_state(sphere) for s in inits])
    run = jax.jit(
        jax.vmap(lambda x: asim.integrate(sphere, x, 1000, 0.01, env=ENV_000, controller=pd)[0])
    )
    xs = np.asarray(run(x0))
    for i, init in enumerate(inits):
        single = asim.simulate(sphere, 10.0, 0.01, initial=init, controller=pd, env=ENV_000)
        np.testing.assert_allclose(xs[i], single.states, atol=1e-12)
