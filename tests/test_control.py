"""Controllers: PID, holds, seed 000's PD waypoint law, user functions and LQR.

Every test names its source and tolerance. Reference answers are derived here by hand or
computed independently with NumPy / SciPy (transfer functions, matrix exponentials, the
Riccati equation solved on paper); the seed-000 targets are docs/papers 000.3.
"""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import scipy.linalg
import scipy.signal

import airshipsim as asim
from airshipsim.control import (
    EULER_STATE_NAMES,
    PID,
    AltitudeHold,
    Autopilot,
    FunctionController,
    HeadingHold,
    LQRController,
    ScheduledLQR,
    VelocityHold,
    WaypointPD,
    euler_error,
    euler_state,
    lqr_gain,
    wrap_angle,
)
from airshipsim.frames import euler_to_quat
from airshipsim.sim.trajectory import output_channels

# Seed 000 (docs/papers 000.2): planar flight with weight and buoyancy both off, rho = 1.225.
ENV_000 = asim.Environment(
    gravity=asim.ConstantGravity(0.0), atmosphere=asim.ConstantDensityAtmosphere(1.225)
)
PAIR = ("thrust_left", "thrust_right")
ARM = (5 / 12) / 3.28  # d [m], docs/papers 000.2
WRENCH_INPUTS = ("X", "Y", "Z", "L", "M", "N")


@pytest.fixture(scope="module")
def sphere(micro_sphere_model):
    return micro_sphere_model


@pytest.fixture(scope="module")
def actuated_spheroid():
    """The neutrally buoyant spheroid with a body wrench [N, N m] as its six inputs."""
    push = asim.ExternalWrench(lambda t, x, u: u[:6], name="actuator")
    return asim.build_model("spheroid", extra_forces=[push], input_names=WRENCH_INPUTS)


def run_pid(pid, references, dt, plant=None):
    """Closed (``plant``) or open loop of ``PID.update``, sample by sample (``lax.scan``).

    ``references`` are ``r_k``; the error is ``r_k - y_k`` with ``y_{k+1} = plant(y_k, u_k)``
    (``y = 0`` without a plant). Returns ``y_k`` (t = k dt), the outputs and the integrals.
    """

    def sample(carry, r):
        state, y = carry
        state, out = pid.update(state, r - y, y, dt)
        y_next = y if plant is None else plant(y, out)
        return (state, y_next), (y, out, state.integral)

    carry = (pid.init(0.0, 0.0), jnp.zeros(()))
    _, history = jax.lax.scan(sample, carry, jnp.asarray(references, dtype=float))
    return tuple(np.asarray(a) for a in history)


# --- PID --------------------------------------------------------------------------------------


def test_pid_step_response_equals_the_discrete_closed_loop_transfer_function():
    # First-order plant tau y' = -y + b u under zero-order hold: y+ = a y + b (1 - a) u,
    # a = exp(-h / tau), G(z) = b (1 - a) / (z - a). The PID of pid.py in z:
    # C(z) = kp + ki h / (z - 1) + kd (z - 1) / ((T_f + h) z - T_f). The step response of
    # C G / (1 + C G) by scipy.signal.lfilter is an independent evaluation of the same
    # difference equations: rtol 1e-9 (round-off of two summation orders, stable loop).
    tau, b, h = 2.0, 0.5, 0.05
    kp, ki, kd, t_f = 2.0, 1.0, 0.3, 0.1
    a = math.exp(-h / tau)
    pid = PID(kp=kp, ki=ki, kd=kd, derivative_time_constant=t_f)
    n = 800
    y, _, _ = run_pid(pid, np.ones(n), h, plant=lambda y, u: a * y + b * (1 - a) * u)
    den_c = np.polymul([1.0, -1.0], [t_f + h, -t_f])
    num_c = kp * den_c + np.polyadd(ki * h * np.array([t_f + h, -t_f]), kd * np.array([1, -2, 1]))
    num = np.polymul(num_c, [b * (1 - a)])
    den = np.polyadd(np.polymul(den_c, [1.0, -a]), num)
    assert np.all(np.abs(np.roots(den)) < 1)  # the reference loop is stable
    num = np.concatenate([np.zeros(len(den) - len(num)), num])
    y_ref = scipy.signal.lfilter(num, den, np.ones(n))
    np.testing.assert_allclose(y, y_ref, rtol=1e-9, atol=1e-12)
    # Integral action, no steady error; slowest pole |z| = 0.9772 (-0.46 /s): 1e-6 at 40 s.
    assert y[-1] == pytest.approx(1.0, abs=1e-6)


