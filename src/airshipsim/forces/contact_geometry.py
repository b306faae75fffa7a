"""Collision geometry: vehicles as unions of spheres, the world as planes, wall segments, boxes.

Vehicles. Each vehicle's collision shape is a set of spheres fixed in its body axes
(``CollisionShapes``): centres relative to the body origin [m] and radii [m], padded to a
common count ``S`` per vehicle with radius 0 (a padded sphere never touches anything). A
sphere is one sphere; a hull is a chain of spheres along its axis (``sphere_chain``).

World (``Walls``), all in NED [m]:

- planes: a point and a unit normal pointing into the free side; the other side is solid
  (a half-space). ``floor``, ``ceiling`` and ``room`` (an inside-out box: six inward planes)
  are built from them.
- floor-plan segments: vertical walls, infinite in height, given by their ends ``a``, ``b`` in
  the north-east plane. A one-sided segment pushes only from its front, the side on the right
  when walking from ``a`` to ``b`` seen from above (north up, east right), so a room traced
  clockwise on the map faces inwards; from behind it exerts no force. A two-sided segment
  pushes from both sides. Both have rounded ends: near an end the force points away from the
  end point.
- boxes: solid, axis-aligned obstacles ``lo <= x <= hi``; a centre inside a box is pushed out
  through the nearest face.

Every primitive gives, for a sphere of centre ``c`` and radius ``r``, the penetration depth
``d = r - dist`` (positive in contact), the unit normal ``n`` pointing from the wall into the
sphere and the contact point: the point of the wall's surface nearest the centre (seed 000's
lever arm ``R_s - delta``, docs/papers 000.1).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.frames import dot

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "CollisionShapes",
    "Walls",
    "box",
    "ceiling",
    "floor",
    "make_walls",
    "plane",
    "room",
    "segment",
    "sphere_chain",
    "sphere_shape",
    "stack_shapes",
]

_INACTIVE = -1.0  # depth of a contact that cannot occur (a one-sided wall seen from behind) [m]

# What ``plane``, ``segment`` and ``box`` return: the kind, then the arrays of ``Walls``.
_Wall = tuple[Any, ...]


class CollisionShapes(NamedTuple):
    """Spheres of N vehicles in body axes, padded with radius 0.

    Attributes
    ----------
    centres_b : (N, S, 3) sphere centres relative to each body origin, body axes [m]
    radii : (N, S) sphere radii [m]; 0 marks padding
    """

    centres_b: jax.Array
    radii: jax.Array


class Walls(NamedTuple):
    """The static world: planes, floor-plan segments and solid boxes (NED) [m].

    Attributes
    ----------
    plane_points, plane_normals : (P, 3) a point of each plane and its unit normal (free side)
    seg_a, seg_b : (Q, 2) ends of each vertical wall in the north-east plane
    seg_two_sided : (Q,) 1.0 where the wall pushes from both sides, 0.0 where only from the front
    box_lo, box_hi : (B, 3) corners of each solid axis-aligned box
    """

    plane_points: jax.Array
    plane_normals: jax.Array
    seg_a: jax.Array
    seg_b: jax.Array
    seg_two_sided: jax.Array
    box_lo: jax.Array
    box_hi: jax.Array


def sphere_shape(
    radius: float, centre_b: npt.ArrayLike = (0.0, 0.0, 0.0)
) -> tuple[Float[np.ndarray, "1 3"], Float[np.ndarray, " 1"]]:
    """One sphere of ``radius`` [m] at ``centre_b`` [m]: ``(centres (1, 3), radii (1,))``."""
    if not radius > 0.0:
        raise ValueError(f"sphere_shape: radius must be > 0 [m], got {radius}")
    return np.asarray([centre_b], dtype=float), np.asarray([radius], dtype=float)


def sphere_chain(
    length: float, diameter: float, count: int, centre_b: npt.ArrayLike = (0.0, 0.0, 0.0)
) -> tuple[Float[np.ndarray, "count 3"], Float[np.ndarray, " count"]]:
    """Spheres along the x axis of a prolate spheroid hull, inscribed with its outline matched.

    The ``count`` centres are equally spaced between the centres of curvature of the two tips,
    ``x = +-(a - b^2/a)`` (``a = length/2``, ``b = diameter/2``); each sphere is the largest
    one inside the hull, of radius ``b sqrt(1 - x^2/(a^2 - b^2))``. The end spheres have the tip
    radius of curvature ``b^2/a`` and touch the tips, every sphere touches the outline, and the
    union never pokes out of the hull: it reaches the full length and the full diameter, and
    misses only the scallops between neighbouring spheres (smaller as ``count`` grows).
    ``count = 1`` gives the inscribed sphere of radius ``b``; a sphere hull (length =
    diameter) gives ``count`` coincident spheres, so use ``sphere_shape`` for it.

    Parameters
    ----------
    length, diameter : hull length and maximum diameter [m], ``length >= diameter``
    count : number of spheres (>= 1)
    centre_b : (3,) centre of the hull relative to the body origin, body axes [m]

    Returns
    -------
    (centres (count, 3) [m], radii (count,) [m]) in body axes.
    """
    if not diameter > 0.0 or length < diameter:
        raise ValueError(f"sphere_chain: need length >= diameter > 0 [m], got {length}, {diameter}")
    if count < 1:
        raise ValueError(f"sphere_chain: count must be >= 1, got {count}")
    a, b = 0.5 * length, 0.5 * diameter
    x_end = a - b * b / a
    x = np.linspace(-x_end, x_end, count) if count > 1 else np.zeros(1)
    c2 = a * a - b * b
    radii = b * np.sqrt(np.clip(1.0 - x * x / c2, 0.0, None)) if c2 > 0.0 else np.full(count, b)
    centres = np.zeros((count, 3))
    centres[:, 0] = x
    return centres + np.asarray(centre_b, dtype=float), radii


def stack_shapes(shapes: Iterable[tuple[npt.ArrayLike, npt.ArrayLike]]) -> CollisionShapes:
    """Pad a list of per-vehicle ``(centres (S_n, 3), radii (S_n,))`` into ``CollisionShapes``."""
    shapes = [(np.asarray(c, dtype=float).reshape(-1, 3), np.asarray(r, float)) for c, r in shapes]
    if not shapes:
        raise ValueError("stack_shapes: need at least one vehicle")
    s_max = max(len(r) for _, r in shapes)
    centres = np.zeros((len(shapes), s_max, 3))
    radii = np.zeros((len(shapes), s_max))
    for n, (c, r) in enumerate(shapes):
        if np.any(r <= 0.0):
            raise ValueError(f"stack_shapes: vehicle {n} has a radius <= 0 [m]: {r}")
        centres[n, : len(r)] = c
        radii[n, : len(r)] = r
    return CollisionShapes(jnp.asarray(centres), jnp.asarray(radii))


def plane(point: npt.ArrayLike, normal: npt.ArrayLike) -> _Wall:
    """A half-space wall through ``point`` [m] with free side along ``normal`` (NED)."""
    n = np.asarray(normal, dtype=float)
    if np.linalg.norm(n) == 0.0:
        raise ValueError("plane: normal must be non-zero")
    return ("plane", np.asarray(point, dtype=float), n / np.linalg.norm(n))


def floor(altitude: float = 0.0) -> _Wall:
    """The floor at ``altitude`` [m] (NED ``z = -altitude``), solid below."""
    return plane((0.0, 0.0, -altitude), (0.0, 0.0, -1.0))


def ceiling(altitude: float) -> _Wall:
    """The ceiling at ``altitude`` [m], solid above."""
    return plane((0.0, 0.0, -altitude), (0.0, 0.0, 1.0))


def room(lo: npt.ArrayLike, hi: npt.ArrayLike) -> list[_Wall]:
    """An inside-out box ``lo <= x <= hi`` (NED) [m]: six planes facing inwards."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    if np.any(hi <= lo):
        raise ValueError(f"room: need hi > lo on every axis [m], got {lo}, {hi}")
    eye = np.eye(3)
    return [plane(lo, eye[k]) for k in range(3)] + [plane(hi, -eye[k]) for k in range(3)]


