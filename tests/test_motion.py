"""Simulated motion against independent answers: conservation laws, analytic frequencies,
frame independence, Galilean invariance and the motion of an air-like body in wind."""

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim import frames
from airshipsim.vehicle import Body
from vehicles import random_added_mass, vehicle

NO_GRAVITY = asim.Environment(gravity=asim.ConstantGravity(0.0))


def _energy_and_impulse(model, xs):
    M = np.asarray(model.mass_matrix)
    energy, linear, angular = [], [], []
    for x in xs:
        nu = x[7:13]
        R = np.asarray(frames.quat_to_dcm(jnp.asarray(x[3:7])))
        p = M @ nu  # Kirchhoff impulse about the body origin, body axes
        P_n = R @ p[:3]
        energy.append(0.5 * nu @ p)
        linear.append(P_n)
        angular.append(R @ p[3:] + np.cross(x[:3], P_n))  # about the NED origin
    return np.array(energy), np.array(linear), np.array(angular)


@pytest.mark.slow
def test_free_motion_in_ideal_fluid_conserves_energy_and_kirchhoff_impulse(rng):
    # Kirchhoff's equations (Lamb 1932 §124): no gravity, no damping, calm air. Kinetic
    # energy 0.5 nu^T (M_RB + M_A) nu and the NED impulse are constants of motion; the
    # issue asks for 1e-9 relative over 1000 s with the adaptive method.
    spec = vehicle(cg=(0.2, -0.1, 0.3), M_A=random_added_mass(rng, scale=2.0))
    model = asim.build_model(spec)
    init = asim.InitialState(
        position_n=[0, 0, -100.0],
        euler=[0.3, -0.2, 1.0],
        velocity_b=[2.0, -0.5, 0.7],
        rates_b=[0.3, -0.4, 0.25],
    )
    traj = asim.simulate(
        model,
        duration=1000.0,
        dt=10.0,
        initial=init,
        env=NO_GRAVITY,
        method="dopri8",
        rtol=1e-13,
        atol=1e-13,
    )
    assert traj.status.ok
    energy, linear, angular = _energy_and_impulse(model, traj.states)
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-9
    assert np.max(np.linalg.norm(linear - linear[0], axis=1)) < 1e-9 * np.linalg.norm(linear[0])
    assert np.max(np.linalg.norm(angular - angular[0], axis=1)) < 1e-9 * np.linalg.norm(angular[0])


def _oscillation_frequency(t, signal):
    """Angular frequency [rad/s] from the mean spacing of upward zero crossings."""
    s = signal - np.mean(signal)
    idx = np.where((s[:-1] < 0) & (s[1:] >= 0))[0]
    crossings = t[idx] - s[idx] * (t[idx + 1] - t[idx]) / (s[idx + 1] - s[idx])
    return 2 * np.pi / np.mean(np.diff(crossings))


@pytest.mark.slow
@pytest.mark.parametrize("axis", ["roll", "pitch"])
def test_small_oscillation_at_the_pendulum_frequency(axis, spheroid_model):
    # omega = sqrt(W BG / I_eff) (Fossen 2021, eq. 4.30). For a free body the rotation
    # drags the CG sideways, so I_eff is the rotational inertia about the CB (rigid +
    # added) less the surge/sway coupling: I_eff = M_rr - M_tr^2 / M_tt (Schur complement
    # of the linearized equations); this is the exact analytic value. Tolerance 0.5 %
    # (the issue); measured 7.6e-5 relative for roll and pitch at 2 deg.
    model = spheroid_model
    M = np.asarray(model.mass_matrix)
    W = float(model.mass) * 9.80665
    BG = float(model.r_g[2] - model.r_b[2])
    i_rot, i_tr = (3, 1) if axis == "roll" else (4, 0)
    I_eff = M[i_rot, i_rot] - M[i_tr, i_rot] ** 2 / M[i_tr, i_tr]
    omega_analytic = np.sqrt(W * BG / I_eff)
    euler = [np.deg2rad(2.0), 0, 0] if axis == "roll" else [0, np.deg2rad(2.0), 0]
    traj = asim.simulate(
        model,
        duration=120.0,
        dt=0.01,
        initial=asim.InitialState(position_n=[0, 0, 0.0], euler=euler),
    )
    angle = traj["phi"] if axis == "roll" else traj["theta"]
    omega = _oscillation_frequency(traj.time, angle)
    assert omega == pytest.approx(omega_analytic, rel=5e-3)
    # Without the coupling correction (plain I + added inertia) the period is different:
    # evidence that the test can see a wrong inertia.
    omega_plain = np.sqrt(W * BG / M[i_rot, i_rot])
    assert abs(omega / omega_plain - 1) > 2 * abs(omega / omega_analytic - 1)


