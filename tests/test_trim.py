"""Trim (issue [E]): operating points checked by simulation, analytic balances and failures."""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.analysis import TrimError, TrimVariable, trim
from airshipsim.core.dynamics import mass_state

# The UETT tables use rho = 1.225 kg/m^3 and g = 9.8 m/s^2 (docs/papers 002.2): with them the
# preset is neutrally buoyant (B = W = 273.81 N).
UETT_ENV = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(9.8)
)
# Seed 000 is planar: no vertical equation (docs/papers 000.4), so gravity is off.
PLANAR = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
)


@pytest.fixture(scope="module")
def uett():
    return asim.build_model("uett")


STEADY_CHANNELS = ("u", "v", "w", "p", "q", "r", "phi", "theta", "altitude")


def _drift(model, result, env, duration, channels=STEADY_CHANNELS):
    traj = asim.simulate(
        model, duration, 0.01, initial=result.initial_state(model), inputs=result.u, env=env
    )
    assert traj.status.ok
    return traj, max(float(np.abs(traj[c] - traj[c][0]).max()) for c in channels)


@pytest.mark.slow
@pytest.mark.parametrize("airspeed", [2.0, 4.0, 6.0, 8.0, 10.0, 12.0])
def test_uett_trims_level_and_stays_there_for_60_s(uett, airspeed):
    """Issue [E]: level flight at 67 m from 2 to 12 m/s; the simulation holds it to 1e-6."""
    result = trim(uett, "level", airspeed=airspeed, altitude=67.0, env=UETT_ENV)
    assert result.success and result.residual_norm < 1e-9
    v_r = result.x[7:10]
    np.testing.assert_allclose(np.linalg.norm(v_r), airspeed, rtol=1e-12)
    assert abs(result.variables["theta"] - result.variables["alpha"]) < 1e-12  # level: gamma 0
    assert result.variables["thrust"] > 0
    _, drift = _drift(uett, result, UETT_ENV, 60.0)
    assert drift < 1e-6


@pytest.mark.slow
def test_uett_climb_and_turn_are_steady(uett):
    climb = trim(uett, "climb", airspeed=8.0, gamma=0.05, altitude=67.0, env=UETT_ENV)
    np.testing.assert_allclose(
        climb.variables["theta"] - climb.variables["alpha"], 0.05, atol=1e-12
    )
    traj, drift = _drift(uett, climb, UETT_ENV, 20.0, ("u", "v", "w", "p", "q", "r", "theta"))
    assert drift < 1e-8
    rate = np.gradient(traj["altitude"], traj.time)
    np.testing.assert_allclose(rate, 8.0 * np.sin(0.05), rtol=1e-9)
    turn = trim(uett, "turn", airspeed=8.0, turn_rate=0.05, altitude=67.0, env=UETT_ENV)
    # An airship heels outward in a turn: the side force that turns it acts at the hull, above
    # the CG, so the gondola swings out (to port in a right turn: phi > 0).
    assert turn.success and turn.variables["phi"] > 0 and turn.variables["rudder"] != 0
    traj, drift = _drift(uett, turn, UETT_ENV, 30.0)
    assert drift < 1e-8
    psi = np.unwrap(traj["psi"])
    np.testing.assert_allclose(np.gradient(psi, traj.time), 0.05, rtol=1e-8)


def test_level_trim_in_a_steady_wind_is_the_calm_trim(uett):
    """Galilean invariance: the air-relative operating point does not depend on the wind."""
    windy = asim.Environment(
        atmosphere=UETT_ENV.atmosphere,
        gravity=UETT_ENV.gravity,
        wind=asim.SteadyWind([3.0, -2.0, 0]),
    )
    calm = trim(uett, "level", airspeed=8.0, altitude=67.0, env=UETT_ENV)
    moving = trim(uett, "level", airspeed=8.0, altitude=67.0, env=windy)
    for name, value in calm.variables.items():
        assert abs(moving.variables[name] - value) < 1e-10, name
    v_wind_b = np.asarray(asim.frames.quat_to_dcm(moving.x[3:7])).T @ [3.0, -2.0, 0.0]
    np.testing.assert_allclose(moving.x[7:10] - v_wind_b, calm.x[7:10], atol=1e-10)


