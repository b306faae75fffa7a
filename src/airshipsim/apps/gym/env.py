"""Gymnasium environments over ``TaskDynamics``: one airship, or a batch stepped in JAX.

``AirshipEnv`` calls the task's ``step`` compiled with ``jit`` once per ``env.step`` (the
interactive slow path of docs/architecture.md). ``AirshipVectorEnv`` steps all ``num_envs`` airships
with one call of ``jit(vmap(step))`` and resets finished ones inside the same call
(Gymnasium's next-step autoreset: the step after an episode ends returns the new episode's
first observation with reward 0). Seeds: ``reset(seed=s)`` starts episode keys from
``jax.random.PRNGKey(s)``; sub-environment ``i`` of a vector env from ``s + i``, so it
flies the episode of ``AirshipEnv`` reset with seed ``s + i``.

A ``Task(precision="float32")`` is compiled and run inside ``jax.enable_x64(False)``
(``_scope``): every array of its state is float32 (int32 counters), whatever the process-wide
setting, and each call of its compiled functions enters the scope again so that it finds them.
Episode keys are made outside it, so a seed means the same key in both precisions.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
from typing import TYPE_CHECKING, Any

import equinox as eqx
import gymnasium
import jax
import jax.numpy as jnp
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from airshipsim.apps.gym.task import N_OBS, Task, task_dynamics
from airshipsim.lanes import batch_map, resolve_batching

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["AirshipEnv", "AirshipVectorEnv"]


def _spaces(n_inputs: int) -> tuple[spaces.Box, spaces.Box]:
    obs = spaces.Box(-np.inf, np.inf, (N_OBS,), np.float32)
    act = spaces.Box(-1.0, 1.0, (n_inputs,), np.float32)
    return obs, act


class AirshipEnv(gymnasium.Env):
    """One airship on a ``Task`` (``airshipsim.apps.gym.task`` documents the task)."""

    metadata = {"render_modes": []}

    def __init__(self, task: Task | None = None, **task_options: Any):
        self.task = task if task is not None else Task(**task_options)
        self.dynamics = task_dynamics(self.task)
        self.observation_space, self.action_space = _spaces(self.dynamics.n_inputs)
        self._step, self._initial, self._observe = _compiled(self.task, False, "vmap")
        # (x, target index, t, turbulence origin, steps taken)
        self._state: tuple[jax.Array, jax.Array, jax.Array, jax.Array, int] | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        key_seed = seed if seed is not None else int(self.np_random.integers(2**31))
        key = jax.random.PRNGKey(key_seed)
        with _scope(self.task):
            x, origin, target = self._initial(key)
            self._state = (x, target, jnp.asarray(0.0), origin, 0)
            return np.asarray(self._observe(x, target)), {}

    def step(self, action: npt.ArrayLike) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._state is None:
            raise RuntimeError("AirshipEnv.step before reset")
        x, target, t, origin, steps = self._state
        with _scope(self.task):
            x, target, t, obs, reward, terminated = self._step(
                x, target, t, np.asarray(action, dtype=float), origin
            )
        steps += 1
        self._state = (x, target, t, origin, steps)
        truncated = steps >= self.task.max_episode_steps
        return np.asarray(obs), float(reward), bool(terminated), bool(truncated), {}


class AirshipVectorEnv(VectorEnv):
    """``num_envs`` airships on one ``Task``, stepped together in one compiled call.

    ``batching`` (``"auto"``, ``"vmap"`` or ``"lanes"``; ``airshipsim.lanes.batch_map``) says
    how the airships' steps are batched: ``"auto"`` is lanes on a CPU, ``jax.vmap`` elsewhere.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        task: Task | None = None,
        *,
        batching: str = "auto",
        **task_options: Any,
    ):
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.task = task if task is not None else Task(**task_options)
        self.dynamics = task_dynamics(self.task)
        self.num_envs = num_envs
        self.batching = resolve_batching(batching)
        self.single_observation_space, self.single_action_space = _spaces(self.dynamics.n_inputs)
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self._step, self._initial, self._observe = _compiled(
            _kernel_task(self.task), True, self.batching
        )
        # (x, target, t, origin, steps, next keys, done): each with a leading num_envs axis
        self._state: tuple[jax.Array, ...] | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31))
        seeds = np.asarray(seed, dtype=np.int64) + np.arange(self.num_envs)
        keys = jax.vmap(jax.random.PRNGKey)(jnp.asarray(seeds))
        next_keys = jax.vmap(lambda k: jax.random.split(k)[1])(keys)
        with _scope(self.task):
            x, origin, target = self._initial(keys)
            zeros = jnp.zeros(self.num_envs)
            done = jnp.zeros(self.num_envs, dtype=bool)
            steps = jnp.zeros(self.num_envs, int)
            self._state = (x, target, zeros, origin, steps, next_keys, done)
            return np.asarray(self._observe(x, target)), {}

    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self._state is None:
            raise RuntimeError("AirshipVectorEnv.step before reset")
        with _scope(self.task):
            state, obs, reward, terminated, truncated = self._step(
                self._state, np.asarray(actions, dtype=np.float64), self.task.max_episode_steps
            )
        self._state = state
        return (
            np.asarray(obs),
            np.asarray(reward),
            np.asarray(terminated),
            np.asarray(truncated),
            {},
        )


