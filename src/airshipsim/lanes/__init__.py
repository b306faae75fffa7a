r"""``lane_vmap``: ``jax.vmap`` for small per-vehicle programs, as a scalar program over lanes.

``jax.vmap`` of a single-vehicle function turns every 3-vector into an ``(n, 3)`` array and
every 6x12 strip table into ``(n, 6, 12)``; on XLA's CPU backend those become a few large
fusions that recompute their shared parts once per output row (``graph`` notes), so the
right-hand side of one UETT costs ~1,650 flops but runs at ~2.6 GFlop/s. ``lane_vmap``
traces the function for one vehicle, then evaluates it as a program of scalars, each
scalar an ``(n,)`` array over the batch (structure of arrays), storing the values that are
used more than once. The arithmetic of every lane is that of the function itself: results
equal ``jax.vmap``'s up to the order of summation in ``dot_general`` and reductions
(written out here left to right), i.e. to rounding.

Same call as ``jax.vmap(f, in_axes)(*args)`` with ``out_axes=0``; ``in_axes`` is ``0`` or
``None`` per positional argument (applied to all its leaves). It composes with ``jit``
(trace inside it). Primitives without a lane rule fall back to ``jax.vmap`` of that
primitive (``interpret`` notes): a different program never gives a different answer. Inside
``with strict():`` a fallback is an error instead (``LaneFallbackError``), which the tests use
to show that the fleet and Gymnasium hot paths need none.

``batch_map(f, in_axes, batching=...)`` is the choice the rest of the package offers its
users: ``"vmap"`` (XLA's own batching), ``"lanes"`` (``lane_vmap``) or ``"auto"`` (lanes on a
CPU, where they are faster, vmap on an accelerator, where XLA's wide kernels are).
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

import jax
import numpy as np

from airshipsim.lanes.graph import emit
from airshipsim.lanes.interpret import (
    Context,
    LaneFallbackError,
    Lanes,
    Stacked,
    run_jaxpr,
    strict,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

__all__ = ["BATCHING", "LaneFallbackError", "batch_map", "lane_vmap", "resolve_batching", "strict"]

#: The batching choices of ``batch_map`` (and of ``simulate_fleet``, ``FleetContacts`` and
#: ``AirshipVectorEnv``, which pass theirs on).
BATCHING = ("auto", "vmap", "lanes")


def resolve_batching(batching: str) -> str:
    """``"vmap"`` or ``"lanes"`` for a choice of ``BATCHING``: ``"auto"`` is lanes on a CPU."""
    if batching not in BATCHING:
        raise ValueError(f"batching must be one of {BATCHING}, got {batching!r}")
    if batching == "auto":
        return "lanes" if jax.default_backend() == "cpu" else "vmap"
    return batching


def batch_map(
    f: Callable[..., Any],
    in_axes: int | None | Sequence[int | None] = 0,
    *,
    batching: str = "auto",
    **options: Any,
) -> Callable[..., Any]:
    """``jax.vmap(f, in_axes)`` computed the way ``batching`` says (``BATCHING``).

    ``options`` go to ``lane_vmap`` when lanes are chosen. The results are the same either way
    up to rounding (the order of summation in reductions).
    """
    if resolve_batching(batching) == "vmap":
        return jax.vmap(f, in_axes=in_axes if isinstance(in_axes, int | None) else tuple(in_axes))
    return lane_vmap(f, in_axes, **options)


def lane_vmap(
    f: Callable[..., Any],
    in_axes: int | None | Sequence[int | None] = 0,
    *,
    threshold: float = 128,
    max_unroll: int = 8,
    assume_finite: bool = False,
) -> Callable[..., Any]:
    """``jax.vmap(f, in_axes)`` evaluated as a scalar program over lanes (module notes).

    Parameters
    ----------
    f : callable
        Pure function of pytrees of arrays, returning a pytree of arrays.
    in_axes : 0, None, or a tuple of them, one per positional argument
        Which arguments carry the batch on their leading axis.
    threshold : int
        Smallest cost (elementwise operations, transcendental ones counting 8) of a value
        used more than once for it to be stored rather than recomputed (``graph``).
    max_unroll : int
        ``scan`` loops up to this length are unrolled into the program; longer ones and
        ``while`` loops run as ``jax.vmap`` of the loop.
    assume_finite : bool
        Also drop multiplications by a constant zero and additions of one (``simplify``):
        the same results for finite values up to the sign of a zero, different once a lane
        holds an infinity or NaN.
    """

    @functools.wraps(f)
    def batched(*args):
        axes = _axes(in_axes, len(args))
        leaves, flags, specs = [], [], []
        for arg, axis in zip(args, axes, strict=True):
            for leaf in jax.tree_util.tree_leaves(arg):
                leaves.append(leaf)
                flags.append(axis == 0)
        sizes = {np.shape(leaf)[0] for leaf, b in zip(leaves, flags, strict=True) if b}
        if len(sizes) != 1:
            raise ValueError(
                f"lane_vmap: the batched arguments need one common leading size, got {sizes}"
            )
        (n,) = sizes
        for leaf, b in zip(leaves, flags, strict=True):
            shape = np.shape(leaf)[1:] if b else np.shape(leaf)
            specs.append(jax.ShapeDtypeStruct(shape, jax.numpy.asarray(leaf).dtype))
        trees = [jax.tree_util.tree_structure(a) for a in args]

        def flat_fun(*flat):
            it = iter(flat)
            rebuilt = [
                jax.tree_util.tree_unflatten(t, [next(it) for _ in range(t.num_leaves)])
                for t in trees
            ]
            return f(*rebuilt)

        closed, out_shape = jax.make_jaxpr(flat_fun, return_shape=True)(*specs)
        ctx = Context(n, threshold, max_unroll, assume_finite)
        inputs = [
            ctx.lanes_of(jax.numpy.asarray(leaf)) if b else leaf
            for leaf, b in zip(leaves, flags, strict=True)
        ]
        outs = run_jaxpr(ctx, closed.jaxpr, closed.consts, inputs)
        lanes = [o for o in outs if isinstance(o, Lanes)]
        emit([x for o in lanes for x in o.a.reshape(-1)], n, threshold)
        arrays = []
        for o, aval in zip(outs, closed.out_avals, strict=True):
            if isinstance(o, (Lanes, Stacked)):
                arrays.append(ctx.stacked(o, aval.dtype))
            else:
                arrays.append(jax.numpy.broadcast_to(o, (n,) + tuple(aval.shape)))
        return jax.tree_util.tree_unflatten(jax.tree_util.tree_structure(out_shape), arrays)

    return batched


def _axes(in_axes, n_args):
    if in_axes in (0, None):
        return [in_axes] * n_args
    axes = list(in_axes)
    if len(axes) != n_args or any(a not in (0, None) for a in axes):
        raise ValueError(
            f"lane_vmap: in_axes must be 0, None, or one of them per argument ({n_args}), "
            f"got {in_axes!r}"
        )
    return axes