@pytest.mark.slow
def test_changing_the_body_origin_gives_the_same_motion(rng):
    # Same physical vehicle about its centre of volume, its CG and its nose: the nose and a
    # point on the tail follow the same NED path to 1e-9 m (adaptive, tight tolerance).
    base = vehicle(
        mass=12.0,
        volume=11.0,
        cg=(-0.3, 0.05, 0.4),
        nose=(2.5, 0.0, 0.0),
        M_A=random_added_mass(rng),
        drag=(1.2, 0.05, (0.4, 0.0, 0.1)),
    )
    points = [np.array([2.5, 0.0, 0.0]), np.array([-2.5, 0.3, -0.2])]
    cv_state = dict(
        p=np.array([0.0, 0.0, -50.0]),
        euler=[0.1, 0.2, -0.3],
        v=np.array([3.0, 0.2, -0.4]),
        w=np.array([0.1, -0.05, 0.2]),
    )
    R = np.asarray(frames.euler_to_dcm(*cv_state["euler"]))
    paths = {}
    for origin in ("centre_of_volume", "cg", "nose"):
        spec = dataclasses.replace(base, body=Body(origin=origin))
        model = asim.build_model(spec)
        r = np.asarray(model.origin_datum) - np.array(base.envelope.centre)  # origin from CV
        init = asim.InitialState(
            position_n=cv_state["p"] + R @ r,
            euler=cv_state["euler"],
            velocity_b=cv_state["v"] + np.cross(cv_state["w"], r),
            rates_b=cv_state["w"],
        )
        traj = asim.simulate(
            model, 30.0, 0.5, initial=init, method="dopri8", rtol=1e-13, atol=1e-13
        )
        paths[origin] = [traj.point_position_n(p) for p in points]
    for origin in ("cg", "nose"):
        for a, b in zip(paths[origin], paths["centre_of_volume"], strict=True):
            np.testing.assert_allclose(a, b, atol=1e-9, rtol=0)


def _spinning_sphere():
    # Isotropic inertia and added mass, CG at the origin, no gravity: constant body rates,
    # the attitude turns about a fixed axis, the NED velocity is constant. Exact solution:
    # q(t) = q0 ⊗ exp(omega t / 2), p(t) = p0 + v_n t.
    M_A = np.diag([2.0, 2.0, 2.0, 0.0, 0.0, 0.0])
    spec = vehicle(mass=5.0, cg=(0, 0, 0), inertia=np.eye(3).tolist(), M_A=M_A)
    return asim.build_model(spec)


@pytest.mark.slow
def test_rk4_converges_with_order_four():
    model = _spinning_sphere()
    omega = np.array([0.9, -1.3, 1.7])
    init = asim.InitialState(position_n=[0, 0, -10.0], velocity_b=[1.0, 0.5, 0.0], rates_b=omega)
    angle = np.linalg.norm(omega) * 20.0
    axis = omega / np.linalg.norm(omega)
    q_exact = frames.quat_multiply(
        init.to_state(model)[3:7],
        jnp.concatenate([jnp.array([np.cos(angle / 2)]), np.sin(angle / 2) * axis]),
    )
    errors = []
    dts = [0.2, 0.1, 0.05]
    for dt in dts:
        traj = asim.simulate(model, 20.0, dt, initial=init, env=NO_GRAVITY)
        q = traj.states[-1, 3:7]
        errors.append(min(np.linalg.norm(q - q_exact), np.linalg.norm(q + q_exact)))
    slopes = np.diff(np.log(errors)) / np.diff(np.log(dts))
    # Classical RK4: slope 4 (Butcher 2016); 3.8..4.2 allows the pre-asymptotic range.
    assert np.all((slopes > 3.8) & (slopes < 4.2)), (errors, slopes)


