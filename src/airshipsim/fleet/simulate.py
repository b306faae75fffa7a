"""Fleets: N vehicles in one compiled ``lax.scan``, coupled through an interaction hook.

The fleet state is ``X`` of shape ``(N, n_x)``, one row per vehicle (``model.layout``). Every
vehicle obeys the one right-hand side, ``dynamics.derivatives``, evaluated for all vehicles
at once with ``vmap``; the environment is shared and each vehicle samples the wind at its own
position. Inter-vehicle forces (contacts, tethers, ...) come from one callable

    interaction(t, X) -> (N, 6)

that returns an extra body-axis wrench about each vehicle's origin [N, N m] computed from all
vehicles' states; it enters ``derivatives`` as ``tau_extra``. The step is a synchronous RK4 of
the whole fleet (seed 000's ``BLIMPAGE.m`` at dt = 0.01 s, docs/papers 000.1): every stage
evaluates the interaction and all vehicles' derivatives on the stage states
(``coupling="synchronous"``, the classical RK4 of the coupled system, fourth order, and for
forces that are equal and opposite it keeps the total momentum's linear invariant exactly).
``coupling="frozen"`` is the seed code's variant: each vehicle's stages perturb only its own
state, the others frozen at the step start (first order in the coupling). Inputs are sampled
at the step start and held (zero-order hold); controllers run per vehicle (``vmap``), each with
its own state and, given as a list, its own parameters (e.g. waypoints).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jax import lax

from airshipsim.core.controller import Controller
from airshipsim.core.dynamics import derivatives, require_planar
from airshipsim.core.integrators import LoopState, normalize_quaternion, rk4
from airshipsim.environment.earth import FlatEarth
from airshipsim.environment.environment import Environment
from airshipsim.fleet.trajectory import FleetTrajectory
from airshipsim.lanes import batch_map, resolve_batching
from airshipsim.sim.batch import stack_models, stack_trees
from airshipsim.sim.inputs import InitialState
from airshipsim.sim.simulate import SimulationDivergedWarning, as_model, step_count
from airshipsim.sim.status import run_status
from airshipsim.sim.trajectory import SimulationStatus

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["simulate_fleet", "fleet_derivatives", "FleetTrajectory", "COUPLINGS"]

COUPLINGS = ("synchronous", "frozen")


def fleet_derivatives(
    t: ArrayLike,
    X: Float[Array, "N n_x"],
    U: Float[Array, "N n_u"],
    model: Model,
    env: Environment,
    interaction: Callable[..., ArrayLike] | None = None,
    *,
    batched: bool = False,
    frozen: Float[Array, "N n_x"] | None = None,
    batching: str = "auto",
) -> Float[Array, "N n_x"]:
    """``(N, n_x)`` state derivatives of a fleet: per-vehicle ``derivatives`` + interaction.

    Parameters
    ----------
    t : float
        Time [s].
    X : jax.Array, shape (N, n_x)
        States of the vehicles.
    U : jax.Array, shape (N, n_u)
        Inputs of the vehicles.
    model : Model
        One model for all vehicles, or (``batched=True``) a ``stack_models`` stack.
    env : Environment
        Shared environment; each vehicle samples it at its own position.
    interaction : callable ``(t, X) -> (N, 6)``, optional
        Extra body wrench about each vehicle's origin [N, N m].
    batched : bool
        Whether ``model``'s array leaves carry a leading vehicle axis.
    frozen : jax.Array, shape (N, n_x), optional
        States at the step start: vehicle ``i``'s interaction wrench is then computed with
        the others at ``frozen`` and itself at ``X[i]`` (seed 000's update).

    Returns
    -------
    jax.Array, shape (N, n_x)
    """
    n = X.shape[0]
    tau: jax.Array | None
    if interaction is None:
        tau = None
    elif frozen is None:
        tau = jnp.asarray(interaction(t, X), dtype=float).reshape(n, 6)
    else:
        own = lambda i, x_i: jnp.asarray(interaction(t, frozen.at[i].set(x_i)))[i]
        tau = jax.vmap(own)(jnp.arange(n), X)
    params, static = eqx.partition(model, eqx.is_array)

    def one(x, u, p, w):
        return derivatives(t, x, u, eqx.combine(p, static), env, w)

    axes = (0, 0, 0 if batched else None, None if tau is None else 0)
    with jax.named_scope("vehicle_dynamics"):  # phase names: bench/profile_fleet.py
        return batch_map(one, in_axes=axes, batching=batching)(X, U, params, tau)


class _ConstantInputs(eqx.Module):
    values: jax.Array

    def __call__(self, t):
        return self.values


@dataclasses.dataclass(frozen=True)
class _FleetSettings:
    n_saves: int
    save_every: int
    control_every: int
    coupling: str
    batched_model: bool
    batched_controller: bool
    batching: str


@eqx.filter_jit
def _fleet_loop(X0, model, env, t0, dt, inputs, controller, interaction, settings):
    """Whole fleet run: ``(Xs (n_saves, N, n_x), Us (n_saves, N, n_u))``; pure."""
    n, n_u = X0.shape[0], len(model.input_names)
    if controller is not None:
        c_params, c_static = eqx.partition(controller, eqx.is_array)
        c_axis = 0 if settings.batched_controller else None
        c_init = jax.vmap(lambda p, x: eqx.combine(p, c_static).init(x), in_axes=(c_axis, 0))
        c_step = batch_map(
            lambda p, c, t, x: eqx.combine(p, c_static).step(c, t, x),
            in_axes=(c_axis, 0, None, 0),
            batching=settings.batching,
        )
        C0 = c_init(c_params, X0)
    else:
        C0 = None
    normalize = jax.vmap(lambda x: normalize_quaternion(x, model))  # static layout only

    prepare = getattr(interaction, "prepare", None)  # step-start data, e.g. a neighbour list

    def one_step(carry, i):
        X, C, U_held, P = carry  # states, controller states, held inputs, prepared data
        t = t0 + i * dt
        if controller is None:
            U = jnp.broadcast_to(jnp.zeros(n_u) if inputs is None else inputs(t), (n, n_u))
        else:
            with jax.named_scope("controller"):
                C, U = lax.cond(
                    i % settings.control_every == 0,
                    lambda: c_step(c_params, C, t, X),
                    lambda: (C, U_held),
                )
        U = jnp.asarray(U, dtype=float).reshape(n, n_u)
        frozen = X if settings.coupling == "frozen" else None
        stage_interaction = interaction
        if prepare is not None:
            with jax.named_scope("neighbour_list"):
                P = prepare(X, P)
            stage_interaction = lambda tt, XX: interaction(tt, XX, P)
        f = lambda tt, XX: fleet_derivatives(
            tt, XX, U, model, env, stage_interaction, batched=settings.batched_model,
            frozen=frozen, batching=settings.batching,
        )  # fmt: skip
        return (normalize(rk4(f, t, X, dt)), C, U, P), U

    def one_save(carry, j):
        steps = j * settings.save_every + jnp.arange(settings.save_every)
        carry, Us = lax.scan(one_step, carry, steps)
        X, _, _, _ = carry
        return carry, (X, Us[0])

    carry = (X0, C0, jnp.zeros((n, n_u)), None if prepare is None else prepare(X0))
    _, (Xs, Us) = lax.scan(one_save, carry, jnp.arange(settings.n_saves))
    return Xs, Us


def _models(models_or_model):
    if isinstance(models_or_model, list | tuple):
        models = [as_model(m) for m in models_or_model]
        if not models:
            raise ValueError("simulate_fleet: the list of models is empty")
        return stack_models(models), models, True
    model = as_model(models_or_model)
    return model, None, False


def _initial(initial_states, models, template, count):
    if isinstance(initial_states, np.ndarray | jax.Array):
        X0 = np.asarray(initial_states, dtype=float)
    else:
        states = list(initial_states)
        if not all(isinstance(s, InitialState) for s in states):
            raise TypeError("initial_states must be InitialState objects or an (N, n_x) array")
        if count and len(states) != count:
            raise ValueError(f"{count} models but {len(states)} initial states")
        X0 = np.stack(
            [
                np.asarray(s.to_state(models[i] if models else template))
                for i, s in enumerate(states)
            ]
        )
    if X0.ndim != 2 or X0.shape[1] != template.n_states or (count and X0.shape[0] != count):
        want = f"({count or 'N'}, {template.n_states})"
        raise ValueError(f"initial states must have shape {want}, got {X0.shape}")
    if not np.all(np.isfinite(X0)):
        raise ValueError("initial states must be finite")
    if template.options.planar:
        for i, x in enumerate(X0):
            require_planar(x, f"initial state of vehicle {i}")
    return X0


def _controllers(controllers, n, dt, duration, save_every):
    if controllers is None:
        return None, False, 1
    batched = isinstance(controllers, list | tuple)
    group = list(controllers) if batched else [controllers]
    if batched and len(group) != n:
        raise ValueError(f"{n} vehicles but {len(group)} controllers")
    for c in group:
        step_count(duration, dt, save_every, c)  # validates the type and controller.dt
    controller = stack_trees(group, "controllers", "static fields or waypoint counts differ")
    controller = controller if batched else group[0]
    return controller, batched, max(1, int(round(group[0].dt / float(dt))))


def _inputs(inputs, n, n_u):
    if inputs is None or callable(inputs):
        return inputs
    values = np.asarray(inputs, dtype=float)
    if values.shape not in ((n_u,), (n, n_u)) or not np.all(np.isfinite(values)):
        raise ValueError(f"inputs must be finite, shape ({n_u},) or ({n}, {n_u}): {values.shape}")
    return _ConstantInputs(jnp.broadcast_to(jnp.asarray(values), (n, n_u)))


def simulate_fleet(
    models_or_model: Model | VehicleSpec | str | Sequence[Model | VehicleSpec | str],
    duration: float,
    dt: float = 0.01,
    initial_states: Sequence[InitialState] | np.ndarray | jax.Array | None = None,
    controllers: Controller | Sequence[Controller] | None = None,
    env: Environment | None = None,
    interaction: Callable | None = None,
    save_every: int = 1,
    *,
    inputs: npt.ArrayLike | Callable[[jax.Array], ArrayLike] | None = None,
    coupling: str = "synchronous",
    t0: float = 0.0,
    divergence_limit: float = 1e8,
    batching: str = "auto",
) -> FleetTrajectory:
    """Simulate N vehicles together: synchronous RK4 in one compiled ``lax.scan``.

    Parameters
    ----------
    models_or_model : Model, VehicleSpec, str, or sequence of them
        One vehicle broadcast to all N, or one per vehicle (same structure, different
        numbers: ``stack_models``).
    duration : float
        Simulated time [s]; a whole number of steps ``dt``.
    dt : float
        RK4 step [s] (seed 000: 0.01 s).
    initial_states : sequence of InitialState or array (N, n_x)
        One initial condition per vehicle; N is their number. With a planar model
        (``ModelOptions(planar=True)``) each must be level with ``w = p = q = 0``.
    controllers : Controller or sequence of Controller, optional
        One controller for every vehicle (same parameters), or one per vehicle (same type
        and static fields, e.g. ``WaypointPD`` with the same number of waypoints: stacked
        and ``vmap``ped); each vehicle has its own controller state.
    env : Environment, optional
        Shared environment; default US 1976, 9.80665 m/s^2, calm.
    interaction : callable ``(t, X (N, n_x)) -> (N, 6)``, optional
        Extra body wrenches about the vehicles' origins [N, N m] from all states, evaluated
        in every RK4 stage (contacts plug in here). A plain function is a compile-time
        constant; an ``equinox.Module`` keeps its arrays traced. If it has a method
        ``prepare(X, previous)``, that is called at every step start on the states and the
        last step's result (``previous=None`` before the first), and its result passed to
        every stage as ``interaction(t, X, prepared)`` (a contact neighbour list).
    save_every : int
        Save one sample every this many steps.
    inputs : array_like (n_u,) or (N, n_u), or callable ``t -> (N, n_u)``, optional
        Open-loop inputs when there are no controllers; default zero.
    coupling : {"synchronous", "frozen"}
        Interaction in the RK4 stages: all vehicles at their stage states (default), or
        seed 000's code, the others frozen at the step start.
    t0 : float
        Start time [s].
    divergence_limit : float
        As in ``simulate``; the first vehicle beyond it stops the record.
    batching : {"auto", "vmap", "lanes"}
        How the per-vehicle dynamics and controllers are batched (``airshipsim.lanes``):
        ``"auto"`` is lanes on a CPU and ``jax.vmap`` elsewhere; the results agree to
        rounding.

    Returns
    -------
    FleetTrajectory
        ``status.ok`` is False, the record truncated at the last good sample and a
        ``SimulationDivergedWarning`` issued if a vehicle diverged.
    """
    if coupling not in COUPLINGS:
        raise ValueError(f"coupling must be one of {COUPLINGS}, got {coupling!r}")
    if env is not None and not isinstance(env.earth, FlatEarth):
        raise ValueError("simulate_fleet: fleets fly on the flat earth (their contacts in NED)")
    batching = resolve_batching(batching)
    model, models, batched_model = _models(models_or_model)
    template = models[0] if models else model
    if initial_states is None:
        raise ValueError("simulate_fleet needs initial_states (one per vehicle)")
    count = len(models) if models else 0
    X0 = _initial(initial_states, models, template, count)
    n = X0.shape[0]
    n_steps = step_count(duration, dt, save_every, None)
    controller, batched_controller, control_every = _controllers(
        controllers, n, dt, duration, save_every
    )
    if interaction is not None and not callable(interaction):
        raise TypeError("interaction must be a callable (t, X) -> (N, 6)")
    settings = _FleetSettings(
        n_steps // save_every, save_every, control_every, coupling, batched_model,
        batched_controller, batching,
    )  # fmt: skip
    env = env if env is not None else Environment()
    Xs, Us = _fleet_loop(
        jnp.asarray(X0),
        model,
        env,
        jnp.asarray(float(t0)),
        jnp.asarray(float(dt)),
        _inputs(inputs, n, template.n_inputs),
        controller,
        interaction,
        settings,
    )
    states = np.concatenate([X0[None], np.asarray(Xs)], axis=0)
    us = np.asarray(Us).reshape(-1, n, template.n_inputs)
    us = np.concatenate([us, us[-1:]], axis=0) if len(us) else np.zeros((1, n, template.n_inputs))
    states, us, status = _check(states, us, models or [template] * n, t0, dt, save_every,
                                divergence_limit, env)  # fmt: skip
    time = t0 + dt * save_every * np.arange(len(states))
    return FleetTrajectory(time, states, us, model, env, status, batched_model, interaction)


def _check(states, us, models, t0, dt, save_every, limit, env):
    """Truncate at the first saved sample where a vehicle is beyond its limits (or NaN)."""
    scales = np.asarray(models[0].layout.divergence_scales)
    bad = ~np.all(np.abs(states) <= limit * scales, axis=2)  # (T, N), True for NaN
    if not bad.any():
        return states, us, SimulationStatus(ok=True)
    k, i = (int(a[0]) for a in np.nonzero(bad))
    carry = LoopState(
        states[max(k - 1, 0), i], None, None, k * save_every - 1, 0, states[k, i], None
    )
    status = run_status(models[i], t0, dt, carry, limit, env, us[max(k - 1, 0), i])
    status = dataclasses.replace(status, message=f"vehicle {i}: {status.message}")
    warnings.warn(status.message, SimulationDivergedWarning, stacklevel=3)
    return states[:k], us[:k], status
