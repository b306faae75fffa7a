"""A run ends with a status that names its cause: leaving the atmosphere's altitude range
(where ``isa`` refuses to go) and the first non-finite quantity of a blow-up (the wind, the
air, a wrench), not the state that happened to be largest."""

from __future__ import annotations

import warnings

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.environment.atmosphere import ConstantDensityAtmosphere
from airshipsim.environment.wind import SteadyWind


def fly(model, initial=None, env=None, duration=2.0, dt=0.1):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", asim.SimulationDivergedWarning)
        return asim.simulate(model, duration, dt, initial=initial, env=env)


@pytest.mark.parametrize("altitude", [120e3, -5e3, 200e3])
def test_a_run_outside_the_atmosphere_ends_with_that_status(spheroid_model, altitude):
    traj = fly(spheroid_model, asim.InitialState(position_n=(0.0, 0.0, -altitude)))
    assert not traj.status.ok
    assert "left the atmosphere" in traj.status.message
    assert "[-2000, 86000] m" in traj.status.message
    assert len(traj.time) == 1 and np.all(np.isfinite(traj.states))


def test_climbing_through_the_top_stops_at_the_last_sample_inside(spheroid_model):
    """From 85,990 m at 100 m/s up: the state at 0.1 s (86,000 m less the deceleration)
    is inside, the one at 0.2 s is not; the run keeps the samples at 0 and 0.1 s."""
    traj = fly(
        spheroid_model, asim.InitialState(position_n=(0, 0, -85990.0), velocity_b=(0, 0, -100.0))
    )
    assert not traj.status.ok and "left the atmosphere" in traj.status.message
    assert traj.status.failed_time == pytest.approx(0.1)
    np.testing.assert_allclose(traj.time, [0.0, 0.1])
    assert np.all(traj["altitude"] <= 86000.0)


def test_an_atmosphere_without_a_range_flies_anywhere(spheroid_model):
    env = asim.Environment(atmosphere=ConstantDensityAtmosphere())
    traj = fly(spheroid_model, asim.InitialState(position_n=(0, 0, -120e3)), env)
    assert traj.status.ok and len(traj.time) == 21


def test_a_nan_wind_is_named_as_the_cause(spheroid_model):
    env = asim.Environment(wind=SteadyWind(jnp.array([jnp.nan, 0.0, 0.0])))
    traj = fly(spheroid_model, env=env)
    assert not traj.status.ok
    assert "the wind model (SteadyWind) gave a non-finite wind" in traj.status.message
    assert "q0" not in traj.status.message


def test_a_nan_force_is_named_by_its_wrench(micro_sphere_model):
    import equinox as eqx

    index = next(
        i for i, f in enumerate(micro_sphere_model.forces) if hasattr(f, "drag_coefficient")
    )
    model = eqx.tree_at(
        lambda m: m.forces[index].drag_coefficient, micro_sphere_model, jnp.asarray(jnp.nan)
    )
    traj = fly(model, asim.InitialState(velocity_b=(1.0, 0.0, 0.0)))
    name = micro_sphere_model.forces[index].name
    assert f"the wrench '{name}' is non-finite at t = 0 s" in traj.status.message
