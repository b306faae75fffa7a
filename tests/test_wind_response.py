"""A finned airship in wind: Galilean invariance with the full aerodynamics, and the response
to a 1 - cos vertical gust from trim (issue [C])."""

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim import frames
from test_hull_fin import HULL_FINS

TRIMMED = HULL_FINS.replace("position = [0.0, 0.0, 1.0]", "position = [0.7, 0.0, 1.0]").replace(
    "[added_mass]", "[ballast]\nposition = [0.0, 0.0, 1.2]\nneutral_altitude = 100.0\n[added_mass]"
)
RHO = float(asim.isa(100.0).density)


def _thrust(t, x, u):
    return jnp.array([8.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # [N] along body x at the centre


@pytest.fixture(scope="module")
def airship():
    spec = asim.load_vehicle_text(TRIMMED)
    return asim.build_model(spec, extra_forces=[asim.ExternalWrench(_thrust, name="thrust")])


@pytest.fixture(scope="module")
def trim(airship):
    """Steady level flight found by flying: thrust 8 N settles at about 7.19 m/s."""
    env = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(RHO))
    init = asim.InitialState(position_n=[0, 0, -100.0], velocity_b=[5.0, 0, 0])
    traj = asim.simulate(airship, 400.0, 0.02, initial=init, env=env, save_every=100)
    x = traj.states[-1]
    assert np.max(np.abs(traj.states[-1, 7:] - traj.states[-2, 7:])) < 1e-6  # settled
    return x, env


@pytest.mark.slow
def test_galilean_invariance_with_the_full_aerodynamics(airship, trim):
    # Same air-relative start with and without a steady horizontal wind: the air-relative
    # motion is identical and the ground track is shifted by wind * t (1e-9, the issue).
    x_trim, env = trim
    wind_n = np.array([-3.0, 2.0, 0.0])
    start = asim.InitialState(
        position_n=[0, 0, -100.0],
        quaternion=tuple(x_trim[3:7]),
        velocity_b=tuple(x_trim[7:10] + [0.3, 0.5, -0.2]),
        rates_b=(0.01, 0.02, -0.03),
    )
    still = asim.simulate(airship, 40.0, 0.02, initial=start, env=env)
    R = np.asarray(frames.quat_to_dcm(jnp.asarray(x_trim[3:7])))
    moved = dataclasses.replace(
        start, velocity_b=tuple(np.asarray(start.velocity_b) + R.T @ wind_n)
    )
    windy = asim.simulate(
        airship,
        40.0,
        0.02,
        initial=moved,
        env=dataclasses.replace(env, wind=asim.SteadyWind(wind_n)),
    )
    np.testing.assert_allclose(
        windy.states[:, :3] - np.outer(windy.time, wind_n), still.states[:, :3], atol=1e-9
    )
    np.testing.assert_allclose(windy.states[:, 3:7], still.states[:, 3:7], atol=1e-9)
    np.testing.assert_allclose(windy["airspeed"], still["airspeed"], atol=1e-9)


@pytest.mark.slow
def test_vertical_one_minus_cosine_gust_from_trim_is_smooth_and_returns_to_trim(airship, trim):
    x_trim, env = trim
    north = float(x_trim[0])
    gust = asim.DiscreteGust(
        amplitude=1.5,
        length=20.0,
        direction=(0.0, 0.0, -1.0),
        shape="full",
        frame="space",
        travel_direction=(1.0, 0.0, 0.0),
        start=(north + 30.0, 0.0, 0.0),
    )
    start = asim.InitialState(
        position_n=tuple(x_trim[:3]),
        quaternion=tuple(x_trim[3:7]),
        velocity_b=tuple(x_trim[7:10]),
        rates_b=tuple(x_trim[10:13]),
    )
    traj = asim.simulate(
        airship, 150.0, 0.02, initial=start, env=dataclasses.replace(env, wind=gust)
    )
    assert traj.status.ok
    # The gust acts: the air-relative incidence and the pitch rate move clearly ...
    assert np.max(np.abs(traj["alpha"])) > np.deg2rad(2.0)
    assert np.max(np.abs(traj["q"])) > 1e-3
    # ... smoothly (the 1 - cos gust is C1, so the pitch acceleration has no jumps) ...
    q_dot = np.diff(traj["q"]) / np.diff(traj.time)
    assert np.max(np.abs(np.diff(q_dot))) < 0.05 * np.max(np.abs(q_dot))
    # ... and the airship returns to its trim speed and attitude (1e-3 after 150 s).
    np.testing.assert_allclose(traj.states[-1, 3:13], x_trim[3:13], atol=1e-3)