def test_derivative_filter_step_and_frequency_response():
    # D(z) = kd (z - 1) / ((T_f + h) z - T_f) (backward difference of kd s / (1 + T_f s)).
    kd, t_f, h = 1.0, 0.2, 1e-3
    pid = PID(kd=kd, derivative_time_constant=t_f)
    # Unit step in the error at k = 0: D_k = kd / (T_f + h) (T_f / (T_f + h))^k exactly
    # (rtol 1e-12, same recursion), which tends to the continuous kd / T_f exp(-t / T_f).
    n = 600
    _, out, _ = run_pid(pid, np.ones(n), h)
    k = np.arange(n)
    np.testing.assert_allclose(out, kd / (t_f + h) * (t_f / (t_f + h)) ** k, rtol=1e-12)
    # Continuous limit: relative error of order h / T_f = 0.5 % (backward Euler), here 2 %.
    np.testing.assert_allclose(out, kd / t_f * np.exp(-(k + 1) * h / t_f), rtol=2e-2)
    # Sinusoid: after the transient (a^k = 4e-9 at k = 4000) the output is |H| sin(w t + arg H)
    # with H = D(exp(j w h)): fitted amplitude and phase to 1e-7. The continuous
    # kd j w / (1 + j w T_f) agrees to within w h (backward-Euler map s ~ (1 - 1/z) / h).
    for w in (0.5, 5.0, 50.0):
        n = 4000 + int(4 * math.pi / (w * h))
        _, out, _ = run_pid(pid, np.sin(w * h * np.arange(n)), h)
        t = np.arange(n)[4000:] * h
        basis = np.stack([np.sin(w * t), np.cos(w * t)], axis=1)
        (c_sin, c_cos), *_ = np.linalg.lstsq(basis, out[4000:], rcond=None)
        z = np.exp(1j * w * h)
        H = kd * (z - 1) / ((t_f + h) * z - t_f)
        assert c_sin + 1j * c_cos == pytest.approx(H, rel=1e-7)
        assert abs(H - kd * 1j * w / (1 + 1j * w * t_f)) <= w * h * abs(H)
    # Low frequency: a differentiator (|H| ~ kd w); high: the filter caps it at kd / T_f.


def test_anti_windup_keeps_the_integral_bounded_and_recovers_fast():
    # PI (kp 1, ki 2, T_i = 0.5 s) on y' = -y + u, |u| <= 1. The set point 2 is out of reach
    # (y <= 1) for 10 s, then drops to 0.5. Without anti-windup the integral winds up to
    # about ki (2 - 1) 10 s = 20 and the output stays saturated until it unwinds at
    # ki (0.5 - y) ~ -1 /s: recovery ~20 s after the drop. With anti-windup the recovery is
    # the unsaturated loop's (s^2 + 2 s + 2: zeta 0.71, w_n 1.41, 2 % settling ~4 / (zeta
    # w_n) = 4 s). Back-calculation with T_t = T_i holds I at the equilibrium of
    # ki e + (out - v) / T_t = 0, i.e. v = 1 + ki T_t e, I = v - kp e = 1 exactly.
    h, a, n = 0.01, math.exp(-0.01), 6000
    t = np.arange(n) * h

    def recovery(mode):
        pid = PID(kp=1.0, ki=2.0, output_min=-1.0, output_max=1.0, anti_windup=mode)
        reference = np.where(t < 10.0, 2.0, 0.5)
        y, out, integral = run_pid(pid, reference, h, plant=lambda y, u: a * y + (1 - a) * u)
        outside = (np.abs(y - 0.5) >= 0.02) | (t <= 10.0)
        return t[np.nonzero(outside)[0].max()] - 10.0, integral, out

    slow, wound, _ = recovery("none")
    assert 15.0 < slow < 30.0
    assert wound.max() > 15.0
    for mode in ("back_calculation", "conditional"):
        fast, integral, out = recovery(mode)
        assert fast < 5.0
        assert np.all(np.abs(out) <= 1.0)
    fast, integral, _ = recovery("back_calculation")
    assert integral[500:1000].max() == pytest.approx(1.0, abs=1e-6)  # I = out_max, derived
    _, integral, _ = recovery("conditional")
    assert integral.max() < 1.0  # frozen below the limit while saturated


