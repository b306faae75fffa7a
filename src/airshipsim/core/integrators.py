"""Integrators over ``derivatives``: fixed-step RK4, Adams-Bashforth 2, forward Euler and
adaptive Runge-Kutta.

Forward Euler (``method="euler"``, first order) is a named simplification kept only to
reproduce codes that use it (seed 000's ``Drag.m``, ``Rotation.m``, ``Contact.m`` step 0.01 s).

Adams-Bashforth 2 (``method="ab2"``, second order, one evaluation of ``derivatives`` a step
where RK4 takes four): ``x_{n+1} = x_n + dt (3/2 f_n - 1/2 f_{n-1})`` (Hairer, Norsett &
Wanner, *Solving ODEs I*, III.1), the first step of a run forward Euler (``f_{-1} = f_0``),
as JSBSim's integrators start. Its stability interval on the negative real axis is
``-1 < lambda dt < 0``, half of forward Euler's: a step for small steps only (JSBSim's
airships fly at 1/120-1/960 s), with the error of a second-order method.

Both advance the state over one simulation step ``dt`` with the input held constant (zero-
order hold) and renormalize the quaternion afterwards. The whole run is one ``lax.scan``
inside one ``jit``: ``advance`` is pure and serves one vehicle, a ``vmap`` batch and gradients.

Divergence: after every step the new state is checked; the first non-finite component (or one
beyond its divergence limit, see ``StateLayout.divergence_scales``) freezes the run and records
the step and the state index, which ``simulate`` turns into a status message.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Any, NamedTuple

import diffrax
import jax
import jax.numpy as jnp
from jax import lax

from airshipsim.core.dynamics import derivatives
from airshipsim.environment.earth import FlatEarth
from airshipsim.frames import dot

if TYPE_CHECKING:
    from collections.abc import Callable

    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.controller import Controller
    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment

__all__ = [
    "LoopState",
    "rk4",
    "rk4_step",
    "euler_step",
    "ab2_step",
    "adaptive_step",
    "normalize_quaternion",
    "initial_carry",
    "advance",
    "RunSettings",
    "ADAPTIVE_SOLVERS",
]

ADAPTIVE_SOLVERS = {
    "dopri5": diffrax.Dopri5,
    "adaptive": diffrax.Dopri5,
    "dopri8": diffrax.Dopri8,
    "tsit5": diffrax.Tsit5,
}


def normalize_quaternion(x: Float[Array, " n_x"], model: Model) -> Float[Array, " n_x"]:
    """``x`` with its attitude quaternion scaled to unit norm (after every step)."""
    sl = model.layout.slice("q_nb")
    q = x[sl]
    return jnp.concatenate([x[: sl.start], q / jnp.sqrt(dot(q, q)), x[sl.stop :]])


def rk4(
    f: Callable[[float | jax.Array, jax.Array], jax.Array],
    t: float | jax.Array,
    x: Float[Array, "*fleet n_x"],
    dt: float | jax.Array,
) -> Float[Array, "*fleet n_x"]:
    """One classical fourth-order Runge-Kutta step of ``x_dot = f(t, x)`` [state at t + dt].

    ``x`` may be one vehicle's state or a whole fleet's ``(N, n_x)``: every stage then
    evaluates all vehicles together (a synchronous update, ``fleet.py``).
    """
    k1 = f(t, x)
    k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1)
    k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def rk4_step(
    t: float | jax.Array,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    dt: float | jax.Array,
    model: Model,
    env: Environment,
) -> tuple[Float[Array, " n_x"], jax.Array]:
    """One classical fourth-order Runge-Kutta step of ``derivatives`` [state at t + dt]."""
    x_new = rk4(lambda tt, xx: derivatives(tt, xx, u, model, env), t, x, dt)
    return x_new, jnp.asarray(True)


def euler_step(
    t: float | jax.Array,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    dt: float | jax.Array,
    model: Model,
    env: Environment,
) -> tuple[Float[Array, " n_x"], jax.Array]:
    """One forward Euler step ``x + dt f(t, x)`` of ``derivatives`` [state at t + dt]."""
    return x + dt * derivatives(t, x, u, model, env), jnp.asarray(True)


def ab2_step(
    t: float | jax.Array,
    x: Float[Array, " n_x"],
    x_dot_prev: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    dt: float | jax.Array,
    model: Model,
    env: Environment,
) -> tuple[Float[Array, " n_x"], Float[Array, " n_x"]]:
    """One Adams-Bashforth 2 step of ``derivatives`` [state at t + dt, and ``f(t, x)``].

    ``x_dot_prev`` is the previous step's derivative, NaN before the first step (which is
    then a forward Euler step).
    """
    x_dot = derivatives(t, x, u, model, env)
    started = jnp.all(jnp.isfinite(x_dot_prev))
    x_dot_prev = jnp.where(started, x_dot_prev, x_dot)
    return x + dt * (1.5 * x_dot - 0.5 * x_dot_prev), x_dot


def adaptive_step(
    t: float | jax.Array,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    dt: float | jax.Array,
    model: Model,
    env: Environment,
    *,
    solver: str = "dopri5",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_steps: int = 100_000,
) -> tuple[Float[Array, " n_x"], jax.Array]:
    """Advance over ``[t, t + dt]`` with an embedded Runge-Kutta pair and PID step control.

    Returns the state at ``t + dt`` and whether the solver succeeded.
    """
    term = diffrax.ODETerm(lambda tt, y, args: derivatives(tt, y, u, model, env))
    sol = diffrax.diffeqsolve(
        term,
        ADAPTIVE_SOLVERS[solver](),
        t0=t,
        t1=t + dt,
        dt0=None,
        y0=x,
        stepsize_controller=diffrax.PIDController(rtol=rtol, atol=atol),
        saveat=diffrax.SaveAt(t1=True),
        max_steps=max_steps,
        throw=False,
    )
    ok = sol.result == diffrax.RESULTS.successful
    return sol.ys[-1], ok


@dataclass(frozen=True)
class RunSettings:
    """Static settings of a run (hashable: a change recompiles, as a shape would).

    Attributes
    ----------
    n_saves : number of saved samples after the initial state
    save_every : steps between saved samples
    method : ``"rk4"``, ``"ab2"``, ``"euler"`` or a key of ``ADAPTIVE_SOLVERS``
    rtol, atol : tolerances of the adaptive methods
    max_steps : step limit of the adaptive solver per interval
    divergence_limit : limit on state magnitudes, times ``layout.divergence_scales``
    control_every : steps per controller sample (``controller.dt / dt``)
    """

    n_saves: int
    save_every: int = 1
    method: str = "rk4"
    rtol: float = 1e-8
    atol: float = 1e-10
    max_steps: int = 100_000
    divergence_limit: float = 1e8
    control_every: int = 1

    def __post_init__(self) -> None:
        if self.method not in FIXED_STEP and self.method not in (*ADAPTIVE_SOLVERS, "ab2"):
            allowed = [*FIXED_STEP, "ab2", *ADAPTIVE_SOLVERS]
            raise ValueError(f"method must be one of {allowed}, got {self.method!r}")

    def step_function(
        self,
    ) -> Callable[
        [float | jax.Array, jax.Array, jax.Array, float | jax.Array, Model, Environment],
        tuple[jax.Array, jax.Array],
    ]:
        """``(t, x, u, dt, model, env) -> (x_next, ok)`` of a one-step method (not ``"ab2"``,
        whose step also takes the previous derivative: ``ab2_step``)."""
        if self.method == "ab2":
            raise ValueError("ab2 is a multistep method: its step is ab2_step")
        if self.method in FIXED_STEP:
            return FIXED_STEP[self.method]
        return partial(
            adaptive_step,
            solver=self.method,
            rtol=self.rtol,
            atol=self.atol,
            max_steps=self.max_steps,
        )


FIXED_STEP = {"rk4": rk4_step, "euler": euler_step}


class LoopState(NamedTuple):
    """State of the integration loop between steps (a pytree: ``lax.scan`` carries it).

    Attributes
    ----------
    x : state vector of the last accepted step
    controller_state : the controller's own state (None without a controller)
    u_held : input applied at the last step, held between controller samples
    fail_step : index of the failed step, -1 while none failed (for a solver failure the
        step itself; for a divergence the last step of the first block of ``save_every``
        steps that ended beyond the limits)
    fail_index : 0 for a state beyond its limits, 1 for an altitude outside the
        atmosphere's range (``Environment.altitude_range``), -1 for a solver failure
    rejected_x : the rejected state of the failed step (zeros while none failed)
    x_dot_prev : the derivative at the start of the last step (``method="ab2"``), NaN before
        the first step
    """

    x: jax.Array
    controller_state: Any
    u_held: jax.Array
    fail_step: jax.Array
    fail_index: jax.Array
    rejected_x: jax.Array
    x_dot_prev: jax.Array


def initial_carry(
    model: Model, x0: Float[Array, " n_x"], controller: Controller | None
) -> LoopState:
    """Loop state at the start: nothing failed, zero inputs held."""
    c_state = None if controller is None else controller.init(x0)
    minus_one = jnp.asarray(-1)
    return LoopState(
        x0,
        c_state,
        jnp.zeros(model.n_inputs),
        minus_one,
        minus_one,
        jnp.zeros_like(x0),
        jnp.full_like(x0, jnp.nan),
    )


def advance(
    carry: LoopState,
    first_step: int | jax.Array,
    model: Model,
    env: Environment,
    t0: float | jax.Array,
    dt: float | jax.Array,
    schedule: Callable[[jax.Array], ArrayLike] | None,
    controller: Controller | None,
    settings: RunSettings,
) -> tuple[LoopState, Float[Array, "n_saves n_x"], Float[Array, "n_saves n_u"], Any]:
    """Integrate ``n_saves * save_every`` steps from global step ``first_step``; pure.

    Parameters
    ----------
    carry : loop state from ``initial_carry`` or a previous ``advance``
    first_step : index of the first step (``t = t0 + i dt``)
    model, env : Model, Environment
    t0, dt : start time of step 0 and step length [s]
    schedule : callable ``t -> u`` or None (used when there is no controller)
    controller : Controller or None; called every ``settings.control_every`` steps
    settings : RunSettings

    Returns
    -------
    carry : ``LoopState`` after the last step (``fail_step``, ``fail_index`` and
        ``rejected_x`` say whether and where it failed)
    xs : (n_saves, n_x) state at the end of each block of ``save_every`` steps
    us : (n_saves, n_u) input applied from the start of each block
    records : the controller's ``record`` after its call at the start of each block, stacked
        (None without a controller or when it records nothing)
    """
    n_u = model.n_inputs
    multistep = settings.method == "ab2"
    step_fn = None if multistep else settings.step_function()
    limits = settings.divergence_limit * jnp.asarray(model.layout.divergence_scales)
    adaptive = settings.method in ADAPTIVE_SOLVERS

    def one_step(carry: LoopState, i: jax.Array) -> tuple[LoopState, tuple[jax.Array, Any]]:
        x, c_state, u_held, fail_step, fail_index, fail_x, x_dot_prev = carry
        t = t0 + i * dt
        if controller is None:
            u = jnp.zeros(n_u) if schedule is None else schedule(t)
        else:
            c_state, u = lax.cond(
                i % settings.control_every == 0,
                lambda: controller.step(c_state, t, x),
                lambda: (c_state, u_held),
            )
        u = jnp.asarray(u, dtype=float).reshape(n_u)
        if step_fn is None:
            x_new, x_dot_prev = ab2_step(t, x, x_dot_prev, u, dt, model, env)
            ok = jnp.asarray(True)
        else:
            x_new, ok = step_fn(t, x, u, dt, model, env)
        x_new = normalize_quaternion(x_new, model)
        if adaptive:  # a failed solve is flagged here; divergence is found after the loop
            failed_now = (fail_step < 0) & ~ok
            fail_index = jnp.where(failed_now, -1, fail_index)
            fail_x = jnp.where(failed_now, x_new, fail_x)
            fail_step = jnp.where(failed_now, i, fail_step)
            x_new = jnp.where(fail_step >= 0, x, x_new)
        record = None if controller is None else controller.record(c_state)
        carry = LoopState(x_new, c_state, u, fail_step, fail_index, fail_x, x_dot_prev)
        return carry, (u, record)

    def one_save(carry, j):
        first = first_step + j * settings.save_every
        if settings.save_every == 1:
            carry, (u, record) = one_step(carry, first)
            return carry, (carry.x, u, record)
        # Only the block's first input and record are kept: carried, not stacked, so that the
        # loop's buffers stay small (``_saves_per_pack``).
        kept = jax.eval_shape(lambda: one_step(carry, first)[1])
        kept = jax.tree.map(lambda a: jnp.zeros(a.shape, a.dtype), kept)

        def step_keeping_first(state, i):
            carry, kept = state
            carry, out = one_step(carry, i)
            kept = jax.tree.map(lambda new, old: jnp.where(i == first, new, old), out, kept)
            return (carry, kept), None

        steps = first + jnp.arange(settings.save_every)
        (carry, (u, record)), _ = lax.scan(step_keeping_first, (carry, kept), steps)
        return carry, (carry.x, u, record)

    def save_pack(carry, saves):
        return lax.scan(one_save, carry, saves)

    x_start = carry.x
    pack = _saves_per_pack(carry.x.shape[-1], n_u, settings.n_saves)
    n_packed = settings.n_saves // pack * pack
    carry, (xs, us, records) = lax.scan(save_pack, carry, jnp.arange(n_packed).reshape(-1, pack))
    xs, us, records = jax.tree.map(lambda a: a.reshape(n_packed, *a.shape[2:]), (xs, us, records))
    if n_packed < settings.n_saves:
        carry, rest = lax.scan(one_save, carry, jnp.arange(n_packed, settings.n_saves))
        xs, us, records = jax.tree.map(
            lambda a, b: jnp.concatenate([a, b]), (xs, us, records), rest
        )
    carry, xs, us = _first_divergence(
        carry, xs, us, x_start, first_step, limits, env, settings.save_every
    )
    return carry, xs, us, records


SEQUENTIAL_BUFFER_BYTES = 512


def _saves_per_pack(n_x: int, n_u: int, n_saves: int) -> int:
    """Saved samples written per iteration of the outer loop.

    XLA's CPU runtime runs a loop body thunk by thunk in order only if every buffer it
    touches is at most 512 bytes (``ThunkExecutor``'s sequential threshold); otherwise it
    schedules the ~100 small kernels of an RK4 step as a task graph, which costs about 1.5 us
    a step. Writing each step into the whole output array made every step pay that; the
    samples are therefore collected in packs of at most 512 bytes (4 states of the 13-state
    rigid body) by an inner loop, and the outer loop, which runs once per pack, copies each
    pack into the output: 1.4x the steps/s of the full uett model saving every step
    (``bench/single.py``), bit for bit the same states.
    """
    per_sample = 8 * max(n_x, n_u, 1)
    return int(max(1, min(SEQUENTIAL_BUFFER_BYTES // per_sample, n_saves)))


def _first_divergence(
    carry: LoopState,
    xs: Float[Array, "n_saves n_x"],
    us: Float[Array, "n_saves n_u"],
    x_start: Float[Array, " n_x"],
    first_step: int | jax.Array,
    limits: Float[Array, " n_x"],
    env: Environment,
    save_every: int,
) -> tuple[LoopState, Float[Array, "n_saves n_x"], Float[Array, "n_saves n_u"]]:
    """Find the first saved state beyond the limits (or NaN), or whose altitude [m] is
    outside the atmosphere's range (``env.altitude_range``), and freeze the run before it.

    Checking the saved states once after the loop instead of every step inside it takes a
    reduction and three selects out of each step (1.6x faster RK4 for the uett preset,
    bench/single.py). A divergence is located to its block of ``save_every`` steps; the
    states after it keep the last good saved state, as before.
    """
    x, c_state, u_held, fail_step, fail_index, fail_x, x_dot_prev = carry
    runaway = ~jnp.all(jnp.abs(xs) <= limits, axis=1)  # False for NaN too
    h_min, h_max = env.altitude_range
    if isinstance(env.earth, FlatEarth):
        outside = (xs[:, 2] < -h_max) | (xs[:, 2] > -h_min)
    else:
        height = env.earth.height(xs[:, :3])
        outside = (height > h_max) | (height < h_min)
    bad = runaway | outside
    k = jnp.argmax(bad)
    diverged = jnp.any(bad) & (fail_step < 0)
    rejected = xs[k]
    last_good = jnp.where(k > 0, xs[jnp.maximum(k - 1, 0)], x_start)
    rows = jnp.arange(xs.shape[0])
    xs = jnp.where(diverged & (rows >= k)[:, None], last_good, xs)
    fail_step = jnp.where(diverged, first_step + (k + 1) * save_every - 1, fail_step)
    # a runaway state is the cause even if it also carried the vehicle out of the air
    fail_index = jnp.where(diverged, jnp.where(runaway[k], 0, 1), fail_index)
    fail_x = jnp.where(diverged, rejected, fail_x)
    x = jnp.where(diverged, last_good, x)
    carry = LoopState(x, c_state, u_held, fail_step, fail_index, fail_x, x_dot_prev)
    return carry, xs, us
