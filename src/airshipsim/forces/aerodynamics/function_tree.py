"""JSBSim function trees (``<function>``, ``<table>``, ``<product>`` ...) as JAX expressions.

A JSBSim aerodynamics file computes every force and moment from functions of named
properties (``aero/qbar-psf``, ``fcs/elevator-pos-deg`` ...). Here each element of such a
function is an ``equinox.Module`` node: the structure (the operation, the property names,
the table layout) is static, the numbers (``<value>``, breakpoints, table data) are pytree
leaves, so ``evaluate(node, properties)`` is pure and works under ``jit``, ``vmap`` and
``grad``. Parsing XML into nodes is the vehicle layer's job (``vehicle/jsbsim_aero_xml.py``).

Semantics are JSBSim's (FGFunction.cpp, FGTable.cpp, JSBSim 1.3):

- ``<sum>``, ``<product>``, ``<difference>`` (first minus the rest), ``<avg>``, ``<min>``,
  ``<max>`` take one or more arguments; ``<quotient>`` gives ``+inf`` for a zero divisor,
  ``<sqrt>`` of a negative and ``<ln>``/``<log10>``/``<log2>`` of a non-positive number give
  ``-inf``; ``<sign>`` of 0 is +1; ``<mod>`` is C's ``%`` of the truncated integers;
  ``<fraction>`` and ``<integer>`` are C's ``modf``.
- comparisons (``<lt>``, ``<le>``, ``<gt>``, ``<ge>``, ``<eq>``, ``<nq>``) give 1 or 0;
  ``<and>``, ``<or>``, ``<not>``, ``<ifthen>`` read an argument as true when ``|x| >= 1e-9``
  (JSBSim's ``GetBinary`` accepts only 0 and 1 and stops the run otherwise; a traced value
  cannot stop a run, so any other value counts as true here).
- tables: linear interpolation between breakpoints, clamped to the end values outside (no
  extrapolation); a 2-D table is interpolated along the row, then the column; a 3-D table
  interpolates linearly between its 2-D sub-tables (``<tableData breakPoint=...>``), clamped
  at the first and last. The arithmetic is written in FGTable's order
  (``v0 + t (v1 - v0)``), so the results agree with JSBSim's to rounding.

Derivatives: where JSBSim's function has no derivative (``acos`` and ``asin`` at +-1, ``pow``
and ``sqrt`` at 0, ``atan2`` at the origin, a zero divisor), the value is JSBSim's and the
gradient through that argument is taken as 0, so no NaN enters a gradient (the airship files
take ``acos(cos(alpha) cos(beta))`` and ``(w_y^2 + w_z^2)^0.5``, both singular at
``alpha = beta = 0``). Comparisons, tables at their ends and the integer functions have the
piecewise derivative (zero where constant).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable, Iterator, Mapping, Sequence

import equinox as eqx
import jax
import jax.numpy as jnp

__all__ = [
    "Node",
    "Value",
    "Property",
    "Operation",
    "Table",
    "Table3",
    "OPERATIONS",
    "arity",
    "evaluate",
    "property_names",
]

_TRUE_TOLERANCE = 1e-9  # JSBSim's GetBinary: |x| < 1e-9 is false (FGFunction.cpp)


class Node(eqx.Module):
    """One element of a JSBSim function: ``node(properties)`` is its value."""

    @abc.abstractmethod
    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        """The node's value for the property values ``properties`` (each subclass)."""

    def children(self) -> tuple[Node, ...]:
        """The nodes this one reads (none for a leaf)."""
        return ()


class Value(Node):
    """``<value>`` (and ``<pi>``): a number, a pytree leaf."""

    value: jax.Array

    def __init__(self, value: float | jax.Array):
        self.value = jnp.asarray(value, dtype=float)

    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        return self.value


class Property(Node):
    """``<property>``: the value of a named property (static name)."""

    name: str = eqx.field(static=True)

    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        return jnp.asarray(properties[self.name], dtype=float)


def _binary(x: jax.Array) -> jax.Array:
    return jnp.abs(x) >= _TRUE_TOLERANCE


def _fold(fn: Callable[[jax.Array, jax.Array], jax.Array]) -> Callable[..., jax.Array]:
    def folded(*args: jax.Array) -> jax.Array:
        out = args[0]
        for a in args[1:]:
            out = fn(out, a)
        return out

    return folded


