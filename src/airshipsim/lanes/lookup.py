r"""Reading an unbatched table at batched indices: ``dynamic_slice`` and ``gather``.

A wind field, an aerodynamic table or a waypoint list is one array shared by every lane;
only the index differs. Each element of the result is one lane-wise read of
``table.ravel()`` at the flat index ``k + c``: ``k`` built from the start indices with the
clamping of XLA's semantics (``dynamic_slice`` always clamps the start into the operand;
``gather`` in modes ``clip`` and ``promise_in_bounds``, which JAX implements by clamping as
well), once per start, and ``c`` the element's constant offset in the slice. Other modes,
batched operands of ``gather`` fall back to ``jax.vmap`` (``interpret``); a small batched
table read by ``dynamic_slice`` (one waypoint list per vehicle) is a select over the starts
the clamp allows (``interpret``).

Windows. When the elements of one start fill at least half of their flat span (a row of a
table, a block of rows), they are read as one contiguous window ``flat[k : k + span]`` per
lane, one XLA gather of shape ``(n, span)``, and each element is a column of it, instead of
one gather per element. The values are the same reads. A Dryden field lookup (one row of
12 Catmull-Rom coefficients) went from 12 gathers to one, and the vectorized gym step in
light turbulence took 0.72-0.77x of its time (docs/gym.md). A window is never stored
by ``graph``'s plan: it is a gather, fused into the kernels that use its columns (storing
it through ``graph``'s reduction made the lookup about 3x slower, measured).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import jax.numpy as jnp
import numpy as np
from jax import lax

from airshipsim.lanes.graph import Node

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from jax.typing import ArrayLike, DTypeLike

    # ``scalar(prim, args, dtype, **params)``: one element of the program (a node or a value)
    Scalar = Callable[..., Any]

__all__ = ["TAKE", "clamped_start", "dynamic_slice", "gather"]


class _Take:
    """The primitive of a lane-wise read: ``bind(k, table=flat) = flat[k]``."""

    name = "take"
    multiple_results = False

    @staticmethod
    def bind(index, *, table):
        return jnp.take(table, index, mode="clip")


class _Window:
    """A lane-wise read of ``size`` consecutive elements: ``bind(k, table=flat, size=m)``
    is the ``(n, m)`` array ``flat[k : k + m]`` per lane, one XLA gather of contiguous
    windows (a row of a table), instead of ``m`` gathers of one element each."""

    name = "take_window"
    multiple_results = False

    @staticmethod
    def bind(index, *, table, size):
        dn = lax.GatherDimensionNumbers(
            offset_dims=(1,), collapsed_slice_dims=(), start_index_map=(0,)
        )
        return lax.gather(table, index[:, None], dn, (size,), mode=lax.GatherScatterMode.CLIP)


class _Column:
    """Element ``index`` of each lane's window: ``bind(w, index=c) = w[:, c]``."""

    name = "window_element"
    multiple_results = False

    @staticmethod
    def bind(window, *, index):
        return window[:, index]


TAKE, WINDOW, COLUMN = _Take(), _Window(), _Column()


def _dtype(x):
    return np.dtype(x.dtype) if hasattr(x, "dtype") else np.asarray(x).dtype


def _int32(scalar, x):
    if _dtype(x) == np.int32:
        return x
    params = {"new_dtype": np.dtype(np.int32), "weak_type": False, "sharding": None}
    return scalar(lax.convert_element_type_p, [x], np.int32, **params)


def clamped_start(scalar: Scalar, index: Any, size: int, dim: int) -> Any:
    """``clamp(index, 0, dim - size)`` in the index's own type (as XLA clamps), as int32."""
    kind = _dtype(index)
    low = scalar(lax.max_p, [index, np.asarray(0, kind)], kind)
    return _int32(scalar, scalar(lax.min_p, [low, np.asarray(dim - size, kind)], kind))