def _time_varying_push(amplitude, omega):
    """A level body with diagonal M, CG at the origin, no gravity, pushed along x by
    F(t) = A sin(omega t): u(t) = u0 + A (1 - cos omega t) / (m omega) and
    x(t) = u0 t + A (t - sin(omega t) / omega) / (m omega), m = M_11 (rigid + added)."""
    spec = vehicle(mass=5.0, cg=(0, 0, 0), inertia=np.eye(3).tolist(), M_A=np.diag([1.0] * 6))

    def push(t, x, u):
        return jnp.array([amplitude * jnp.sin(omega * t), 0.0, 0.0, 0.0, 0.0, 0.0])

    model = asim.build_model(spec, extra_forces=[asim.ExternalWrench(push)])
    m = float(np.asarray(model.mass_matrix)[0, 0])
    return model, m


@pytest.mark.parametrize(("method", "order"), [("rk4", 4), ("euler", 1)])
def test_fixed_step_methods_keep_their_order_with_time_varying_forcing(method, order):
    """Each stage must see its own time: a forcing that varies in time (as gusts and
    turbulence do) gives the method's order only if it does. Slopes of log error against
    log dt over dt = 0.4, 0.2, 0.1 s on a 10-s run (omega = 1 rad/s): order +-0.25 allows
    the pre-asymptotic range (Butcher 2016); RK4 with its second stage at t instead of
    t + dt/2 falls to order 1 here."""
    amplitude, omega, u0, T = 3.0, 1.0, 0.5, 10.0
    model, m = _time_varying_push(amplitude, omega)
    x_exact = u0 * T + amplitude * (T - np.sin(omega * T) / omega) / (m * omega)
    init = asim.InitialState(position_n=[0, 0, -10.0], velocity_b=[u0, 0.0, 0.0])
    dts = [0.4, 0.2, 0.1]
    errors = []
    for dt in dts:
        traj = asim.simulate(model, T, dt, initial=init, env=NO_GRAVITY, method=method)
        errors.append(abs(float(traj.states[-1, 0]) - x_exact))
    slopes = np.diff(np.log(errors)) / np.diff(np.log(dts))
    assert np.all(np.abs(slopes - order) < 0.25), (errors, slopes)


@pytest.mark.slow
def test_rk4_agrees_with_the_adaptive_method(spheroid_model):
    # Second method: RK4 at dt = 0.01 s against Dormand-Prince at rtol 1e-11 over 60 s.
    init = asim.InitialState(
        position_n=[0, 0, -100.0],
        euler=[0.1, 0.2, 0.0],
        velocity_b=[2.0, 0.3, 0.1],
        rates_b=[0.05, -0.02, 0.03],
    )
    rk4 = asim.simulate(spheroid_model, 60.0, 0.01, initial=init)
    ref = asim.simulate(
        spheroid_model,
        60.0,
        0.01,
        initial=init,
        method="dopri5",
        rtol=1e-11,
        atol=1e-12,
        save_every=100,
    )
    # RK4's global error at dt = 0.01 s on motions of period ~10 s is O(1e-9): 1e-7 bound.
    np.testing.assert_allclose(rk4.states[::100], ref.states, atol=1e-7)


@pytest.mark.slow
def test_a_body_of_air_moves_with_any_uniform_unsteady_wind():
    # docs/theory.md: density and mass distribution of air (m = rho V, CG at CB) in a
    # spatially uniform, time-varying wind: it moves exactly with the air. Constant density
    # so that climbing with the air does not change rho.
    rho = 1.225
    spec = vehicle(mass=rho * 8.0, volume=8.0, cg=(0, 0, 0), M_A=np.diag([1.0, 6, 6, 0, 4, 4]))
    model = asim.build_model(spec)

    def gusty(t):
        return jnp.array([3.0 * jnp.sin(0.7 * t), 2.0 - jnp.cos(1.3 * t), 0.5 * jnp.sin(0.4 * t)])

    env = asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(density=rho), wind=asim.UniformWind(gusty)
    )
    init = asim.InitialState(position_n=[0, 0, -50.0], euler=[0.2, -0.1, 0.5])
    R0 = np.asarray(frames.euler_to_dcm(0.2, -0.1, 0.5))
    init = dataclasses.replace(init, velocity_b=tuple(R0.T @ np.asarray(gusty(0.0))))
    traj = asim.simulate(
        model, 20.0, 0.1, initial=init, env=env, method="dopri8", rtol=1e-12, atol=1e-12
    )
    v_n = np.array(
        [np.asarray(frames.quat_to_dcm(jnp.asarray(x[3:7]))) @ x[7:10] for x in traj.states]
    )
    v_wind = np.array([np.asarray(gusty(t)) for t in traj.time])
    np.testing.assert_allclose(v_n, v_wind, atol=1e-9)
    np.testing.assert_allclose(traj.states[:, 10:13], 0.0, atol=1e-9)
    # Switching the fluid-acceleration terms off makes the body lag the air: the test sees them.
    lazy = asim.build_model(spec, options=asim.ModelOptions(fluid_acceleration=False))
    lag = asim.simulate(
        lazy, 20.0, 0.1, initial=init, env=env, method="dopri8", rtol=1e-12, atol=1e-12
    )
    v_lag = np.array(
        [np.asarray(frames.quat_to_dcm(jnp.asarray(x[3:7]))) @ x[7:10] for x in lag.states]
    )
    assert np.max(np.abs(v_lag - v_wind)) > 0.1