def test_pid_derivative_on_measurement_has_no_kick_and_angles_wrap():
    # A set-point step moves the error but not the measurement: with derivative on
    # measurement the first output is kp e only (exact).
    pid = PID(kp=2.0, kd=5.0, derivative_on_measurement=True)
    state = pid.init(error=0.0, measurement=0.0)
    _, out = pid.update(state, 1.0, 0.0, 0.1)
    assert float(out) == 2.0
    _, kick = PID(kp=2.0, kd=5.0).update(PID(kp=2.0, kd=5.0).init(), 1.0, 0.0, 0.1)
    assert float(kick) == pytest.approx(2.0 + 5.0 / 0.1, rel=1e-15)
    # An angle crossing 180 deg: the change is +2 deg, not -358 deg (kd change / dt, rtol 1e-12).
    pid = PID(kd=1.0, derivative_on_measurement=True, angle=True)
    state = pid.init(measurement=math.radians(179.0))
    _, out = pid.update(state, 0.0, math.radians(-179.0), 0.1)
    assert float(out) == pytest.approx(-math.radians(2.0) / 0.1, rel=1e-12)
    with pytest.raises(ValueError, match="anti_windup"):
        PID(anti_windup="clamp")


# --- holds and autopilot ----------------------------------------------------------------------


def test_heading_error_wraps_from_350_to_10_deg(sphere):
    # The brief's case: from 350 deg to 10 deg the error is +20 deg (1e-12 rad).
    x = asim.InitialState(euler=[0.0, 0.0, math.radians(350.0)]).to_state(sphere)
    hold = HeadingHold(sphere, PID(kp=1.0), "thrust_left", math.radians(10.0))
    error, psi = hold.measure(0.0, x)
    assert float(error) == pytest.approx(math.radians(20.0), abs=1e-12)
    assert float(wrap_angle(math.radians(-190.0))) == pytest.approx(math.radians(170.0))
    # Eq. 12 uses dpsi = wrap(psi - psi_c): -20 deg for a waypoint at a bearing of 10 deg.
    pd = WaypointPD(sphere, [math.cos(math.radians(10.0)), math.sin(math.radians(10.0))])
    dpsi = pd.heading_error(jnp.zeros(2), psi, pd.waypoints[0])
    assert float(dpsi) == pytest.approx(math.radians(-20.0), abs=1e-12)
    assert hold.pid.angle  # the hold differentiates a wrapped heading


