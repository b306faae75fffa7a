"""The hot paths that run on lanes need no fallback to ``jax.vmap``, and the batching choice
gives the same numbers either way.

A primitive without a lane rule is computed by ``jax.vmap`` of itself: right, but slower,
and silent. ``lanes.strict()`` makes it an error while tracing, so these tests fail when a
JAX release renames a primitive or a parameter the interpreter reads (``pyproject.toml``
bounds JAX to the tested minor release for that reason). Each test empties JAX's caches
first so that the code is traced inside the block.
"""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.apps.gym import AirshipVectorEnv, Task
from airshipsim.config.fleet import load_scenario, run_scenario
from airshipsim.lanes import BATCHING, LaneFallbackError, batch_map, resolve_batching, strict


def test_strict_refuses_a_primitive_without_a_lane_rule():
    """The check itself can fail: a sort has no lane rule."""
    jax.clear_caches()
    f = batch_map(lambda x: jnp.sort(x), batching="lanes")
    with strict(), pytest.raises(LaneFallbackError, match="sort"):
        jax.jit(f)(jnp.ones((4, 3)))
    np.testing.assert_array_equal(jax.jit(f)(jnp.ones((4, 3))), np.ones((4, 3)))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["seed000-mission1", "seed000-mission2"])
def test_fleet_scenarios_with_contacts_and_controllers_need_no_fallback(name):
    """Per-vehicle dynamics, waypoint controllers, sphere pairs and walls: all on lanes."""
    jax.clear_caches()
    scenario = dataclasses.replace(load_scenario(name), duration=0.05)
    with strict():
        fleet, _ = run_scenario(scenario)
    assert fleet.status.ok and np.isfinite(np.asarray(fleet.states)).all()


@pytest.mark.slow
def test_vector_env_step_in_turbulence_needs_no_fallback():
    jax.clear_caches()
    env = AirshipVectorEnv(4, Task(), batching="lanes")
    with strict():
        env.reset(seed=0)
        obs, reward, *_ = env.step(np.zeros((4, env.single_action_space.shape[0])))
    assert np.isfinite(obs).all() and np.isfinite(reward).all()


@pytest.mark.slow
def test_fleet_batching_choices_agree_to_rounding():
    """lanes and vmap do the same arithmetic but for the order of summation in reductions:
    the states after 100 RK4 steps agree to 1e-12 relative (rounding, amplified by steps)."""
    scenario = dataclasses.replace(load_scenario("seed000-mission1"), duration=1.0)
    models = asim.build_model(scenario.vehicles[0])
    initial = [
        asim.InitialState(position_n=(float(p[0]), float(p[1]), 0.0), euler=(0.0, 0.0, float(h)))
        for p, h in zip(scenario.positions, scenario.headings, strict=True)
    ]
    runs = {
        b: asim.simulate_fleet(models, 1.0, 0.01, initial, batching=b) for b in ("vmap", "lanes")
    }
    np.testing.assert_allclose(
        np.asarray(runs["lanes"].states), np.asarray(runs["vmap"].states), rtol=1e-12, atol=1e-12
    )


def test_batching_choices_are_checked():
    assert resolve_batching("auto") == ("lanes" if jax.default_backend() == "cpu" else "vmap")
    assert set(BATCHING) == {"auto", "vmap", "lanes"}
    with pytest.raises(ValueError, match="batching must be one of"):
        resolve_batching("fast")