@pytest.mark.slow
def test_micro_sphere_thrust_balances_the_drag_law():
    """Seed 000: each thruster gives half of 1/2 rho Vol^(2/3) C_D V^2 (eq. 6-7), to 1e-12."""
    model = asim.build_model("micro_sphere")
    result = trim(model, "level", airspeed=0.8, env=PLANAR)
    drag = 0.5 * 1.225 * float(model.volume) ** (2 / 3) * 0.125 * 0.8**2
    for name in ("thrust_left", "thrust_right"):
        np.testing.assert_allclose(result.variables[name], drag / 2, rtol=1e-12)


def test_unreachable_airspeed_names_the_limit_and_the_largest_airspeed():
    """Beyond 2 T_max = drag: V_max = sqrt(4 T_max / (rho Vol^(2/3) C_D)) (bisection, 1e-4)."""
    model = asim.build_model("micro_sphere")
    v_max = np.sqrt(4 * 0.045 / (1.225 * float(model.volume) ** (2 / 3) * 0.125))
    with pytest.raises(TrimError, match=r"thrust limit 0.045 N reached") as info:
        trim(model, "level", airspeed=2.0, env=PLANAR)
    message = str(info.value)
    reported = float(message.rsplit("maximum level airspeed is ", 1)[1].split()[0])
    np.testing.assert_allclose(reported, v_max, rtol=1e-3)  # 4 digits, bisection to 1e-4
    assert not info.value.result.success
    assert info.value.result.active["thrust_left"] == "upper"


@pytest.mark.slow
def test_heading_only_inputs_cannot_trim_forward_flight(uett):
    with pytest.raises(TrimError, match=r"free variables \(rudder\) cannot balance u_dot"):
        trim(uett, "level", airspeed=8.0, altitude=67.0, env=UETT_ENV, free=["rudder"])


def test_contradictory_and_unknown_trim_settings(uett):
    with pytest.raises(ValueError, match="'thrust_port' is both fixed and free"):
        trim(uett, "level", airspeed=8.0, env=UETT_ENV, fixed={"thrust_port": 1.0})
    with pytest.raises(ValueError, match="'flaps' is neither an input"):
        trim(uett, "level", airspeed=8.0, env=UETT_ENV, free=["flaps"])
    with pytest.raises(ValueError, match="kind must be one of"):
        trim(uett, "cruise", airspeed=8.0)
    with pytest.raises(ValueError, match="needs an airspeed > 0"):
        trim(uett, "level", airspeed=0.0)  # (no airspeed at all: the cruise airspeed)
    # conditions a kind does not use are refused: a "level" trim with a flight-path angle
    # used to climb, a climb with a turn rate to fly straight, a hover to drop its airspeed
    for kind, bad in [("level", {"gamma": 0.1}), ("climb", {"gamma": 0.1, "turn_rate": 0.05}),
                      ("hover", {"airspeed": 2.0})]:  # fmt: skip
        with pytest.raises(ValueError, match=f"{kind} flight takes no"):
            trim(uett, kind, **{"airspeed": 8.0, **bad} if kind != "hover" else bad)
    # A zero-sideslip turn of a neutrally buoyant airship has no centripetal force: banking
    # tilts no net weight, so only the hull's side force at a sideslip could turn it.
    with pytest.raises(TrimError, match="cannot balance"):
        trim(
            uett,
            "turn",
            airspeed=8.0,
            turn_rate=0.05,
            env=UETT_ENV,
            free=["thrust", "elevator", "rudder"],
        )


