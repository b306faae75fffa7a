"""RGBlimp: the motion-capture data, the ``rgblimp`` preset against the authors' equations, and
the open-loop replay of the published model.

Source: ``data/reference/rgblimp/`` (README.md and the CSVs of the repository
``zhu-yj/ABNODE``, folder ``data/``), the authors' model code ``models/RGBlimp_dynamics.py`` and
parameters ``utils/parameters.py`` of the same repository (Zhu, Cheng & Zhang, IEEE RA-L 2024).
The tests fail (never skip) if a file is missing, as tests/test_nesc.py does.

Besides the measured channels the files carry the authors' model accelerations at every row
(``vb_dot_sim_*``, ``wb_dot_sim_*``): a second implementation to check the preset against.
"""

import dataclasses
import math
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from airshipsim.frames import euler_to_dcm, euler_to_quat
from airshipsim.io.rgblimp import (
    read_rgblimp_csv,
    replay,
    replay_metrics,
    rgblimp_environment,
    rgblimp_vehicle,
)
from reference import RGBLIMP

REFERENCE_DIR = RGBLIMP
STRAIGHT = tuple(range(121, 131))
SPIRAL = 17

# README "Inputs of the copied flights": rb_x [m], Fl, Fr [N]; rb_y = 0.0006, rb_z = 0.238 m.
INPUTS = {121: (0.0747, 0.02009, 0.02009), 125: (0.0847, 0.02009, 0.02009)}
INPUTS.update({129: (0.0947, 0.02009, 0.02009), 17: (0.0647, 0.01666, 0.05292)})

# The authors' parameters (README / utils/parameters.py).
M, MB, B_MASS, G = 0.10482, 0.05407, 0.15204, 9.8
R_CG = np.array([-0.0432, -0.0003, 0.0079])
INERTIA = np.diag([0.0300, 0.0150, 0.0100])
D_ARM = 0.150


def flight_path(number: int) -> Path:
    path = REFERENCE_DIR / f"data_{number}.csv"
    if not path.is_file():
        pytest.fail(
            f"RGBlimp data not found: {path} (data/reference/rgblimp in the repository).",
            pytrace=False,
        )
    return path


def flight(number: int):
    return read_rgblimp_csv(flight_path(number))


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def with_damping_axes(axes):
    spec = asim.load_vehicle("rgblimp")
    aero = dataclasses.replace(spec.aerodynamics[0], damping_axes=axes)
    return dataclasses.replace(spec, aerodynamics=(aero,))


# --- the data ----------------------------------------------------------------------------------


