r"""Interpreting a jaxpr over lanes: batched values are object arrays of ``Node``.

A batched value of shape ``s`` is ``Lanes``: a NumPy object array of shape ``s`` whose
elements are nodes (or unbatched constants). Structural primitives (slice, reshape,
broadcast, concatenate, transpose, ...) only rearrange that array; elementwise ones make
one node per element; reductions and ``dot_general`` are written out as sums of nodes.
Calls (``jit``, custom derivatives) are inlined (a gradient taken outside ``lane_vmap``
then differentiates the primal code, not the custom rule), short ``scan`` loops unrolled
and ``cond``
with a batched index evaluates every branch and selects, as ``vmap`` does. Every other
primitive with a batched operand falls back to ``jax.vmap`` of the primitive itself, so the
result is always that of ``vmap`` (the fallback is only slower).
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import jax
import jax.numpy as jnp
import numpy as np
from jax import lax
from jax.extend import core as jcore

from airshipsim.lanes import lookup
from airshipsim.lanes.graph import Node, emit, lane_value
from airshipsim.lanes.simplify import fold

if TYPE_CHECKING:
    from collections.abc import Sequence

    from jax.typing import DTypeLike

__all__ = ["Lanes", "Stacked", "Context", "LaneFallbackError", "run_jaxpr", "strict"]

ELEMENTWISE = frozenset(
    """add add_any sub mul div neg abs sign sqrt rsqrt cbrt exp exp2 log log1p expm1 sin cos
    tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh max min pow integer_pow
    select_n convert_element_type ge gt le lt eq ne and or not xor floor ceil round
    is_finite square logistic erf erfc erf_inv clamp rem nextafter copy copy_p
    reduce_precision""".split()
)
CALLS = {
    "jit": "jaxpr",
    "pjit": "jaxpr",
    "closed_call": "call_jaxpr",
    "core_call": "call_jaxpr",
    "custom_jvp_call": "call_jaxpr",
    "custom_vjp_call": "call_jaxpr",
    "remat": "jaxpr",
    "checkpoint": "jaxpr",
}
REDUCTIONS = {
    "reduce_sum": lax.add_p,
    "reduce_prod": lax.mul_p,
    "reduce_max": lax.max_p,
    "reduce_min": lax.min_p,
    "reduce_and": lax.and_p,
    "reduce_or": lax.or_p,
}
_ARITHMETIC = frozenset((lax.mul_p, lax.add_p, lax.sub_p, lax.div_p, lax.select_n_p))
#: Largest number of elements per lane held as nodes; larger batched values stay arrays.
MAX_LANE_ELEMENTS = 4096


class Lanes:
    """A batched value as an object array of nodes and constants (module notes)."""

    __slots__ = ("a",)

    def __init__(self, a: np.ndarray):
        self.a = a  # object array of nodes and 0-d constants, shape of one lane's value


class Stacked:
    """A batched value kept as one ``(n, *shape)`` array (large, or a fallback's result)."""

    __slots__ = ("array",)

    def __init__(self, array: jax.Array):
        self.array = array


class Context:
    """The batch size and the options of ``lane_vmap``."""

    def __init__(self, n: int, threshold: float, max_unroll: int, assume_finite: bool):
        self.n, self.threshold, self.max_unroll = n, threshold, max_unroll
        self.assume_finite = assume_finite

    def stacked(self, value: Lanes | Stacked, dtype: DTypeLike) -> jax.Array:
        """``value`` as an ``(n, *shape)`` array (emits what it needs)."""
        if isinstance(value, Stacked):
            return value.array
        flat = value.a.reshape(-1)
        emit(list(flat), self.n, self.threshold)
        if flat.size == 0:
            return jnp.zeros((self.n,) + value.a.shape, dtype)
        cols = [lane_value(x, self.n, dtype) for x in flat]
        return jnp.stack(cols, axis=-1).reshape((self.n,) + value.a.shape)

    def lanes_of(self, array: jax.Array, force: bool = False) -> Lanes | Stacked:
        """An ``(n, *shape)`` array as ``Lanes`` of leaves, or ``Stacked`` when large
        (unless ``force``: rules that need the elements)."""
        shape = array.shape[1:]
        if not force and int(np.prod(shape, dtype=int)) > MAX_LANE_ELEMENTS:
            return Stacked(array)
        a = np.empty(shape, dtype=object)
        for idx in np.ndindex(*shape):
            a[idx] = Node.leaf(array[(slice(None),) + idx])
        return Lanes(a)


def _batched(x):
    return isinstance(x, (Lanes, Stacked))


def _objects(x):
    """An unbatched value's elements as an object array of 0-d constants."""
    if isinstance(x, Lanes):
        return x.a
    concrete = not isinstance(x, jax.core.Tracer)
    v = np.asarray(x) if concrete else x
    a = np.empty(np.shape(v), dtype=object)
    for idx in np.ndindex(*np.shape(v)):
        a[idx] = np.asarray(v[idx]) if concrete else v[idx]
    return a


def _scalar(ctx, prim, params, args, dtype):
    """One element: an identity (``simplify``), a constant when no argument is a node, or
    a new node."""
    if prim in _ARITHMETIC:
        folded, args = fold(prim, args, dtype, ctx.assume_finite)
        if folded is None:
            return args
        if folded is not prim:
            prim, params = folded, {}
    if not params:
        params = _default_params(prim)
    if any(isinstance(a, Node) for a in args):
        return Node(prim, params, tuple(args), dtype)
    return prim.bind(*[jnp.asarray(a) for a in args], **params)


_DEFAULTS: dict[Any, dict[str, Any]] = {}  # primitive -> the parameters it is bound with


def _default_params(prim):
    """The parameters JAX itself binds ``prim`` with (e.g. ``mul``'s ``out_dtype``), for
    the nodes made here: traced once per primitive from its ``lax`` function."""
    if prim not in _DEFAULTS:
        make = {
            lax.mul_p: lax.mul,
            lax.add_p: lax.add,
            lax.sub_p: lax.sub,
            lax.max_p: lax.max,
            lax.min_p: lax.min,
            lax.neg_p: lax.neg,
            lax.and_p: lax.bitwise_and,
            lax.or_p: lax.bitwise_or,
        }.get(prim)
        params = {}
        if make is not None:
            args = (np.float64(1),) * (1 if prim is lax.neg_p else 2)
            if prim in (lax.and_p, lax.or_p):
                args = (True, True)
            params = dict(jax.make_jaxpr(make)(*args).eqns[0].params)
        _DEFAULTS[prim] = params
    return _DEFAULTS[prim]


def _elementwise(ctx, prim, params, objs, dtype):
    shape = np.broadcast_shapes(*[o.shape for o in objs])
    objs = [np.broadcast_to(o, shape) for o in objs]
    out = np.empty(shape, dtype=object)
    for idx in np.ndindex(*shape):
        out[idx] = _scalar(ctx, prim, params, [o[idx] for o in objs], dtype)
    return out


def _fold(ctx, prim, terms, dtype):
    acc = terms[0]
    for t in terms[1:]:
        acc = _scalar(ctx, prim, {}, [acc, t], dtype)
    return acc


def _reduce(ctx, prim, a, axes, dtype):
    rest = [d for d in range(a.ndim) if d not in axes]
    t = np.transpose(a, rest + list(axes))
    t = t.reshape(t.shape[: len(rest)] + (int(np.prod([a.shape[d] for d in axes])),))
    if t.shape[-1] == 0:
        return None
    out = np.empty(t.shape[:-1], dtype=object)
    for idx in np.ndindex(*out.shape):
        out[idx] = _fold(ctx, prim, list(t[idx]), dtype)
    return out


def _argmax(ctx, a, axis, index_dtype):
    """``argmax`` of booleans or integers along ``axis``: the first index of the largest, by a
    left-to-right pass (no NaN to order); ``None`` for an empty axis."""
    if a.shape[axis] == 0:
        return None
    t = np.moveaxis(a, axis, -1)
    out = np.empty(t.shape[:-1], dtype=object)
    for idx in np.ndindex(*out.shape):
        row = t[idx]
        best, where = row[0], np.asarray(0, index_dtype)
        for k in range(1, row.shape[0]):
            better = _scalar(ctx, lax.gt_p, {}, [row[k], best], np.bool_)
            best = _scalar(ctx, lax.select_n_p, {}, [better, best, row[k]], row[k].dtype
                           if hasattr(row[k], "dtype") else np.asarray(row[k]).dtype)  # fmt: skip
            where = _scalar(ctx, lax.select_n_p, {}, [better, where, np.asarray(k, index_dtype)],
                            index_dtype)  # fmt: skip
        out[idx] = where
    return out


def _dot_general(ctx, a, b, params, dtype):
    (lc, rc), (lb, rb) = params["dimension_numbers"]
    lf = [d for d in range(a.ndim) if d not in lc and d not in lb]
    rf = [d for d in range(b.ndim) if d not in rc and d not in rb]
    A = np.transpose(a, list(lb) + lf + list(lc))
    B = np.transpose(b, list(rb) + list(rc) + rf)
    nb, nf = len(lb), len(lf)
    batch, free, other = A.shape[:nb], A.shape[nb : nb + nf], B.shape[nb + len(rc) :]
    depth = int(np.prod([a.shape[d] for d in lc]))
    if depth == 0:
        return None
    A = A.reshape(batch + free + (depth,))
    B = B.reshape(batch + (depth,) + other)
    out = np.empty(batch + free + other, dtype=object)
    for i in np.ndindex(*batch):
        for j in np.ndindex(*free):
            for k in np.ndindex(*other):
                products = [
                    _scalar(ctx, lax.mul_p, {}, [A[i + j + (c,)], B[i + (c,) + k]], dtype)
                    for c in range(A.shape[-1])
                ]
                out[i + j + k] = _fold(ctx, lax.add_p, products, dtype)
    return out


def _structural(name, params, objs):
    """Rearrangements of the object arrays; ``None`` when ``name`` is not one."""
    o = objs[0]
    if name == "slice":
        strides = params["strides"] or (1,) * o.ndim
        index = zip(params["start_indices"], params["limit_indices"], strides, strict=True)
        return o[tuple(slice(s, e, k) for s, e, k in index)]
    if name == "squeeze":
        return np.squeeze(o, axis=tuple(params["dimensions"]))
    if name == "reshape" and params.get("dimensions") is None:
        return o.reshape(params["new_sizes"])
    if name == "broadcast_in_dim":
        shape, dims = params["shape"], params["broadcast_dimensions"]
        tmp = [1] * len(shape)
        for i, d in enumerate(dims):
            tmp[d] = o.shape[i]
        return np.broadcast_to(o.reshape(tmp), shape)
    if name == "concatenate":
        return np.concatenate(objs, axis=params["dimension"])
    if name == "stack":
        return np.stack(objs, axis=params["axis"])
    if name == "transpose":
        return np.transpose(o, params["permutation"])
    if name == "rev":
        return np.flip(o, axis=tuple(params["dimensions"]))
    if name == "split":
        cuts = np.cumsum(params["sizes"])[:-1]
        return np.split(o, cuts, axis=params["axis"])
    return None


def run_jaxpr(
    ctx: Context, jaxpr: jcore.Jaxpr, consts: Sequence[Any], args: Sequence[Any]
) -> list[Any]:
    """Evaluate ``jaxpr`` with batched and unbatched ``args``; outputs likewise."""
    env: dict[jcore.Var, Any] = {}

    def read(v):
        if isinstance(v, jcore.Literal):
            return np.asarray(v.val, dtype=v.aval.dtype)
        return env[v]

    for v, c in zip(jaxpr.constvars, consts, strict=True):
        env[v] = c
    for v, a in zip(jaxpr.invars, args, strict=True):
        env[v] = a
    for eqn in jaxpr.eqns:
        outs = _apply(ctx, eqn, [read(v) for v in eqn.invars])
        if not eqn.primitive.multiple_results:
            outs = [outs]
        for v, o in zip(eqn.outvars, outs, strict=True):
            env[v] = o
    return [read(v) for v in jaxpr.outvars]


def _call(ctx, closed, args):
    if isinstance(closed, jcore.ClosedJaxpr):
        return run_jaxpr(ctx, closed.jaxpr, closed.consts, args)
    return run_jaxpr(ctx, closed, (), args)


def _apply(ctx, eqn, ins):
    prim, params, name = eqn.primitive, eqn.params, eqn.primitive.name
    if not any(_batched(a) for a in ins):
        return prim.bind(*ins, **params)
    if name in CALLS:
        return _call(ctx, params[CALLS[name]], ins)
    if name == "scan" and 0 < params["length"] <= ctx.max_unroll:
        return _unrolled_scan(ctx, params, ins)
    if name == "cond":
        return _cond(ctx, eqn, ins)
    if name == "optimization_barrier":  # removed before fusion on CPU (graph notes)
        return ins
    if any(isinstance(a, Stacked) for a in ins):
        return _fallback(ctx, eqn, ins)
    dtype = eqn.outvars[0].aval.dtype
    if name == "dynamic_slice" and _batched(ins[0]):
        out = _batched_dynamic_slice(ctx, eqn, [_objects(a) for a in ins], dtype)
        return _fallback(ctx, eqn, ins) if out is None else Lanes(out)
    if name in ("dynamic_slice", "gather") and not _batched(ins[0]):
        # an unbatched table read at batched indices: only the indices are split into
        # elements (splitting a traced table of a 10,000-vehicle fleet took minutes)
        out = _lookup(ctx, eqn, ins, [None] + [_objects(a) for a in ins[1:]], dtype)
        return _fallback(ctx, eqn, ins) if out is None else Lanes(out)
    objs = [_objects(a) for a in ins]
    if name in ELEMENTWISE:
        return Lanes(_elementwise(ctx, prim, params, objs, dtype))
    if name == "argmax" and np.dtype(eqn.invars[0].aval.dtype).kind in "biu":
        out = _argmax(ctx, objs[0], params["axes"][0], dtype)
        return _fallback(ctx, eqn, ins) if out is None else Lanes(out)
    if name in REDUCTIONS:
        out = _reduce(ctx, REDUCTIONS[name], objs[0], tuple(params["axes"]), dtype)
        return _fallback(ctx, eqn, ins) if out is None else Lanes(out)
    same = all(np.dtype(v.aval.dtype) == dtype for v in eqn.invars)
    if name == "dot_general" and same:
        out = _dot_general(ctx, objs[0], objs[1], params, dtype)
        return _fallback(ctx, eqn, ins) if out is None else Lanes(out)
    out = _structural(name, params, objs)
    if out is None:
        return _fallback(ctx, eqn, ins)
    return [Lanes(o) for o in out] if isinstance(out, list) else Lanes(out)


MAX_SLICE_CASES = 16  # starts a batched table's dynamic_slice may select between


def _batched_dynamic_slice(ctx, eqn, objs, dtype):
    """A table of its own per lane (a vehicle's waypoints) read at per-lane starts: every
    element of the slice is a ``select_n`` over the starts XLA's clamp allows, at most
    ``MAX_SLICE_CASES`` of them (else ``None``: the fallback). The same values as the slice."""
    table, starts = objs[0], [o[()] for o in objs[1:]]
    sizes, shape = eqn.params["slice_sizes"], table.shape
    counts = [dim - size + 1 for dim, size in zip(shape, sizes, strict=True)]
    if int(np.prod(counts)) > MAX_SLICE_CASES:
        return None

    def scalar(prim, args, out_dtype, **p):
        return _scalar(ctx, prim, p, args, out_dtype)

    begin = [
        lookup.clamped_start(scalar, start, size, dim) if count > 1 else None
        for start, size, dim, count in zip(starts, sizes, shape, counts, strict=True)
    ]

    def pick(offset, d, index):
        if d == len(shape):
            return table[tuple(index)]
        if counts[d] == 1:
            return pick(offset, d + 1, [*index, offset[d]])
        cases = [pick(offset, d + 1, [*index, k + offset[d]]) for k in range(counts[d])]
        return _scalar(ctx, lax.select_n_p, {}, [begin[d], *cases], dtype)

    out = np.empty(tuple(sizes), dtype=object)
    for offset in np.ndindex(*sizes):
        out[offset] = pick(offset, 0, [])
    return out


def _lookup(ctx, eqn, ins, objs, dtype):
    """An unbatched table ``ins[0]`` read at batched indices (``lookup``), else ``None``;
    ``objs`` holds the elements of the indices (``objs[0]``, the table's, is not used)."""
    name, params = eqn.primitive.name, eqn.params

    def scalar(prim, args, out_dtype, **p):
        return _scalar(ctx, prim, p, args, out_dtype)

    if name == "dynamic_slice":
        starts = [o[()] for o in objs[1:]]
        return lookup.dynamic_slice(scalar, ins[0], starts, params["slice_sizes"], dtype)
    dn = params["dimension_numbers"]
    modes = (lax.GatherScatterMode.CLIP, lax.GatherScatterMode.PROMISE_IN_BOUNDS)
    if dn.operand_batching_dims or params["mode"] not in modes:
        return None
    shape = eqn.outvars[0].aval.shape
    return lookup.gather(scalar, ins[0], objs[1], params, shape, dtype)


def _unrolled_scan(ctx, params, ins):
    nc, ncarry, length = params["num_consts"], params["num_carry"], params["length"]
    consts, carry, xs = ins[:nc], list(ins[nc : nc + ncarry]), ins[nc + ncarry :]
    steps = range(length - 1, -1, -1) if params["reverse"] else range(length)
    ys = {}
    for i in steps:
        x_i = [Lanes(x.a[i]) if isinstance(x, Lanes) else _index(ctx, x, i) for x in xs]
        outs = _call(ctx, params["jaxpr"], list(consts) + carry + x_i)
        carry, ys[i] = outs[:ncarry], outs[ncarry:]
    stacked = []
    for k in range(len(ys[0])):
        parts = [ys[i][k] for i in range(length)]
        if not any(_batched(p) for p in parts):
            stacked.append(jnp.stack(parts))
        else:
            stacked.append(Lanes(np.stack([_objects(_as_lanes(ctx, p)) for p in parts])))
    return carry + stacked


def _index(ctx, x, i):
    if isinstance(x, Stacked):
        return ctx.lanes_of(x.array[:, i])
    return x[i]


def _as_lanes(ctx, x):
    if isinstance(x, Stacked):
        return ctx.lanes_of(x.array, force=True)
    return x


def _cond(ctx, eqn, ins):
    index, operands = ins[0], ins[1:]
    branches = eqn.params["branches"]
    if not _batched(index):
        if isinstance(index, jax.core.Tracer):
            return _fallback(ctx, eqn, ins)
        return _call(ctx, branches[int(index)], operands)
    if isinstance(index, Stacked) or any(isinstance(o, Stacked) for o in operands):
        return _fallback(ctx, eqn, ins)
    results = [_call(ctx, b, operands) for b in branches]
    outs = []
    for k, aval in enumerate(branches[0].out_avals):
        parts = [_objects(_as_lanes(ctx, r[k])) for r in results]
        select = _elementwise(ctx, lax.select_n_p, {}, [index.a] + parts, aval.dtype)
        outs.append(Lanes(select))
    return outs


class LaneFallbackError(RuntimeError):
    """A primitive without a lane rule met while tracing under ``strict()``."""


_STRICT: contextvars.ContextVar[bool] = contextvars.ContextVar("lanes_strict", default=False)


@contextlib.contextmanager
def strict() -> Iterator[None]:
    """Refuse every fallback to ``jax.vmap`` while tracing inside this block.

    A fallback gives the same answer, only slower; under ``strict()`` the trace stops with a
    ``LaneFallbackError`` naming the primitive instead, so that a test can show a hot path runs
    on lane rules alone (a new JAX release renaming a primitive or a parameter is caught).
    Only tracing is affected: code compiled before the block is not traced again.
    """
    token = _STRICT.set(True)
    try:
        yield
    finally:
        _STRICT.reset(token)


def _fallback(ctx, eqn, ins):
    """``jax.vmap`` of the primitive itself on stacked operands: always right, slower."""
    prim, params = eqn.primitive, eqn.params
    if _STRICT.get():
        shapes = [tuple(v.aval.shape) for v in eqn.invars]
        raise LaneFallbackError(
            f"lanes: no lane rule for primitive {prim.name!r} (operand shapes {shapes})"
        )
    axes, arrays = [], []
    for v, a in zip(eqn.invars, ins, strict=True):
        if _batched(a):
            arrays.append(ctx.stacked(a, v.aval.dtype))
            axes.append(0)
        else:
            arrays.append(a)
            axes.append(None)
    bind_params = prim.get_bind_params(params)  # as jax's own eval_jaxpr
    out = jax.vmap(lambda *xs: prim.bind(*xs, **bind_params), in_axes=axes)(*arrays)
    if prim.multiple_results:
        return [ctx.lanes_of(o) for o in out]
    return ctx.lanes_of(out)