def segment(a: npt.ArrayLike, b: npt.ArrayLike, two_sided: bool = False) -> _Wall:
    """A vertical wall from ``a`` to ``b`` = (north, east) [m]; front on the right of a -> b."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != (2,) or b.shape != (2,) or np.allclose(a, b):
        raise ValueError(f"segment: need two distinct (north, east) points [m], got {a}, {b}")
    return ("segment", a, b, float(two_sided))


def box(lo: npt.ArrayLike, hi: npt.ArrayLike) -> _Wall:
    """A solid axis-aligned box obstacle ``lo <= x <= hi`` (NED) [m]."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    if np.any(hi <= lo):
        raise ValueError(f"box: need hi > lo on every axis [m], got {lo}, {hi}")
    return ("box", lo, hi)


def make_walls(*items: _Wall | list[_Wall]) -> Walls:
    """``Walls`` from ``plane``, ``floor``, ``ceiling``, ``segment``, ``box``, ``room`` items."""
    flat = []
    for item in items:
        flat.extend(item if isinstance(item, list) else [item])
    kinds: dict[str, list[tuple[Any, ...]]] = {"plane": [], "segment": [], "box": []}
    for item in flat:
        kinds[item[0]].append(item[1:])

    def stack(rows: list[tuple[Any, ...]], k: int, width: tuple[int, ...]) -> jax.Array:
        return jnp.asarray(np.array([row[k] for row in rows], dtype=float).reshape(-1, *width))

    p, s, bx = kinds["plane"], kinds["segment"], kinds["box"]
    return Walls(
        plane_points=stack(p, 0, (3,)),
        plane_normals=stack(p, 1, (3,)),
        seg_a=stack(s, 0, (2,)),
        seg_b=stack(s, 1, (2,)),
        seg_two_sided=stack(s, 2, ()),
        box_lo=stack(bx, 0, (3,)),
        box_hi=stack(bx, 1, (3,)),
    )


