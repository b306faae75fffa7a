"""Linear-quadratic state feedback on the Euler-angle state, fixed or scheduled on airspeed.

The linear models of airshipsim (``linearize``) use the 12-state Euler form
``z = [north, east, down, phi, theta, psi, u, v, w, p, q, r]`` followed by the extra states of
the layout (actuators, masses). ``euler_state`` maps the simulation state
``x = [p_n, q_nb, nu, extra]`` to it; the feedback is

    u = clip(u_op - K (z(x) - z_op)[S], input_min, input_max)

on a chosen subset ``S`` of ``z`` (e.g. attitude and velocities, position excluded). The
differences of ``phi`` and ``psi`` are wrapped to [-pi, pi], so a yaw near +-180 deg does not
jump by 2 pi; ``theta`` lies in [-pi/2, pi/2] and needs no wrap.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import scipy.linalg

from airshipsim.constants import SCALE_FLOOR
from airshipsim.control.common import AirVelocity, rigid_body_parts, wrap_angle
from airshipsim.core.controller import Controller
from airshipsim.environment.environment import Environment
from airshipsim.state import RIGID_BODY_LAYOUT

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = [
    "EULER_STATE_NAMES",
    "euler_state",
    "euler_error",
    "lqr_gain",
    "LQRController",
    "ScheduledLQR",
]

EULER_STATE_NAMES = (
    "north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"
)  # fmt: skip
_ANGLES = jnp.asarray([3, 5])  # phi, psi: wrapped differences


def euler_state(x: Float[Array, " n_x"]) -> Float[Array, " n_z"]:
    """The Euler-form state ``z`` (12 + extra,) of a state vector ``x`` (13 + extra,).

    ``[north, east, down] [m], [phi, theta, psi] [rad] (frames.quat_to_euler), [u, v, w]
    [m/s], [p, q, r] [rad/s]``, then ``x``'s extra states unchanged.
    """
    p_n, euler, nu = rigid_body_parts(x)
    return jnp.concatenate([p_n, euler, nu, x[RIGID_BODY_LAYOUT.size :]])


def euler_error(z: ArrayLike, z_op: ArrayLike) -> jax.Array:
    """``z - z_op`` with the roll and yaw differences wrapped to -pi..pi [rad]."""
    dz = jnp.asarray(z, dtype=float) - jnp.asarray(z_op, dtype=float)
    return dz.at[_ANGLES].set(wrap_angle(dz[_ANGLES]))


def lqr_gain(
    A: npt.ArrayLike, B: npt.ArrayLike, Q: npt.ArrayLike, R: npt.ArrayLike
) -> Float[np.ndarray, "m n"]:
    """Continuous-time LQR gain ``K = R^-1 B^T P`` minimising ``int z'Qz + u'Ru dt``.

    ``P`` solves the algebraic Riccati equation ``A'P + PA - PBR^-1B'P + Q = 0``
    (``scipy.linalg.solve_continuous_are``); the closed loop is ``z' = (A - B K) z``.

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, m)
    Q : array_like, shape (n, n), symmetric positive semi-definite
    R : array_like, shape (m, m), symmetric positive definite

    Returns
    -------
    numpy.ndarray, shape (m, n)

    Raises
    ------
    ValueError
        Bad shapes, a non-symmetric or indefinite weight, no stabilizing Riccati solution
        ((A, B) not stabilizable or (Q, A) with unobservable modes on the imaginary axis),
        or a closed loop with an eigenvalue whose real part is not negative.
    """
    A, B, Q, R = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (A, B, Q, R))
    n, m = A.shape[0], B.shape[1]
    for name, mat, shape in (
        ("A", A, (n, n)),
        ("B", B, (n, m)),
        ("Q", Q, (n, n)),
        ("R", R, (m, m)),
    ):
        if mat.shape != shape or not np.all(np.isfinite(mat)):
            raise ValueError(f"lqr_gain: {name} must be a finite {shape} matrix, got {mat.shape}")
    for name, mat in (("Q", Q), ("R", R)):
        if not np.allclose(mat, mat.T, rtol=1e-10, atol=1e-12 * np.abs(mat).max()):
            raise ValueError(f"lqr_gain: {name} must be symmetric")
    scale_q = max(np.abs(Q).max(), SCALE_FLOOR)
    if np.linalg.eigvalsh(Q).min() < -1e-12 * scale_q:
        raise ValueError("lqr_gain: Q must be positive semi-definite")
    if np.linalg.eigvalsh(R).min() <= 0:
        raise ValueError("lqr_gain: R must be positive definite")
    try:
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    except (np.linalg.LinAlgError, ValueError) as err:
        raise ValueError(
            "lqr_gain: no stabilizing Riccati solution: (A, B) is not stabilizable or (Q, A) "
            f"has unobservable modes on the imaginary axis ({err})"
        ) from None
    K = np.linalg.solve(R, B.T @ P)
    poles = np.linalg.eigvals(A - B @ K)
    margin = 1e-9 * max(1.0, np.abs(A).max())
    if not np.all(np.isfinite(poles)) or poles.real.max() >= -margin:
        raise ValueError(
            "lqr_gain: the closed loop A - B K is not stable; eigenvalues with real part "
            f">= {-margin:.3g}: {poles[poles.real >= -margin]}"
        )
    return K


def _indices(state_indices: Sequence[int | str] | None) -> tuple[int, ...]:
    if state_indices is None:
        return tuple(range(len(EULER_STATE_NAMES)))
    out = []
    for i in state_indices:
        if isinstance(i, str):
            if i not in EULER_STATE_NAMES:
                raise ValueError(f"unknown Euler state {i!r}; names are {EULER_STATE_NAMES}")
            i = EULER_STATE_NAMES.index(i)
        if int(i) < 0:
            raise ValueError(f"state indices must be >= 0, got {i}")
        out.append(int(i))
    if len(set(out)) != len(out):
        raise ValueError(f"state indices listed twice: {list(state_indices)}")
    return tuple(out)


def _limits(input_limits: npt.ArrayLike | None, m: int) -> Float[Array, "2 m"] | None:
    if input_limits is None:
        return None
    return jnp.broadcast_to(jnp.asarray(input_limits, dtype=float), (2, m))


def _check_z_op(z_op: jax.Array, indices: tuple[int, ...], x0: Float[Array, " n_x"]) -> None:
    n_z = euler_state(x0).shape[0]
    if z_op.shape[-1] != n_z or max(indices) >= n_z:
        raise ValueError(
            f"z_op has {z_op.shape[-1]} components and the state indices go to "
            f"{max(indices)}, but the Euler state of this vehicle has {n_z} (12 + extra)"
        )


def _feedback(
    K: Float[Array, "m k"],
    z_op: Float[Array, " n_z"],
    u_op: Float[Array, " m"],
    limits: Float[Array, "2 m"] | None,
    indices: tuple[int, ...],
    x: Float[Array, " n_x"],
    v_r: Float[Array, " 3"] | None = None,
) -> Float[Array, " m"]:
    z = euler_state(x)
    if v_r is not None:  # air-relative velocity states: hold airspeed, not ground speed
        z = z.at[6:9].set(v_r)
    dz = euler_error(z, z_op)[jnp.asarray(indices)]
    u = u_op - K @ dz
    return u if limits is None else jnp.clip(u, limits[0], limits[1])


class LQRController(Controller):
    """``u = clip(u_op - K (z(x) - z_op)[S])`` with a fixed gain (module docstring).

    Parameters
    ----------
    K : array_like, shape (m, k)
        Gain on the ``k`` selected Euler states (``lqr_gain`` of the matching rows and
        columns of ``A`` and rows of ``B``); ``m = model.n_inputs`` (pad rows with zeros
        for inputs left out of the design).
    z_op : array_like, shape (n_z,)
        Operating point as a full Euler state (``euler_state`` of the trim state).
    u_op : array_like, shape (m,)
        Trim inputs.
    input_limits : (array_like, array_like), optional
        ``(input_min, input_max)``, each (m,).
    state_indices : sequence of int or str, optional
        ``S``: indices into ``z`` or names of ``EULER_STATE_NAMES``; default the 12
        rigid-body states in order.
    model, env : Model and Environment, optional
        With both, the velocity states ``u, v, w`` fed back are relative to the air
        (``AirVelocity``): the autopilot holds airspeed, not ground speed, in wind. A design
        in calm air, where the two are equal, is consistent with either.
    dt : float
        Sample period [s].
    """

    K: jax.Array
    z_op: jax.Array
    u_op: jax.Array
    input_limits: jax.Array | None
    air: AirVelocity | None
    state_indices: tuple = eqx.field(static=True)

    def __init__(
        self,
        K: npt.ArrayLike,
        z_op: npt.ArrayLike,
        u_op: npt.ArrayLike,
        input_limits: npt.ArrayLike | None = None,
        state_indices: Sequence[int | str] | None = None,
        *,
        model: Model | None = None,
        env: Environment | None = None,
        dt: float = 0.01,
    ):
        if (model is None) != (env is None):
            raise ValueError("LQRController: give both model and env (air data), or neither")
        # model is not None with env (checked above)
        self.air = None if env is None else AirVelocity(cast("Model", model), env)
        self.state_indices = _indices(state_indices)
        self.K = jnp.atleast_2d(jnp.asarray(K, dtype=float))
        self.u_op = jnp.asarray(u_op, dtype=float).reshape(-1)
        self.z_op = jnp.asarray(z_op, dtype=float).reshape(-1)
        if self.K.shape != (self.u_op.shape[0], len(self.state_indices)):
            raise ValueError(
                f"K must have shape (n_inputs, n_states) = ({self.u_op.shape[0]}, "
                f"{len(self.state_indices)}), got {self.K.shape}"
            )
        self.input_limits = _limits(input_limits, self.u_op.shape[0])
        self.dt = float(dt)

    def init(self, x0: Float[Array, " n_x"]) -> tuple[()]:
        """No state (checks that ``z_op`` fits the vehicle's state)."""
        _check_z_op(self.z_op, self.state_indices, x0)
        return ()

    def step(
        self, state: tuple[()], t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[tuple[()], Float[Array, " n_u"]]:
        """``((), u)``."""
        v_r = None if self.air is None else self.air(t, x)
        return state, _feedback(
            self.K, self.z_op, self.u_op, self.input_limits, self.state_indices, x, v_r
        )


class ScheduledLQR(Controller):
    """LQR gains scheduled on airspeed: ``K``, ``z_op``, ``u_op`` interpolated linearly.

    Between design airspeeds ``V_0 < V_1 < ...`` the three are interpolated linearly in
    the airspeed ``V``; below ``V_0`` and above the last point they are held (clamped).
    ``V = |v_r|``, the air-relative speed of ``AirVelocity`` (wind at the centre of volume,
    the same as ``traj["airspeed"]``) when ``env`` is given; without it the controller
    schedules on ground speed ``|nu[:3]|``, which is the airspeed in calm air. Yaw in
    ``z_ops`` is interpolated as a number: give the design points the same heading.

    Parameters
    ----------
    airspeeds : array_like, shape (P,)
        Design airspeeds, strictly increasing [m/s].
    gains : array_like, shape (P, m, k)
    z_ops : array_like, shape (P, n_z)
    u_ops : array_like, shape (P, m)
    input_limits, state_indices, dt : as in ``LQRController``
    model : Model, optional
        Needed with ``env`` (centre of volume and the dynamics' air data).
    env : Environment, optional
        Its wind gives the airspeed.
    reference_airspeed : float, optional
        Hold this airspeed [m/s]: the operating point (``z_op``, ``u_op``) is taken there and
        only the gains follow the measured airspeed. Without it the operating point is
        scheduled on the measured airspeed too, which tracks, rather than holds, a speed: a
        disturbance that speeds the airship up moves the reference with it.
    """

    airspeeds: jax.Array
    gains: jax.Array
    z_ops: jax.Array
    u_ops: jax.Array
    input_limits: jax.Array | None
    air: AirVelocity | None
    reference_airspeed: jax.Array | None
    state_indices: tuple = eqx.field(static=True)

    def __init__(
        self,
        airspeeds: npt.ArrayLike,
        gains: npt.ArrayLike,
        z_ops: npt.ArrayLike,
        u_ops: npt.ArrayLike,
        input_limits: npt.ArrayLike | None = None,
        state_indices: Sequence[int | str] | None = None,
        *,
        model: Model | None = None,
        env: Environment | None = None,
        dt: float = 0.01,
        reference_airspeed: float | None = None,
    ):
        self.state_indices = _indices(state_indices)
        v = np.asarray(airspeeds, dtype=float).reshape(-1)
        if v.size == 0 or not np.all(np.isfinite(v)) or np.any(np.diff(v) <= 0):
            raise ValueError(f"airspeeds must be finite and strictly increasing, got {v}")
        p = v.size
        self.airspeeds = jnp.asarray(v)
        self.gains = jnp.asarray(gains, dtype=float).reshape(p, -1, len(self.state_indices))
        self.z_ops = jnp.asarray(z_ops, dtype=float).reshape(p, -1)
        self.u_ops = jnp.asarray(u_ops, dtype=float).reshape(p, -1)
        if self.u_ops.shape[1] != self.gains.shape[1]:
            raise ValueError(
                f"gains have {self.gains.shape[1]} rows but u_ops {self.u_ops.shape[1]} inputs"
            )
        if env is not None and model is None:
            raise ValueError("ScheduledLQR: give the model with env (for the air data)")
        # model is not None with env (checked above)
        self.air = None if env is None else AirVelocity(cast("Model", model), env)
        self.input_limits = _limits(input_limits, self.u_ops.shape[1])
        self.dt = float(dt)
        self.reference_airspeed = (
            None if reference_airspeed is None else jnp.asarray(float(reference_airspeed))
        )

    def airspeed(self, t: jax.Array, x: Float[Array, " n_x"]) -> jax.Array:
        """The scheduling speed ``V`` [m/s] (class docstring)."""
        v = rigid_body_parts(x)[2][:3] if self.air is None else self.air(t, x)
        return jnp.sqrt(v @ v)

    def schedule(self, airspeed: ArrayLike) -> tuple[jax.Array, ...]:
        """``(K, z_op, u_op)`` at ``airspeed`` [m/s]: linear between points, clamped."""
        v = self.airspeeds
        if v.shape[0] == 1:
            return self.gains[0], self.z_ops[0], self.u_ops[0]
        i = jnp.clip(jnp.searchsorted(v, airspeed, side="right") - 1, 0, v.shape[0] - 2)
        w = jnp.clip((airspeed - v[i]) / (v[i + 1] - v[i]), 0.0, 1.0)
        return tuple((1 - w) * a[i] + w * a[i + 1] for a in (self.gains, self.z_ops, self.u_ops))

    def init(self, x0: Float[Array, " n_x"]) -> tuple[()]:
        """No state (checks that ``z_ops`` fit the vehicle's state)."""
        _check_z_op(self.z_ops, self.state_indices, x0)
        return ()

    def step(
        self, state: tuple[()], t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[tuple[()], Float[Array, " n_u"]]:
        """``((), u)`` with the gains at the current airspeed (air-relative velocity states
        with ``env``, as ``LQRController``)."""
        v_r = None if self.air is None else self.air(t, x)
        V = jnp.sqrt(v_r @ v_r) if v_r is not None else self.airspeed(t, x)
        K, z_op, u_op = self.schedule(V)
        if self.reference_airspeed is not None:
            _, z_op, u_op = self.schedule(self.reference_airspeed)
        return state, _feedback(K, z_op, u_op, self.input_limits, self.state_indices, x, v_r)