@pytest.mark.slow
def test_a_body_of_air_follows_the_particle_path_of_a_steady_strain_field():
    # The spatial-gradient term of the wind the body meets, dv/dt + J p_dot (Thomasson 2000,
    # dynamics.py): in the steady irrotational strain v = G p, G = diag(0.1, -0.1, 0) [1/s],
    # a body of air released at the local air velocity moves as an air particle,
    # p(t) = expm(G t) p0 = (x0 e^{0.1 t}, y0 e^{-0.1 t}, z0), without rotating. Uniform
    # winds (above) have J = 0 and do not see the term. 1e-8 m over 20 s: dopri8 at 1e-12.
    rho = 1.225
    spec = vehicle(mass=rho * 8.0, volume=8.0, cg=(0, 0, 0), M_A=np.diag([1.0, 6, 6, 0, 4, 4]))
    model = asim.build_model(spec)
    G = np.diag([0.1, -0.1, 0.0])
    env = asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(density=rho),
        wind=asim.LinearShear([0.0, 0.0, 0.0], G),
    )
    p0 = np.array([2.0, 3.0, -50.0])
    init = asim.InitialState(position_n=p0, euler=[0.2, -0.1, 0.5])
    R0 = np.asarray(frames.euler_to_dcm(0.2, -0.1, 0.5))
    init = dataclasses.replace(init, velocity_b=tuple(R0.T @ (G @ p0)))

    def run(m):
        return asim.simulate(
            m, 20.0, 0.1, initial=init, env=env, method="dopri8", rtol=1e-12, atol=1e-12
        )

    traj = run(model)
    exact = p0 * np.exp(np.outer(traj.time, np.diag(G)))
    np.testing.assert_allclose(traj.states[:, :3], exact, atol=1e-8)
    np.testing.assert_allclose(traj.states[:, 10:13], 0.0, atol=1e-10)
    # Without the fluid-acceleration terms the body lags the accelerating air by metres.
    lazy = run(asim.build_model(spec, options=asim.ModelOptions(fluid_acceleration=False)))
    assert np.max(np.abs(lazy.states[:, :3] - exact)) > 1.0


@pytest.mark.slow
def test_galilean_invariance_in_steady_wind(spheroid_model):
    # Same air-relative initial condition with and without a steady horizontal wind: the
    # motion relative to the air is identical (position shifted by wind * t).
    wind_n = np.array([3.0, -4.0, 0.0])
    init = asim.InitialState(
        position_n=[0, 0, -100.0],
        euler=[0.1, 0.15, 0.4],
        velocity_b=[2.0, 0.1, 0.2],
        rates_b=[0.02, 0.0, 0.05],
    )
    still = asim.simulate(spheroid_model, 30.0, 0.01, initial=init)
    R0 = np.asarray(frames.euler_to_dcm(*init.euler))
    windy_init = dataclasses.replace(
        init, velocity_b=tuple(np.asarray(init.velocity_b) + R0.T @ wind_n)
    )
    windy = asim.simulate(
        spheroid_model,
        30.0,
        0.01,
        initial=windy_init,
        env=asim.Environment(wind=asim.SteadyWind(wind_n)),
    )
    shifted = windy.states[:, :3] - np.outer(windy.time, wind_n)
    np.testing.assert_allclose(shifted, still.states[:, :3], atol=1e-9)
    # Round-off (1e-16 relative) grows along the run; 1e-9 leaves room for it.
    np.testing.assert_allclose(windy.states[:, 3:7], still.states[:, 3:7], atol=1e-9)
    np.testing.assert_allclose(windy["airspeed"], still["airspeed"], atol=1e-10)
