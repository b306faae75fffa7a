"""The MIL-F-8785C discrete "1 - cosine" gust, as a frozen spatial pattern or in time.

References
----------
* MIL-F-8785C, *Flying Qualities of Piloted Airplanes*, 5 Nov 1980, §3.7 (discrete
  gust model): ``v = 0`` for ``x < 0``, ``v = (V_m/2)(1 - cos(pi x/d_m))`` for
  ``0 <= x <= d_m``, ``v = V_m`` for ``x > d_m``.
* MIL-HDBK-1797, *Flying Qualities of Piloted Aircraft*, 19 Dec 1997, §4.9 and
  Appendix A (the same discrete-gust shape).
* 14 CFR 25.341(a) (FAA), discrete gust design criteria: the full shape
  ``U = (U_ds/2)(1 - cos(pi s/H))`` for ``0 <= s <= 2H`` (H the distance to the peak),
  which is the "full" option here with ``d_m = H``.
* F. M. Hoblit, *Gust Loads on Aircraft: Concepts and Applications*, AIAA, 1988
  (discrete "1-cosine" gusts and gust tuning).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.environment.wind import Wind

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = ["DiscreteGust", "one_minus_cosine"]

_SHAPES = ("ramp", "full")
_FRAMES = ("space", "time")


def one_minus_cosine(x: ArrayLike, length: ArrayLike, shape: str = "ramp") -> jax.Array:
    r"""Normalized 1-cosine gust profile ``f(x)``, so the gust speed is ``V_m f(x)``.

    .. math::

        f(x) = \tfrac12\left(1 - \cos\frac{\pi \bar x}{d_m}\right), \qquad
        \bar x = \min(\max(x, 0), X), \quad
        X = d_m\ (\text{"ramp"}),\ 2 d_m\ (\text{"full"}).

    "ramp" is the MIL-F-8785C shape (0 before onset, rises to 1 at ``x = d_m``, stays
    at 1); "full" rises to 1 at ``d_m`` and falls back to 0 at ``2 d_m``. Both are C1:
    ``f'(x) = (pi/(2 d_m)) sin(pi x/d_m)`` vanishes at ``x = 0``, ``d_m`` and ``2 d_m``,
    so clipping ``x`` leaves a continuous derivative. The peak slope is
    ``pi/(2 d_m)`` at ``x = d_m/2`` (and ``3 d_m/2``).

    Parameters
    ----------
    x : array_like
        Distance penetrated into the gust [m].
    length : array_like
        Build-up length ``d_m`` [m] (> 0).
    shape : {"ramp", "full"}
        Static choice of shape.
    """
    if shape not in _SHAPES:
        raise ValueError(f"shape must be one of {_SHAPES}, got {shape!r}")
    x = jnp.asarray(x, dtype=float)
    span = length if shape == "ramp" else 2.0 * length
    x_clipped = jnp.clip(x, 0.0, span)
    return 0.5 * (1.0 - jnp.cos(jnp.pi * x_clipped / length))


def _check_concrete(
    name: str, value: object, ok: Callable[[np.ndarray], object], problem: str
) -> None:
    """Refuse a bad concrete ``value`` (traced ones, in a sweep or a gradient, pass)."""
    if isinstance(value, jax.core.Tracer):
        return
    v = np.asarray(value, dtype=float)
    if not (np.all(np.isfinite(v)) and ok(v)):
        raise ValueError(f"DiscreteGust {name} {problem}, got {value!r}")


class DiscreteGust(Wind):
    r"""MIL-F-8785C discrete gust of the "1 - cosine" shape.

    .. math::

        \mathbf v_n(t, \mathbf p) = V_m\, f(x)\, \hat{\mathbf g}, \qquad
        x = \begin{cases}
            \hat{\mathbf e}\cdot(\mathbf p - \mathbf p_\mathrm{start}) & \text{frame "space"}\\
            V\,(t - t_\mathrm{start}) & \text{frame "time"}
        \end{cases}

    with ``f`` from :func:`one_minus_cosine`.

    * ``frame="space"``: a gust frozen in space (MIL-F-8785C's model: the vehicle
      penetrates a stationary spatial pattern); ``x`` is the distance past the gust front,
      a plane through ``start`` normal to ``travel_direction``. The field is steady
      (``dv/dt = 0``) and its gradient is ``J = V_m f'(x) g e^T``.
    * ``frame="time"``: a spatially uniform gust with the time history the vehicle
      would see flying at ``speed`` through the spatial gust, ``x = V (t - t_start)``.
      ``J = 0``, ``dv/dt = V_m V f'(x) g``.

    Parameters
    ----------
    amplitude : float
        Gust magnitude ``V_m`` [m/s] (negative reverses the gust).
    length : float
        Build-up length ``d_m`` [m]: the distance over which the gust rises to ``V_m``.
    direction : array_like, shape (3,)
        Direction of the gust velocity in NED (normalized here); ``[0, 0, -1]`` is an
        updraft (air moving up), ``[1, 0, 0]`` air moving north.
    shape : {"ramp", "full"}
        "ramp" (default, MIL-F-8785C): stays at ``V_m`` after ``d_m``; "full": returns to 0
        at ``2 d_m``.
    frame : {"space", "time"}
        Frozen spatial pattern (default) or time history.
    travel_direction : array_like, shape (3,)
        Frame "space": unit normal ``e`` of the gust front, pointing into the gust (the
        direction the vehicle penetrates it) [-], normalized here. Default north.
    start : array_like, shape (3,)
        Frame "space": a NED point on the gust front at onset (``x = 0``) [m].
    speed : float
        Frame "time": the penetration speed ``V`` [m/s] (> 0), required.
    start_time : float
        Frame "time": onset time ``t_start`` [s].

    References
    ----------
    MIL-F-8785C (1980) §3.7; MIL-HDBK-1797 (1997) §4.9, Appendix A; 14 CFR 25.341(a);
    Hoblit (1988).
    """

    amplitude: jax.Array
    length: jax.Array
    direction: jax.Array
    travel_direction: jax.Array
    start: jax.Array
    speed: jax.Array
    start_time: jax.Array
    shape: str = eqx.field(static=True)
    frame: str = eqx.field(static=True)

    def __init__(
        self,
        amplitude: ArrayLike,
        length: ArrayLike,
        direction: npt.ArrayLike = (0.0, 0.0, -1.0),
        *,
        shape: str = "ramp",
        frame: str = "space",
        travel_direction: npt.ArrayLike = (1.0, 0.0, 0.0),
        start: npt.ArrayLike = (0.0, 0.0, 0.0),
        speed: ArrayLike | None = None,
        start_time: ArrayLike = 0.0,
    ):
        if shape not in _SHAPES:
            raise ValueError(f"shape must be one of {_SHAPES}, got {shape!r}")
        if frame not in _FRAMES:
            raise ValueError(f"frame must be one of {_FRAMES}, got {frame!r}")
        if frame == "time" and speed is None:
            raise ValueError('frame="time" needs the penetration speed [m/s]')
        _check_concrete("length", length, lambda v: np.all(v > 0), "must be > 0 [m]")
        for name, vector in (("direction", direction), ("travel_direction", travel_direction)):
            _check_concrete(name, vector, lambda v: np.linalg.norm(v) > 0, "must not be zero")
        self.shape = shape
        self.frame = frame
        self.amplitude = jnp.asarray(amplitude, dtype=float)
        self.length = jnp.asarray(length, dtype=float)
        g = jnp.asarray(direction, dtype=float).reshape(3)
        self.direction = g / jnp.linalg.norm(g)
        e = jnp.asarray(travel_direction, dtype=float).reshape(3)
        self.travel_direction = e / jnp.linalg.norm(e)
        self.start = jnp.asarray(start, dtype=float).reshape(3)
        self.speed = jnp.asarray(0.0 if speed is None else speed, dtype=float)
        self.start_time = jnp.asarray(start_time, dtype=float)

    def penetration(self, t: ArrayLike, p_n: Float[ArrayLike, " 3"]) -> jax.Array:
        """Distance ``x`` [m] into the gust at time ``t`` [s] and NED position ``p_n`` [m]."""
        if self.frame == "space":
            return self.travel_direction @ (jnp.asarray(p_n, dtype=float) - self.start)
        return self.speed * (jnp.asarray(t, dtype=float) - self.start_time)

    def velocity(self, t: ArrayLike, p_n: Float[ArrayLike, " 3"]) -> Float[Array, " 3"]:
        f = one_minus_cosine(self.penetration(t, p_n), self.length, self.shape)
        return self.amplitude * f * self.direction