def _quotient(x: jax.Array, y: jax.Array) -> jax.Array:
    ok = y != 0.0
    return jnp.where(ok, x / jnp.where(ok, y, 1.0), jnp.inf)


def _pow(x: jax.Array, y: jax.Array) -> jax.Array:
    zero = x == 0.0
    regular = jnp.power(jnp.where(zero, 1.0, x), y)
    return jnp.where(zero, jax.lax.stop_gradient(jnp.power(x, y)), regular)


def _guarded(
    fn: Callable[[jax.Array], jax.Array], ok: jax.Array, x: jax.Array, safe: float, other: jax.Array
) -> jax.Array:
    """``fn(x)`` where ``ok``, ``other`` elsewhere, with no gradient from the other branch."""
    return jnp.where(ok, fn(jnp.where(ok, x, safe)), jax.lax.stop_gradient(other))


def _arc(fn: Callable[[jax.Array], jax.Array]) -> Callable[[jax.Array], jax.Array]:
    def arc(x: jax.Array) -> jax.Array:
        return _guarded(fn, jnp.abs(x) < 1.0, x, 0.0, fn(x))

    return arc


def _log(fn: Callable[[jax.Array], jax.Array]) -> Callable[[jax.Array], jax.Array]:
    def log(x: jax.Array) -> jax.Array:
        return _guarded(fn, x > 0.0, x, 1.0, jnp.full_like(x, -jnp.inf))

    return log


def _sqrt(x: jax.Array) -> jax.Array:
    return _guarded(jnp.sqrt, x > 0.0, x, 1.0, jnp.where(x == 0.0, 0.0, -jnp.inf))


def _atan2(y: jax.Array, x: jax.Array) -> jax.Array:
    ok = (x != 0.0) | (y != 0.0)
    value = jnp.arctan2(jnp.where(ok, y, 0.0), jnp.where(ok, x, 1.0))
    return jnp.where(ok, value, jax.lax.stop_gradient(jnp.arctan2(y, x)))


def _fmod(x: jax.Array, y: jax.Array) -> jax.Array:
    ok = y != 0.0
    return jnp.where(ok, jnp.fmod(x, jnp.where(ok, y, 1.0)), jnp.inf)


def _ifthen(c: jax.Array, a: jax.Array, b: jax.Array) -> jax.Array:
    return jnp.where(_binary(c), a, b)


def _flag(condition: jax.Array) -> jax.Array:
    return jnp.where(condition, 1.0, 0.0)


#: JSBSim operation element -> (least, most arguments (None: any), function of the values).
OPERATIONS: dict[str, tuple[int, int | None, Callable[..., jax.Array]]] = {
    "sum": (1, None, _fold(jnp.add)),
    "product": (1, None, _fold(jnp.multiply)),
    "difference": (1, None, _fold(jnp.subtract)),
    "avg": (1, None, lambda *a: _fold(jnp.add)(*a) / len(a)),
    "min": (1, None, _fold(jnp.minimum)),
    "max": (1, None, _fold(jnp.maximum)),
    "quotient": (2, 2, _quotient),
    "pow": (2, 2, _pow),
    "sqrt": (1, 1, _sqrt),
    "exp": (1, 1, jnp.exp),
    "ln": (1, 1, _log(jnp.log)),
    "log10": (1, 1, _log(jnp.log10)),
    "log2": (1, 1, _log(jnp.log2)),
    "abs": (1, 1, jnp.abs),
    "sign": (1, 1, lambda x: jnp.where(x < 0.0, -1.0, 1.0)),
    "toradians": (1, 1, lambda x: x * (math.pi / 180.0)),
    "todegrees": (1, 1, lambda x: x * (180.0 / math.pi)),
    "sin": (1, 1, jnp.sin),
    "cos": (1, 1, jnp.cos),
    "tan": (1, 1, jnp.tan),
    "asin": (1, 1, _arc(jnp.arcsin)),
    "acos": (1, 1, _arc(jnp.arccos)),
    "atan": (1, 1, jnp.arctan),
    "atan2": (2, 2, _atan2),
    "floor": (1, 1, jnp.floor),
    "ceil": (1, 1, jnp.ceil),
    "fmod": (2, 2, _fmod),
    "mod": (2, 2, lambda x, y: jnp.fmod(jnp.trunc(x), jnp.trunc(y))),
    "fraction": (1, 1, lambda x: x - jnp.trunc(x)),
    "integer": (1, 1, jnp.trunc),
    "lt": (2, 2, lambda x, y: _flag(x < y)),
    "le": (2, 2, lambda x, y: _flag(x <= y)),
    "gt": (2, 2, lambda x, y: _flag(x > y)),
    "ge": (2, 2, lambda x, y: _flag(x >= y)),
    "eq": (2, 2, lambda x, y: _flag(x == y)),
    "nq": (2, 2, lambda x, y: _flag(x != y)),
    "and": (2, None, lambda *a: _flag(jnp.all(jnp.stack([_binary(x) for x in a]), axis=0))),
    "or": (2, None, lambda *a: _flag(jnp.any(jnp.stack([_binary(x) for x in a]), axis=0))),
    "not": (1, 1, lambda x: _flag(~_binary(x))),
    "ifthen": (3, 3, _ifthen),
}