@pytest.mark.slow
def test_speed_and_heading_holds_on_the_thruster_pair(sphere):
    # Autopilot = VelocityHold (PI, total thrust split equally) + HeadingHold (PID, yaw
    # moment split 1 / (2 d), -1 / (2 d)) on micro_sphere. Integral action removes the
    # steady errors; at steady state each thruster gives half the drag of eq. (6):
    # T = 1/4 rho Vol^(2/3) C_D u^2. Slowest linearized mode: heading integrator ~ -0.1 /s,
    # so after 150 s the residuals are below 1e-4 (measured 1e-6).
    speed = VelocityHold(sphere, PID(kp=0.2, ki=0.05, output_min=0.0, output_max=0.09), PAIR, 0.3)
    gains = {"thrust_left": 1 / (2 * ARM), "thrust_right": -1 / (2 * ARM)}
    heading = HeadingHold(
        sphere, PID(kp=0.01, ki=0.001, kd=0.02, output_min=-0.0114, output_max=0.0114), gains, 1.5
    )
    traj = asim.simulate(
        sphere, 150.0, 0.01, controller=Autopilot([speed, heading], [0.0, 0.0]), env=ENV_000
    )
    assert traj["u"][-1] == pytest.approx(0.3, abs=1e-4)
    assert traj["psi"][-1] == pytest.approx(1.5, abs=1e-4)
    drag_each = 0.25 * 1.225 * float(sphere.volume) ** (2 / 3) * 0.125 * 0.3**2
    np.testing.assert_allclose(traj.inputs[-1], drag_each, rtol=1e-3)
    with pytest.raises(ValueError, match="dt"):
        Autopilot([speed, VelocityHold(sphere, PID(kp=1.0), PAIR, 0.3, dt=0.1)], [0.0, 0.0])
    with pytest.raises(ValueError, match="thrust_left"):
        VelocityHold(sphere, PID(kp=1.0), "thrust_middle", 0.3)


@pytest.mark.slow
def test_altitude_hold_finds_the_heaviness(actuated_spheroid):
    # A 1 % heavy spheroid, gravity on, altitude PID -> body Z force (gain -1: up). At
    # steady state the integral supplies the heaviness W - B at the set altitude exactly
    # (asim.heaviness); PID gains place a triple pole at -0.3 /s for the 75 kg heave mass,
    # so 120 s leave ~1e-8 of the error; tolerances 1e-4 m and rel 1e-5 (measured 1e-9).
    heavy = actuated_spheroid.replace(mass=actuated_spheroid.mass * 1.01)
    hold = AltitudeHold(
        heavy,
        PID(kp=20.25, ki=2.025, kd=67.5, derivative_time_constant=0.5),
        {"Z": -1.0},
        5.0,
    )
    traj = asim.simulate(heavy, 120.0, 0.01, controller=hold, env=asim.Environment())
    assert traj["altitude"][-1] == pytest.approx(5.0, abs=1e-4)
    w_minus_b = float(asim.heaviness(heavy, 5.0, asim.Environment()))
    assert -traj.inputs[-1][2] == pytest.approx(w_minus_b, rel=1e-5)
    np.testing.assert_allclose(np.delete(traj.inputs[-1], 2), 0.0, atol=1e-15)


def test_velocity_hold_measures_airspeed_in_wind(sphere):
    # With env the hold measures u relative to the air, as traj["airspeed"] does: flying
    # north at 0.5 m/s into a 0.2 m/s headwind (air moving south) the air-relative u is 0.7.
    env = asim.Environment(wind=asim.SteadyWind([-0.2, 0.0, 0.0]))
    x = asim.InitialState(velocity_b=[0.5, 0.0, 0.0]).to_state(sphere)
    air = VelocityHold(sphere, PID(kp=1.0), PAIR, 1.0, env=env)
    ground = VelocityHold(sphere, PID(kp=1.0), PAIR, 1.0)
    assert float(air.measure(0.0, x)[1]) == pytest.approx(0.7, abs=1e-15)
    assert float(ground.measure(0.0, x)[1]) == pytest.approx(0.5, abs=1e-15)
    speed = output_channels(0.0, x, jnp.zeros(2), sphere, env)["airspeed"]
    assert float(speed) == pytest.approx(0.7, abs=1e-15)


# --- FunctionController -----------------------------------------------------------------------


