"""Shared helpers of the aerodynamic models: air data, safe norms, input lookup, validation.

Conventions (docs/conventions.md): FRD body axes, SI units and radians.

- airspeed ``V = |v_r|`` [m/s], ``v_r`` the velocity of the body point relative to the air;
- angle of attack ``alpha = atan2(w_r, u_r)`` in (-pi, pi] (flying backwards gives
  ``|alpha| > pi/2``);
- sideslip ``beta = asin(v_r / V)`` in [-pi/2, pi/2], computed as the equivalent and better
  conditioned ``atan2(v_r, sqrt(u_r^2 + w_r^2))``;
- dynamic pressure ``qbar = 1/2 rho V^2`` [Pa].

Behaviour at the singular points, chosen so that every model stays finite and differentiable:

- ``V -> 0`` (hover): ``alpha = beta = 0`` once ``V^2 < TINY_SPEED_SQ``; ``qbar`` is
  computed as ``1/2 rho (u^2 + v^2 + w^2)`` and goes to zero smoothly, so any force of the
  form ``qbar * bounded(alpha, beta)`` goes to zero like ``V^2`` and its Jacobian at
  ``V = 0`` is finite (zero). The angles themselves have no limit at ``V = 0`` (they depend on
  the direction of approach); only the products with ``qbar`` are continuous there.
- ``u_r = w_r = 0``, ``v_r != 0`` (90 deg sideslip): ``alpha = 0`` (its value is arbitrary
  there), ``beta = +-pi/2``.

Every function is pure ``jax.numpy`` (jit, vmap, grad); the guards use the "double where"
pattern so that no NaN enters a gradient through an unused branch.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.frames import dot

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "AirData",
    "TINY_SPEED_SQ",
    "air_data",
    "safe_norm",
    "safe_atan2",
    "wind_to_body",
    "input_value",
    "check_index",
    "as_vector3",
    "check_positive",
]

# Below this V^2 [m^2/s^2] (V < 1e-15 m/s) the air data are those of V = 0: forces there are
# of order qbar ~ 1e-30 N per unit coefficient, far below anything a test resolves.
TINY_SPEED_SQ = 1e-30


class AirData(NamedTuple):
    """Air data of one body point (see the module docstring for conventions).

    Attributes
    ----------
    airspeed : V [m/s], 0 at rest relative to the air
    alpha : angle of attack [rad] in (-pi, pi]
    beta : sideslip angle [rad] in [-pi/2, pi/2]
    dynamic_pressure : qbar = 1/2 rho V^2 [Pa]
    """

    airspeed: jax.Array
    alpha: jax.Array
    beta: jax.Array
    dynamic_pressure: jax.Array


def safe_norm(x: ArrayLike, tiny: float = TINY_SPEED_SQ) -> jax.Array:
    """Euclidean norm ``|x|`` with a finite (zero) gradient at ``x = 0``.

    Exact wherever ``x @ x >= tiny``; 0 below. The gradient of ``|x|`` is undefined at 0 (it
    depends on the direction); here it is taken as 0, which is what products such as
    ``|x| x`` (quadratic drag) need, since their true derivative at 0 is 0.

    Parameters
    ----------
    x : array_like, shape (n,)
    tiny : float
        Threshold on ``x @ x`` [units of x squared].
    """
    x = jnp.asarray(x)
    xx = dot(x, x)
    small = xx < tiny
    return jnp.where(small, 0.0, jnp.sqrt(jnp.where(small, 1.0, xx)))


def safe_atan2(
    y: jax.Array | float, x: jax.Array | float, tiny: float = TINY_SPEED_SQ
) -> jax.Array:
    """``atan2(y, x)`` with value 0 and a zero gradient where ``x^2 + y^2 < tiny``."""
    small = x * x + y * y < tiny
    return jnp.where(small, 0.0, jnp.arctan2(jnp.where(small, 0.0, y), jnp.where(small, 1.0, x)))


def air_data(v_r: Float[ArrayLike, " 3"], density: ArrayLike) -> AirData:
    """Airspeed, angle of attack, sideslip and dynamic pressure of an air-relative velocity.

    Parameters
    ----------
    v_r : array_like, shape (3,)
        Velocity of the point relative to the air, FRD body axes [m/s].
    density : array_like
        Air density rho [kg/m^3].

    Returns
    -------
    AirData
        ``(V [m/s], alpha [rad], beta [rad], qbar [Pa])``; ``alpha = beta = 0`` at ``V = 0``
        and ``alpha = 0`` at 90 deg sideslip (``u_r = w_r = 0``).
    """
    v_r = jnp.asarray(v_r)
    u, v, w = v_r[0], v_r[1], v_r[2]
    vv = u * u + v * v + w * w
    airspeed = safe_norm(v_r)
    alpha = safe_atan2(w, u)
    # beta = asin(v / V) = atan2(v, sqrt(u^2 + w^2)) for V > 0, with cos(beta) >= 0.
    # At V = 0 it is 0: safe_atan2 returns 0 once v^2 + (u^2 + w^2) < tiny.
    beta = safe_atan2(v, safe_norm(jnp.stack([u, w])))
    return AirData(airspeed, alpha, beta, 0.5 * jnp.asarray(density) * vv)


def wind_to_body(alpha: ArrayLike, beta: ArrayLike) -> Float[Array, "3 3"]:
    """Direction cosine matrix ``C_bw`` from wind axes to FRD body axes.

    Columns are the wind axes in body coordinates (the wind axes of Stevens, Lewis & Johnson
    2016, *Aircraft Control and Simulation*, 3rd ed., ch. 2): ``x_w = v_r / V =
    [cos a cos b, sin b, sin a cos b]``, ``y_w = [-cos a sin b, cos b, -sin a sin b]``,
    ``z_w = [-sin a, 0, cos a]``.
    """
    ca, sa, cb, sb = jnp.cos(alpha), jnp.sin(alpha), jnp.cos(beta), jnp.sin(beta)
    zero = jnp.zeros_like(ca)
    return jnp.array(
        [
            [ca * cb, -ca * sb, -sa],
            [sb, cb, zero],
            [sa * cb, -sa * sb, ca],
        ]
    )


def input_value(u: ArrayLike, index: int | None) -> jax.Array:
    """``u[index]`` [input units], or 0.0 when ``index`` is None (static choice)."""
    if index is None:
        return jnp.zeros((), dtype=jnp.result_type(float))
    return jnp.asarray(u)[index]


def check_index(owner: str, field: str, index: object) -> int | None:
    """A static input index: None or a non-negative int (raises ValueError otherwise)."""
    if index is None:
        return None
    if isinstance(index, bool) or not isinstance(index, int | np.integer) or index < 0:
        raise ValueError(f"{owner}.{field} must be None or a non-negative int, got {index!r}")
    return int(index)


def as_vector3(owner: str, field: str, value: npt.ArrayLike) -> Float[Array, " 3"]:
    """``value`` as a float (3,) array (raises ValueError on another shape)."""
    arr = jnp.asarray(value, dtype=float)
    if arr.shape != (3,):
        raise ValueError(f"{owner}.{field} must have shape (3,), got {arr.shape}")
    return arr


def check_positive(
    owner: str, field: str, value: npt.ArrayLike, *, allow_zero: bool = False
) -> jax.Array:
    """``value`` as a float array; checks ``> 0`` (``>= 0`` with allow_zero) when concrete.

    Traced values (a model built inside ``jit`` or differentiated with respect to its
    parameters) are passed through unchecked.
    """
    arr = jnp.asarray(value, dtype=float)
    if isinstance(arr, jax.core.Tracer):
        return arr
    a = np.asarray(arr)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{owner}.{field} must be finite, got {a}")
    bad = np.any(a < 0) if allow_zero else np.any(a <= 0)
    if bad:
        need = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{owner}.{field} must be {need}, got {a}")
    return arr