@functools.lru_cache(maxsize=16)
def _compiled(task, vector, batching):
    """``(step, initial, observe)`` compiled once per task, kind and batching, shared by
    every environment of that task; the model's numbers are compile-time constants."""
    dyn = task_dynamics(task)
    if task.precision == "float32":
        with _scope(task):
            dyn = jax.tree_util.tree_map(_single, dyn)
    if not vector:
        return (
            jax.jit(lambda *args: dyn.step(*args)),
            jax.jit(lambda key: dyn.initial(key)),
            jax.jit(lambda x, target: dyn.observe(x, target)),
        )
    return (
        jax.jit(_vector_step(dyn, batching)),
        jax.jit(jax.vmap(lambda key: dyn.initial(key))),
        jax.jit(jax.vmap(lambda x, target: dyn.observe(x, target))),
    )


def _scope(task: Task) -> contextlib.AbstractContextManager[Any]:
    """Where a task's arrays are made and its functions traced and called (module notes)."""
    return jax.enable_x64(False) if task.precision == "float32" else contextlib.nullcontext()


def _single(leaf):
    if eqx.is_array(leaf) and jnp.issubdtype(leaf.dtype, jnp.floating):
        return leaf.astype(jnp.float32)
    return leaf


def _kernel_task(task: Task) -> Task:
    """The task as the compiled vector step sees it: the episode length is an argument."""
    return dataclasses.replace(task, max_episode_steps=1)


def _vector_step(dyn, batching):
    """``(state, actions, max_steps) -> (state, obs, reward, terminated, truncated)`` for the
    batch; sub-environments whose episode ended at the previous step start a new one
    instead (the new episodes and the next keys are drawn only on steps where some are due:
    ``lax.cond``). The step of every airship is batched as ``batching`` says
    (``airshipsim.lanes``: lanes, the same arithmetic as ``jax.vmap``, are 2-3x faster on
    CPU)."""
    step_all = batch_map(dyn.step, batching=batching)

    def fresh_all(keys, x, origin, target):
        x0, origin0, target0 = jax.vmap(dyn.initial)(keys)
        key_next = jax.vmap(lambda k: jax.random.split(k)[1])(keys)  # as after reset
        return x0, origin0, target0, jax.vmap(dyn.observe)(x0, target0), key_next

    def keep(keys, x, origin, target):
        return x, origin, target, jnp.zeros((x.shape[0], N_OBS), jnp.float32), keys

    def step(state, actions, max_steps):
        x, target, t, origin, steps, key, done = state
        x1, target1, t1, obs1, reward1, term1 = step_all(x, target, t, actions, origin)
        steps1 = steps + 1
        trunc1 = steps1 >= max_steps
        x0, origin0, target0, obs0, key_next = jax.lax.cond(
            jnp.any(done), fresh_all, keep, key, x, origin, target
        )

        def pick(fresh, stepped):
            mask = done.reshape(done.shape + (1,) * (jnp.ndim(stepped) - 1))
            return jnp.where(mask, fresh, stepped)

        new = (
            pick(x0, x1),
            pick(target0, target1),
            pick(0.0, t1),
            pick(origin0, origin),
            pick(0, steps1),
            pick(key_next, key),
            ~done & (term1 | trunc1),
        )
        return (
            new,
            pick(obs0, obs1),
            pick(jnp.float32(0.0), reward1),
            ~done & term1,
            ~done & trunc1 & ~term1,
        )

    return step
