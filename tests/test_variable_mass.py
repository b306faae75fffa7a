"""Varying mass: tanks, payload release, ballonets, gas leakage and moving masses (issue [D]).

Independent answers: the rocket equation, conservation of the momentum and angular momentum
of the vehicle plus the mass it has shed, the free-fall parabola of the system CG, the
ideal-gas ballonet fill of the US 1976 atmosphere (evaluated with ``isa`` and scipy, not with
the model's code), a static pitch equilibrium, and closed-form servo responses.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.optimize import brentq

import airshipsim as asim
from airshipsim.build.variable_mass import R_AIR
from airshipsim.core.dynamics import mass_state
from airshipsim.frames import quat_to_dcm
from airshipsim.vehicle.envelope import MOLAR_MASS, R_STAR

R_HE = R_STAR / MOLAR_MASS["helium"]
NO_GRAVITY = asim.Environment(gravity=asim.ConstantGravity(0.0))

ROCKET = """
name = "rocket"
[body]
origin = "datum"
[[masses]]
name = "structure"
mass = 100.0
position = [0.0, 0.0, 0.0]
inertia = [[20.0, 0, 0], [0, 30.0, 0], [0, 0, 40.0]]
[[tanks]]
name = "fuel"
position = [{tx}, {ty}, 0.0]
mass = 50.0
burn_rate = 1.0
exit_velocity = [{ex}, {ey}, 0.0]
"""


def _rocket(tx=0.0, ty=0.0, ex=0.0, ey=0.0):
    return asim.build_model(asim.load_vehicle_text(ROCKET.format(tx=tx, ty=ty, ex=ex, ey=ey)))


@pytest.mark.slow
def test_rocket_equation():
    """Mass leaving at c = 100 m/s backwards through the CG: u(t) = c ln(m0 / m(t))."""
    model = _rocket(ex=-100.0)
    traj = asim.simulate(model, 60.0, 0.01, env=NO_GRAVITY)
    t = traj.time
    m = 150.0 - np.minimum(t, 50.0)
    expected = 100.0 * np.log(150.0 / m)
    # RK4 at dt = 0.01 s on a smooth 1/m law: error ~1e-10 m/s; the tank runs dry at 50 s,
    # within one step of which the rate switches (one step of 1 kg/s at 100 m/s: <1e-2 m/s).
    before = t < 49.99
    np.testing.assert_allclose(traj["u"][before], expected[before], rtol=1e-9)
    np.testing.assert_allclose(traj["mass_fuel"][before], 50.0 - t[before], atol=1e-9)
    after = t > 50.01
    np.testing.assert_allclose(traj["u"][after], 100.0 * np.log(1.5), atol=1e-2)
    assert np.all(traj["mass_fuel"] >= -0.01)


@pytest.mark.slow
def test_mass_leaving_with_the_body_exerts_no_force():
    """Without a jet the paper's m' terms are cancelled by the momentum flux (seed 003 fix)."""
    model = _rocket(tx=1.0, ty=0.5)
    initial = asim.InitialState(velocity_b=(3.0, -1.0, 0.5), rates_b=(0.1, -0.2, 0.3))
    x0 = initial.to_state(model)
    u = jnp.zeros(model.n_inputs)
    tau = asim.wrenches(0.0, x0, u, model, NO_GRAVITY)
    assert float(jnp.linalg.norm(tau["mass_rate"])) > 1.0  # the paper's term alone is large
    np.testing.assert_allclose(tau["mass_rate"] + tau["momentum_flux"], 0.0, atol=1e-12)


def _momenta_n(model, traj):
    """Linear and angular momentum (about the NED origin) of the vehicle, NED axes."""
    lay = model.layout

    def one(t, x):
        ms = mass_state(t, x, jnp.zeros(model.n_inputs), model, NO_GRAVITY)
        h_b = ms.M_RB @ x[lay.slice("nu")]
        R = quat_to_dcm(x[lay.slice("q_nb")])
        P = R @ h_b[:3]
        return P, R @ h_b[3:] + jnp.cross(x[lay.slice("p_n")], P)

    P, H = jax.jit(jax.vmap(one))(jnp.asarray(traj.time), jnp.asarray(traj.states))
    return np.asarray(P), np.asarray(H)


def _trapezoid(y, t):
    return np.concatenate(
        [np.zeros((1, y.shape[1])), np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t)[:, None], axis=0)]
    )


@pytest.mark.slow
def test_momentum_balance_of_vehicle_and_shed_mass():
    """Off-centre tank with a sideways jet on a tumbling body, no external force.

    The vehicle's momentum plus that carried away by the exhaust (quadrature of
    ``mdot (v_point + v_exit)`` over the steps) stays at its initial value; each exhaust
    parcel flies free afterwards, so its momentum and angular momentum about a fixed point
    keep their values. Trapezoid quadrature at dt = 2 ms: error ~1e-6 of the momentum.
    """
    model = _rocket(tx=1.0, ty=0.5, ex=-20.0, ey=5.0)
    initial = asim.InitialState(velocity_b=(3.0, -1.0, 0.5), rates_b=(0.1, -0.2, 0.3))
    traj = asim.simulate(model, 4.0, 0.002, initial=initial, env=NO_GRAVITY)
    P, H = _momenta_n(model, traj)
    lay = model.layout
    r_tank = np.array([1.0, 0.5, 0.0])
    v_exit = np.array([-20.0, 5.0, 0.0])
    dP, dH = [], []
    for k in range(len(traj.time)):
        x = traj.states[k]
        R = np.asarray(quat_to_dcm(jnp.asarray(x[lay.slice("q_nb")])))
        nu = x[lay.slice("nu")]
        v_abs = R @ (nu[:3] + np.cross(nu[3:], r_tank) + v_exit)
        where = x[lay.slice("p_n")] + R @ r_tank
        dP.append(1.0 * v_abs)  # mdot_out = 1 kg/s
        dH.append(np.cross(where, 1.0 * v_abs))
    P_shed = _trapezoid(np.array(dP), traj.time)
    H_shed = _trapezoid(np.array(dH), traj.time)
    np.testing.assert_allclose(
        P + P_shed, np.broadcast_to(P[0], P.shape), atol=1e-6 * np.abs(P).max()
    )
    np.testing.assert_allclose(
        H + H_shed, np.broadcast_to(H[0], H.shape), atol=1e-6 * np.abs(H).max()
    )
    assert np.abs(P[-1] - P[0]).max() > 10.0  # the vehicle alone did change its momentum


MOVER = """
name = "mover"
[body]
origin = "datum"
[[masses]]
name = "structure"
mass = 20.0
position = [0.0, 0.0, 0.0]
inertia = [[2.0, 0, 0], [0, 3.0, 0], [0, 0, 4.0]]
[[moving_masses]]
name = "slider"
mass = 5.0
position = [0.5, 0.2, 0.1]
frequency = {w}
damping = 0.7
"""


@pytest.mark.slow
@pytest.mark.parametrize("frequency", [0.0, 4.0])
def test_moving_mass_does_not_move_the_system_cg_in_free_fall(frequency):
    """Internal forces cannot move the CG: it follows p0 + v0 t + g t^2 / 2 (to 1e-9 m).

    frequency 0: the mass coasts at constant relative speed; 4 rad/s: a servo step.
    """
    model = asim.build_model(asim.load_vehicle_text(MOVER.format(w=frequency)))
    initial = asim.InitialState(
        velocity_b=(1.0, 0.5, -2.0),
        rates_b=(0.3, -0.2, 0.4),
        extra={"slider_vx": -0.4, "slider_vz": 0.3},
    )
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("slider_dx_cmd")] = -0.8
    env = asim.Environment()
    traj = asim.simulate(model, 3.0, 0.001, initial=initial, inputs=u, env=env)
    lay = model.layout
    cg, v_cg = [], []
    for k in (0, len(traj.time) // 2, len(traj.time) - 1):
        x = jnp.asarray(traj.states[k])
        ms = mass_state(traj.time[k], x, jnp.asarray(u), model, env)
        R = quat_to_dcm(x[lay.slice("q_nb")])
        cg.append(np.asarray(x[lay.slice("p_n")] + R @ ms.r_g))
        h_b = ms.M_RB @ x[lay.slice("nu")]
        # the moving mass's own relative momentum m (d') adds to M_RB nu
        d_v = x[lay.slice("mass")][3:6]
        v_cg.append(np.asarray(R @ (h_b[:3] + 5.0 * d_v)) / float(ms.mass))
    g = np.array([0.0, 0.0, 9.80665])
    for k, t in zip(range(3), (0.0, 1.5, 3.0), strict=True):
        np.testing.assert_allclose(cg[k], cg[0] + v_cg[0] * t + 0.5 * g * t**2, atol=1e-9)
    assert traj["theta"].std() > 1e-3  # the body did react to the mass moving


@pytest.mark.slow
def test_moving_mass_servo_step_response():
    """Critically damped servo: d(t) = c (1 - (1 + w t) exp(-w t)) (to 1e-8 m, RK4 1 ms)."""
    text = MOVER.format(w=3.0).replace("damping = 0.7", "damping = 1.0")
    model = asim.build_model(asim.load_vehicle_text(text))
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("slider_dz_cmd")] = 0.25
    traj = asim.simulate(model, 2.0, 0.001, inputs=u, env=NO_GRAVITY)
    t = traj.time
    np.testing.assert_allclose(
        traj["slider_dz"], 0.25 * (1 - (1 + 3 * t) * np.exp(-3 * t)), atol=1e-8
    )


def test_input_driven_moving_mass_matches_servo():
    """Position, velocity and acceleration given as inputs reproduce the servo's wrench."""
    servo = asim.build_model(asim.load_vehicle_text(MOVER.format(w=2.0)))
    text = MOVER.format(w=2.0).replace("damping = 0.7", 'damping = 0.7\ndrive = "input"')
    driven = asim.build_model(asim.load_vehicle_text(text))
    d, v = np.array([0.1, -0.2, 0.05]), np.array([0.3, 0.1, -0.2])
    cmd = np.array([0.4, 0.0, -0.1])
    a = 4.0 * (cmd - d) - 2 * 0.7 * 2.0 * v
    initial = asim.InitialState(velocity_b=(1.0, 0.0, 0.2), rates_b=(0.2, 0.1, -0.3))
    names = ("slider_dx", "slider_dy", "slider_dz", "slider_vx", "slider_vy", "slider_vz")
    extra = dict(zip(names, (*d, *v), strict=True))
    xs = dataclasses.replace(initial, extra=extra).to_state(servo)
    xd = initial.to_state(driven)
    tau_s = asim.wrenches(0.0, xs, jnp.asarray(cmd), servo, NO_GRAVITY)
    tau_d = asim.wrenches(0.0, xd, jnp.asarray(np.concatenate([d, v, a])), driven, NO_GRAVITY)
    np.testing.assert_allclose(tau_s["moving_masses"], tau_d["moving_masses"], atol=1e-12)
    np.testing.assert_allclose(
        tau_s["coriolis_rigid_body"], tau_d["coriolis_rigid_body"], atol=1e-12
    )


