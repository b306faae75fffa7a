"""Tabulated aerodynamic coefficients against alpha, beta (and optionally Mach), from CSV.

Forces ``[X, Y, Z] = qbar S [C_X, C_Y, C_Z]`` in FRD body axes and moments
``[L, M, N] = qbar S [l_x C_l, l_y C_m, l_z C_n]`` about the reference point ``r_ref``
(transported to the body origin), with ``qbar = 1/2 rho V^2`` and ``alpha``, ``beta`` of the
velocity of ``r_ref`` relative to the air (``common.air_data``). The table is on a rectilinear
grid (spacing may vary per axis) and is interpolated multilinearly (bilinear in alpha, beta;
trilinear with Mach), clamped to the edge values outside the grid: the coefficients are
continuous, piecewise linear, and bounded everywhere, so the wrench is ``qbar`` times a bounded
function and vanishes smoothly in hover. An axis with a single value is constant along it.

CSV format (``TableAero.from_csv``): one header row, then one row per grid point, in any order;
blank lines and lines starting with ``#`` are skipped. Columns (names exact, extra columns
ignored):

=========== ============================================================
alpha_deg   angle of attack [deg], -180..180
beta_deg    sideslip [deg], -90..90
mach        optional: Mach number [-], >= 0 (adds a third grid axis)
CX CY CZ    body-axis force coefficients [-]
Cl Cm Cn    body-axis moment coefficients about r_ref [-]
=========== ============================================================

Every combination of the distinct alpha, beta (and Mach) values must appear exactly once.
Errors (:class:`AeroTableError`) start with the file name and name the column and line.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import csv
import itertools
import math
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, NoReturn

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.aerodynamics.common import air_data, as_vector3, check_positive
from airshipsim.forces.context import FlightState, air_velocity_at
from airshipsim.frames import transport_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "TableAero",
    "AeroTableError",
    "COEFFICIENT_COLUMNS",
    "interpolate_grid",
    "read_table_csv",
]

COEFFICIENT_COLUMNS = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")
_ANGLE_LIMITS = {"alpha_deg": 180.0, "beta_deg": 90.0}


class AeroTableError(ValueError):
    """A bad aerodynamic table file; the message starts with the file name."""


def _axis_weights(grid: Float[Array, " n"], x: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Lower index and fraction of ``x`` on a 1-D increasing grid, clamped to its ends."""
    n = grid.shape[0]
    if n == 1:
        return jnp.zeros((), dtype=int), jnp.zeros_like(x)
    i = jnp.clip(jnp.searchsorted(grid, x, side="right") - 1, 0, n - 2)
    g0, g1 = grid[i], grid[i + 1]
    return i, jnp.clip((x - g0) / (g1 - g0), 0.0, 1.0)


def interpolate_grid(
    grids: Sequence[Float[Array, " n_k"]], values: jax.Array, point: Sequence[ArrayLike]
) -> Float[Array, " m"]:
    """Multilinear interpolation on a rectilinear grid, clamped at the edges.

    Parameters
    ----------
    grids : sequence of d increasing 1-D arrays (lengths n_k >= 1)
    values : array, shape (n_1, ..., n_d, m)
    point : sequence of d scalars

    Returns
    -------
    jax.Array, shape (m,)
        Exact at the nodes; linear along each axis between them; the edge values outside.
    """
    idx_t = [
        _axis_weights(g, jnp.asarray(x, dtype=float)) for g, x in zip(grids, point, strict=True)
    ]
    out = jnp.zeros(values.shape[-1], dtype=values.dtype)
    for corner in itertools.product((0, 1), repeat=len(grids)):
        weight: float | jax.Array
        index: list[jax.Array]
        weight, index = 1.0, []
        for bit, g, (i, t) in zip(corner, grids, idx_t, strict=True):
            if g.shape[0] == 1:
                if bit:
                    weight = 0.0
                index.append(i)
                continue
            weight = weight * (t if bit else 1.0 - t)
            index.append(i + bit)
        if isinstance(weight, float) and weight == 0.0:
            continue
        out = out + weight * values[tuple(index)]
    return out


