"""Gymnasium environments (airshipsim.apps.gym): the checker, seeding, the vectorized step
against the single one, the documented reward, termination, truncation and autoreset."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env  # dev dependency: fails, never skips

from airshipsim.apps.gym import AirshipEnv, AirshipVectorEnv, Task
from airshipsim.apps.gym.task import PRECISIONS

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.mark.parametrize(
    "mode, precision",
    [("station_keeping", "float64"), ("waypoints", "float64"), ("station_keeping", "float32")],
)
def test_environments_pass_the_gymnasium_checker(mode, precision):
    env = AirshipEnv(Task(mode=mode, precision=precision))
    check_env(env, skip_render_check=True)


def _rollout(env, seed, steps=15):
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 6)).astype(np.float32)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append(np.append(obs, reward))
    return out, actions


@pytest.mark.parametrize("precision", PRECISIONS)
def test_seeded_episodes_repeat_exactly(precision):
    task = Task(precision=precision)
    a, _ = _rollout(AirshipEnv(task), seed=7)
    b, _ = _rollout(AirshipEnv(task), seed=7)
    c, _ = _rollout(AirshipEnv(task), seed=8)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])


@pytest.mark.parametrize("precision", PRECISIONS)
def test_vector_env_steps_like_single_envs_with_consecutive_seeds(precision):
    n, seed, steps = 3, 20, 12
    task = Task(precision=precision)
    vec = AirshipVectorEnv(n, task)
    obs, _ = vec.reset(seed=seed)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, n, 6)).astype(np.float32)
    singles = [AirshipEnv(task) for _ in range(n)]
    single_obs = [env.reset(seed=seed + i)[0] for i, env in enumerate(singles)]
    # tolerance: float32 observations; lane_vmap and the single kernel sum in different orders,
    # which in a float32 task moves the last bits of states of ~70 m (eps 1.2e-7) each step
    tol = 1e-5 if precision == "float64" else 1e-4
    np.testing.assert_allclose(obs, np.stack(single_obs), rtol=1e-6, atol=1e-6)
    for a in actions:
        obs, reward, terminated, truncated, _ = vec.step(a)
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(a[i])
            np.testing.assert_allclose(obs[i], o, rtol=tol, atol=tol)
            assert reward[i] == pytest.approx(r, rel=tol, abs=10 * tol)
            assert (terminated[i], truncated[i]) == (te, tr)
    assert vec.observation_space.contains(obs) and obs.dtype == np.float32


def test_a_float32_task_flies_the_float64_task_to_float32_rounding():
    """Same state, same actions, light turbulence: 100 steps (10 s) of the float32 task stay
    within float32 rounding of the float64 task, and its state is float32 (int32 counters)
    although the process runs with 64-bit types on."""
    import jax
    import jax.numpy as jnp

    e64, e32 = AirshipEnv(Task()), AirshipEnv(Task(precision="float32"))
    e64.reset(seed=3)
    e32.reset(seed=3)
    x, target, _, origin, _ = e64._state
    with jax.enable_x64(False):
        e32._state = (
            jnp.asarray(np.asarray(x), jnp.float32),
            jnp.asarray(int(target)),
            jnp.asarray(0.0),
            jnp.asarray(np.asarray(origin), jnp.float32),
            0,
        )
    actions = np.random.default_rng(1).uniform(-0.3, 0.3, (100, 6)).astype(np.float32)
    for a in actions:
        o64, r64, te64, _, _ = e64.step(a)
        o32, r32, te32, _, _ = e32.step(a)
        assert te64 == te32
    # tolerance: measured 2.4e-4 (observation) and 1.6e-4 m (position) after 100 steps, from
    # float32 rounding (eps 1.2e-7) of positions ~70 m and of the 4 km field coordinate
    np.testing.assert_allclose(o32, o64, atol=1e-3)
    np.testing.assert_allclose(
        np.asarray(e32._state[0][:3]), np.asarray(e64._state[0][:3]), atol=1e-3
    )
    assert r32 == pytest.approx(r64, abs=1e-3)
    assert e32._state[0].dtype == np.float32 and e32._state[2].dtype == np.float32
    vec = AirshipVectorEnv(2, Task(precision="float32"))
    vec.reset(seed=0)
    assert {a.dtype for a in vec._state[:5]} == {np.dtype(np.float32), np.dtype(np.int32)}


def test_an_unknown_precision_is_named():
    with pytest.raises(ValueError, match="Task.precision must be one of .*'float16'"):
        Task(precision="float16")


def test_reward_is_the_documented_formula():
    """Station keeping: r = -(d/L)^2 - w_att (phi^2 + theta^2) - w_a mean(a^2), with d the
    norm of the body-axis target vector of the observation (a rotation keeps norms)."""
    task = Task()
    env = AirshipEnv(task)
    env.reset(seed=1)
    a = np.array([0.3, -0.2, 0.1, 0.0, 0.5, 0.4], dtype=np.float32)
    obs, reward, *_ = env.step(a)
    d = np.linalg.norm(obs[:3].astype(float))
    expected = (
        -((d / task.distance_scale) ** 2)
        - task.attitude_weight * (obs[3] ** 2 + obs[4] ** 2)
        - task.action_weight * np.mean(a.astype(float) ** 2)
    )
    assert reward == pytest.approx(expected, rel=1e-5)  # tolerance: float32 observation


def test_reaching_the_last_waypoint_terminates_with_the_bonus():
    task = Task(mode="waypoints", waypoints=((0.5, 0.0),), waypoint_radius=2.0,
                initial_position_std=0.0, initial_speed_std=0.0, turbulence=None)  # fmt: skip
    env = AirshipEnv(task)
    env.reset(seed=0)
    _, reward, terminated, truncated, _ = env.step(np.zeros(6, np.float32))
    assert terminated and not truncated
    assert reward > task.reach_bonus - 1.0  # bonus minus the small distance/action terms


def test_truncation_and_next_step_autoreset():
    vec = AirshipVectorEnv(2, Task(max_episode_steps=3))
    first, _ = vec.reset(seed=4)
    zeros = np.zeros((2, 6), np.float32)
    for _ in range(2):
        _, _, terminated, truncated, _ = vec.step(zeros)
        assert not truncated.any() and not terminated.any()
    _, _, terminated, truncated, _ = vec.step(zeros)
    assert truncated.all() and not terminated.any()
    obs, reward, terminated, truncated, _ = vec.step(zeros)
    assert np.all(reward == 0.0) and not (terminated.any() or truncated.any())
    assert not np.array_equal(obs, first)  # a new episode (its own key), not the first again
    assert vec.observation_space.contains(obs)
