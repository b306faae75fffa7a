r"""The scalar program over lanes: nodes, where to materialize, and emission to JAX.

A ``Node`` is one scalar of the single-vehicle program, computed for every lane (every
vehicle of the batch) at once: once emitted, its value is an array of shape ``(n,)``.
Arguments of a node are other nodes or unbatched constants (0-d arrays).

Why materialize. XLA's CPU fusion duplicates cheap elementwise work into every consumer
fusion (``InstructionFusion`` with ``may_duplicate``): a force sum used by six
accelerations is recomputed six times, and ``optimization_barrier`` is removed before
fusion on this backend. ``emit`` therefore plans a cut through the program: a node used
more than once whose not-yet-stored cone costs at least ``threshold`` is stored. Stored
nodes are grouped by their depth in the cut and each group is written through one small
reduction, ``prod(stack([values, 1]), axis=0)``, which XLA neither removes nor fuses into
its consumers. ``x * 1`` is exact for every float (signed zeros, infinities and NaN
included) except subnormals, which XLA's CPU code flushes to zero (as the arithmetic that
produced them does under ``vmap`` in most cases), so storing does not change a value.
"""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING, Any, cast

import jax.numpy as jnp
import numpy as np
from jax import lax

if TYPE_CHECKING:
    from collections.abc import Sequence

    import jax
    from jax.typing import ArrayLike, DTypeLike

__all__ = ["Node", "emit", "lane_value", "EXPENSIVE"]

#: Primitives counted as expensive in the cost of a cone (XLA's own notion, roughly).
EXPENSIVE = frozenset(
    "div sqrt rsqrt cbrt exp exp2 log log1p expm1 pow sin cos tan asin acos atan atan2 "
    "sinh cosh tanh asinh acosh atanh erf erfc erf_inv logistic rem".split()
)
EXPENSIVE_WEIGHT = 8


class Node:
    """One scalar of the per-lane program: ``prim.bind(*args, **params)`` over lanes.

    A leaf has ``prim`` None and its ``value`` set (an input column, a fallback result).
    """

    __slots__ = ("prim", "params", "args", "dtype", "value")

    def __init__(
        self,
        prim: Any,
        params: dict[str, Any] | None,
        args: tuple[Any, ...],
        dtype: DTypeLike,
        value: jax.Array | None = None,
    ):
        # prim: a jax Primitive or a read of ``lookup``; args: nodes and 0-d constants
        self.prim = prim
        self.params = params
        self.args = args
        self.dtype = np.dtype(dtype)
        self.value = value

    @classmethod
    def leaf(cls, value: jax.Array) -> Node:
        return cls(None, None, (), value.dtype, value)


def lane_value(x: Node | ArrayLike, n: int, dtype: DTypeLike | None = None) -> jax.Array:
    """The ``(n,)`` array of a node or of an unbatched constant broadcast over the lanes."""
    if isinstance(x, Node):
        return cast("jax.Array", x.value)  # an emitted node
    c = jnp.asarray(x) if dtype is None else jnp.asarray(x, dtype=dtype)
    return lax.broadcast(c, (n,))


def _pending(targets):
    """The un-emitted nodes reachable from ``targets``, in topological order."""
    order, state = [], {}
    stack = [(t, False) for t in targets if isinstance(t, Node) and t.value is None]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            if state.get(key) != 2:
                state[key] = 2
                order.append(node)
            continue
        if key in state:
            continue
        state[key] = 1
        stack.append((node, True))
        for a in node.args:
            if isinstance(a, Node) and a.value is None and id(a) not in state:
                stack.append((a, False))
    return order


def _weight(node):
    return EXPENSIVE_WEIGHT if node.prim.name in EXPENSIVE else 1


def _floating(node):
    return bool(jnp.issubdtype(node.dtype, jnp.floating))


def _cone_costs(order, stored):
    """Cost of recomputing each node from stored values and leaves (shared parts counted
    once per path: an upper bound)."""
    cost = {}
    for node in order:
        c = _weight(node)
        for a in node.args:
            if isinstance(a, Node) and a.value is None and id(a) not in stored:
                c += cost[id(a)]
        cost[id(node)] = c
    return cost


def _plan(order, targets, threshold):
    """The nodes to store (module notes): a node's value flows, through nodes that are not
    stored, into ``k`` roots (outputs and stored nodes), each its own fusion, so it is
    computed ``k`` times; storing it costs one kernel, worth ``threshold`` operations.
    Decided from the outputs down, then once more with the cone costs of that cut."""
    consumers = defaultdict(list)
    for node in order:
        for a in node.args:
            if isinstance(a, Node) and a.value is None:
                consumers[id(a)].append(node)
    bit = {id(t): 1 << i for i, t in enumerate(targets) if isinstance(t, Node)}
    stored = set()
    for _ in range(2):
        cost = _cone_costs(order, stored)
        stored, roots, fresh = set(), {}, len(bit)
        for node in reversed(order):
            r = bit.get(id(node), 0)
            for c in consumers[id(node)]:
                r |= roots[id(c)]
            k = bin(r).count("1")
            floating = _floating(node) and node.prim.name != "take_window"  # lookup notes
            shared = k >= 2 or (len(consumers[id(node)]) >= 2 and node.prim.name in EXPENSIVE)
            if floating and shared and cost[id(node)] * max(k - 1, 1) >= threshold:
                stored.add(id(node))
                r = 1 << fresh
                fresh += 1
            roots[id(node)] = r
    return stored


def _bind(node, n):
    args = [lane_value(a, n) for a in node.args]
    return node.prim.bind(*args, **node.params)


def _store(values):
    """Values written once, in one kernel: a variadic ``reduce`` of ``stack([v, 1])``
    with ``*`` (module notes); XLA fuses every producer into it as one multi-output loop."""
    operands = [jnp.stack([v, jnp.ones_like(v)]) for v in values]
    inits = [jnp.ones((), v.dtype) for v in values]

    def times(a, b):
        return tuple(x * y for x, y in zip(a, b, strict=True))

    return lax.reduce(operands, inits, times, (0,))


def _levels(order, stored):
    level = {}
    for node in order:
        lv = 0
        for a in node.args:
            if isinstance(a, Node) and a.value is None:
                lv = max(lv, level[id(a)] + (id(a) in stored))
        level[id(node)] = lv
    return level


def emit(targets: Sequence[Any], n: int, threshold: float) -> None:
    """Give every node reachable from ``targets`` its ``(n,)`` value (module notes)."""
    order = _pending(targets)
    if not order:
        return
    stored = _plan(order, targets, threshold)
    stored |= {id(t) for t in targets if isinstance(t, Node) and t.value is None and _floating(t)}
    level = _levels(order, stored)
    groups: defaultdict[int, defaultdict[np.dtype, list[Node]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for node in order:
        if id(node) in stored:
            groups[level[id(node)]][node.dtype].append(node)
    for lv in range(max(level.values()) + 1):
        for node in order:
            if level[id(node)] == lv:
                node.value = _bind(node, n)
        for nodes in groups[lv].values():
            for node, value in zip(nodes, _store([m.value for m in nodes]), strict=True):
                node.value = value