@pytest.mark.slow
def test_heavy_quad_rotor_hover_has_the_analytic_rotor_speed():
    """mc500 hovers at 1000 m on its rotors, with the ballonets at the regulator's fill.

    The ballonets have breathed out (less air: the heaviness barely changes with altitude,
    which is what they are for); the rotors lift what is left, (m(h) - rho(h) V) g, and the
    simulation from the trim stays there (regulator, rotors and attitude all steady).
    """
    spec = asim.load_vehicle("mc500")
    # No fuel burn or leak, so that the hover is steady (trim is a snapshot of the mass).
    spec = dataclasses.replace(
        spec,
        tanks=(dataclasses.replace(spec.tanks[0], burn_rate=0.0),),
        pressure=dataclasses.replace(spec.pressure, helium_leak_rate=0.0),
    )
    model = asim.build_model(spec)
    result = trim(model, "hover", altitude=1000.0)
    x = result.x
    mass = float(model.mass) + float(np.sum(x[13:17] - np.asarray(model.initial_extra)))
    excess = (
        mass - float(asim.isa(1000.0 - float(model.r_b[2])).density) * float(model.volume)
    ) * 9.80665
    assert excess > 0
    speeds = np.array([result.variables[f"speed_{n}"] for n in ("front", "left", "back", "right")])
    # The rotors tilt with the attitude (theta ~ 1e-5 rad): their total lift is the excess
    # weight to cos(theta) ~ 1 - 1e-10. The CG lies 1.6e-5 m ahead of the centre of volume,
    # so the front rotor carries the weight's moment: f_front - f_back = m g (x_g - x_b) / 9 m
    # (arm of the '+' layout), to the relative size of the tilt terms (1e-3).
    thrust = 0.01571 * speeds**2
    np.testing.assert_allclose(np.sum(thrust), excess, rtol=1e-9)
    r_g = mass_state(0.0, jnp.asarray(x), jnp.asarray(result.u), model, asim.Environment()).r_g
    offset = float(r_g[0] - model.r_b[0])
    moment_share = mass * 9.80665 * offset / 9.0
    np.testing.assert_allclose(thrust[0] - thrust[2], moment_share, rtol=1e-3)
    np.testing.assert_allclose(thrust[1], thrust[3], atol=1e-8)  # solver tolerance [N]
    assert speeds[0] > speeds[2]
    _, drift = _drift(model, result, asim.Environment(), 10.0, ("u", "v", "w", "p", "q", "r"))
    assert drift < 1e-8


def test_trim_variable_groups_and_results(uett):
    """A user group (differential thrust) trims the yaw of a rudderless condition."""
    free = [
        "elevator",
        "thrust",
        TrimVariable("yaw", {"thrust_port": 1.0, "thrust_starboard": -1.0}),
    ]
    result = trim(uett, "level", airspeed=6.0, altitude=67.0, env=UETT_ENV, free=free)
    assert result.success
    assert abs(result.variables["yaw"]) < 1e-9  # symmetric flight: no differential thrust
    assert "thrust" in result.summary()
    state = result.initial_state(uett)
    np.testing.assert_allclose(state.velocity_b, result.x[7:10])


@pytest.mark.slow
def test_trim_takes_a_spec_or_a_preset_name_like_linearize():
    """docs/architecture.md: ``asim.trim(spec_or_model, ...)``; a name or a spec is built first."""
    by_model = asim.trim(asim.build_model("uett"), airspeed=8.3, altitude=67.0)
    for vehicle in ("uett", asim.load_vehicle("uett")):
        op = asim.trim(vehicle, airspeed=8.3, altitude=67.0)
        np.testing.assert_array_equal(np.asarray(op.x), np.asarray(by_model.x))


@pytest.mark.slow
def test_a_planar_model_trims_in_its_plane():
    """``ModelOptions(planar=True)`` (seed 000's x, y, psi; u, v, r): no pitch, roll or
    incidence is freed, so the trim is the full model's level one (1 m/s: same thrust, 1e-9
    relative) and 2 m/s, past the thrust limit, has none (before, a 64 deg pitch absorbed
    the drag in the zeroed w, p, q equations and was reported trimmed)."""
    env = asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
    )
    planar = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    full = asim.trim("micro_sphere", airspeed=1.0, altitude=10.0, env=env)
    op = asim.trim(planar, airspeed=1.0, altitude=10.0, env=env)
    np.testing.assert_allclose(np.asarray(op.u), np.asarray(full.u), rtol=1e-9)
    np.testing.assert_array_equal(np.asarray(op.x[3:7]), [1.0, 0.0, 0.0, 0.0])
    with pytest.raises(asim.TrimError, match="maximum level airspeed is 1.393 m/s"):
        asim.trim(planar, airspeed=2.0, altitude=10.0, env=env)
