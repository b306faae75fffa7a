"""Thrusters and rotors from the vehicle file: inputs, wrenches, combined with surfaces."""

import numpy as np
import pytest

import airshipsim as asim
from test_hull_fin import HULL_FINS

PROPELLED = (
    HULL_FINS
    + """
[[thrusters]]
name = "port"
position = [-0.4, -1.3, 1.1]
mass = 1.0
max_thrust = 30.0
reverse_gain = 0.5
vector_axis = [0.0, 1.0, 0.0]
vector_limits_deg = [-30.0, 90.0]
[[thrusters]]
name = "starboard"
position = [-0.4, 1.3, 1.1]
mass = 1.0
max_thrust = 30.0
reverse_gain = 0.5
vector_axis = [0.0, 1.0, 0.0]
vector_limits_deg = [-30.0, 90.0]
[[rotors]]
name = "tail"
position = [-4.0, 0.0, 0.0]
axis = [0.0, 1.0, 0.0]
k_f = 1e-4
k_q = 2e-6
max_speed = 500.0
"""
)


@pytest.fixture(scope="module")
def model():
    return asim.build_model(asim.load_vehicle_text(PROPELLED))


def test_inputs_follow_the_file(model):
    assert model.input_names == (
        "elevator",
        "rudder",
        "aileron",
        "thrust_port",
        "vector_port",
        "thrust_starboard",
        "vector_starboard",
        "speed_tail",
    )


@pytest.mark.slow
def test_vectored_pair_matches_the_gomes_formulas(model):
    # docs/papers 002.1 with d_x measured aft of the centre of volume, port at y = -d_y:
    # X = (Ts+Tp) cos mu, Z = -(Ts+Tp) sin mu, L = (Tp-Ts) sin mu d_y,
    # M = (Ts+Tp)(d_z cos mu - d_x sin mu), N = (Tp-Ts) cos mu d_y.
    d_x, d_y, d_z = 0.4, 1.3, 1.1
    x = asim.InitialState(position_n=[0, 0, -50.0]).to_state(model)
    for Tp, Ts, mu in ((10.0, 10.0, 0.0), (12.0, 7.0, 0.5), (25.0, 3.0, 1.2)):
        u = np.array([0, 0, 0, Tp, mu, Ts, mu, 0.0])
        tau = asim.wrenches(0.0, x, u, model, asim.Environment())
        total = np.asarray(tau["thruster_port"]) + np.asarray(tau["thruster_starboard"])
        T = Tp + Ts
        expected = [
            T * np.cos(mu),
            0.0,
            -T * np.sin(mu),
            (Tp - Ts) * np.sin(mu) * d_y,
            T * (d_z * np.cos(mu) - d_x * np.sin(mu)),
            (Tp - Ts) * np.cos(mu) * d_y,
        ]
        np.testing.assert_allclose(total, expected, atol=1e-12)


def test_limits_reverse_thrust_and_rotor(model):
    x = asim.InitialState(position_n=[0, 0, -50.0]).to_state(model)
    u = np.array([0, 0, 0, -100.0, 2.0, 100.0, -2.0, 300.0])
    tau = asim.wrenches(0.0, x, u, model, asim.Environment())
    # port: reverse, limited to -0.5 * 30 N, vectoring clipped at 90 deg: thrust along +z
    np.testing.assert_allclose(np.asarray(tau["thruster_port"])[:3], [0.0, 0.0, 15.0], atol=1e-9)
    # starboard: 30 N, vectoring clipped at -30 deg: tilted down (Z > 0)
    np.testing.assert_allclose(
        np.asarray(tau["thruster_starboard"])[:3],
        [30 * np.cos(np.pi / 6), 0.0, 30 * np.sin(np.pi / 6)],
        atol=1e-9,
    )
    rotor = np.asarray(tau["rotor_tail"])
    assert rotor[1] == pytest.approx(1e-4 * 300.0**2)  # k_f w^2 along +y
    assert rotor[5] == pytest.approx(-4.0 * 1e-4 * 300.0**2)  # arm 4 m aft: nose left
    assert rotor[4] == pytest.approx(-2e-6 * 300.0**2)  # reaction torque about -y (spin +1)


def test_thrusters_and_rotors_add_their_mass(model):
    spec = asim.load_vehicle_text(PROPELLED)
    names = {p.name for p in asim.vehicle.mass.parts(spec)}
    assert {"thruster port", "thruster starboard"} <= names
    bad = PROPELLED.replace("k_f = 1e-4", "k_f = -1e-4")
    with pytest.raises(asim.VehicleFileError, match=r"\[rotors.tail\] k_f: must be >= 0"):
        asim.load_vehicle_text(bad)


CURVED = """
name = "curve"
[body]
origin = "datum"
[[masses]]
name = "body"
mass = 2.0
position = [0.0, 0.0, 0.0]
inertia = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
[[thrusters]]
name = "fan"
position = [-1.0, 0.0, 0.5]
thrust_curve = [[-1.0, -3.0], [0.0, 0.0], [0.5, 2.0], [1.0, 10.0]]
"""


@pytest.mark.parametrize(
    ("command", "thrust"),
    [(0.75, 6.0), (0.25, 1.0), (-0.5, -1.5), (2.0, 10.0), (-4.0, -3.0)],
)
def test_thrust_curve_is_interpolated_and_held_at_its_ends(command, thrust):
    """Piecewise linear by hand: between (0.5, 2) and (1, 10) a command of 0.75 gives 6 N."""
    model = asim.build_model(asim.load_vehicle_text(CURVED))
    assert model.input_names == ("thrust_fan",)
    x0 = asim.InitialState().to_state(model)
    tau = asim.wrenches(0.0, x0, np.array([command]), model, asim.Environment())["thruster_fan"]
    # thrust along +x at (-1, 0, 0.5): M = r x F = (0, 0.5 T, 0)
    np.testing.assert_allclose(tau, [thrust, 0, 0, 0, 0.5 * thrust, 0], atol=1e-12)
    assert asim.analysis.input_limits(model)["thrust_fan"] == (-1.0, 1.0)


def test_thrust_curve_errors_and_round_trip():
    spec = asim.load_vehicle_text(CURVED)
    assert spec.thrusters[0].max_thrust == 10.0
    assert asim.load_vehicle_text(asim.dump_vehicle(spec)) == spec
    bad = CURVED.replace("[0.5, 2.0], [1.0, 10.0]", "[1.0, 2.0], [0.5, 10.0]")
    with pytest.raises(asim.VehicleFileError, match="thrust_curve: commands must be"):
        asim.load_vehicle_text(bad)
    with pytest.raises(asim.VehicleFileError, match="thrust_curve: must be rows"):
        asim.load_vehicle_text(CURVED.replace("[[-1.0, -3.0], ", "[[-1.0], "))