@pytest.mark.slow
def test_function_controller_equals_the_built_in_hold(sphere):
    # A P and a PI speed hold written as plain functions give the trajectories of
    # VelocityHold (same arithmetic up to ordering: atol 1e-12 m, m/s).
    init = asim.InitialState(velocity_b=[0.1, 0.0, 0.0])

    def run(controller):
        return asim.simulate(sphere, 20.0, 0.01, initial=init, controller=controller, env=ENV_000)

    p_law = lambda t, x, p: jnp.full(2, 0.5 * p["k"] * (p["ref"] - x[7]))
    user = run(FunctionController(p_law, params={"k": 0.05, "ref": 0.4}))
    built = run(VelocityHold(sphere, PID(kp=0.05), PAIR, 0.4))
    np.testing.assert_allclose(user.states, built.states, rtol=0, atol=1e-12)

    def pi_law(integral, t, x):
        error = 0.4 - x[7]
        return integral + 0.02 * 0.01 * error, jnp.full(2, 0.5 * (0.05 * error + integral))

    user = run(FunctionController(pi_law, initial_state=jnp.zeros(())))
    built = run(VelocityHold(sphere, PID(kp=0.05, ki=0.02, anti_windup="none"), PAIR, 0.4))
    np.testing.assert_allclose(user.states, built.states, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="stateless"):
        FunctionController(pi_law, params={"k": 1.0}, initial_state=0.0)


# --- LQR ------------------------------------------------------------------------------------


def test_lqr_gain_of_the_double_integrator():
    # x'' = u. Riccati by hand: with Q = diag(1, 0), R = 1: p12 = 1, p22 = sqrt(2), so
    # K = [1, sqrt(2)]; with Q = I: p22^2 = 2 p12 + 1 = 3, K = [1, sqrt(3)]. rtol 1e-10.
    A, B = [[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]]
    np.testing.assert_allclose(
        lqr_gain(A, B, np.diag([1.0, 0.0]), 1.0), [[1.0, 2**0.5]], rtol=1e-10
    )
    np.testing.assert_allclose(lqr_gain(A, B, np.eye(2), [[1.0]]), [[1.0, 3**0.5]], rtol=1e-10)
    with pytest.raises(ValueError, match="stabiliz"):
        lqr_gain(np.diag([1.0, 0.0]), [[0.0], [1.0]], np.eye(2), 1.0)  # unstable, no input
    with pytest.raises(ValueError, match="symmetric"):
        lqr_gain(A, B, [[1.0, 1.0], [0.0, 1.0]], 1.0)
    with pytest.raises(ValueError, match="B must"):
        lqr_gain(A, [[1.0, 0.0]], np.eye(2), 1.0)


def euler_linearization(model, env, z_op, u_op):
    """A, B of the Euler-form dynamics z' = J(x) f(x(z), u) by forward-mode autodiff (a
    stand-in for the linearize module, which is written separately)."""

    def f(z, u):
        x = jnp.concatenate([z[:3], euler_to_quat(*z[3:6]), z[6:]])
        x_dot = asim.derivatives(0.0, x, u, model, env)
        return jax.jvp(euler_state, (x,), (x_dot,))[1]

    z_op, u_op = jnp.asarray(z_op), jnp.asarray(u_op)
    A, B = (np.asarray(jax.jacfwd(f, i)(z_op, u_op)) for i in (0, 1))
    return A, B, np.asarray(f(z_op, u_op))


def euler_history(traj):
    return np.stack([traj[name] for name in EULER_STATE_NAMES], axis=1)


def hover_design(model):
    """Hover LQR of the actuated spheroid with Bryson weights (0.1 m, 0.05 rad, 0.1 m/s,
    0.05 rad/s, 10 N / N m); the trim input cancels the residual heaviness."""
    env = asim.Environment()
    A, B, residual = euler_linearization(model, env, np.zeros(12), np.zeros(6))
    u_op = -np.linalg.lstsq(B, residual, rcond=None)[0]  # the input is affine: exact trim
    Q = np.diag([100.0] * 3 + [400.0] * 3 + [100.0] * 3 + [400.0] * 3)
    return A, B, Q, np.eye(6) / 100.0, u_op, env