BALLOON = """
name = "ballonet test hull"
[envelope]
shape = "prolate_spheroid"
length = 20.0
diameter = 5.0
gas = "helium"
[gas]
species = "helium"
superpressure = 300.0
[[masses]]
name = "structure"
mass = {structure}
position = [0.0, 0.0, 1.2]
inertia = [[60.0, 0, 0], [0, 900.0, 0], [0, 0, 900.0]]
[[ballonets]]
name = "fore"
position = [5.0, 0.0, 1.5]
volume_max = 30.0
fill_volume = 15.0
blower_flow = 1.0
valve_flow = 1.0
[[ballonets]]
name = "aft"
position = [-5.0, 0.0, 1.5]
volume_max = 30.0
fill_volume = 15.0
blower_flow = 1.0
valve_flow = 1.0
[pressure]
superpressure = 300.0
regulator_time_constant = {tau}
"""


def _balloon(structure, tau=0.2):
    return asim.build_model(asim.load_vehicle_text(BALLOON.format(structure=structure, tau=tau)))


def _drag(model, cd=0.05):
    area = float(model.volume) ** (2 / 3)
    return asim.QuadraticDrag(jnp.asarray(area), jnp.asarray(cd), jnp.zeros(3))


def _air_mass_at_constant_superpressure(h, m_gas, volume, dp=300.0):
    """Ballonet air [kg] that holds superpressure ``dp`` at the altitudes ``h`` (US 1976)."""
    air = asim.isa(np.asarray(h))
    p, T = np.asarray(air.pressure) + dp, np.asarray(air.temperature)
    v_gas = m_gas * R_HE * T / p
    return np.maximum(volume - v_gas, 0.0) * p / (R_AIR * T)


