"""Broad phase of the sphere contacts: which sphere pairs can touch.

Two paths give the same candidate set for every pair in contact:

- ``all_pairs``: every pair of spheres of different vehicles (cost ~ M^2 for M spheres; the
  reference, for small fleets);
- ``grid_pairs``: a uniform cell list in JAX. Spheres are keyed by their cell of edge ``h``
  (at least the largest contact distance ``2 r_max``), sorted by key, and each sphere looks up
  the 27 cells around its own by binary search, taking at most ``max_per_cell`` spheres from
  each (static shapes: cost ~ 27 ``max_per_cell`` M log M). A pair appears once (``i < j``).
  ``planar=True`` keys the cells on north and east only and searches a half shell (the own
  cell for ``i < j`` and 4 of its 8 neighbours for every pair): for fleets in one horizontal
  plane, where the vertical cells would all be empty;
- ``neighbour_pairs``: a Verlet neighbour list for a whole integration step. The cell list of
  edge ``2 r_max + skin`` is searched once, the pairs closer than ``skin`` (gap between the
  surfaces) are kept and compacted into ``max_pairs`` static slots. As long as no sphere has
  moved by ``skin / 2`` or more since, every pair in contact is among them (a gap shrinks by
  at most the sum of the two displacements), so the RK4 stages evaluate the contact law on
  ``max_pairs`` pairs only, not on ``9 max_per_cell M`` candidates (``moved_beyond`` on centres,
  or ``skin_exceeded`` on positions and attitudes, tells).

A cell holding more than ``max_per_cell`` valid spheres would lose contacts: ``grid_pairs``
returns an ``overflow`` flag instead of dropping them silently; ``check_overflow`` turns it
into a ``ContactOverflowError`` outside ``jit``.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.contact_geometry import CollisionShapes, as_dcm, world_centres
from airshipsim.frames import dot

if TYPE_CHECKING:
    from jax.typing import ArrayLike
    from jaxtyping import Array, Bool, Float, Int

__all__ = [
    "ContactOverflowError",
    "SpherePairs",
    "all_pairs",
    "check_overflow",
    "grid_pairs",
    "moved_beyond",
    "neighbour_pairs",
    "skin_exceeded",
]

_KEY_BASE = 2**20  # cells per axis the keys can tell apart
_NO_CELL = 2**62  # key of a padded sphere: no neighbour lookup ever asks for it
_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)])
# planar half shell: the own cell (pairs i < j) and four of its eight neighbours, so that each
# pair of neighbouring cells is searched from one side only
_OFFSETS_PLANAR = np.array([(0, 0, 0), (1, -1, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)])


class ContactOverflowError(RuntimeError):
    """A broad-phase cell held more spheres than its static capacity (contacts would be lost)."""


class SpherePairs(NamedTuple):
    """Candidate sphere pairs, as flat sphere indices ``n * S + s``.

    Attributes
    ----------
    i, j : (P,) int sphere indices
    valid : (P,) bool, False for padding entries
    """

    i: jax.Array
    j: jax.Array
    valid: jax.Array


def all_pairs(shapes: CollisionShapes) -> SpherePairs:
    """Every pair of spheres on different vehicles (padding spheres marked invalid)."""
    n, s = shapes.radii.shape
    i_all, j_all = np.triu_indices(n * s, k=1)
    keep = (i_all // s) != (j_all // s)
    i, j = jnp.asarray(i_all[keep]), jnp.asarray(j_all[keep])
    r = shapes.radii.reshape(-1)
    return SpherePairs(i, j, (r[i] > 0.0) & (r[j] > 0.0))


def grid_pairs(
    p_n: Float[ArrayLike, "N 3"],
    R_nb: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
    shapes: CollisionShapes,
    max_per_cell: int = 8,
    cell_size: ArrayLike | None = None,
    planar: bool = False,
) -> tuple[SpherePairs, Bool[Array, ""]]:
    """Candidate pairs from a uniform cell list, and an overflow flag.

    Parameters
    ----------
    p_n : (N, 3) NED positions of the body origins [m]
    R_nb : (N, 3, 3) rotations body to NED, or (N, 4) quaternions ``q_nb`` [-]
    shapes : CollisionShapes
    max_per_cell : static capacity of a cell (spheres)
    cell_size : cell edge [m]; default ``2 r_max (1 + 1e-9)``, the largest contact distance
        with a margin so that pairs touching to rounding error are never missed. A given
        value must be at least ``2 r_max``.
    planar : static; key the cells on north and east only (every down in one cell): exact for
        any positions, efficient for a fleet in one horizontal plane

    Returns
    -------
    (SpherePairs, overflow: bool scalar array) -- ``overflow`` is True when a cell holds more
    than ``max_per_cell`` spheres, ``cell_size < 2 r_max``, the positions span more than
    2^20 - 2 cells per axis, or a
    position is not finite; the pairs are then incomplete.
    """
    n, s = shapes.radii.shape
    m = n * s
    R_nb = as_dcm(R_nb)
    c = world_centres(jnp.asarray(p_n, dtype=float), R_nb, shapes)
    r = shapes.radii.reshape(-1)
    ok = r > 0.0
    h = 2.0 * jnp.max(r) * (1.0 + 1e-9) if cell_size is None else jnp.asarray(cell_size, float)
    lo = jnp.min(jnp.where(ok[:, None], c, jnp.inf), axis=0)
    cell = jnp.floor((c - lo) / h).astype(jnp.int64) + 1
    offsets = _OFFSETS_PLANAR if planar else _OFFSETS
    if planar:
        cell = cell.at[:, 2].set(1)

    def key_of(ijk: Int[Array, "*batch 3"]) -> Int[Array, "*batch"]:
        return (ijk[..., 0] * _KEY_BASE + ijk[..., 1]) * _KEY_BASE + ijk[..., 2]

    key = jnp.where(ok, key_of(cell), _NO_CELL)
    order = jnp.argsort(key)
    sorted_key = key[order]
    own = jnp.searchsorted(sorted_key, key, side="right") - jnp.searchsorted(sorted_key, key)
    finite = jnp.all(jnp.isfinite(c), axis=1)
    overflow = jnp.any(ok & ((own > max_per_cell) | ~finite | jnp.any(cell >= _KEY_BASE - 1, 1)))
    overflow = overflow | (h < 2.0 * jnp.max(r))

    near = key_of(cell[:, None, :] + jnp.asarray(offsets)[None])  # (M, 27) or (M, 9)
    start = jnp.searchsorted(sorted_key, near)
    count = jnp.searchsorted(sorted_key, near, side="right") - start
    slot = jnp.arange(max_per_cell)
    j = order[jnp.clip(start[..., None] + slot, 0, m - 1)]  # (M, 27 or 9, cap)
    i = jnp.broadcast_to(jnp.arange(m)[:, None, None], j.shape)
    own_cell = jnp.asarray(np.all(offsets == 0, axis=1))[None, :, None]  # (1, cells, 1)
    ordered = (i < j) if not planar else ((i < j) | ~own_cell)
    valid = (slot < count[..., None]) & ok[i] & ok[j] & ordered & (i // s != j // s)
    return SpherePairs(i.reshape(-1), j.reshape(-1), valid.reshape(-1)), overflow


def neighbour_pairs(
    p_n: Float[ArrayLike, "N 3"],
    R_nb: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
    shapes: CollisionShapes,
    skin: jax.Array | float,
    max_pairs: int,
    max_per_cell: int = 8,
    planar: bool = False,
) -> tuple[SpherePairs, Bool[Array, ""]]:
    """Verlet list: the sphere pairs whose surfaces are closer than ``skin`` [m], compacted.

    Parameters
    ----------
    p_n, R_nb, shapes : as ``grid_pairs``
    skin : margin [m] (> 0): the list stays complete while every sphere has moved less than
        ``skin / 2`` from these positions (``skin_exceeded``, ``moved_beyond``)
    max_pairs : static number of pair slots
    max_per_cell, planar : as ``grid_pairs`` (cell edge ``2 r_max + skin``)

    Returns
    -------
    (SpherePairs with ``max_pairs`` entries, overflow: bool scalar array) -- ``overflow`` as
    ``grid_pairs``, or more than ``max_pairs`` pairs within ``skin``.
    """
    r = shapes.radii.reshape(-1)
    h = (2.0 * jnp.max(r) + skin) * (1.0 + 1e-9)
    candidates, overflow = grid_pairs(p_n, R_nb, shapes, max_per_cell, h, planar)
    c = world_centres(jnp.asarray(p_n, dtype=float), as_dcm(R_nb), shapes)
    i, j = candidates.i, candidates.j
    delta = c[i] - c[j]
    gap = jnp.sqrt(dot(delta, delta)) - r[i] - r[j]
    close = candidates.valid & (gap < skin)
    (k,) = jnp.nonzero(close, size=max_pairs, fill_value=0)
    count = jnp.sum(close)
    valid = jnp.arange(max_pairs) < count
    return SpherePairs(i[k], j[k], valid & close[k]), overflow | (count > max_pairs)


def skin_exceeded(
    p_n: Float[ArrayLike, "N 3"],
    R_nb: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
    p_ref: Float[ArrayLike, "N 3"],
    R_ref: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
    shapes: CollisionShapes,
    skin: jax.Array | float,
    fraction: float = 0.5,
) -> Bool[Array, ""]:
    """Whether a sphere has moved by ``fraction skin`` or more from where the list was built
    (``fraction = 1/2``: the list may have lost a contact)."""
    c = world_centres(jnp.asarray(p_n, dtype=float), as_dcm(R_nb), shapes)
    c_ref = world_centres(jnp.asarray(p_ref, dtype=float), as_dcm(R_ref), shapes)
    return moved_beyond(c, c_ref, shapes.radii.reshape(-1), fraction * skin)


def moved_beyond(
    centres: Float[Array, "M 3"],
    centres_ref: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    distance: jax.Array | float,
) -> Bool[Array, ""]:
    """Whether a (non-padding) sphere centre is ``distance`` [m] or more from its reference."""
    d = centres - centres_ref
    moved = dot(d, d)
    return jnp.any((radii > 0.0) & (moved >= distance * distance))


def check_overflow(overflow: ArrayLike, max_per_cell: int | None = None) -> None:
    """Raise ``ContactOverflowError`` if the ``grid_pairs`` flag is set (call outside ``jit``)."""
    if bool(np.any(np.asarray(overflow))):
        cap = "" if max_per_cell is None else f" (max_per_cell = {max_per_cell})"
        raise ContactOverflowError(
            "contact broad phase: a grid cell held more spheres than its capacity"
            f"{cap}, or a position was not finite or too far out; contacts would be lost. "
            "Raise max_per_cell or check the positions."
        )
