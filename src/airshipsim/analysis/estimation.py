"""Parameter estimation: output error on flight records, Gauss-Newton / Levenberg-Marquardt.

Parameters are named by their path in the vehicle description, e.g.
``"aerodynamics[0].parameters.drag_coefficient"`` or ``"thrusters[1].max_thrust"``, or in a
named scenario object that is not the vehicle's (``"contact.k"``, see ``output_error``). The
cost is
the output error ``r(theta) = (y_sim(theta) - y_meas) / sigma`` over the chosen channels of one
or more records, each simulated open loop from its first sample with its inputs.

Jacobians: the simulation is differentiated by JAX (``jax.jvp`` of ``integrate`` along each
parameter's direction in the model's leaves); the model's dependence on the vehicle file
(``build_model``, NumPy) by a forward difference of the built leaves, recomputed at every
iterate, so that a parameter entering the model nonlinearly (a mass, a length) is handled too.
``scipy.optimize.least_squares`` (trust-region reflective, bounds) minimises, from several
starts if asked. The covariance is ``s^2 (J^T J)^-1`` with ``s^2 = RSS / (n - p)``; 95 %
intervals ``+-1.96 sigma``; correlations above 0.95 are reported as parameters the data
cannot separate.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, overload

import numpy as np
from scipy.optimize import least_squares

from airshipsim.analysis.output_error import (
    STATE_CHANNELS,
    OutputError,
    get_path,
    set_parameter,
    set_path,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from airshipsim.io.records import FlightRecord
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = [
    "Parameter",
    "FitResult",
    "GridResult",
    "STATE_CHANNELS",
    "get_path",
    "set_path",
    "set_parameter",
    "fit",
    "grid_search",
    "summarize",
]


@dataclass(frozen=True)
class Parameter:
    """A parameter to estimate: ``path`` in the vehicle spec, bounds, optional start.

    ``tied`` sets further paths to a factor times the value, ``((path, factor), ...)``: one
    parameter shared by symmetric parts (a thruster pair's arms, ``factor`` -1 for the mirror
    one); the bounds and the start are those of ``path``.
    """

    path: str
    lower: float = -np.inf
    upper: float = np.inf
    start: float | None = None
    tied: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class FitResult:
    """Estimates, their standard errors and 95 % intervals, correlations and the cost.

    ``cost`` is ``sum r^2`` (weighted by ``sigma``); ``problem`` the ``OutputError`` it was
    computed on (for predictions and reports), ``method`` ``"gradient"`` or ``"grid"``,
    ``wall_time`` the seconds the search took (this process, including compilation).
    """

    names: tuple
    estimate: np.ndarray
    std_error: np.ndarray
    correlation: np.ndarray
    cost: float
    n_residuals: int
    success: bool
    message: str
    warnings: tuple = ()
    method: str = "gradient"
    wall_time: float = float("nan")
    problem: OutputError | None = field(default=None, repr=False, compare=False)

    @property
    def interval(self) -> np.ndarray:
        """(p, 2) 95 % confidence intervals, ``estimate -+ 1.96 std_error``."""
        return np.column_stack(
            [self.estimate - 1.96 * self.std_error, self.estimate + 1.96 * self.std_error]
        )

    def as_dict(self) -> dict:
        """JSON-ready summary (non-finite numbers as None)."""

        def num(x: float) -> float | None:
            return float(x) if np.isfinite(x) else None

        return {
            "method": self.method,
            "estimates": {n: num(v) for n, v in zip(self.names, self.estimate, strict=True)},
            "std_errors": {n: num(v) for n, v in zip(self.names, self.std_error, strict=True)},
            "intervals_95": {
                n: [num(v) for v in iv] for n, iv in zip(self.names, self.interval, strict=True)
            },
            "correlation": [[num(v) for v in row] for row in self.correlation],
            "cost": num(self.cost),
            "n_residuals": self.n_residuals,
            "success": self.success,
            "message": self.message,
            "wall_time_s": num(self.wall_time),
            "warnings": list(self.warnings),
        }


@dataclass(frozen=True)
class GridResult:
    """A grid search: the grids (one 1-D array per parameter) and the cost on their mesh."""

    names: tuple
    grids: tuple
    cost: np.ndarray

    @property
    def best(self) -> np.ndarray:
        """Grid point of least cost."""
        index = np.unravel_index(np.argmin(self.cost), self.cost.shape)
        return np.array([g[i] for g, i in zip(self.grids, index, strict=True)])


def summarize(
    problem: OutputError,
    theta: Sequence[float] | np.ndarray,
    *,
    success: bool = True,
    message: str = "",
    method: str = "gradient",
    wall_time: float = np.nan,
) -> FitResult:
    """``FitResult`` at ``theta``: covariance ``s^2 (J^T J)^-1`` from the JAX Jacobian there,
    95 % intervals and correlation warnings (also for a grid optimum: linearized there)."""
    theta = np.asarray(theta, dtype=float)
    names = tuple(p.path for p in problem.parameters)
    r = problem.residuals(theta)
    J = problem.jacobian(theta)
    n, p = J.shape
    rss = float(np.sum(r**2))
    s2 = rss / max(n - p, 1)
    notes = [
        f"{names[i]} does not change the compared channels (its column of J is zero): the "
        "records do not excite it, or the built model does not depend on it (a part's mass "
        "under [mass_properties], say)"
        for i in range(p)
        if not np.any(J[:, i])
    ]
    try:
        cov = s2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov = np.full((p, p), np.inf)
        notes.append("J^T J is singular: the data do not determine the parameters")
    std = np.sqrt(np.abs(np.diag(cov)))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(std, std)
    for i in range(p):
        for j in range(i + 1, p):
            if abs(corr[i, j]) > 0.95:
                notes.append(
                    f"{names[i]} and {names[j]} are correlated ({corr[i, j]:+.3f}): the data "
                    "hardly separate them"
                )
    for note in notes:
        warnings.warn(note, stacklevel=3)
    return FitResult(
        names, theta, std, corr, rss, n, bool(success), message, tuple(notes), method,
        float(wall_time), problem,
    )  # fmt: skip


_PROBLEM_DOC = """    env : Environment
    channels : compared channels (states: ``STATE_CHANNELS``)
    sigma : ``{channel: measurement standard deviation}`` weights [SI]; default 1
    substeps : RK4 steps per sample of a uniformly sampled record
    dt : simulation step [s] instead: must divide every sample time (irregular records)
    scenario, forces, vehicle, method : as ``OutputError`` (scenario parameters such as
        ``contact.k``, a spec per record, ``"rk4"`` or ``"euler"``)"""


def output_error_problem(
    spec: VehicleSpec,
    records: FlightRecord | list[FlightRecord] | tuple[FlightRecord, ...],
    parameters: Sequence[Parameter],
    options: dict[str, Any],
) -> OutputError:
    records = [records] if not isinstance(records, list | tuple) else list(records)
    return OutputError(
        spec, records, tuple(parameters), options.pop("env", None),
        options.pop("channels", ("north", "east", "down")), options.pop("sigma", None),
        options.pop("substeps", 1), options.pop("dt", None), **options,
    )  # fmt: skip


def fit(
    spec: VehicleSpec,
    records: FlightRecord | list[FlightRecord] | tuple[FlightRecord, ...],
    parameters: Sequence[Parameter],
    *,
    starts: int = 1,
    seed: int | None = 0,
    **options: Any,
) -> FitResult:
    """Estimate ``parameters`` of ``spec`` from ``records`` by output error.

        Parameters
        ----------
        spec : VehicleSpec
        records : FlightRecord or a list of them
        parameters : sequence of Parameter
        starts : number of starting points: the current values (or ``Parameter.start``), then
            uniform draws within finite bounds from ``numpy.random.default_rng(seed)``
        **options
    {doc}

        Returns
        -------
        FitResult
    """
    tic = time.perf_counter()
    problem = output_error_problem(spec, records, parameters, dict(options))
    lo = np.array([p.lower for p in parameters], dtype=float)
    hi = np.array([p.upper for p in parameters], dtype=float)
    first = np.array(
        [p.start if p.start is not None else problem.value(p.path) for p in parameters]
    )
    rng = np.random.default_rng(seed)
    points = [first] + [
        np.where(np.isfinite(lo) & np.isfinite(hi), rng.uniform(lo, hi), first)
        for _ in range(starts - 1)
    ]
    best: Any = None  # scipy's OptimizeResult, set by the first start
    for x0 in points:
        sol = least_squares(
            problem.residuals,
            np.clip(x0, lo, hi),
            jac=problem.jacobian,
            bounds=(lo, hi),
            method="trf",
            x_scale="jac",
        )
        if best is None or sol.cost < best.cost:
            best = sol
    elapsed = time.perf_counter() - tic
    return summarize(problem, best.x, success=best.success, message=best.message,
                     wall_time=elapsed)  # fmt: skip


@overload
def grid_search(
    spec: VehicleSpec,
    records: FlightRecord | list[FlightRecord] | tuple[FlightRecord, ...],
    parameters: Sequence[Parameter],
    grids: Sequence[npt.ArrayLike],
    *,
    result: Literal[False] = False,
    **options: Any,
) -> tuple[np.ndarray, np.ndarray]: ...
@overload
def grid_search(
    spec: VehicleSpec,
    records: FlightRecord | list[FlightRecord] | tuple[FlightRecord, ...],
    parameters: Sequence[Parameter],
    grids: Sequence[npt.ArrayLike],
    *,
    result: Literal[True],
    **options: Any,
) -> tuple[FitResult, GridResult]: ...
def grid_search(
    spec: VehicleSpec,
    records: FlightRecord | list[FlightRecord] | tuple[FlightRecord, ...],
    parameters: Sequence[Parameter],
    grids: Sequence[npt.ArrayLike],
    *,
    result: bool = False,
    **options: Any,
) -> tuple[np.ndarray, np.ndarray] | tuple[FitResult, GridResult]:
    """Cost ``sum r^2`` on the Cartesian grid of ``grids`` (one 1-D array per parameter), as
        seed 000's calibrations; the simulations of the grid points are vmapped in chunks.

        Returns ``(best values, cost array of the grid's shape)``, or with ``result=True``
        ``(FitResult at the best grid point, GridResult)``.

        Parameters
        ----------
        **options
    {doc}
    """
    tic = time.perf_counter()
    problem = output_error_problem(spec, records, parameters, dict(options))
    grids = tuple(np.asarray(g, dtype=float) for g in grids)
    mesh = np.meshgrid(*grids, indexing="ij")
    thetas = np.column_stack([m.ravel() for m in mesh])
    cost = problem.batch_costs(thetas).reshape(mesh[0].shape)
    grid = GridResult(tuple(p.path for p in parameters), grids, cost)
    if not result:
        return grid.best, cost
    elapsed = time.perf_counter() - tic
    message = f"best of {cost.size} grid points"
    return summarize(problem, grid.best, message=message, method="grid", wall_time=elapsed), grid


if fit.__doc__ is not None:  # python -OO strips docstrings
    fit.__doc__ = fit.__doc__.format(doc=_PROBLEM_DOC)
    grid_search.__doc__ = grid_search.__doc__.format(doc=_PROBLEM_DOC)  # type: ignore[union-attr]