@pytest.mark.slow
def test_ballonets_follow_the_ideal_gas_law_and_empty_at_the_pressure_altitude():
    """A light airship climbs; the regulator vents the ballonets as the gas expands.

    The air mass follows the constant-superpressure fill of the US 1976 atmosphere within
    the regulator's lag, tau * |d m_air / dt| (tau = 0.2 s); the ballonets are empty where
    the gas fills the envelope, ``m_gas R_He T(h) / (p(h) + 300 Pa) = V`` (brentq on isa),
    within the distance climbed in two lag times.
    """
    spec_model = _balloon(0.0 + 240.0)
    model = asim.build_model(
        asim.load_vehicle_text(BALLOON.format(structure=240.0, tau=0.2)),
        extra_forces=[_drag(spec_model)],
    )
    m_gas = float(model.initial_extra[2])
    volume = float(model.volume)
    traj = asim.simulate(model, 400.0, 0.05, env=asim.Environment())
    h = traj["altitude"]
    m_air = traj["air_fore"] + traj["air_aft"]
    expected = _air_mass_at_constant_superpressure(h, m_gas, volume)
    rate = np.abs(np.gradient(expected, traj.time))
    full = expected > 0.5
    assert full.sum() > 1000 and (~full).sum() > 100  # it climbed through the pressure height
    np.testing.assert_array_less(np.abs(m_air - expected)[full], 2 * 0.2 * rate[full] + 1e-3)
    np.testing.assert_allclose(traj["superpressure"][full], 300.0, atol=40.0)
    h_p = brentq(
        lambda z: (
            m_gas * R_HE * float(asim.isa(z).temperature) / (float(asim.isa(z).pressure) + 300.0)
            - volume
        ),
        0.0,
        5000.0,
    )
    empty = h[np.argmax(m_air < 1e-6)]
    climb = np.abs(np.gradient(h, traj.time)).max()
    assert abs(empty - h_p) < 2 * 0.2 * climb + 1.0, (empty, h_p)
    # Above the pressure height the sealed gas alone sets the pressure (ideal gas, US 1976).
    above = h > h_p + 50
    assert above.sum() > 100
    residual = m_air[above]  # what the valves left (they shut at empty): a few grams
    assert np.abs(residual).max() < 0.01
    air_above = asim.isa(h[above])
    sealed = (m_gas * R_HE + residual * R_AIR) * np.asarray(
        air_above.temperature
    ) / volume - np.asarray(air_above.pressure)
    np.testing.assert_allclose(traj["superpressure"][above], sealed, rtol=1e-9)


