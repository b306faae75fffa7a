"""Propulsion: thrusters (fixed or vectored, with forward/reverse levels) and rotors.

Every model here is an ``equinox.Module`` force model: ``model(s: FlightState)`` returns the
body-axis wrench ``[X, Y, Z, L, M, N]`` [N, N m] about the body origin (FRD: x forward, y
right, z down). The commands are read from the input vector ``s.u`` at static indices, so a
model is pure ``jax.numpy`` and works under ``jit``, ``vmap`` and ``grad``; saturations are
``jnp.clip`` of the command (zero gradient outside the limits, one inside).

The seed propulsion models docs/papers are all special cases:

- 000.1 eq. (5), the planar differential pair ``X_T = T1 + T2``, ``N_T = d (T2 - T1)``,
  ``0 <= T_k <= T_max``: two ``Thruster`` with ``direction = (1, 0, 0)`` at ``(0, -/+d, 0)``
  and ``min_thrust = 0``. Seed 000 is z-up (``N`` counter-clockwise); in FRD ``N = d (T1 -
  T2)`` with T1 the left (port) thruster. ``mixers.differential_pair_mixing`` inverts it.
- 001.1/001.2 "Propulsion (SEED)", fans with forward and weaker reverse levels (Table V:
  ``T_s, T_p = +0.03559 / -0.02135 N``, ``T_z = +0.04404 / -0.01157 N``): ``Thruster`` with
  ``max_thrust`` the forward level, ``min_thrust`` the reverse level and ``reverse_gain`` their
  ratio; the vertical fan points up, ``direction = (0, 0, -1)`` (the printed ``Z_p = +T_z``
  has no stated sign convention, 001.1).
- 002.1 "Propulsion F_p" (Gomes 1998), two thrusters vectored by a common angle ``mu``:
  ``Thruster`` with ``direction = (1, 0, 0)``, ``vector_axis = (0, 1, 0)`` (positive ``mu``
  tilts the thrust upward, ``Z = -T sin mu``) and the same ``vector_index``. The printed
  ``M_p = (T_s + T_p)(d_z cos mu - d_x sin mu)`` is ``r x F`` for thrusters at body
  ``x = -d_x``: Gomes' ``d_x`` is the distance of the thrusters *aft* of the CV. Port is at
  ``y = -d_y``, starboard at ``y = +d_y``. ``tests/test_propulsion.py`` checks all six
  components.
- 003.1 "Propulsion (26)", the quad rotor ``f_i = k w_i^2``: four ``Rotor``
  (``mixers.quad_rotors``); ``mixers.quad_rotor_speeds`` inverts eq. (26) for the speeds.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.context import FlightState
from airshipsim.frames import dot, force_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "Thruster",
    "Rotor",
    "PropulsionSet",
    "rodrigues",
]


def _unit(v: npt.ArrayLike, what: str) -> Float[Array, " 3"]:
    v = jnp.asarray(v, dtype=float)
    if v.shape != (3,):
        raise ValueError(f"{what} must have shape (3,), got {v.shape}")
    return v / jnp.linalg.norm(v)


def rodrigues(d: Float[Array, " 3"], k: Float[Array, " 3"], angle: ArrayLike) -> Float[Array, " 3"]:
    """Rotate a vector about a unit axis (Rodrigues' rotation formula).

    ``d' = d cos a + (k x d) sin a + k (k . d)(1 - cos a)``.

    Parameters
    ----------
    d : array_like, shape (3,)
        Vector to rotate [any unit].
    k : array_like, shape (3,)
        Unit rotation axis [-]; the rotation is right-handed about ``k``.
    angle : float
        Rotation angle ``a`` [rad].

    Returns
    -------
    jax.Array, shape (3,)
    """
    c, s = jnp.cos(angle), jnp.sin(angle)
    return d * c + jnp.cross(k, d) * s + k * dot(k, d) * (1.0 - c)


class Thruster(eqx.Module):
    """A thruster (propeller, fan, ducted fan) commanded in thrust, optionally vectored.

    The thrust command ``c = u[input_index]`` [N] maps to the thrust

    ``T = clip(c, min_thrust, max_thrust)`` for ``c >= 0``, and
    ``T = clip(reverse_gain * c, min_thrust, max_thrust)`` for ``c < 0``,

    so a reverse command ``-c`` gives ``-reverse_gain c`` (seed 001: a fan reverses at 0.6 of
    its forward level, docs/papers 001.2 Table V). The thrust acts along the unit direction
    ``d = Rodrigues(direction, vector_axis, mu)`` with ``mu = clip(u[vector_index],
    *vector_limits)`` (fixed ``d = direction`` without vectoring), at ``position``:

    ``F = T d``,  ``M_O = position x F - spin * torque_ratio * T * d``.

    The last term is the propeller's reaction torque: a propeller spinning positively
    (right-handed) about ``d`` pushes the body the opposite way.

    Parameters
    ----------
    position : array_like, shape (3,)
        Thrust point relative to the body origin, body axes [m].
    direction : array_like, shape (3,)
        Thrust direction at zero vectoring, body axes [-]; normalised here.
    input_index : int
        Index of the thrust command in ``u`` (static). With ``build_model(...,
        input_names=...)`` extra inputs follow the vehicle's own: see ``model.input_names``.
    max_thrust : float
        Upper thrust limit [N] (default ``inf``).
    min_thrust : float
        Lower thrust limit [N]; negative allows reverse thrust (default 0: no reverse).
    reverse_gain : float
        Thrust per unit negative command relative to forward [-] (default 1).
    vector_axis : array_like, shape (3,), optional
        Axis the thrust direction turns about under vectoring [-]; normalised here. For
        forward thrust, ``(0, 1, 0)`` turns it upward for positive angles (Gomes, 002.1).
    vector_index : int, optional
        Index of the vectoring angle in ``u`` [rad] (static); required with ``vector_axis``.
    vector_limits : (float, float)
        Vectoring angle limits (min, max) [rad] (default ``(-pi, pi)``).
    torque_ratio : float
        Reaction torque per unit thrust ``k_q`` [N m / N = m] (default 0).
    curve : ((command, thrust [N]), ...), optional
        Thrust map: ``T = interp(c, command, thrust)`` (held at the ends) instead of the
        linear law; ``reverse_gain`` is then unused.
    spin : float
        ``+1`` if the propeller turns right-handed about the thrust direction, ``-1`` if not.
    name : str
        Force-model name (static); must be distinct within a model.
    """

    position: jax.Array
    direction: jax.Array
    max_thrust: jax.Array
    min_thrust: jax.Array
    reverse_gain: jax.Array
    vector_axis: jax.Array | None
    vector_limits: jax.Array
    torque_ratio: jax.Array
    spin: jax.Array
    curve_command: jax.Array | None
    curve_thrust: jax.Array | None
    input_index: int = eqx.field(static=True)
    vector_index: int | None = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        position: npt.ArrayLike,
        direction: npt.ArrayLike,
        input_index: int,
        max_thrust: ArrayLike = np.inf,
        min_thrust: ArrayLike = 0.0,
        reverse_gain: ArrayLike = 1.0,
        vector_axis: npt.ArrayLike | None = None,
        vector_index: int | None = None,
        vector_limits: npt.ArrayLike = (-np.pi, np.pi),
        torque_ratio: ArrayLike = 0.0,
        spin: ArrayLike = 1.0,
        name: str = "thruster",
        curve: npt.ArrayLike | None = None,
    ):
        if (vector_axis is None) != (vector_index is None):
            raise ValueError("Thruster: give both vector_axis and vector_index, or neither")
        self.position = jnp.asarray(position, dtype=float)
        if self.position.shape != (3,):
            raise ValueError(f"position must have shape (3,), got {self.position.shape}")
        self.direction = _unit(direction, "direction")
        self.input_index = int(input_index)
        self.max_thrust = jnp.asarray(max_thrust, dtype=float)
        self.min_thrust = jnp.asarray(min_thrust, dtype=float)
        self.reverse_gain = jnp.asarray(reverse_gain, dtype=float)
        self.vector_axis = None if vector_axis is None else _unit(vector_axis, "vector_axis")
        self.vector_index = None if vector_index is None else int(vector_index)
        self.vector_limits = jnp.asarray(vector_limits, dtype=float)
        self.torque_ratio = jnp.asarray(torque_ratio, dtype=float)
        self.spin = jnp.asarray(spin, dtype=float)
        self.name = name
        if curve is None:
            self.curve_command = self.curve_thrust = None
        else:
            table = np.asarray(curve, dtype=float)
            self.curve_command = jnp.asarray(table[:, 0])
            self.curve_thrust = jnp.asarray(table[:, 1])

    def thrust(self, u: Float[Array, " n_u"]) -> jax.Array:
        """Thrust ``T`` [N] of the input vector ``u`` (saturated, reverse gain applied, or
        interpolated in the thrust curve)."""
        c = u[self.input_index]
        if self.curve_command is not None:
            # curve_thrust is set together with curve_command
            raw = jnp.interp(c, self.curve_command, self.curve_thrust)  # type: ignore[arg-type]
        else:
            raw = jnp.where(c >= 0.0, c, self.reverse_gain * c)
        return jnp.clip(raw, self.min_thrust, self.max_thrust)

    def vector_angle(self, u: Float[Array, " n_u"]) -> jax.Array:
        """Vectoring angle ``mu`` [rad], clipped to ``vector_limits`` (0 without vectoring)."""
        if self.vector_index is None:
            return jnp.zeros(())
        return jnp.clip(u[self.vector_index], self.vector_limits[0], self.vector_limits[1])

    def thrust_direction(self, u: Float[Array, " n_u"]) -> Float[Array, " 3"]:
        """Unit thrust direction, body axes [-], after vectoring."""
        if self.vector_axis is None:
            return self.direction
        return rodrigues(self.direction, self.vector_axis, self.vector_angle(u))

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Wrench about the body origin [N, N m]."""
        T = self.thrust(s.u)
        d = self.thrust_direction(s.u)
        tau = force_wrench(T * d, self.position)
        reaction = -self.spin * self.torque_ratio * T * d
        return tau + jnp.concatenate([jnp.zeros(3), reaction])


class Rotor(eqx.Module):
    """A rotor commanded in angular speed: ``f = k_f w^2`` along its axis (docs/papers 003.1
    eq. 26).

    ``w = clip(u[speed_index], 0, max_speed)`` [rad/s];
    ``F = k_f w^2 a``,  ``M_O = position x F - spin k_q w^2 a``.

    Sign convention of the reaction torque: ``spin = +1`` means the rotor turns right-handed
    about its thrust axis ``a``; the air's drag on the blades then acts on the body as a torque
    *opposite* to the spin, ``-k_q w^2 a``. Example: a rotor thrusting up, ``a = (0, 0, -1)``,
    with ``spin = +1`` turns counter-clockwise seen from above and yaws the body nose-right,
    ``N = +k_q w^2``.

    Parameters
    ----------
    position : array_like, shape (3,)
        Rotor hub relative to the body origin, body axes [m].
    axis : array_like, shape (3,)
        Thrust direction, body axes [-]; normalised here.
    speed_index : int
        Index of the speed command in ``u`` [rad/s] (static).
    k_f : float
        Thrust coefficient [N / (rad/s)^2].
    k_q : float
        Torque coefficient [N m / (rad/s)^2].
    spin : float
        ``+1`` or ``-1``: sense of rotation about ``axis``.
    max_speed : float
        Speed limit [rad/s] (default ``inf``).
    name : str
        Force-model name (static); must be distinct within a model.
    """

    position: jax.Array
    axis: jax.Array
    k_f: jax.Array
    k_q: jax.Array
    spin: jax.Array
    max_speed: jax.Array
    speed_index: int = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        position: npt.ArrayLike,
        axis: npt.ArrayLike,
        speed_index: int,
        k_f: ArrayLike,
        k_q: ArrayLike = 0.0,
        spin: ArrayLike = 1.0,
        max_speed: ArrayLike = np.inf,
        name: str = "rotor",
    ):
        self.position = jnp.asarray(position, dtype=float)
        if self.position.shape != (3,):
            raise ValueError(f"position must have shape (3,), got {self.position.shape}")
        self.axis = _unit(axis, "axis")
        self.speed_index = int(speed_index)
        self.k_f = jnp.asarray(k_f, dtype=float)
        self.k_q = jnp.asarray(k_q, dtype=float)
        self.spin = jnp.asarray(spin, dtype=float)
        self.max_speed = jnp.asarray(max_speed, dtype=float)
        self.name = name

    def speed(self, u: Float[Array, " n_u"]) -> jax.Array:
        """Rotor speed ``w`` [rad/s], clipped to ``[0, max_speed]``."""
        return jnp.clip(u[self.speed_index], 0.0, self.max_speed)

    def thrust(self, u: Float[Array, " n_u"]) -> jax.Array:
        """Thrust ``f = k_f w^2`` [N]."""
        return self.k_f * self.speed(u) ** 2

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Wrench about the body origin [N, N m]."""
        w2 = self.speed(s.u) ** 2
        tau = force_wrench(self.k_f * w2 * self.axis, self.position)
        reaction = -self.spin * self.k_q * w2 * self.axis
        return tau + jnp.concatenate([jnp.zeros(3), reaction])


class PropulsionSet(eqx.Module):
    """Several propulsion models as one force model: the sum of their wrenches [N, N m].

    Parameters
    ----------
    models : sequence of force models
        E.g. ``Thruster`` and ``Rotor`` instances (their own names need not be distinct).
    name : str
        Force-model name (static).
    """

    models: tuple
    name: str = eqx.field(static=True, default="propulsion")

    def __init__(self, models: Sequence, name: str = "propulsion"):
        self.models = tuple(models)
        self.name = name

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Sum of the member wrenches about the body origin [N, N m]."""
        total = jnp.zeros(6)
        for m in self.models:
            total = total + m(s)
        return total
