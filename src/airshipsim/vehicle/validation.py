"""Checks and converters shared by the vehicle dataclasses; every error names table and key."""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.constants import SCALE_FLOOR

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = [
    "SpecError",
    "VehicleFileError",
    "as_float",
    "as_vector3",
    "as_matrix",
    "as_choice",
    "as_count",
    "MAX_FINS",
    "MAX_MAGNITUDE",
    "MIN_MAGNITUDE",
    "check_magnitudes",
    "MAX_STRIPS",
    "check_inertia",
]


class SpecError(ValueError):
    """An invalid vehicle description; ``table`` and ``key`` say where, ``problem`` what."""

    def __init__(self, table: str, key: str, problem: str):
        self.table, self.key, self.problem = table, key, problem
        where = f"[{table}] {key}" if key else f"[{table}]"
        super().__init__(f"{where}: {problem}")


class VehicleFileError(ValueError):
    """An invalid vehicle file: the message starts with the file name, then table and key."""

    def __init__(self, source: str, error: SpecError | str):
        self.source = source
        self.error = error
        super().__init__(f"{source}: {error}")


def as_float(
    table: str, key: str, value: object, *, minimum: float | None = None, strictly: bool = False
) -> float:
    """A finite float, optionally ``>= minimum`` (``> minimum`` if ``strictly``)."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise SpecError(table, key, f"must be a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise SpecError(table, key, f"must be finite, got {x}")
    if minimum is not None:
        if strictly and not x > minimum:
            raise SpecError(table, key, f"must be > {minimum}, got {x}")
        if strictly and minimum == 0.0 and x < MIN_MAGNITUDE:
            raise SpecError(table, key, f"must be at least {MIN_MAGNITUDE:g} (> 0), got {x}")
        if not strictly and not x >= minimum:
            raise SpecError(table, key, f"must be >= {minimum}, got {x}")
    return x


MAX_FINS = 16
"""Most fins in one ``[fins]`` set (airships fly 3, 4 or 6; the sizes of arrays the hull and
fin model builds grow with it)."""
MAX_STRIPS = 2000
"""Most strips or slices in a strip-theory integral (the presets use 12 to 400; the arrays
the model builds and compiles grow with the count)."""


MAX_MAGNITUDE = 1e12
"""Largest magnitude of any number in a vehicle file (SI units): three orders above the
pitch inertia of a 200 t, 245 m airship (m L^2 / 12 = 1e9 kg m^2); products of a few such
numbers stay far from overflow, which ``1e300`` reaches at once."""
MIN_MAGNITUDE = 1e-30
"""Smallest value of a quantity that must be > 0 (a size, a mass): squares and cubes stay
normal floats, which ``1e-300`` does not (it divides by zero). Other numbers (positions,
directions) may be as small as they like."""


def check_magnitudes(table: str, key: str, value: object) -> None:
    """Every number in ``value`` (nested arrays and tables too) is finite and at most
    ``MAX_MAGNITUDE`` in magnitude."""
    if isinstance(value, bool):
        return
    if isinstance(value, int | float):
        x = abs(float(value))
        if not math.isfinite(x):
            raise SpecError(table, key, f"must be finite, got {value!r}")
        if x > MAX_MAGNITUDE:
            raise SpecError(
                table,
                key,
                f"{value!r} is beyond the largest magnitude a vehicle's numbers may take "
                f"({MAX_MAGNITUDE:g}, SI units)",
            )
    elif isinstance(value, list | tuple):
        for item in value:
            check_magnitudes(table, key, item)
    elif isinstance(value, dict):
        for inner, item in value.items():
            check_magnitudes(table, f"{key}.{inner}", item)


def as_count(table: str, key: str, value: object, minimum: int, maximum: int) -> int:
    """An integer in ``[minimum, maximum]`` (booleans are not integers here)."""
    ok = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
    if not ok or not minimum <= int(value) <= maximum:  # type: ignore[call-overload]
        raise SpecError(
            table, key, f"must be an integer from {minimum} to {maximum}, got {value!r}"
        )
    return int(value)  # type: ignore[call-overload]


def as_matrix(table: str, key: str, value: object, shape: tuple[int, ...]) -> tuple[Any, ...]:
    """A finite float array of exactly ``shape``, returned as nested tuples; strings and
    booleans are not numbers here (``["0.0", "1.6"]`` and ``[true, true]`` are refused)."""
    odd = _first_non_number(value)
    if odd is not None:
        raise SpecError(table, key, f"must be an array of numbers, got {odd!r} in it")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(table, key, f"must be a {_shape_text(shape)} array of numbers") from None
    if arr.shape != tuple(shape):
        raise SpecError(table, key, f"must have shape {_shape_text(shape)}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise SpecError(table, key, "must contain only finite numbers")
    return tuple(arr.tolist()) if arr.ndim == 1 else tuple(tuple(row) for row in arr.tolist())


def as_vector3(table: str, key: str, value: object) -> tuple[float, ...]:
    """A position or vector with three finite components."""
    return as_matrix(table, key, value, (3,))


def as_choice(table: str, key: str, value: str, choices: Collection[str]) -> str:
    """One of the allowed strings."""
    if value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise SpecError(table, key, f"must be one of {allowed}, got {value!r}")
    return value


def check_inertia(
    table: str, key: str, inertia: npt.ArrayLike, *, allow_zero: bool = False, physical: bool = True
) -> None:
    """A symmetric inertia tensor whose principal moments obey the triangle inequalities.

    A real mass distribution has ``I1 + I2 >= I3`` for every permutation of the principal
    moments; violating it means the tensor belongs to no physical body. ``physical=False``
    skips that test (an identified effective inertia that includes the air's inertia).
    """
    I = np.asarray(inertia, dtype=float)
    scale = max(float(np.max(np.abs(I))), SCALE_FLOOR)
    if not np.allclose(I, I.T, rtol=0.0, atol=1e-9 * scale):
        raise SpecError(table, key, "inertia tensor must be symmetric")
    principal = np.linalg.eigvalsh(I)
    if allow_zero and np.all(np.abs(principal) <= 1e-12 * scale):
        return
    if principal[0] <= (0.0 if not allow_zero else -1e-12 * scale):
        raise SpecError(
            table,
            key,
            f"inertia tensor must be positive definite, principal moments {principal.tolist()}",
        )
    i1, i2, i3 = principal
    if physical and i1 + i2 < i3 * (1.0 - 1e-9):
        raise SpecError(
            table,
            key,
            "principal moments violate the triangle inequality I1 + I2 >= I3 "
            f"({principal.tolist()}): no physical body has this inertia",
        )


def _first_non_number(value: object) -> object | None:
    """The first string or boolean in a nested sequence, or None."""
    if isinstance(value, str | bool | np.bool_):
        return value
    if isinstance(value, list | tuple):
        for item in value:
            odd = _first_non_number(item)
            if odd is not None:
                return odd
    return None


def _shape_text(shape: tuple[int, ...]) -> str:
    return "x".join(str(n) for n in shape) if len(shape) > 1 else f"{shape[0]}-vector"