class TableAero(eqx.Module):
    """Body-axis coefficients tabulated on an (alpha, beta[, Mach]) grid.

    Parameters
    ----------
    alpha : (n_a,) increasing angles of attack [rad]
    beta : (n_b,) increasing sideslip angles [rad]
    coefficients : array, shape (n_a, n_b, 6) or (n_a, n_b, n_m, 6)
        ``[C_X, C_Y, C_Z, C_l, C_m, C_n]`` [-] at the grid points.
    reference_area : float
        S [m^2].
    reference_length : float or (3,) array_like
        Moment reference length [m], or one per axis ``(l_x, l_y, l_z)`` (e.g. b, c, b).
    r_ref : (3,) array_like
        Moment reference point relative to the body origin [m].
    mach : (n_m,) increasing Mach numbers [-], optional (with a 4-D ``coefficients``).
    name : str
        Label of the contribution in the outputs.
    """

    alpha: jax.Array
    beta: jax.Array
    mach: jax.Array | None
    table: jax.Array
    reference_area: jax.Array
    reference_length: jax.Array
    r_ref: jax.Array
    name: str = eqx.field(static=True)

    def __init__(
        self,
        alpha: npt.ArrayLike,
        beta: npt.ArrayLike,
        coefficients: npt.ArrayLike,
        reference_area: ArrayLike,
        reference_length: npt.ArrayLike,
        r_ref: npt.ArrayLike = (0.0, 0.0, 0.0),
        mach: npt.ArrayLike | None = None,
        name: str = "aero_table",
    ):
        grids = [("alpha", alpha), ("beta", beta)] + ([] if mach is None else [("mach", mach)])
        arrays = []
        for label, g in grids:
            a = np.asarray(g, dtype=float)
            if a.ndim != 1 or a.size < 1 or not np.all(np.isfinite(a)):
                raise ValueError(f"TableAero.{label} must be a non-empty finite 1-D array")
            if np.any(np.diff(a) <= 0):
                raise ValueError(f"TableAero.{label} must be strictly increasing")
            arrays.append(a)
        table = jnp.asarray(coefficients, dtype=float)
        shape = tuple(a.size for a in arrays) + (6,)
        if table.shape != shape:
            raise ValueError(f"TableAero.coefficients must have shape {shape}, got {table.shape}")
        self.alpha = jnp.asarray(arrays[0])
        self.beta = jnp.asarray(arrays[1])
        self.mach = None if mach is None else jnp.asarray(arrays[2])
        self.table = table
        self.reference_area = check_positive("TableAero", "reference_area", reference_area)
        length = check_positive("TableAero", "reference_length", reference_length)
        if length.shape not in ((), (3,)):
            raise ValueError("TableAero.reference_length must be a scalar or shape (3,)")
        self.reference_length = jnp.broadcast_to(length, (3,))
        self.r_ref = as_vector3("TableAero", "r_ref", r_ref)
        self.name = name

    @classmethod
    def from_csv(
        cls,
        path: str | os.PathLike[str],
        reference_area: ArrayLike,
        reference_length: npt.ArrayLike,
        r_ref: npt.ArrayLike = (0.0, 0.0, 0.0),
        name: str = "aero_table",
    ) -> TableAero:
        """Load a table from CSV (module docstring for the format).

        Raises
        ------
        AeroTableError
            Missing column, non-numeric or out-of-range value, or an incomplete or duplicated
            grid; the message names the file, the column and the line.
        """
        alpha, beta, mach, coefficients = read_table_csv(path)
        return cls(
            np.deg2rad(alpha),
            np.deg2rad(beta),
            coefficients,
            reference_area,
            reference_length,
            r_ref=r_ref,
            mach=mach,
            name=name,
        )

    def coefficients_at(
        self, alpha: ArrayLike, beta: ArrayLike, mach: ArrayLike = 0.0
    ) -> Float[Array, " 6"]:
        """Interpolated ``[C_X, C_Y, C_Z, C_l, C_m, C_n]`` [-] at alpha, beta [rad], Mach [-]."""
        if self.mach is None:
            return interpolate_grid((self.alpha, self.beta), self.table, (alpha, beta))
        return interpolate_grid((self.alpha, self.beta, self.mach), self.table, (alpha, beta, mach))

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        ad = air_data(air_velocity_at(s, self.r_ref), s.air.density)
        mach = ad.airspeed / s.air.speed_of_sound
        c = self.coefficients_at(ad.alpha, ad.beta, mach)
        qs = ad.dynamic_pressure * self.reference_area
        tau = qs * jnp.concatenate([c[:3], self.reference_length * c[3:]])
        return transport_wrench(tau, self.r_ref)


