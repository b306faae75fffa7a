r"""Reading an unbatched table at batched indices: ``dynamic_slice`` and ``gather``.

A wind field, an aerodynamic table or a waypoint list is one array shared by every lane;
only the index differs. Each element of the result is then one lane-wise read
``table.ravel()[k]`` with ``k`` the flat index of that element in that lane, built from the
start indices with the clamping of XLA's semantics (``dynamic_slice`` always clamps the
start into the operand; ``gather`` in modes ``clip`` and ``promise_in_bounds``, which JAX
implements by clamping as well). Other modes, batched tables and batched operands fall
back to ``jax.vmap`` (``interpret``).
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np
from jax import lax

from .graph import Node

__all__ = ["TAKE", "dynamic_slice", "gather"]


class _Take:
    """The primitive of a lane-wise read: ``bind(k, table=flat) = flat[k]``."""

    name = "take"
    multiple_results = False

    @staticmethod
    def bind(index, *, table):
        return jnp.take(table, index, mode="clip")


TAKE = _Take()


def _dtype(x):
    return np.dtype(x.dtype) if hasattr(x, "dtype") else np.asarray(x).dtype


def _int32(scalar, x):
    if _dtype(x) == np.int32:
        return x
    params = {"new_dtype": np.dtype(np.int32), "weak_type": False, "sharding": None}
    return scalar(lax.convert_element_type_p, [x], np.int32, **params)


def _start(scalar, index, size, dim):
    """``clamp(index, 0, dim - size)`` in the index's own type (as XLA clamps), as int32."""
    kind = _dtype(index)
    low = scalar(lax.max_p, [index, np.asarray(0, kind)], kind)
    return _int32(scalar, scalar(lax.min_p, [low, np.asarray(dim - size, kind)], kind))


def _read(scalar, flat, shape, index, dtype):
    """One lane-wise read of ``flat`` at the row-major position of ``index``."""
    k = np.asarray(0, np.int32)
    for d, i in enumerate(index):
        stride = np.asarray(int(np.prod(shape[d + 1 :], dtype=int)), np.int32)
        k = scalar(lax.add_p, [k, scalar(lax.mul_p, [i, stride], np.int32)], np.int32)
    if not isinstance(k, Node):
        return jnp.take(flat, k, mode="clip").astype(dtype)
    return Node(TAKE, {"table": flat}, (k,), dtype)


def _plus(scalar, start, offset):
    return scalar(lax.add_p, [start, np.asarray(offset, np.int32)], np.int32)


def dynamic_slice(scalar, table, starts, slice_sizes, dtype):
    """Object array of the slice ``table[starts : starts + slice_sizes]`` per lane."""
    shape = np.shape(table)
    flat = jnp.ravel(table)
    begin = [_start(scalar, s, z, d) for s, z, d in zip(starts, slice_sizes, shape, strict=True)]
    out = np.empty(tuple(slice_sizes), dtype=object)
    for off in np.ndindex(*slice_sizes):
        index = [_plus(scalar, b, o) for b, o in zip(begin, off, strict=True)]
        out[off] = _read(scalar, flat, shape, index, dtype)
    return out


def gather(scalar, table, indices, params, out_shape, dtype):
    """Object array of ``lax.gather(table, indices, ...)`` per lane (module notes)."""
    dn = params["dimension_numbers"]
    shape = np.shape(table)
    flat = jnp.ravel(table)
    offset_dims = tuple(dn.offset_dims)
    kept = [d for d in range(len(shape)) if d not in dn.collapsed_slice_dims]
    sizes = params["slice_sizes"]
    starts = {}
    out = np.empty(out_shape, dtype=object)
    for o in np.ndindex(*out_shape):
        batch = tuple(o[d] for d in range(len(out_shape)) if d not in offset_dims)
        if batch not in starts:
            starts[batch] = [np.asarray(0, np.int32)] * len(shape)
            for k, d in enumerate(dn.start_index_map):
                starts[batch][d] = _start(scalar, indices[batch + (k,)], sizes[d], shape[d])
        offsets = dict(zip(kept, (o[d] for d in offset_dims), strict=True))
        index = [_plus(scalar, s, offsets.get(d, 0)) for d, s in enumerate(starts[batch])]
        out[o] = _read(scalar, flat, shape, index, dtype)
    return out
