r"""Identities applied while the scalar program is built, with constants known at trace time.

Exact for every input (IEEE 754, signed zeros, infinities and NaN included)::

    x * 1 = x        x * -1 = -x       x / 1 = x       x - (+0) = x      x + (-0) = x
    for integers also  x * 0 = 0  and  x + 0 = x
    x / 2^k = x * 2^-k  (both correctly rounded from the same real number; only when 2^k
                         and 2^-k are normal numbers)
    select_n(c, a, b) with a constant c: the chosen case; select_n(p, a, a) = a

Only with ``assume_finite`` (a named option of ``lane_vmap``, off by default): ``x * 0 = 0``
and ``x + 0 = x``, ``0 - x = -x``. They hold for finite ``x`` up to the sign of a zero
result; they differ when ``x`` is infinite or NaN (``0 * inf`` is NaN), i.e. only once a
run has already diverged. The single-vehicle model is full of such terms (skew matrices,
sparse mass matrices, zero offsets): about a sixth of the multiplications of the UETT
right-hand side are by a constant zero.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import jax
import numpy as np
from jax import lax

if TYPE_CHECKING:
    from collections.abc import Sequence

    from jax.typing import DTypeLike

__all__ = ["fold"]


def _const(a):
    """The value of a concrete scalar constant, or ``None``."""
    if not _concrete(a):
        return None
    v = np.asarray(a)
    if v.shape != () or v.dtype.kind not in "fiu":
        return None
    return float(v) if v.dtype.kind == "f" else int(v)


def _concrete(a):
    return not isinstance(a, jax.core.Tracer) and not hasattr(a, "prim")


def _power_of_two(c, dtype):
    """``c`` is a power of two whose reciprocal is exact: both normal numbers of ``dtype``."""
    if c is None or c == 0 or not np.isfinite(c) or np.frexp(abs(c))[0] != 0.5:
        return False
    info = np.finfo(dtype)
    return bool(info.tiny <= abs(c) <= info.max and info.tiny <= 1.0 / abs(c) <= info.max)


def fold(prim: Any, args: Sequence[Any], dtype: DTypeLike, assume_finite: bool) -> tuple[Any, Any]:
    """``(prim, args)`` to build instead of ``prim(*args)`` (module notes): ``(None, value)``
    when the result is an existing value, ``(prim, args)`` unchanged when nothing applies."""
    name = prim.name
    if name == "select_n":
        pred, cases = args[0], args[1:]
        if all(c is cases[0] for c in cases[1:]):
            return None, cases[0]
        if _concrete(pred):
            return None, cases[int(np.asarray(pred))]
        return prim, args
    if len(args) != 2:
        return prim, args
    a, b = args
    ca, cb = _const(a), _const(b)
    integer = np.dtype(dtype).kind in "iu"
    if name == "mul":
        for x, c in ((a, cb), (b, ca)):
            if c == 1.0:
                return None, x
            if c == -1.0:
                return lax.neg_p, (x,)
            if c == 0 and (assume_finite or integer):
                return None, np.zeros((), dtype)
    elif name == "add":
        for x, c, raw in ((a, cb, b), (b, ca, a)):
            if c == 0 and (assume_finite or integer or np.signbit(np.asarray(raw))):
                return None, x
    elif name == "sub":
        if cb == 0.0 and not np.signbit(np.asarray(b)):
            return None, a
        if ca == 0.0 and assume_finite:
            return lax.neg_p, (b,)
    elif name == "div":
        if cb == 1.0:
            return None, a
        if not integer and _power_of_two(cb, dtype):
            return lax.mul_p, (a, np.asarray(1.0 / cb, dtype))
    return prim, args
