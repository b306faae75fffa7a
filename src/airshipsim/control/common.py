"""Shared pieces of the controllers: angle wrapping, input lookup and the air-relative velocity.

Conventions (docs/conventions.md): NED earth axes, FRD body axes, yaw ``psi`` positive nose-right
(clockwise seen from above), SI units and radians.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, cast

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.core.dynamics import flight_state
from airshipsim.environment.environment import Environment
from airshipsim.frames import quat_to_euler
from airshipsim.state import RIGID_BODY_LAYOUT

if TYPE_CHECKING:
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = [
    "body_x_heading",
    "wrap_angle",
    "input_indices",
    "input_gains",
    "AirVelocity",
    "rigid_body_parts",
]

_P_N, _Q_NB, _NU = (RIGID_BODY_LAYOUT.slice(b) for b in ("p_n", "q_nb", "nu"))


def rigid_body_parts(
    x: Float[Array, " n_x"],
) -> tuple[Float[Array, " 3"], Float[Array, " 3"], Float[Array, " 6"]]:
    """``(p_n (3,) [m], euler (3,) [rad], nu (6,) [m/s, rad/s])`` of a state vector.

    The rigid-body blocks come first in every layout (``state.RIGID_BODY_LAYOUT``); the
    Euler angles are ``frames.quat_to_euler`` of ``q_nb``.
    """
    return x[_P_N], quat_to_euler(x[_Q_NB]), x[_NU]


def body_x_heading(q_nb: Float[Array, " 4"]) -> Float[Array, " 2"]:
    """``(R_00, R_10)``: north and east components of the body x axis [-], a positive
    multiple ``cos(theta) (cos psi, sin psi)`` of the heading direction, from the quaternion
    without an angle (Fossen 2021, eq. 2.72). Zero with the nose straight up or down, where
    the heading is undefined (``quat_to_euler`` then keeps ``psi -/+ phi`` in ``psi``)."""
    w, x, y, z = q_nb[0], q_nb[1], q_nb[2], q_nb[3]
    return jnp.stack([1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + z * w)])


def wrap_angle(angle: ArrayLike) -> jax.Array:
    """Angle wrapped to -pi..pi [rad], ``atan2(sin a, cos a)``: exact and traceable.

    Half a turn maps to ``+pi`` or ``-pi`` depending on the rounding of ``sin``; every
    other angle to its unique representative in (-pi, pi).

    The wrap-safe heading error of seed 000 (docs/papers 000.1 eq. 12) is
    ``wrap_angle(psi - psi_c)``; from 350 deg to 10 deg the error ``wrap(10 - 350)`` is +20 deg.
    """
    angle = jnp.asarray(angle, dtype=float)
    return jnp.arctan2(jnp.sin(angle), jnp.cos(angle))


def input_indices(model: Model, names: Sequence[str]) -> tuple[int, ...]:
    """Static indices of the named inputs in ``u`` (``model.input_names``).

    Raises
    ------
    ValueError
        A name is not an input of the model; the message lists the model's inputs.
    """
    out = []
    for name in names:
        if name not in model.input_names:
            raise ValueError(
                f"vehicle {model.name!r} has no input {name!r}; its inputs are "
                f"{list(model.input_names)}"
            )
        out.append(model.input_names.index(name))
    if len(set(out)) != len(out):
        raise ValueError(f"inputs listed twice: {list(names)}")
    return tuple(out)


def input_gains(
    model: Model, inputs: str | Sequence[str] | Mapping[str, float]
) -> tuple[tuple[int, ...], Float[Array, " k"]]:
    """Indices and gains of a controller output mapped onto named inputs.

    Parameters
    ----------
    model : Model
    inputs : str, sequence of str, or mapping of str to float
        One input name (gain 1); several names (the output split equally, gain ``1/k``
        each, so the output is their sum, e.g. the total thrust of a pair); or explicit
        gains ``{name: gain}`` [input unit per output unit].

    Returns
    -------
    (tuple of int, jax.Array)
        Static indices into ``u`` and the gains, shape (k,).
    """
    if isinstance(inputs, str):
        names, gains = [inputs], [1.0]
    elif isinstance(inputs, Mapping):
        names, gains = list(inputs), [float(g) for g in inputs.values()]
    else:
        names = list(inputs)
        gains = [1.0 / max(len(names), 1)] * len(names)
    if not names:
        raise ValueError("a controller needs at least one input name")
    return input_indices(model, names), jnp.asarray(gains, dtype=float)


class AirVelocity(eqx.Module):
    """Body-axis velocity relative to the air, as the dynamics and ``traj["airspeed"]`` see it.

    ``v_r = nu[:3] - R_nb^T v_wind_n(t, p_cv)``: the body origin's velocity less the wind
    sampled at the centre of volume (``dynamics.flight_state``, whose ``nu_r`` this is). A
    controller's ``step`` receives only ``(t, x)``, so a controller that needs air data
    carries the model and the environment with it.

    Parameters
    ----------
    model : Model
    env : Environment, optional
        Default: ``Environment()`` (calm air: the air-relative velocity is the ground one).
    """

    model: eqx.Module
    env: Environment

    def __init__(self, model: Model, env: Environment | None = None):
        self.model = model
        self.env = env if env is not None else Environment()

    def __call__(self, t: ArrayLike, x: Float[Array, " n_x"]) -> Float[Array, " 3"]:
        """``v_r`` [m/s], body axes, shape (3,)."""
        model = cast("Model", self.model)  # the field is typed eqx.Module
        u = jnp.zeros(model.n_inputs)
        s, _, _ = flight_state(jnp.asarray(t, dtype=float), x, u, model, self.env)
        return s.nu_r[:3]