def read_table_csv(
    path: str | os.PathLike[str],
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray]:
    """Parse a coefficient CSV into grids and a dense table.

    Returns
    -------
    alpha_deg : (n_a,) numpy array [deg]
    beta_deg : (n_b,) numpy array [deg]
    mach : (n_m,) numpy array or None
    coefficients : numpy array, shape (n_a, n_b, [n_m,] 6)
    """
    source = os.fspath(path)

    def fail(message: str) -> NoReturn:
        raise AeroTableError(f"{source}: {message}")

    try:
        with open(source, newline="", encoding="utf-8") as f:
            lines = list(csv.reader(f))
    except OSError as err:
        raise AeroTableError(f"{source}: cannot read: {err.strerror or err}") from err
    numbered = [
        (n, [c.strip() for c in row])
        for n, row in enumerate(lines, start=1)
        if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
    ]
    if not numbered:
        fail("empty file: expected a header row and data rows")
    header_line, header = numbered[0]
    seen: set[str] = set()
    for column in header:
        if column in seen:
            fail(f"line {header_line}: column {column!r} appears twice in the header")
        seen.add(column)
    has_mach = "mach" in header
    axes = ["alpha_deg", "beta_deg"] + (["mach"] if has_mach else [])
    required = axes + list(COEFFICIENT_COLUMNS)
    for column in required:
        if column not in header:
            fail(f"missing column {column!r} in the header on line {header_line}")
    position = {c: header.index(c) for c in required}
    rows = numbered[1:]
    if not rows:
        fail("no data rows after the header")
    data = np.empty((len(rows), len(required)))
    for r, (line, fields) in enumerate(rows):
        if len(fields) != len(header):
            fail(f"line {line}: expected {len(header)} fields like the header, got {len(fields)}")
        for k, column in enumerate(required):
            text = fields[position[column]]
            value: float | None
            try:
                value = float(text)
            except ValueError:
                value = None
            if value is None:
                fail(f"line {line}, column {column!r}: not a number: {text!r}")
            if not math.isfinite(value):
                fail(f"line {line}, column {column!r}: must be finite, got {text!r}")
            limit = _ANGLE_LIMITS.get(column)
            if limit is not None and abs(value) > limit:
                fail(
                    f"line {line}, column {column!r}: {value:g} is outside [-{limit:g}, {limit:g}]"
                )
            if column == "mach" and value < 0:
                fail(f"line {line}, column 'mach': must be >= 0, got {value:g}")
            data[r, k] = value
    grids = [np.unique(data[:, k]) for k in range(len(axes))]
    shape = tuple(g.size for g in grids)
    table = np.full(shape + (6,), np.nan)
    first_line: dict[tuple[int, ...], int] = {}
    for r, (line, _) in enumerate(rows):
        index = tuple(int(np.searchsorted(g, data[r, k])) for k, g in enumerate(grids))
        if index in first_line:
            where = ", ".join(f"{c} = {data[r, k]:g}" for k, c in enumerate(axes))
            fail(f"lines {first_line[index]} and {line} both give the grid point {where}")
        first_line[index] = line
        table[index] = data[r, len(axes) :]
    n_points = int(np.prod(shape))
    if len(first_line) != n_points:
        missing = next(i for i in np.ndindex(*shape) if i not in first_line)
        where = ", ".join(f"{c} = {grids[k][missing[k]]:g}" for k, c in enumerate(axes))
        sizes = " x ".join(f"{g.size} {c}" for g, c in zip(grids, axes, strict=True))
        fail(
            f"the grid is not rectangular: no row for {where} "
            f"({n_points - len(first_line)} of the {sizes} = {n_points} grid points missing)"
        )
    mach = grids[2] if has_mach else None
    return grids[0], grids[1], mach, table
