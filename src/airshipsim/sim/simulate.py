"""``simulate`` and ``integrate``: whole runs inside one ``jit`` + ``lax.scan``.

Input semantics (both methods): the input is sampled at the start of every step ``dt`` and
held over it (zero-order hold). A controller runs every ``controller.dt`` (a multiple of
``dt``) and its output is held in between. With an adaptive method, ``dt`` is the output and
input-sampling interval; inside it the solver picks its own steps to meet ``rtol``/``atol``.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import dataclasses
import math
import warnings
from collections import OrderedDict
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.build.model import build_model
from airshipsim.core.controller import Controller
from airshipsim.core.integrators import (
    ADAPTIVE_SOLVERS,
    LoopState,
    RunSettings,
    advance,
    initial_carry,
)
from airshipsim.core.model import Model
from airshipsim.environment.earth import FlatEarth
from airshipsim.environment.environment import Environment
from airshipsim.sensors.ekf import ErrorStateEkf
from airshipsim.sensors.loop import SensedLoop
from airshipsim.sensors.suite import SensorSuite
from airshipsim.sim.inputs import InitialState, InputSchedule
from airshipsim.sim.status import ended_by_burst, ended_by_power, run_status
from airshipsim.sim.trajectory import Trajectory

if TYPE_CHECKING:
    from typing import TypeVar

    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.vehicle.spec import VehicleSpec

    _F = TypeVar("_F", bound=Callable[..., Any])

    # What ``simulate`` accepts as open-loop inputs, and what ``advance`` calls.
    Inputs = InputSchedule | ArrayLike | Callable[[jax.Array], ArrayLike] | None
    Schedule = InputSchedule | Callable[[jax.Array], ArrayLike] | None
    # ``advance`` with the model bound: (carry, first_step, env, t0, dt, schedule,
    # controller, settings) -> (carry, xs, us)
    Loop = Callable[
        [
            LoopState,
            jax.Array,
            Environment,
            jax.Array,
            jax.Array,
            Schedule,
            Controller | None,
            RunSettings,
        ],
        tuple[LoopState, jax.Array, jax.Array, Any],
    ]

__all__ = ["simulate", "integrate", "METHODS", "SimulationDivergedWarning"]

METHODS = (
    "rk4",
    "ab2",
    *ADAPTIVE_SOLVERS,
)  # the general methods; ``"euler"`` only reproduces codes


class SimulationDivergedWarning(RuntimeWarning):
    """A run stopped early because a state became non-finite or too large."""


@eqx.filter_jit
def advance_jit(
    carry: LoopState,
    first_step: int | jax.Array,
    model: Model,
    env: Environment,
    t0: float | jax.Array,
    dt: float | jax.Array,
    schedule: Schedule,
    controller: Controller | None,
    settings: RunSettings,
) -> tuple[LoopState, Float[Array, "n_saves n_x"], Float[Array, "n_saves n_u"], Any]:
    return advance(carry, first_step, model, env, t0, dt, schedule, controller, settings)


_PER_MODEL: OrderedDict[tuple[int, str], tuple[Model, Any]] = OrderedDict()
# (id(model), kind) -> (model, compiled function)
_PER_MODEL_SIZE = 16


def per_model(model: Model, kind: str, factory: Callable[[Model], _F]) -> _F:
    """A function compiled for one model object, cached for the last 16 (model, kind) pairs."""
    key = (id(model), kind)
    entry = _PER_MODEL.get(key)
    if entry is not None and entry[0] is model:
        _PER_MODEL.move_to_end(key)
        return entry[1]
    function = factory(model)
    _PER_MODEL[key] = (model, function)
    if len(_PER_MODEL) > _PER_MODEL_SIZE:
        _PER_MODEL.popitem(last=False)
    return function


def specialized_advance(model: Model) -> Loop:
    """``advance`` compiled with ``model``'s numbers as constants.

    XLA then folds the geometry (strip stations, fin normals, mass matrix) into the kernels:
    about 2x faster for the full aerodynamic model (``bench/single.py``). One compilation per
    model object; ``integrate`` and parameter batches keep the model traced, so gradients and
    vmaps over parameters are unaffected.
    """

    def factory(model):
        @eqx.filter_jit
        def run(carry, first_step, env, t0, dt, schedule, controller, settings):
            return advance(carry, first_step, model, env, t0, dt, schedule, controller, settings)

        return run

    return per_model(model, "advance", factory)


_sensed_initial_carry = eqx.filter_jit(initial_carry)
"""``initial_carry`` compiled: the sensors' first samples and the filter's start are hundreds
of small operations, seconds when dispatched one by one."""

_SEEN: OrderedDict[int, Model] = OrderedDict()
# id(model) -> model, models simulated once (for compile_model=None)


def _loop_for(model: Model, compile_model: bool | None) -> Loop:
    """The loop to run ``model`` with: model-specialized or traced (``compile_model``)."""
    if compile_model is None:
        if per_model_cached(model, "advance") or _SEEN.get(id(model)) is model:
            compile_model = True
        else:
            _SEEN[id(model)] = model
            if len(_SEEN) > _PER_MODEL_SIZE:
                _SEEN.popitem(last=False)
    if compile_model:
        return specialized_advance(model)

    def traced(carry, first_step, env, t0, dt, schedule, controller, settings):
        return advance_jit(carry, first_step, model, env, t0, dt, schedule, controller, settings)

    return traced


def per_model_cached(model: Model, kind: str) -> bool:
    """Whether a function for this model object and kind is compiled already."""
    entry = _PER_MODEL.get((id(model), kind))
    return entry is not None and entry[0] is model


def as_model(vehicle: Model | VehicleSpec | str) -> Model:
    return vehicle if isinstance(vehicle, Model) else build_model(vehicle)


def as_schedule(inputs: Inputs, model: Model) -> Schedule:
    if inputs is None or isinstance(inputs, InputSchedule):
        schedule = inputs
    elif callable(inputs):
        return inputs
    else:
        values = np.asarray(inputs, dtype=float).reshape(1, -1)
        schedule = InputSchedule([0.0], values)
    if schedule is not None and schedule.n_inputs != model.n_inputs:
        raise ValueError(
            f"inputs have {schedule.n_inputs} columns but the model has {model.n_inputs} "
            f"inputs {list(model.input_names)}"
        )
    return schedule


def step_count(duration: float, dt: float, save_every: int, controller: Controller | None) -> int:
    for name, value in (("duration", duration), ("dt", dt)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number of seconds, got {value!r}")
    n_steps = int(round(duration / dt))
    if abs(n_steps * dt - duration) > 1e-9 * max(duration, 1.0):
        raise ValueError(f"duration {duration} s is not a whole number of steps dt = {dt} s")
    if not isinstance(save_every, int) or save_every < 1 or n_steps % save_every:
        raise ValueError(
            f"save_every must be a positive integer dividing the {n_steps} steps, got {save_every}"
        )
    if controller is not None:
        if not isinstance(controller, Controller):
            raise TypeError("controller must be an airshipsim.Controller (init, step, dt)")
        ratio = controller.dt / dt
        if controller.dt <= 0 or abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(f"controller.dt = {controller.dt} s must be a multiple of dt = {dt} s")
    return n_steps


def run_settings(
    n_steps: int,
    dt: float | jax.Array,
    controller: Controller | None,
    save_every: int,
    *options: *tuple[str, float, float, int, float],
) -> RunSettings:
    """Static run settings; ``dt`` must be concrete to count steps per controller sample."""
    control_every = 1 if controller is None else max(1, int(round(controller.dt / float(dt))))
    return RunSettings(n_steps // save_every, save_every, *options, control_every)


def simulate(
    vehicle: Model | VehicleSpec | str,
    duration: float,
    dt: float = 0.01,
    initial: InitialState | None = None,
    inputs: Inputs = None,
    controller: Controller | None = None,
    env: Environment | None = None,
    method: str = "rk4",
    *,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    save_every: int = 1,
    t0: float = 0.0,
    max_steps: int = 100_000,
    divergence_limit: float = 1e8,
    progress: Callable[[float], None] | None = None,
    compile_model: bool | None = None,
    sensors: SensorSuite | None = None,
    sensor_seed: int = 0,
    estimator: ErrorStateEkf | None = None,
) -> Trajectory:
    """Simulate one vehicle.

    Parameters
    ----------
    vehicle : Model, VehicleSpec or str
        The vehicle (a model, a description, a preset name or a TOML path).
    duration : float
        Simulated time [s]; a whole number of steps ``dt``.
    dt : float
        Step [s] (RK4) or output/input-sampling interval (adaptive methods).
    initial : InitialState, optional
        Initial condition; default at rest at the origin, level.
    inputs : InputSchedule, array_like (n_u,), callable ``t -> u``, or None
        Open-loop inputs (zero-order hold at the step start); ignored with a controller.
    controller : Controller, optional
        Closed-loop controller with its own state, run every ``controller.dt``.
    env : Environment, optional
        Atmosphere, gravity and wind; default US 1976, 9.80665 m/s^2, calm.
    method : str
        ``"rk4"`` (fixed step), ``"ab2"`` (Adams-Bashforth 2, fixed step, one evaluation a
        step: for small steps, ``core/integrators.py``), ``"euler"`` (forward Euler, only to
        reproduce codes that use it) or ``"dopri5"`` / ``"adaptive"``, ``"dopri8"``,
        ``"tsit5"``.
    rtol, atol : float
        Tolerances of the adaptive methods.
    save_every : int
        Save one sample every this many steps.
    t0 : float
        Start time [s].
    max_steps : int
        Step limit of the adaptive solver per interval ``dt``.
    divergence_limit : float
        A state component beyond this magnitude, scaled per state by
        ``layout.divergence_scales`` (default: 1e8 m, 1e5 m/s, 1e4 rad/s), stops the run.
    compile_model : bool, optional
        Compile the model's numbers into the kernel (about 2x faster for the full
        aerodynamic model, one compilation per model object). ``None`` (default) does so from
        the second run of the same model object on, so a sweep over many models does not
        recompile while repeated runs get the speed; ``True`` always, ``False`` never.
    progress : callable, optional
        Called with the fraction done (0..1) between chunks of the run (the CLI's bar).
    sensors : SensorSuite, optional
        Sensors sampled inside the loop every step (``build_sensors(spec)``; docs/sensors.md);
        their outputs are the trajectory's channels ``<sensor>_<channel>``.
    sensor_seed : int
        Seed of the sensors' random errors (and of the estimator's initial error).
    estimator : ErrorStateEkf, optional
        A navigation filter on ``sensors`` (``ErrorStateEkf.for_suite``; docs/navigation.md):
        the controller sees its estimate, and its estimates, standard deviations and
        consistency statistics are channels ``ekf_*``.

    Returns
    -------
    Trajectory
        ``status.ok`` is False and the history ends at the last good sample if the run
        diverged; a ``SimulationDivergedWarning`` is issued as well.
    """
    model = as_model(vehicle)
    env = env if env is not None else Environment()
    initial = initial if initial is not None else InitialState()
    n_steps = step_count(duration, dt, save_every, controller)
    schedule = None if controller is not None else as_schedule(inputs, model)
    if estimator is not None and sensors is None:
        raise ValueError("simulate: an estimator needs the sensors it fuses (sensors=...)")
    if estimator is not None and not isinstance(env.earth, FlatEarth):
        raise ValueError("simulate: the estimator navigates on the flat earth (Environment())")
    if estimator is not None and sensors is not None:
        estimator.check_suite(sensors)
    if sensors is not None:
        if not isinstance(sensors, SensorSuite):
            raise TypeError("sensors must be an airshipsim SensorSuite (build_sensors)")
        controller = SensedLoop(
            float(dt), sensors.with_tick(dt), model, env, controller, schedule,
            jax.random.key(sensor_seed), float(t0), estimator,
        )  # fmt: skip
        schedule = None
    x0 = initial.to_state(model, env)
    n_saves = n_steps // save_every
    settings = run_settings(
        n_steps, dt, controller, save_every, method, rtol, atol, max_steps, divergence_limit
    )
    chunks = _chunk_sizes(n_saves) if progress is not None else [n_saves]
    start = _sensed_initial_carry if isinstance(controller, SensedLoop) else initial_carry
    carry = start(model, x0, controller)
    t0_, dt_ = jnp.asarray(float(t0)), jnp.asarray(float(dt))
    xs_parts, us_parts, record_parts, done = [], [], [], 0
    loop = _loop_for(model, compile_model)
    for size in chunks:
        carry, xs, us, records = loop(
            carry,
            jnp.asarray(done * save_every),
            env,
            t0_,
            dt_,
            schedule,
            controller,
            dataclasses.replace(settings, n_saves=size),
        )
        xs_parts.append(np.asarray(xs))
        us_parts.append(np.asarray(us))
        if sensors is not None:
            record_parts.append(np.asarray(records))
        done += size
        if progress is not None:
            progress(done / n_saves)
        if int(carry.fail_step) >= 0:
            break
    diverged = int(carry.fail_step) >= 0 and int(carry.fail_index) >= 0
    if diverged and save_every > 1 and controller is None:
        carry = _refine_divergence(model, loop, carry, env, t0_, dt_, schedule, settings)
    traj = _trajectory(model, env, x0, carry, xs_parts, us_parts, t0, dt, settings)
    if not isinstance(controller, SensedLoop):
        return traj
    return _with_sensor_channels(traj, controller, record_parts)


def _with_sensor_channels(
    traj: Trajectory, loop: SensedLoop, parts: list[np.ndarray]
) -> Trajectory:
    """The trajectory with the sensors' outputs as channels: row k as delivered at sample k
    (the last sample holds the one before it, as the inputs do)."""
    values = np.concatenate(parts, axis=0)
    values = np.concatenate([values, values[-1:]], axis=0)[: len(traj)]
    names = loop.channel_names
    recorded = {name: values[:, i] for i, name in enumerate(names)}
    return Trajectory(
        traj.time, traj.states, traj.inputs, traj.model, traj.env, traj.status,
        recorded, loop.channel_units,
    )  # fmt: skip


def _refine_divergence(
    model: Model,
    loop: Loop,
    carry: LoopState,
    env: Environment,
    t0: jax.Array,
    dt: jax.Array,
    schedule: Schedule,
    settings: RunSettings,
) -> LoopState:
    """Rerun the block that diverged step by step from its last good state: the exact step
    and the state that ran away (the loop itself checks only the saved states)."""
    start = int(carry.fail_step) - settings.save_every + 1
    fine = dataclasses.replace(settings, save_every=1, n_saves=settings.save_every)
    redo, _, _, _ = loop(
        initial_carry(model, carry.x, None), jnp.asarray(start), env, t0, dt, schedule, None, fine
    )
    # the last good step names the runaway state
    return redo._replace(controller_state=carry.controller_state, u_held=carry.u_held)


def integrate(
    model: Model,
    x0: Float[Array, " n_x"],
    n_steps: int,
    dt: float | jax.Array,
    *,
    env: Environment | None = None,
    inputs: Inputs = None,
    controller: Controller | None = None,
    method: str = "rk4",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    save_every: int = 1,
    t0: float | jax.Array = 0.0,
    max_steps: int = 100_000,
    divergence_limit: float = 1e8,
) -> tuple[Float[Array, "n_saves+1 n_x"], Float[Array, "n_saves n_u"], jax.Array]:
    """The pure JAX core of ``simulate``: differentiable, traceable by ``jit`` and ``vmap``.

    Parameters
    ----------
    model : Model
    x0 : (n_x,) initial state (``InitialState.to_state(model)``)
    n_steps : int
        Number of steps (static: a duration becomes a step count).
    dt, t0 : step and start time [s]; may be traced.
    env, inputs, controller, method, rtol, atol, save_every, max_steps, divergence_limit
        As in ``simulate``.

    Returns
    -------
    xs : jax.Array, shape (n_steps // save_every + 1, n_x)
        States at ``t0 + k save_every dt``; after a divergence they stay at the last good one.
    us : jax.Array, shape (n_steps // save_every, n_u)
        Input applied from the start of each saved interval.
    fail_step : jax.Array
        -1, or the step at which the run diverged.
    """
    env = env if env is not None else Environment()
    schedule = None if controller is not None else as_schedule(inputs, model)
    settings = run_settings(
        n_steps, dt, controller, save_every, method, rtol, atol, max_steps, divergence_limit
    )
    carry = initial_carry(model, x0, controller)
    t0, dt = jnp.asarray(t0, dtype=float), jnp.asarray(dt, dtype=float)
    carry, xs, us, _ = advance(carry, 0, model, env, t0, dt, schedule, controller, settings)
    return jnp.concatenate([jnp.asarray(x0)[None, :], xs], axis=0), us, carry.fail_step


def _chunk_sizes(n_saves: int, target: int = 50) -> list[int]:
    size = max(1, n_saves // target)
    sizes = [size] * (n_saves // size)
    if n_saves % size:
        sizes.append(n_saves % size)
    return sizes


def _trajectory(
    model: Model,
    env: Environment,
    x0: jax.Array,
    carry: LoopState,
    xs_parts: list[np.ndarray],
    us_parts: list[np.ndarray],
    t0: float,
    dt: float,
    settings: RunSettings,
) -> Trajectory:
    xs = np.concatenate([np.asarray(x0)[None, :], *xs_parts], axis=0)
    us = np.concatenate(us_parts, axis=0)
    us = np.concatenate([us, us[-1:]], axis=0) if len(us) else np.zeros((1, model.n_inputs))
    status = run_status(
        model,
        t0,
        dt,
        carry,
        settings.divergence_limit,
        env,
        us[min(int(carry.fail_step) // settings.save_every, len(us) - 1)],
    )
    if not status.ok:
        keep = int(carry.fail_step) // settings.save_every + 1
        xs, us = xs[:keep], us[:keep]
        warnings.warn(status.message, SimulationDivergedWarning, stacklevel=3)
    time = t0 + dt * settings.save_every * np.arange(len(xs))
    return ended_by_power(ended_by_burst(Trajectory(time, xs, us, model, env, status)))
