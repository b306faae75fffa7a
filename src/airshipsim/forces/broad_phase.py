"""Broad phase of the sphere contacts: which sphere pairs can touch.

Two paths give the same candidate set for every pair in contact:

- ``all_pairs``: every pair of spheres of different vehicles (cost ~ M^2 for M spheres; the
  reference, for small fleets);
- ``grid_pairs``: a uniform cell list in JAX. Spheres are keyed by their cell of edge ``h``
  (at least the largest contact distance ``2 r_max``), sorted by key, and each sphere looks up
  the 27 cells around its own by binary search, taking at most ``max_per_cell`` spheres from
  each (static shapes: cost ~ 27 ``max_per_cell`` M log M). A pair appears once (``i < j``).

A cell holding more than ``max_per_cell`` valid spheres would lose contacts: ``grid_pairs``
returns an ``overflow`` flag instead of dropping them silently; ``check_overflow`` turns it
into a ``ContactOverflowError`` outside ``jit``.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .contact_geometry import CollisionShapes, as_dcm, world_centres

__all__ = ["ContactOverflowError", "SpherePairs", "all_pairs", "check_overflow", "grid_pairs"]

_KEY_BASE = 2**20  # cells per axis the keys can tell apart
_NO_CELL = 2**62  # key of a padded sphere: no neighbour lookup ever asks for it
_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)])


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
    i, j = np.triu_indices(n * s, k=1)
    keep = (i // s) != (j // s)
    i, j = jnp.asarray(i[keep]), jnp.asarray(j[keep])
    r = shapes.radii.reshape(-1)
    return SpherePairs(i, j, (r[i] > 0.0) & (r[j] > 0.0))


def grid_pairs(p_n, R_nb, shapes: CollisionShapes, max_per_cell: int = 8, cell_size=None):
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

    def key_of(ijk):
        return (ijk[..., 0] * _KEY_BASE + ijk[..., 1]) * _KEY_BASE + ijk[..., 2]

    key = jnp.where(ok, key_of(cell), _NO_CELL)
    order = jnp.argsort(key)
    sorted_key = key[order]
    own = jnp.searchsorted(sorted_key, key, side="right") - jnp.searchsorted(sorted_key, key)
    finite = jnp.all(jnp.isfinite(c), axis=1)
    overflow = jnp.any(ok & ((own > max_per_cell) | ~finite | jnp.any(cell >= _KEY_BASE - 1, 1)))
    overflow = overflow | (h < 2.0 * jnp.max(r))

    near = key_of(cell[:, None, :] + jnp.asarray(_OFFSETS)[None])  # (M, 27)
    start = jnp.searchsorted(sorted_key, near)
    count = jnp.searchsorted(sorted_key, near, side="right") - start
    slot = jnp.arange(max_per_cell)
    j = order[jnp.clip(start[..., None] + slot, 0, m - 1)]  # (M, 27, cap)
    i = jnp.broadcast_to(jnp.arange(m)[:, None, None], j.shape)
    valid = (slot < count[..., None]) & ok[i] & ok[j] & (i < j) & (i // s != j // s)
    return SpherePairs(i.reshape(-1), j.reshape(-1), valid.reshape(-1)), overflow


def check_overflow(overflow, max_per_cell: int | None = None) -> None:
    """Raise ``ContactOverflowError`` if the ``grid_pairs`` flag is set (call outside ``jit``)."""
    if bool(np.any(np.asarray(overflow))):
        cap = "" if max_per_cell is None else f" (max_per_cell = {max_per_cell})"
        raise ContactOverflowError(
            "contact broad phase: a grid cell held more spheres than its capacity"
            f"{cap}, or a position was not finite or too far out; contacts would be lost. "
            "Raise max_per_cell or check the positions."
        )