def safe_norm(v: Float[Array, "*batch d"]) -> Float[Array, "*batch"]:
    """``|v|`` with a zero (not NaN) gradient at ``v = 0``."""
    vv = dot(v, v)
    return jnp.where(vv > 0.0, jnp.sqrt(jnp.where(vv > 0.0, vv, 1.0)), 0.0)


def unit_or(v: Float[Array, " d"], fallback: Float[Array, " d"]) -> Float[Array, " d"]:
    """``v / |v|``, or ``fallback`` where ``v = 0``."""
    n = safe_norm(v)
    return jnp.where(n > 0.0, v / jnp.where(n > 0.0, n, 1.0), fallback)


def plane_contact(
    c: Float[Array, " 3"], r: jax.Array, point: Float[Array, " 3"], normal: Float[Array, " 3"]
) -> tuple[jax.Array, Float[Array, " 3"], Float[Array, " 3"]]:
    """(depth [m], normal into the sphere, contact point [m]) of a sphere and a half-space."""
    s = dot(c - point, normal)
    return r - s, normal, c - s * normal


def segment_contact(
    c: Float[Array, " 3"],
    r: jax.Array,
    a: Float[Array, " 2"],
    b: Float[Array, " 2"],
    two_sided: jax.Array,
) -> tuple[jax.Array, Float[Array, " 3"], Float[Array, " 3"]]:
    """(depth, normal, contact point) of a sphere and a vertical floor-plan wall."""
    d = b - a
    t = jnp.clip(dot(c[:2] - a, d) / dot(d, d), 0.0, 1.0)
    q = a + t * d
    w = c[:2] - q
    front = jnp.array([-d[1], d[0]]) / jnp.sqrt(dot(d, d))
    n2 = unit_or(w, front)
    visible = (two_sided > 0.5) | (dot(w, front) >= 0.0)
    depth = jnp.where(visible, r - safe_norm(w), _INACTIVE)
    return depth, jnp.array([n2[0], n2[1], 0.0]), jnp.array([q[0], q[1], c[2]])


def box_contact(
    c: Float[Array, " 3"], r: jax.Array, lo: Float[Array, " 3"], hi: Float[Array, " 3"]
) -> tuple[jax.Array, Float[Array, " 3"], Float[Array, " 3"]]:
    """(depth, normal, contact point) of a sphere and a solid axis-aligned box."""
    q = jnp.clip(c, lo, hi)
    w = c - q
    dist = safe_norm(w)
    gaps = jnp.concatenate([c - lo, hi - c])  # inside: distances to the six faces
    k = jnp.argmin(gaps)
    axis = k % 3
    sign = jnp.where(k < 3, -1.0, 1.0)
    n_in = sign * jnp.eye(3)[axis]
    x_in = c.at[axis].set(jnp.where(k < 3, lo[axis], hi[axis]))
    outside = dist > 0.0
    depth = jnp.where(outside, r - dist, r + gaps[k])
    normal = jnp.where(outside, w / jnp.where(outside, dist, 1.0), n_in)
    return depth, normal, jnp.where(outside, q, x_in)


def as_dcm(
    attitude: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
) -> Float[Array, "N 3 3"]:
    """(N, 3, 3) rotation matrices ``R_nb`` from (N, 3, 3) DCMs or (N, 4) quaternions ``q_nb``.

    Quaternions are scaled to unit norm first: the stage states of an RK4 step carry
    quaternions off the unit sphere by O((h omega)^2), and the contacts rely on ``R`` being
    orthonormal (``R^T`` as its inverse, ``docs/contact.md``).
    """
    from airshipsim.frames import quat_to_dcm

    attitude = jnp.asarray(attitude, dtype=float)
    if attitude.shape[-1] == 4:
        unit = attitude / jnp.sqrt(dot(attitude, attitude))[..., None]
        return jax.vmap(quat_to_dcm)(unit)
    return attitude


def world_centres(
    p_n: Float[Array, "N 3"], R_nb: Float[Array, "N 3 3"], shapes: CollisionShapes
) -> Float[Array, "N*S 3"]:
    """(N*S, 3) NED sphere centres [m] of ``shapes`` at positions ``p_n`` (N, 3) [m]."""
    c_b = shapes.centres_b  # (N, S, 3); R c_b as a sum of scaled columns (fuses, no reduce)
    offsets = sum(R_nb[:, None, :, k] * c_b[:, :, k, None] for k in range(3))
    return (p_n[:, None, :] + offsets).reshape(-1, 3)