@pytest.mark.slow
def test_fore_aft_transfer_pitches_the_nose_down():
    """Air blown into the fore ballonet and let out of the aft one moves the CG forward.

    The airship settles (pitch damped by an external -c q moment) at the static equilibrium
    with the CG below the CB: tan(theta) = -x_g / z_g (body origin at the CB), to 1e-4 rad.
    """
    probe = _balloon(240.0, tau=1.0)
    neutral = 240.0 + float(asim.isa(0.0).density) * float(probe.volume) - float(probe.mass)
    damper = asim.ExternalWrench(lambda t, x, u: jnp.zeros(6).at[4].set(-2000.0 * x[11]), "damper")
    model = asim.build_model(
        asim.load_vehicle_text(BALLOON.format(structure=neutral, tau=1.0)),
        extra_forces=[_drag(probe), damper],
    )
    names = model.input_names
    u = np.zeros((2, model.n_inputs))
    u[0, names.index("blower_fore")] = 0.05
    u[0, names.index("valve_aft")] = 0.05
    schedule = asim.InputSchedule([0.0, 30.0], u)
    traj = asim.simulate(model, 300.0, 0.05, inputs=schedule)
    assert traj["air_fore"][-1] > traj["air_fore"][0] + 1.0
    assert traj["air_aft"][-1] < traj["air_aft"][0] - 1.0
    assert traj["cg_x"][-1] > traj["cg_x"][0] + 0.05
    theta = traj["theta"][-1]
    assert theta < -0.01  # nose down
    np.testing.assert_allclose(theta, np.arctan(-traj["cg_x"][-1] / traj["cg_z"][-1]), atol=1e-4)


@pytest.mark.slow
def test_gas_leak_lowers_the_superpressure_as_the_ideal_gas_law_says():
    """No regulator, 1 g/s leak at rest at sea level: p = m_gas(t) R T / V + m_air R T / V."""
    text = BALLOON.format(structure=240.0, tau=1.0).replace(
        "superpressure = 300.0\nregulator", "helium_leak_rate = 0.001\nregulator"
    )
    text = text.replace("[pressure]\nsuperpressure = 300.0\n", "[pressure]\n")
    model = asim.build_model(asim.load_vehicle_text(text))
    x0 = asim.InitialState().to_state(model)
    traj = asim.simulate(model, 10.0, 0.1, env=asim.Environment())
    np.testing.assert_allclose(traj["gas_mass"], float(x0[15]) - 0.001 * traj.time, atol=1e-12)
    air = asim.isa(traj["altitude"][-1])
    m_air = float(x0[13] + x0[14])
    p = (traj["gas_mass"][-1] * R_HE + m_air * R_AIR) * float(air.temperature) / float(model.volume)
    np.testing.assert_allclose(traj["superpressure"][-1], p - float(air.pressure), rtol=1e-9)