def arity(least: int, most: int | None) -> str:
    """``"2"``, ``"1 to 3"`` or ``"at least 1"``: the argument count an operation takes."""
    if most is None:
        return f"at least {least}"
    return f"{least}" if most == least else f"{least} to {most}"


class Operation(Node):
    """An operation element of ``OPERATIONS`` (static name) applied to its argument nodes."""

    op: str = eqx.field(static=True)
    args: tuple[Node, ...]

    def __check_init__(self) -> None:
        if self.op not in OPERATIONS:
            raise ValueError(f"unknown JSBSim operation <{self.op}>")
        least, most, _ = OPERATIONS[self.op]
        n = len(self.args)
        if n < least or (most is not None and n > most):
            raise ValueError(f"<{self.op}> takes {arity(least, most)} arguments, got {n}")

    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        return OPERATIONS[self.op][2](*(a(properties) for a in self.args))

    def children(self) -> tuple[Node, ...]:
        return self.args


def _interval(grid: jax.Array, x: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Lower index and fraction in [0, 1] of ``x`` on an increasing grid (>= 2 points)."""
    i = jnp.clip(
        jnp.searchsorted(grid, x, side="right", method="compare_all") - 1, 0, grid.shape[0] - 2
    )
    g0 = grid[i]
    return i, jnp.clip((x - g0) / (grid[i + 1] - g0), 0.0, 1.0)


#: A one-dimensional table of up to ``SHORT_TABLE`` breakpoints is evaluated by its weights
#: (``_weights``), a longer one by a search of its interval: both are a few kernels, and the
#: weights of a long table a long program to compile (the ZLT-NT's ten 20- and 39-point
#: tables: its first RK4 run compiled in about 30 s instead of 15 s, for 0.3 us an evaluation).
SHORT_TABLE = 10
#: A two-dimensional table of up to this many values is evaluated by weights, columns first.
ELEMENTWISE_TABLE_POINTS = 512


def _weights(grid: jax.Array, x: jax.Array) -> list[jax.Array]:
    """The weight of each breakpoint in the clamped linear interpolation at ``x``.

    With ``t_k = clip((x - g_k) / (g_{k+1} - g_k), 0, 1)`` per interval, ``w_0 = 1 - t_0``,
    ``w_k = t_{k-1} - t_k``, ``w_{n-1} = t_{n-2}``: inside interval ``k`` only ``w_k = 1 - t``
    and ``w_{k+1} = t`` are non-zero (the others exactly 0), below the grid ``w_0 = 1``, above
    it ``w_{n-1} = 1``, so ``sum_k w_k v_k`` is FGTable's lookup. Elementwise arithmetic: it
    fuses with the rest of the function tree, where a search is a loop and a gather or a sum
    a kernel of its own on CPU (docs/jsbsim.md, "Speed on the same vehicle").
    """
    inverse_width = 1.0 / (grid[1:] - grid[:-1])  # a constant of the model: no divide per call
    t = [jnp.clip((x - grid[k]) * inverse_width[k], 0.0, 1.0) for k in range(grid.shape[0] - 1)]
    return [1.0 - t[0], *(t[k - 1] - t[k] for k in range(1, len(t))), t[-1]]


def _weighted(weights: list[jax.Array], values: jax.Array | Sequence[jax.Array]) -> jax.Array:
    """``sum_k weights[k] values[k]``, written out."""
    return sum(
        (w * v for w, v in zip(weights[1:], values[1:], strict=True)), weights[0] * values[0]
    )


def _lookup_1d(grid: jax.Array, values: jax.Array, x: jax.Array) -> jax.Array:
    """FGTable::GetValue(key): clamped at both ends, ``v0 + t (v1 - v0)`` inside."""
    if grid.shape[0] == 1:
        return jnp.broadcast_to(values[0], jnp.shape(x))
    if grid.shape[0] <= SHORT_TABLE:
        return _weighted(_weights(grid, x), values)
    i, t = _interval(grid, x)
    v0 = values[i]
    inside = v0 + t * (values[i + 1] - v0)
    return jnp.where(x <= grid[0], values[0], jnp.where(x >= grid[-1], values[-1], inside))


class Table(Node):
    """``<table>`` in one or two dimensions (FGTable.cpp).

    Attributes
    ----------
    keys : the row (and column) lookup property names (static)
    grids : the row breakpoints (n_r,) and, for 2-D, the column breakpoints (n_c,),
        strictly increasing
    data : (n_r,) or (n_r, n_c) values at the breakpoints
    """

    keys: tuple[str, ...] = eqx.field(static=True)
    grids: tuple[jax.Array, ...]
    data: jax.Array

    def __check_init__(self) -> None:
        shape = tuple(int(g.shape[0]) for g in self.grids)
        if len(self.keys) != len(self.grids) or len(shape) not in (1, 2):
            raise ValueError("a Table has one or two lookup properties, one grid each")
        if tuple(self.data.shape) != shape:
            raise ValueError(f"table data of shape {tuple(self.data.shape)}, grids give {shape}")

    def lookup(self, row: jax.Array, column: jax.Array | None = None) -> jax.Array:
        """The interpolated value at ``row`` (and ``column``) keys."""
        if len(self.grids) == 1:
            return _lookup_1d(self.grids[0], self.data, row)
        assert column is not None
        n_r, n_c = (int(g.shape[0]) for g in self.grids)
        if n_r > 1 and n_c > 1 and n_r * n_c <= ELEMENTWISE_TABLE_POINTS:
            # the column interpolation as n_c vectors over the rows (a small program to
            # compile: n_c + n_r terms, not n_r n_c), then the rows'
            w_c = [jnp.asarray(w)[..., None] for w in _weights(self.grids[1], column)]
            rows = _weighted(w_c, list(self.data.T))
            w_r = _weights(self.grids[0], row)
            return _weighted(w_r, [rows[..., i] for i in range(n_r)])
        i, tr = _interval(self.grids[0], row)
        j, tc = _interval(self.grids[1], column)
        d = self.data
        col1 = tr * (d[i + 1, j] - d[i, j]) + d[i, j]
        col2 = tr * (d[i + 1, j + 1] - d[i, j + 1]) + d[i, j + 1]
        return col1 + tc * (col2 - col1)

    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        keys = [jnp.asarray(properties[k], dtype=float) for k in self.keys]
        return self.lookup(*keys)


class Table3(Node):
    """A 3-D ``<table>``: 2-D sub-tables at the breakpoints of a third key (FGTable.cpp).

    Attributes
    ----------
    key : the table lookup property (static)
    breakpoints : (n_t,) strictly increasing values of ``key``
    tables : the n_t two-dimensional sub-tables (each with its own grids)
    """

    key: str = eqx.field(static=True)
    breakpoints: jax.Array
    tables: tuple[Table, ...]

    def __check_init__(self) -> None:
        if len(self.tables) != int(self.breakpoints.shape[0]):
            raise ValueError("a Table3 needs one sub-table per breakpoint")
        if any(len(t.grids) != 2 for t in self.tables):
            raise ValueError("the sub-tables of a Table3 are two-dimensional")

    def __call__(self, properties: Mapping[str, jax.Array]) -> jax.Array:
        values = jnp.stack([t(properties) for t in self.tables])
        x = jnp.asarray(properties[self.key], dtype=float)
        return _lookup_1d(self.breakpoints, values, x)

    def children(self) -> tuple[Node, ...]:
        return self.tables


def evaluate(node: Node, properties: Mapping[str, jax.Array]) -> jax.Array:
    """The value of a function tree for the given property values (JAX arrays)."""
    return node(properties)


def _walk(node: Node) -> Iterator[Node]:
    yield node
    for child in node.children():
        yield from _walk(child)


def property_names(node: Node) -> frozenset[str]:
    """Every property a function tree reads (``<property>`` and table lookup keys)."""
    names: set[str] = set()
    for n in _walk(node):
        if isinstance(n, Property):
            names.add(n.name)
        elif isinstance(n, Table):
            names.update(n.keys)
        elif isinstance(n, Table3):
            names.add(n.key)
    return frozenset(names)