def _reads(scalar, flat, shape, starts, offsets, dtype):
    """Lane-wise reads of ``flat`` at the row-major positions ``starts + offset`` for every
    offset of ``offsets``, ``starts`` the clamped start index per dimension: the flat base
    ``k`` once, then one contiguous window when the elements fill most of their span (a
    row, say), else one read each (module notes)."""
    strides = [int(np.prod(shape[d + 1 :], dtype=int)) for d in range(len(shape))]
    k = np.asarray(0, np.int32)
    for i, stride in zip(starts, strides, strict=True):
        k = scalar(lax.add_p, [k, scalar(lax.mul_p, [i, np.asarray(stride, np.int32)], np.int32)],
                   np.int32)  # fmt: skip
    c = [sum(o * st for o, st in zip(off, strides, strict=True)) for off in offsets]
    if not c:
        return []
    if not isinstance(k, Node):
        return [jnp.take(flat, k + ci, mode="clip").astype(dtype) for ci in c]
    low, span = min(c), max(c) - min(c) + 1
    if len(c) >= 2 and span <= 2 * len(c):
        window = Node(WINDOW, {"table": flat, "size": span}, (_plus(scalar, k, low),), dtype)
        return [Node(COLUMN, {"index": ci - low}, (window,), dtype) for ci in c]
    return [Node(TAKE, {"table": flat}, (_plus(scalar, k, ci),), dtype) for ci in c]


def _plus(scalar, start, offset):
    return scalar(lax.add_p, [start, np.asarray(offset, np.int32)], np.int32)


def dynamic_slice(
    scalar: Scalar,
    table: ArrayLike,
    starts: Sequence[Any],
    slice_sizes: Sequence[int],
    dtype: DTypeLike,
) -> np.ndarray:
    """Object array of the slice ``table[starts : starts + slice_sizes]`` per lane."""
    shape = np.shape(table)
    begin = [
        clamped_start(scalar, s, z, d) for s, z, d in zip(starts, slice_sizes, shape, strict=True)
    ]
    offsets = list(np.ndindex(*slice_sizes))
    out = np.empty(tuple(slice_sizes), dtype=object)
    for off, value in zip(offsets, _reads(scalar, jnp.ravel(table), shape, begin, offsets, dtype),
                          strict=True):  # fmt: skip
        out[off] = value
    return out


def gather(
    scalar: Scalar,
    table: ArrayLike,
    indices: np.ndarray,
    params: dict[str, Any],
    out_shape: tuple[int, ...],
    dtype: DTypeLike,
) -> np.ndarray:
    """Object array of ``lax.gather(table, indices, ...)`` per lane (module notes)."""
    dn = params["dimension_numbers"]
    shape = np.shape(table)
    flat = jnp.ravel(table)
    offset_dims = tuple(dn.offset_dims)
    kept = [d for d in range(len(shape)) if d not in dn.collapsed_slice_dims]
    sizes = params["slice_sizes"]
    # batch position -> [(output index, offset per table dimension)]
    elements: dict[tuple[int, ...], list[tuple[tuple[int, ...], list[int]]]] = {}
    for o in np.ndindex(*out_shape):
        batch = tuple(o[d] for d in range(len(out_shape)) if d not in offset_dims)
        offsets = dict(zip(kept, (o[d] for d in offset_dims), strict=True))
        elements.setdefault(batch, []).append((o, [offsets.get(d, 0) for d in range(len(shape))]))
    out = np.empty(out_shape, dtype=object)
    for batch, items in elements.items():
        starts = [np.asarray(0, np.int32)] * len(shape)
        for k, d in enumerate(dn.start_index_map):
            starts[d] = clamped_start(scalar, indices[batch + (k,)], sizes[d], shape[d])
        values = _reads(scalar, flat, shape, starts, [off for _, off in items], dtype)
        for (o, _), value in zip(items, values, strict=True):
            out[o] = value
    return out