PAYLOAD = """
name = "dropper"
[envelope]
shape = "sphere"
diameter = 4.0
gas_mass = 5.0
[added_mass]
method = "ellipsoid"
[[masses]]
name = "structure"
mass = {structure}
position = [0.0, 0.0, 0.5]
[[payloads]]
name = "sonde"
mass = 3.0
position = [0.0, 0.0, 2.0]
"""


@pytest.mark.slow
def test_payload_release_changes_the_heaviness_without_an_impulse():
    """Neutral with the payload; released at 1 s: w' = -m_p g / (m - m_p + A_33), w continuous."""
    volume = 4 / 3 * np.pi * 2.0**3
    rho = float(asim.isa(0.0).density)
    structure = rho * volume - 5.0 - 3.0
    model = asim.build_model(asim.load_vehicle_text(PAYLOAD.format(structure=structure)))
    u = np.zeros((2, 1))
    u[1, 0] = 1.0
    env = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(rho))
    traj = asim.simulate(model, 1.5, 0.01, inputs=asim.InputSchedule([0.0, 1.0], u), env=env)
    before = traj.time <= 1.0
    np.testing.assert_allclose(traj["w"][before], 0.0, atol=1e-12)
    A33 = float(model.M_A[2, 2])
    expected = -3.0 * 9.80665 / (float(model.mass) - 3.0 + A33)
    np.testing.assert_allclose(traj["w"][traj.time > 1.0][0], expected * 0.01, rtol=1e-6)
    np.testing.assert_allclose(traj["mass"][-1], float(model.mass) - 3.0, rtol=1e-12)


TANKER = """
name = "tanker"
[body]
origin = "datum"
[[masses]]
name = "structure"
mass = 10.0
position = [0.0, 0.0, 0.0]
inertia = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
[[thrusters]]
name = "main"
position = [0.0, 0.0, 0.0]
max_thrust = 10.0
[[tanks]]
name = "fuel"
position = [0.0, 0.0, 0.0]
mass = 0.1
sfc = 0.002
"""


@pytest.mark.slow
def test_dry_tank_cuts_the_thrust():
    """sfc 2 g/(N s) at 10 N drains 0.1 kg in 5 s; then no thrust and no more draining."""
    model = asim.build_model(asim.load_vehicle_text(TANKER))
    traj = asim.simulate(model, 8.0, 0.01, inputs=np.array([10.0]), env=NO_GRAVITY)
    wet = traj.time < 4.99
    np.testing.assert_allclose(traj["mass_fuel"][wet], 0.1 - 0.02 * traj.time[wet], atol=1e-12)
    late = traj.time > 5.02
    np.testing.assert_allclose(traj["thruster_main_X"][late], 0.0)
    assert np.ptp(traj["mass_fuel"][late]) == 0.0
    assert abs(traj["mass_fuel"][-1]) < 0.02 * 0.01 + 1e-12


def test_varying_mass_tables_round_trip_and_errors():
    spec = asim.load_vehicle_text(BALLOON.format(structure=240.0, tau=1.0))
    assert asim.load_vehicle_text(asim.dump_vehicle(spec)) == spec
    with pytest.raises(asim.VehicleFileError, match=r"tanks.fuel.*feeds.*'aft'"):
        asim.load_vehicle_text(TANKER + 'feeds = ["aft"]\n')
    big = BALLOON.format(structure=240.0, tau=1.0).replace(
        "volume_max = 30.0", "volume_max = 200.0"
    )
    with pytest.raises(asim.VehicleFileError, match="ballonets.*smaller than the envelope"):
        asim.load_vehicle_text(big)
    with pytest.raises(asim.VehicleFileError, match="fill_volume.*exceeds"):
        asim.load_vehicle_text(big.replace("fill_volume = 15.0", "fill_volume = 250.0"))
    with pytest.raises(ValueError, match="no state 'mass_water'"):
        asim.InitialState(extra={"mass_water": 1.0}).to_state(asim.build_model(spec))


@pytest.mark.slow
def test_varying_mass_rhs_is_differentiable():
    """The gradient of the climb rate with respect to the ballonet air is finite."""
    model = _balloon(240.0)
    x0 = asim.InitialState().to_state(model)

    def w_dot(m_fore):
        x = x0.at[13].set(m_fore)
        return asim.derivatives(0.0, x, jnp.zeros(model.n_inputs), model, asim.Environment())[9]

    g = jax.grad(w_dot)(x0[13])
    assert np.isfinite(g) and g > 0  # heavier: sinks faster (NED w down)
