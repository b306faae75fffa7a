"""Dispersed and swept parameters: distributions with explicit seeds, grids, run plans.

Reproducibility: the draw of run ``i`` comes from its own generator,
``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))`` (NumPy's documented way to
make independent streams), and the parameters are drawn from it in the order they are listed.
A run's values therefore depend only on ``(seed, i)``: not on the chunk size, the backend, the
number of workers or the order in which chunks finish.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Iterable

__all__ = [
    "Normal",
    "Uniform",
    "LogNormal",
    "Choice",
    "Integers",
    "Dispersion",
    "Grid",
    "RunPlan",
    "DISTRIBUTIONS",
]


@dataclass(frozen=True)
class Normal:
    """Gaussian ``N(mean, std^2)`` [units of the parameter]."""

    mean: float
    std: float

    def __post_init__(self) -> None:
        _check(self.std >= 0 and math.isfinite(self.mean), f"Normal: std {self.std} must be >= 0")

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.normal(self.mean, self.std))


@dataclass(frozen=True)
class Uniform:
    """Uniform on ``[low, high)``."""

    low: float
    high: float

    def __post_init__(self) -> None:
        _check(self.high > self.low, f"Uniform: high {self.high} must exceed low {self.low}")

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class LogNormal:
    """``exp(N(mu, sigma^2))``: positive values (masses, coefficients); ``mu``, ``sigma`` are
    the mean and standard deviation of the logarithm. Mean ``exp(mu + sigma^2 / 2)``."""

    mu: float
    sigma: float

    def __post_init__(self) -> None:
        _check(self.sigma >= 0, f"LogNormal: sigma {self.sigma} must be >= 0")

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.lognormal(self.mu, self.sigma))


@dataclass(frozen=True)
class Choice:
    """One of ``values``, with probabilities ``weights`` (default equal)."""

    values: tuple
    weights: tuple | None = None

    def __post_init__(self) -> None:
        _check(len(self.values) > 0, "Choice: values must not be empty")
        if self.weights is not None:
            w = np.asarray(self.weights, dtype=float)
            _check(
                w.shape == (len(self.values),) and np.all(w >= 0) and w.sum() > 0,
                "Choice: weights must be one non-negative number per value, not all zero",
            )

    def draw(self, rng: np.random.Generator) -> float | str:
        p = None if self.weights is None else np.asarray(self.weights) / np.sum(self.weights)
        value = self.values[int(rng.choice(len(self.values), p=p))]
        return value if isinstance(value, str) else float(value)


@dataclass(frozen=True)
class Integers:
    """Integers uniform on ``[low, high)``: seeds of turbulence realizations."""

    low: int
    high: int

    def __post_init__(self) -> None:
        _check(int(self.high) > int(self.low), f"Integers: high {self.high} must exceed low")

    def draw(self, rng: np.random.Generator) -> int:
        return int(rng.integers(self.low, self.high))


DISTRIBUTIONS = {
    "normal": Normal,
    "uniform": Uniform,
    "lognormal": LogNormal,
    "choice": Choice,
    "integers": Integers,
}


def _check(ok: bool | np.bool_, message: str) -> None:
    if not ok:
        raise ValueError(message)


@dataclass(frozen=True)
class Dispersion:
    """A parameter drawn per run: ``path`` into the scenario (``Scenario`` docs) and its law."""

    path: str
    distribution: Normal | Uniform | LogNormal | Choice | Integers


@dataclass(frozen=True)
class Grid:
    """A swept parameter: every value in ``values`` (grids combine as a Cartesian product)."""

    path: str
    values: tuple

    def __post_init__(self) -> None:
        _check(len(self.values) > 0, f"Grid {self.path}: values must not be empty")


@dataclass(frozen=True)
class RunPlan:
    """Which values every run gets.

    Runs are numbered ``0 .. n_total - 1``: ``runs`` Monte Carlo replicates of every point
    of the grid product, run ``i`` at grid point ``i // runs`` (last grid varying fastest).
    """

    dispersions: tuple = ()
    grids: tuple = ()
    runs: int = 1
    seed: int = 0

    def __post_init__(self) -> None:
        _check(isinstance(self.runs, int) and self.runs >= 1, f"runs must be >= 1, got {self.runs}")
        _check(isinstance(self.seed, int) and self.seed >= 0, f"seed must be >= 0: {self.seed}")
        paths = [p.path for p in (*self.grids, *self.dispersions)]
        twice = sorted({p for p in paths if paths.count(p) > 1})
        _check(not twice, f"parameters given twice: {twice}")

    @property
    def n_total(self) -> int:
        """Number of runs: ``runs`` times the number of grid points."""
        return self.runs * math.prod(len(g.values) for g in self.grids)

    @property
    def paths(self) -> tuple:
        """The varied paths, grids first."""
        return tuple(p.path for p in (*self.grids, *self.dispersions))

    def values(self, indices: Iterable[int]) -> dict[str, list[Any]]:
        """``{path: list of values}`` for the runs ``indices`` (see the module notes)."""
        points = list(itertools.product(*(g.values for g in self.grids)))
        out: dict[str, list[Any]] = {path: [] for path in self.paths}
        for i in indices:
            i = int(i)
            if not 0 <= i < self.n_total:
                raise IndexError(f"run {i} outside 0 .. {self.n_total - 1}")
            for grid, value in zip(self.grids, points[i // self.runs], strict=True):
                out[grid.path].append(value)
            rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(i,)))
            for d in self.dispersions:
                out[d.path].append(d.distribution.draw(rng))
        return out