@pytest.mark.slow
def test_lqr_holds_position_and_attitude_of_the_hovering_spheroid(actuated_spheroid):
    model = actuated_spheroid
    A, B, Q, R, u_op, env = hover_design(model)
    K = lqr_gain(A, B, Q, R)
    ctrl = LQRController(K, np.zeros(12), u_op)
    # Large offset (2 m, 30 deg yaw): converges; slowest closed-loop pole -0.45 /s, so
    # after 60 s the state is below e^-27 of the offset; test 1e-9.
    offset = dict(position_n=[2.0, -1.0, 0.5], euler=np.radians([5.0, -3.0, 30.0]).tolist())
    init = asim.InitialState(**offset, velocity_b=[0.2, 0.0, 0.0])
    z = euler_history(asim.simulate(model, 60.0, 0.01, initial=init, controller=ctrl, env=env))
    assert np.abs(z[-1]).max() < 1e-9
    # Small offsets: the simulation equals the sampled-data linear loop z+ = Phi z - Gamma K z
    # (zero-order hold over 0.01 s, from expm) up to the second-order terms: the error over
    # the offset scales with its size (measured 2.2e-4 at 1e-3, 2.2e-3 at 1e-2).
    h = 0.01
    aug = scipy.linalg.expm(np.block([[A, B], [np.zeros((6, 18))]]) * h)
    phi, gamma = aug[:12, :12], aug[:12, 12:]
    errors = []
    for eps in (1e-3, 1e-2):
        small = asim.InitialState(
            position_n=(eps * np.array([2.0, -1.0, 0.5])).tolist(),
            euler=(eps * np.radians([5.0, -3.0, 30.0])).tolist(),
            velocity_b=[0.2 * eps, 0.0, 0.0],
        )
        z = euler_history(asim.simulate(model, 20.0, h, initial=small, controller=ctrl, env=env))
        z_lin = [z[0]]
        for _ in range(len(z) - 1):
            z_lin.append((phi - gamma @ K) @ z_lin[-1])
        errors.append(np.abs(z - np.array(z_lin)).max() / np.abs(z[0]).max())
    assert errors[0] < 1e-3
    assert errors[1] / errors[0] == pytest.approx(10.0, rel=0.2)


