"""Gymnasium environments (airshipsim.gym): the checker, seeding, the vectorized step
against the single one, the documented reward, termination, truncation and autoreset."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from airshipsim.gym import AirshipEnv, AirshipVectorEnv, Task  # noqa: E402


@pytest.mark.parametrize("mode", ["station_keeping", "waypoints"])
def test_environments_pass_the_gymnasium_checker(mode):
    env = AirshipEnv(Task(mode=mode))
    check_env(env, skip_render_check=True)


def _rollout(env, seed, steps=15):
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 6)).astype(np.float32)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append(np.append(obs, reward))
    return out, actions


def test_seeded_episodes_repeat_exactly():
    a, _ = _rollout(AirshipEnv(), seed=7)
    b, _ = _rollout(AirshipEnv(), seed=7)
    c, _ = _rollout(AirshipEnv(), seed=8)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])


def test_vector_env_steps_like_single_envs_with_consecutive_seeds():
    n, seed, steps = 3, 20, 12
    vec = AirshipVectorEnv(n)
    obs, _ = vec.reset(seed=seed)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, n, 6)).astype(np.float32)
    singles = [AirshipEnv() for _ in range(n)]
    single_obs = [env.reset(seed=seed + i)[0] for i, env in enumerate(singles)]
    # tolerance: float32 observations; vmapped and single kernels may differ in the last bits
    np.testing.assert_allclose(obs, np.stack(single_obs), rtol=1e-6, atol=1e-6)
    for a in actions:
        obs, reward, terminated, truncated, _ = vec.step(a)
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(a[i])
            np.testing.assert_allclose(obs[i], o, rtol=1e-5, atol=1e-5)
            assert reward[i] == pytest.approx(r, rel=1e-5, abs=1e-6)
            assert (terminated[i], truncated[i]) == (te, tr)
    assert vec.observation_space.contains(obs) and obs.dtype == np.float32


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
