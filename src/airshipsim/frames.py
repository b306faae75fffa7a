"""Frames and rotations: quaternions, direction cosine matrices, Euler angles, transport.

Conventions (docs/conventions.md):

- quaternions are scalar-first Hamilton quaternions ``q = [w, x, y, z]``;
- ``R_nb`` maps body (FRD) coordinates to NED: ``v_n = R_nb @ v_b``;
- Euler angles are the aerospace ZYX sequence ``(phi, theta, psi)``: yaw ``psi`` about z,
  then pitch ``theta`` about the new y, then roll ``phi`` about the new x;
- a wrench is ``tau = [F(3), M(3)]``, a 6-DOF velocity ``nu = [v(3), omega(3)]``.

Every function is pure ``jax.numpy`` and works under ``jit``, ``vmap`` and ``grad``.

References
----------
Fossen, T. I. (2021). *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
Wiley. Ch. 2 (kinematics), Sec. 3.3 (transport of the rigid-body mass matrix, eq. 3.43).
Shepperd, S. W. (1978). Quaternion from rotation matrix. *J. Guidance and Control* 1(3).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING, cast, overload

import jax
import jax.numpy as jnp
import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "array_module",
    "dot",
    "matvec",
    "matmul",
    "rotate_rows",
    "skew",
    "quat_multiply",
    "quat_conjugate",
    "quat_normalize",
    "quat_rate",
    "quat_to_dcm",
    "dcm_to_quat",
    "euler_to_quat",
    "quat_to_euler",
    "rotation_vector_to_quat",
    "quat_to_rotation_vector",
    "euler_to_dcm",
    "dcm_to_euler",
    "transport_matrix",
    "transport_wrench",
    "force_wrench",
    "transport_mass_matrix",
]


def dot(a: ArrayLike, b: ArrayLike) -> jax.Array:
    """``a . b`` over the last axis, written as a sum of products.

    Elementwise, so that under ``vmap`` XLA fuses it with its neighbours; ``jnp.sum(a * b)``
    over a short axis is a reduction, compiled as a kernel of its own on CPU (written out
    the same way, the sphere centres of 1,000 contacts took 7 us instead of 19, bench/fleet.py).
    """
    a, b = jnp.asarray(a), jnp.asarray(b)
    return cast(jax.Array, sum(a[..., k] * b[..., k] for k in range(a.shape[-1])))


def matvec(A: Float[Array, "m n"], x: Float[Array, " n"]) -> Float[Array, " m"]:
    """``A @ x`` for a small matrix, written as a sum of scaled columns.

    Equal to ``A @ x``; the column sum is elementwise, so XLA fuses it with its neighbours
    instead of issuing one small ``dot`` per product (a 3x speed-up of the right-hand side
    on CPU, measured by ``bench/single.py``).

    Parameters
    ----------
    A : array_like, shape (m, n)
    x : array_like, shape (n,)
    """
    return cast(jax.Array, sum(A[:, j] * x[j] for j in range(A.shape[1])))


def matmul(A: Float[Array, "m k"], B: Float[Array, "k n"]) -> Float[Array, "m n"]:
    """``A @ B`` for small matrices, written as a sum of outer products of columns and rows.

    Equal to ``A @ B``; elementwise, so XLA fuses it with its neighbours instead of issuing
    a ``dot`` kernel per product, as in ``matvec``.
    """
    return cast(jax.Array, sum(A[:, j : j + 1] * B[j : j + 1, :] for j in range(A.shape[1])))


def rotate_rows(R: Float[Array, "3 3"], rows: Float[Array, "S 3"]) -> Float[Array, "S 3"]:
    """``R @ r`` of every row ``r`` of ``rows`` (``rows @ R.T``), written as a sum of scaled
    columns of ``R`` (elementwise, as in ``matvec``)."""
    return cast(jax.Array, sum(rows[:, j : j + 1] * R[:, j][None, :] for j in range(3)))


def array_module(*arrays: object) -> ModuleType:
    """``jax.numpy`` if an argument is a JAX array (or a tracer), else NumPy: the matrices
    that ``build_model`` assembles from plain numbers cost one eager XLA call per element
    otherwise (about 6 ms of a 19 ms UETT build)."""
    return jnp if any(isinstance(a, jax.Array) for a in arrays) else np


@overload
def skew(v: jax.Array) -> Float[Array, "3 3"]: ...
@overload
def skew(v: np.ndarray | Sequence[float]) -> Float[np.ndarray, "3 3"]: ...
def skew(
    v: jax.Array | np.ndarray | Sequence[float],
) -> Float[Array, "3 3"] | Float[np.ndarray, "3 3"]:
    """Skew-symmetric cross-product matrix ``S(v)`` with ``S(v) @ a == cross(v, a)``.

    Parameters
    ----------
    v : array_like, shape (3,)
        Vector [any unit].

    Returns
    -------
    array, shape (3, 3)
        A ``jax.Array``, or a NumPy array when ``v`` is not a JAX array.
    """
    xp = array_module(v)
    v = xp.asarray(v)
    zero = xp.zeros_like(v[0])
    return xp.array(
        [
            [zero, -v[2], v[1]],
            [v[2], zero, -v[0]],
            [-v[1], v[0], zero],
        ]
    )


def quat_multiply(p: Float[Array, " 4"], q: Float[Array, " 4"]) -> Float[Array, " 4"]:
    """Hamilton product ``p ⊗ q`` of scalar-first quaternions (shape (4,))."""
    p0, p1, p2, p3 = p[0], p[1], p[2], p[3]
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    return jnp.array(
        [
            p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
        ]
    )


def quat_conjugate(q: Float[Array, " 4"]) -> Float[Array, " 4"]:
    """Conjugate (inverse of a unit quaternion) ``[w, -x, -y, -z]``."""
    return q * jnp.array([1.0, -1.0, -1.0, -1.0])


def quat_normalize(q: Float[Array, " 4"]) -> Float[Array, " 4"]:
    """Unit quaternion with the sign chosen so that the scalar part is non-negative."""
    q = q / jnp.sqrt(dot(q, q))
    return jnp.where(q[0] < 0.0, -q, q)


def quat_rate(q_nb: Float[Array, " 4"], omega_b: Float[Array, " 3"]) -> Float[Array, " 4"]:
    """Quaternion kinematics ``q_dot = 0.5 * q ⊗ [0, omega_b]`` (Fossen 2021, eq. 2.82).

    Parameters
    ----------
    q_nb : array_like, shape (4,)
        Attitude quaternion, body to NED [-].
    omega_b : array_like, shape (3,)
        Body angular rate relative to NED, in body axes [rad/s].

    Returns
    -------
    jax.Array, shape (4,)
        Time derivative of ``q_nb`` [1/s]. No normalization is applied here; the integrator
        renormalizes after each step.
    """
    omega_q = jnp.concatenate([jnp.zeros(1, dtype=jnp.result_type(omega_b)), omega_b])
    return 0.5 * quat_multiply(q_nb, omega_q)


def quat_to_dcm(q_nb: Float[Array, " 4"]) -> Float[Array, "3 3"]:
    """Rotation matrix ``R_nb`` (body to NED) of a unit quaternion (Fossen 2021, eq. 2.72)."""
    w, x, y, z = q_nb[0], q_nb[1], q_nb[2], q_nb[3]
    return jnp.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def dcm_to_quat(R_nb: Float[ArrayLike, "3 3"]) -> Float[Array, " 4"]:
    """Unit quaternion of a rotation matrix, by Shepperd's method (no singularity).

    The largest of ``(w, x, y, z)`` in magnitude is computed from the trace first, the others
    from off-diagonal sums, so the result is accurate for every rotation.
    """
    R = jnp.asarray(R_nb)
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    candidates = jnp.array([trace, R[0, 0], R[1, 1], R[2, 2]])
    k = jnp.argmax(candidates)
    # Four algebraically equivalent formulas, one per pivot (Shepperd 1978).
    qs = jnp.array(
        [
            [1 + trace, R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]],
            [R[2, 1] - R[1, 2], 1 + 2 * R[0, 0] - trace, R[0, 1] + R[1, 0], R[0, 2] + R[2, 0]],
            [R[0, 2] - R[2, 0], R[0, 1] + R[1, 0], 1 + 2 * R[1, 1] - trace, R[1, 2] + R[2, 1]],
            [R[1, 0] - R[0, 1], R[0, 2] + R[2, 0], R[1, 2] + R[2, 1], 1 + 2 * R[2, 2] - trace],
        ]
    )
    return quat_normalize(qs[k])


def euler_to_quat(phi: ArrayLike, theta: ArrayLike, psi: ArrayLike) -> Float[Array, " 4"]:
    """Quaternion ``q_nb`` of ZYX Euler angles roll ``phi``, pitch ``theta``, yaw ``psi`` [rad]."""
    cphi, sphi = jnp.cos(phi / 2), jnp.sin(phi / 2)
    cth, sth = jnp.cos(theta / 2), jnp.sin(theta / 2)
    cpsi, spsi = jnp.cos(psi / 2), jnp.sin(psi / 2)
    return jnp.array(
        [
            cphi * cth * cpsi + sphi * sth * spsi,
            sphi * cth * cpsi - cphi * sth * spsi,
            cphi * sth * cpsi + sphi * cth * spsi,
            cphi * cth * spsi - sphi * sth * cpsi,
        ]
    )


def quat_to_euler(q_nb: Float[Array, " 4"]) -> Float[Array, " 3"]:
    """ZYX Euler angles ``(phi, theta, psi)`` [rad] of a unit quaternion.

    ``theta`` lies in [-pi/2, pi/2], ``phi`` and ``psi`` in (-pi, pi]. At exactly
    ``theta = ±pi/2`` roll and yaw are not separable; the sum (or difference) is kept in
    ``psi`` and ``phi`` is returned as 0, so the conversion never produces NaN.
    """
    w, x, y, z = q_nb[0], q_nb[1], q_nb[2], q_nb[3]
    sin_theta = jnp.clip(2.0 * (w * y - x * z), -1.0, 1.0)
    theta = jnp.arcsin(sin_theta)
    gimbal = jnp.abs(sin_theta) > 1.0 - 1e-12
    phi_regular = jnp.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    psi_regular = jnp.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    # At the singularity only psi -/+ phi is defined: 2*atan2(z, w) resp. -2*atan2(x, w) forms.
    psi_gimbal = jnp.where(sin_theta > 0, -2.0, 2.0) * jnp.arctan2(x, w)
    psi_gimbal = jnp.arctan2(jnp.sin(psi_gimbal), jnp.cos(psi_gimbal))
    phi = jnp.where(gimbal, 0.0, phi_regular)
    psi = jnp.where(gimbal, psi_gimbal, psi_regular)
    return jnp.array([phi, theta, psi])


# Below this squared angle [rad^2] the exp and log maps use their Taylor series, which are
# exact to double precision there (the first omitted terms are below 1e-20) and, unlike the
# closed forms, have finite derivatives of every order at zero rotation (for ``jax.jacfwd``).
_SMALL_ANGLE_SQ = 1e-6


def rotation_vector_to_quat(delta: Float[ArrayLike, " 3"]) -> Float[Array, " 4"]:
    """Unit quaternion ``exp(delta / 2)`` of a rotation vector (exponential map).

    ``[cos(|delta|/2), sin(|delta|/2) delta/|delta|]``: the rotation by the angle ``|delta|``
    about the axis ``delta/|delta|``. Smooth at ``delta = 0`` (series there).

    Parameters
    ----------
    delta : array_like, shape (3,)
        Rotation vector [rad].
    """
    delta = jnp.asarray(delta)
    angle_sq = delta @ delta
    small = angle_sq < _SMALL_ANGLE_SQ
    # The closed form is evaluated at a safe angle where the series is used, so that its
    # derivative never produces NaN (the "double where" idiom).
    safe_sq = jnp.where(small, 1.0, angle_sq)
    angle = jnp.sqrt(safe_sq)
    cos_half = jnp.where(small, 1.0 - angle_sq / 8.0 + angle_sq**2 / 384.0, jnp.cos(angle / 2))
    sinc_half = jnp.where(
        small, 0.5 - angle_sq / 48.0 + angle_sq**2 / 3840.0, jnp.sin(angle / 2) / angle
    )
    return jnp.concatenate([cos_half[None], sinc_half * delta])


def quat_to_rotation_vector(q: Float[ArrayLike, " 4"]) -> Float[Array, " 3"]:
    """Rotation vector ``delta`` with ``q = exp(delta / 2)`` (logarithmic map), ``|delta| <= pi``.

    ``q`` and ``-q`` give the same rotation vector (the sign with a non-negative scalar part is
    used). Smooth at the identity (series there); the length of ``q`` does not matter for the
    closed form, which is homogeneous of degree 0.

    Parameters
    ----------
    q : array_like, shape (4,)
        Quaternion (scalar first), unit length.

    Returns
    -------
    jax.Array, shape (3,)
        Rotation vector [rad].
    """
    q = jnp.asarray(q)
    q = jnp.where(q[0] < 0.0, -q, q)
    w, v = q[0], q[1:]
    s_sq = v @ v
    small = s_sq < _SMALL_ANGLE_SQ
    safe_sq = jnp.where(small, 1.0, s_sq)
    s = jnp.sqrt(safe_sq)
    # atan2(s, w) / s, with atan(x)/x = 1 - x^2/3 + x^4/5 for x = s/w near the identity
    x_sq = s_sq / (w * w)
    ratio = jnp.where(small, (1.0 - x_sq / 3.0 + x_sq**2 / 5.0) / w, jnp.arctan2(s, w) / s)
    return 2.0 * ratio * v


def euler_to_dcm(phi: ArrayLike, theta: ArrayLike, psi: ArrayLike) -> Float[Array, "3 3"]:
    """Rotation matrix ``R_nb = R_z(psi) R_y(theta) R_x(phi)`` (Fossen 2021, eq. 2.18)."""
    cphi, sphi = jnp.cos(phi), jnp.sin(phi)
    cth, sth = jnp.cos(theta), jnp.sin(theta)
    cpsi, spsi = jnp.cos(psi), jnp.sin(psi)
    return jnp.array(
        [
            [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
            [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
            [-sth, cth * sphi, cth * cphi],
        ]
    )


def dcm_to_euler(R_nb: Float[ArrayLike, "3 3"]) -> Float[Array, " 3"]:
    """ZYX Euler angles ``(phi, theta, psi)`` [rad] of a rotation matrix (via the quaternion)."""
    return quat_to_euler(dcm_to_quat(R_nb))


@overload
def transport_matrix(r: jax.Array) -> Float[Array, "6 6"]: ...
@overload
def transport_matrix(r: np.ndarray | Sequence[float]) -> Float[np.ndarray, "6 6"]: ...
def transport_matrix(
    r: jax.Array | np.ndarray | Sequence[float],
) -> Float[Array, "6 6"] | Float[np.ndarray, "6 6"]:
    """Velocity transformation ``H(r)``: ``nu_P = H(r) @ nu_O`` for the point ``P = O + r``.

    ``v_P = v_O + omega x r = v_O - S(r) omega``, so ``H(r) = [[I, -S(r)], [0, I]]``
    (Fossen 2021, eq. 3.42 with ``S(r).T = -S(r)``).

    Parameters
    ----------
    r : array_like, shape (3,)
        Position of P relative to O, body axes [m]; NumPy in, NumPy out (``skew``).
    """
    xp = array_module(r)
    eye = xp.eye(3)
    top = xp.hstack([eye, -skew(r)])
    bottom = xp.hstack([xp.zeros((3, 3)), eye])
    return xp.vstack([top, bottom])


def transport_wrench(tau_P: Float[Array, " 6"], r: Float[ArrayLike, " 3"]) -> Float[Array, " 6"]:
    """Wrench about O equal to the wrench ``tau_P`` acting about ``P = O + r``.

    The force is unchanged; the moment gains ``r x F`` (``tau_O = H(r).T @ tau_P``).

    Parameters
    ----------
    tau_P : array_like, shape (6,)
        Force [N] and moment about P [N m], body axes.
    r : array_like, shape (3,)
        Position of P relative to O, body axes [m].
    """
    F = tau_P[:3]
    return jnp.concatenate([F, tau_P[3:] + jnp.cross(r, F)])


def force_wrench(F: Float[Array, " 3"], r: Float[Array, " 3"]) -> Float[Array, " 6"]:
    """Wrench about O of a force ``F`` [N] acting at ``r`` [m] (body axes): ``[F, r x F]``.

    Written as six scalars so that XLA fuses it with its neighbours.
    """
    return jnp.stack(
        [
            F[0],
            F[1],
            F[2],
            r[1] * F[2] - r[2] * F[1],
            r[2] * F[0] - r[0] * F[2],
            r[0] * F[1] - r[1] * F[0],
        ]
    )


@overload
def transport_mass_matrix(
    M_P: jax.Array, r: jax.Array | np.ndarray | Sequence[float]
) -> Float[Array, "6 6"]: ...
@overload
def transport_mass_matrix(M_P: np.ndarray, r: jax.Array) -> Float[Array, "6 6"]: ...
@overload
def transport_mass_matrix(
    M_P: np.ndarray, r: np.ndarray | Sequence[float]
) -> Float[np.ndarray, "6 6"]: ...
def transport_mass_matrix(
    M_P: Float[Array, "6 6"] | Float[np.ndarray, "6 6"],
    r: jax.Array | np.ndarray | Sequence[float],
) -> Float[Array, "6 6"] | Float[np.ndarray, "6 6"]:
    """Mass matrix about O of a 6x6 mass matrix ``M_P`` given about ``P = O + r``.

    Kinetic energy is invariant: ``0.5 nu_P.T M_P nu_P = 0.5 nu_O.T (H.T M_P H) nu_O``, so
    ``M_O = H(r).T @ M_P @ H(r)`` (Fossen 2021, eq. 3.43). Applied to
    ``diag(m I, I_g)`` at the CG this gives the rigid-body ``M_RB`` with the CG offset.
    NumPy when neither argument is a JAX array (``skew``).
    """
    H = transport_matrix(r)
    return H.T @ M_P @ H