@pytest.mark.slow
def test_lqr_on_a_subset_of_states_ignores_position(actuated_spheroid):
    # Attitude and velocity feedback only (9 states, position excluded): the velocities
    # and angles go to zero (slowest pole -0.45 /s: below 1e-4 after 30 s), the position
    # stays wherever the transient left it. The start is at the neutral altitude: below it,
    # the buoyancy gradient, which the design leaves out with "down", would make the
    # airship creep up against the w feedback alone (a time constant of hours).
    model = actuated_spheroid
    A, B, Q, R, u_op, env = hover_design(model)
    names = ["phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    idx = [EULER_STATE_NAMES.index(n) for n in names]
    K = lqr_gain(A[np.ix_(idx, idx)], B[idx], Q[np.ix_(idx, idx)], R)
    ctrl = LQRController(K, np.zeros(12), u_op, state_indices=names)
    init = asim.InitialState(
        position_n=[2.0, -1.0, 0.0], euler=np.radians([5.0, -3.0, 30.0]).tolist()
    )
    z = euler_history(asim.simulate(model, 30.0, 0.01, initial=init, controller=ctrl, env=env))
    assert np.abs(z[-1, 3:]).max() < 1e-4
    assert z[-1, 0] == pytest.approx(2.0, abs=0.5)  # not pulled back to the origin
    with pytest.raises(ValueError, match="shape"):
        LQRController(K[:, :4], np.zeros(12), u_op, state_indices=names)


def test_euler_state_and_wrapped_error():
    # euler_state = [p_n, quat_to_euler(q), nu, extra]; the yaw error from 179 to -179 deg
    # is +2 deg (wrapped), and the extra states pass through (exact up to 1e-15).
    q = euler_to_quat(0.1, -0.2, math.radians(-179.0))
    x = jnp.concatenate([jnp.array([1.0, 2.0, 3.0]), q, jnp.arange(6.0), jnp.array([7.0])])
    z = np.asarray(euler_state(x))
    np.testing.assert_allclose(z[3:6], [0.1, -0.2, math.radians(-179.0)], atol=1e-15)
    np.testing.assert_allclose(z[[0, 1, 2, 6, 7, 8, 9, 10, 11, 12]], [1, 2, 3, 0, 1, 2, 3, 4, 5, 7])
    z_op = jnp.zeros(13).at[5].set(math.radians(179.0))
    assert float(euler_error(z, z_op)[5]) == pytest.approx(math.radians(2.0), abs=1e-12)


def test_scheduled_lqr_interpolates_linearly_and_clamps(actuated_spheroid, rng):
    # Exact at the design points, linear between (rel 1e-14), held outside.
    speeds = np.array([1.0, 3.0, 6.0])
    gains, z_ops, u_ops = (
        rng.normal(size=(3, 6, 12)),
        rng.normal(size=(3, 12)),
        rng.normal(size=(3, 6)),
    )
    sched = ScheduledLQR(speeds, gains, z_ops, u_ops)
    for i, v in enumerate(speeds):
        for got, want in zip(sched.schedule(v), (gains[i], z_ops[i], u_ops[i]), strict=True):
            np.testing.assert_allclose(got, want, rtol=1e-14)
    for v, i, w in ((2.5, 0, 0.75), (4.2, 1, 0.4)):
        for got, table in zip(sched.schedule(v), (gains, z_ops, u_ops), strict=True):
            np.testing.assert_allclose(got, (1 - w) * table[i] + w * table[i + 1], rtol=1e-13)
    for v, i in ((0.0, 0), (-1.0, 0), (10.0, 2)):
        np.testing.assert_allclose(sched.schedule(v)[0], gains[i], rtol=1e-15)
    # Airspeed: with env, the norm of the air-relative velocity (traj["airspeed"]).
    env = asim.Environment(wind=asim.SteadyWind([1.0, -2.0, 0.5]))
    air = ScheduledLQR(speeds, gains, z_ops, u_ops, model=actuated_spheroid, env=env)
    x = asim.InitialState(euler=[0.1, 0.2, 0.3], velocity_b=[3.0, 0.5, -0.2]).to_state(
        actuated_spheroid
    )
    channel = output_channels(0.0, x, jnp.zeros(6), actuated_spheroid, env)["airspeed"]
    assert float(air.airspeed(0.0, x)) == pytest.approx(float(channel), rel=1e-14)
    assert float(sched.airspeed(0.0, x)) == pytest.approx(math.sqrt(9.29), rel=1e-14)
    with pytest.raises(ValueError, match="increasing"):
        ScheduledLQR([1.0, 1.0], gains[:2], z_ops[:2], u_ops[:2])


@pytest.mark.slow
def test_scheduled_lqr_with_equal_points_flies_like_lqr(actuated_spheroid):
    # Two design points with the same design are the fixed-gain controller (atol 1e-12).
    A, B, Q, R, u_op, env = hover_design(actuated_spheroid)
    K = lqr_gain(A, B, Q, R)
    sched = ScheduledLQR([0.0, 5.0], [K, K], np.zeros((2, 12)), [u_op, u_op])
    init = asim.InitialState(position_n=[1.0, 0.0, 0.0], velocity_b=[0.3, 0.0, 0.0])
    runs = [
        asim.simulate(actuated_spheroid, 10.0, 0.01, initial=init, controller=c, env=env)
        for c in (sched, LQRController(K, np.zeros(12), u_op))
    ]
    np.testing.assert_allclose(runs[0].states, runs[1].states, rtol=0, atol=1e-12)