@pytest.mark.parametrize("number", sorted(INPUTS))
def test_reader_gives_time_channels_and_the_readme_inputs(number):
    """t = row / 60 (README "Format"); rb and thrusts as in the README's input table."""
    f = flight(number)
    raw = pd.read_csv(flight_path(number))
    assert len(f.data) == len(raw)
    np.testing.assert_allclose(f.time, np.arange(len(raw)) / 60.0, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(f.data["theta"], raw["e_2"])
    np.testing.assert_array_equal(f.data["w"], raw["vb_3"])
    rb_x, fl, fr = INPUTS[number]
    assert f.rb == (rb_x, 0.0006, 0.238)
    assert (f.thrust_left, f.thrust_right) == (fl, fr)
    start = f.initial_state()
    assert start.euler == tuple(raw[["e_1", "e_2", "e_3"]].iloc[0])
    assert start.velocity_b == tuple(raw[["vb_1", "vb_2", "vb_3"]].iloc[0])


def test_reader_rejects_inputs_that_change(tmp_path):
    raw = pd.read_csv(flight_path(121))
    raw.loc[10, "Fl_series"] = 0.03
    path = tmp_path / "changed.csv"
    raw.to_csv(path, index=False)
    with pytest.raises(ValueError, match="changed.csv: column Fl_series changes"):
        read_rgblimp_csv(path)
    raw.drop(columns="wb_2").to_csv(path, index=False)
    with pytest.raises(ValueError, match=r"missing columns \['wb_2'\]"):
        read_rgblimp_csv(path)


def velocity_check(number, rotation=euler_to_dcm):
    """Central-difference dp/dt against R_nb(euler) vb, and the positions integrated from it."""
    f = flight(number)
    d = f.data
    p = d[["north", "east", "down"]].to_numpy()
    euler = d[["phi", "theta", "psi"]].to_numpy()
    R = np.asarray(jax.vmap(lambda e: rotation(e[0], e[1], e[2]))(jnp.asarray(euler)))
    v_n = np.einsum("kij,kj->ki", R, d[["u", "v", "w"]].to_numpy())
    dt = 1.0 / 60.0
    fd = (p[2:] - p[:-2]) / (2.0 * dt)
    error = np.linalg.norm(fd - v_n[1:-1], axis=1)[10:-10]  # smoothing edge effects at the ends
    integrated = p[0] + np.concatenate(
        [np.zeros((1, 3)), np.cumsum(0.5 * (v_n[1:] + v_n[:-1]) * dt, axis=0)]
    )
    return float(np.median(error)), float(np.max(np.linalg.norm(integrated - p, axis=1)))


@pytest.mark.parametrize("number", (*STRAIGHT, SPIRAL))
def test_positions_are_the_integral_of_the_rotated_body_velocity(number):
    """README "Format": finite-differenced positions match R(euler) vb to about 1e-3 m/s, with
    p in a z-down frame (taken as NED), e = (roll, pitch, yaw) ZYX in radians, vb in FRD body
    axes. Measured (median over the interior samples; 10 at each end are left out, where the
    smoothing gives up to 5e-2 m/s): 5.2e-4 to 1.1e-3 m/s on the straight flights, 8.5e-3 m/s on
    the spiral, whose finite-differenced speed is 0.9 % above |vb| throughout (a data property,
    not a frame error: the same rotation fits the straight flights to 1e-3). Tolerances 1.5e-3
    and 1e-2 m/s. Trapezoidal integration of R vb stays within 0.02 m of p over each straight
    flight (measured 4e-3 to 1.4e-2 m) and 0.04 m on the spiral (3.2e-2 m). With R_nb^T in
    place of R_nb the median error is 0.58 to 1.1 m/s (asserted > 0.05): the check tells the
    conventions apart."""
    median, drift = velocity_check(number)
    straight = number in STRAIGHT
    assert median < (1.5e-3 if straight else 1e-2)
    assert drift < (0.02 if straight else 0.04)
    transposed = lambda phi, theta, psi: euler_to_dcm(phi, theta, psi).T
    assert velocity_check(number, transposed)[0] > 0.05


def test_euler_angles_are_radians_and_zyx():
    """README: the yaw rate from finite differences equals the ZYX Euler kinematics of wb
    (radians, not degrees). Median error below 3e-3 rad/s on the spiral (measured 2.0e-3,
    2.0e-3, 2.8e-3 for roll, pitch, yaw rates), its yaw rate about -0.53 rad/s."""
    d = flight(SPIRAL).data
    euler = d[["phi", "theta", "psi"]].to_numpy()
    euler[:, 2] = np.unwrap(euler[:, 2])
    rates = d[["p", "q", "r"]].to_numpy()
    fd = (euler[2:] - euler[:-2]) * 30.0
    phi, theta = euler[1:-1, 0], euler[1:-1, 1]
    p, q, r = rates[1:-1].T
    kinematics = np.stack(
        [
            p + np.tan(theta) * (np.sin(phi) * q + np.cos(phi) * r),
            np.cos(phi) * q - np.sin(phi) * r,
            (np.sin(phi) * q + np.cos(phi) * r) / np.cos(theta),
        ],
        axis=1,
    )
    assert np.all(np.median(np.abs(fd - kinematics), axis=0) < 3e-3)
    assert np.mean(fd[:, 2]) == pytest.approx(-0.53, abs=0.05)


# --- the preset against the authors' equations --------------------------------------------------


@pytest.mark.slow
def test_preset_mass_matrix_and_statics_are_the_authors():
    """models/RGBlimp_dynamics.py: H = [[(m+mb) 1, -S(l)], [S(l), I - mb S(rb)^2]], l = m r +
    mb rb, about the centre of buoyancy; net weight (m + mb - B) g = 0.06713 N (README G);
    buoyancy has no moment about the origin. Equal to 1e-15 (exact decimal inputs), for the
    nominal gondola and the spiral's rb."""
    env = rgblimp_environment()
    for rb in ((0.0747, 0.0006, 0.238), (0.0647, 0.0006, 0.238)):
        model = asim.build_model(rgblimp_vehicle(rb))
        rb = np.array(rb)
        lever = M * R_CG + MB * rb
        H = np.block(
            [
                [(M + MB) * np.eye(3), -skew(lever)],
                [skew(lever), INERTIA - MB * skew(rb) @ skew(rb)],
            ]
        )
        np.testing.assert_allclose(np.asarray(model.M_RB), H, rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.asarray(model.M_A), 0.0, atol=0)
        x = asim.InitialState().to_state(model)
        tau = asim.wrenches(0.0, x, jnp.zeros(2), model, env)
        static = np.asarray(tau["gravity"] + tau["buoyancy"])
        np.testing.assert_allclose(static[:3], [0.0, 0.0, (M + MB - B_MASS) * G], atol=1e-15)
        assert static[2] == pytest.approx(0.06713, abs=5e-6)
        np.testing.assert_allclose(np.asarray(tau["buoyancy"])[3:], 0.0, atol=0)
        np.testing.assert_allclose(static[3:], np.cross(lever, [0, 0, G]), atol=1e-15)


def test_identified_inertia_is_effective_not_rigid():
    """I = diag(0.03, 0.015, 0.01) violates I1 + I2 >= I3: as a rigid part it is rejected with
    the triangle-inequality message; effective_inertia = true accepts it, still requires
    positive semi-definiteness, and the preset round-trips through TOML."""
    spec = asim.load_vehicle("rgblimp")
    text = asim.dump_vehicle(spec)
    assert asim.load_vehicle_text(text) == spec
    rigid = text.replace("effective_inertia = true", "effective_inertia = false")
    with pytest.raises(asim.VehicleFileError, match="violate the triangle inequality"):
        asim.load_vehicle_text(rigid)
    element = spec.masses[0]
    with pytest.raises(asim.SpecError, match="positive definite"):
        dataclasses.replace(element, inertia=np.diag([0.03, -0.015, 0.01]))
    with pytest.raises(asim.SpecError, match="effective_inertia: must be true or false"):
        dataclasses.replace(element, effective_inertia=1)


def test_thrust_inputs_are_newtons_with_the_authors_moments():
    """README "Propulsion": X = Fl + Fr, pitch (Fl + Fr) rb_z, yaw (Fl - Fr) d, d = 0.150 m;
    the inputs thrust_left, thrust_right are Fl, Fr in N (to 1e-15)."""
    rb = (0.0647, 0.0006, 0.238)
    model = asim.build_model(rgblimp_vehicle(rb))
    assert model.input_names == ("thrust_left", "thrust_right")
    fl, fr = 0.01666, 0.05292
    x = asim.InitialState().to_state(model)
    tau = asim.wrenches(0.0, x, jnp.array([fl, fr]), model, rgblimp_environment())
    total = np.asarray(tau["thruster_left"] + tau["thruster_right"])
    expected = [fl + fr, 0.0, 0.0, 0.0, (fl + fr) * rb[2], (fl - fr) * D_ARM]
    np.testing.assert_allclose(total, expected, rtol=0, atol=1e-15)


def accelerations(number, spec):
    """Body accelerations [m/s^2, rad/s^2] of the model at every row of a flight."""
    f = flight(number)
    model = asim.build_model(rgblimp_vehicle(f.rb, spec))
    d = f.data
    q = jax.vmap(lambda e: euler_to_quat(e[0], e[1], e[2]))(
        jnp.asarray(d[["phi", "theta", "psi"]].to_numpy())
    )
    cols = ["north", "east", "down"], ["u", "v", "w", "p", "q", "r"]
    x = jnp.concatenate([jnp.asarray(d[cols[0]].to_numpy()), q, jnp.asarray(d[cols[1]])], axis=1)
    u = jnp.array([f.thrust_left, f.thrust_right])
    env = rgblimp_environment()
    x_dot = jax.vmap(lambda xi: asim.derivatives(0.0, xi, u, model, env))(x)
    sim = [f"vb_dot_sim_{i}" for i in (1, 2, 3)] + [f"wb_dot_sim_{i}" for i in (1, 2, 3)]
    return np.asarray(x_dot[:, 7:13]), f.raw[sim].to_numpy()


@pytest.mark.slow
@pytest.mark.parametrize("number", [121, SPIRAL])
def test_authors_code_variant_reproduces_their_accelerations(number):
    """With damping_axes = "velocity" (the code's R_bv (M + K omega)) the preset's body
    accelerations equal the authors' model outputs vb_dot_sim, wb_dot_sim stored in the file at
    every row: max error 1.6e-5 m/s^2 and 7.7e-5 rad/s^2 (measured), within 5e-5 and 2e-4 (the
    parameters are published to 4 decimals: 5e-5 in C_my0 alone moves q_dot by 2e-4 rad/s^2 at
    the flights' speeds). This fixes the velocity-frame rotation, the signs of D, S, L and the
    moments, the mass matrix and the origin. The body-axis damping of the preset differs from
    these columns by up to 3e-2 rad/s^2 (file 121) and 0.1 rad/s^2 (file 17)."""
    got, expected = accelerations(number, with_damping_axes("velocity"))
    assert np.max(np.abs(got[:, :3] - expected[:, :3])) < 5e-5
    assert np.max(np.abs(got[:, 3:] - expected[:, 3:])) < 2e-4
    body, _ = accelerations(number, asim.load_vehicle("rgblimp"))
    assert np.max(np.abs(body[:, 3:] - expected[:, 3:])) > 1e-2


# --- the replay ----------------------------------------------------------------------------------


@pytest.mark.slow
def test_replay_meets_the_published_accuracy():
    """README "How to use it": the authors' model re-implemented gives a position RMSE over the
    first 5 s of about 0.06 m (file 121) and 0.20 m (file 17), mean speed within 0.02 m/s and
    final pitch within 0.03 rad. Targets: RMSE < 0.10 m and < 0.25 m, mean speed within
    0.03 m/s, final pitch within 0.03 rad. Measured (RK4, dt = 1/60 s): 0.0597 m and 0.2015 m,
    speed errors 0.0043 and 0.0135 m/s, pitch errors 0.0040 and 0.0277 rad. With dt = 1/240 s
    the RMSE changes by 5e-10 m (asserted 1e-5 m): converged."""
    for number, limit in ((121, 0.10), (SPIRAL, 0.25)):
        f = flight(number)
        m = replay_metrics(f, replay(f, horizon=12.0))
        assert m.rmse_position < limit
        assert abs(m.mean_speed_sim - m.mean_speed_data) < 0.03
        assert abs(m.final_pitch_sim - m.final_pitch_data) < 0.03
    fine = replay_metrics(f, replay(f, substeps=4))
    assert fine.rmse_position == pytest.approx(m.rmse_position, abs=1e-5)


@pytest.mark.slow
def test_replay_of_the_authors_code_variant():
    """The code's R_bv (M + K omega) damping (damping_axes = "velocity"): RMSE 0.063 m (121)
    and 0.180 m (17), but the spiral's mean speed is 0.690 m/s against 0.755 m/s measured
    (0.065 low): the README's 0.02 m/s belongs to the published body-axis K omega (preset
    default). Bands: +-0.005 m on the RMSE, 0.05..0.08 m/s on the speed error."""
    spec = with_damping_axes("velocity")
    f121, f17 = flight(121), flight(SPIRAL)
    m121 = replay_metrics(f121, replay(f121, spec, horizon=12.0))
    m17 = replay_metrics(f17, replay(f17, spec, horizon=12.0))
    assert m121.rmse_position == pytest.approx(0.063, abs=0.005)
    assert m17.rmse_position == pytest.approx(0.180, abs=0.005)
    assert 0.05 < m17.mean_speed_data - m17.mean_speed_sim < 0.08


@pytest.mark.slow
def test_replay_trajectory_is_at_the_sample_times_and_holds_the_inputs():
    f = flight(123)
    traj = replay(f, horizon=12.0)
    np.testing.assert_allclose(traj.time, f.time, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(traj.inputs, np.tile([0.02009, 0.02009], (len(f.time), 1)))
    np.testing.assert_array_equal(traj.states[0, :3], f.data[["north", "east", "down"]].iloc[0])
    assert math.isclose(float(traj["theta"][0]), float(f.data["theta"].iloc[0]), abs_tol=1e-15)
