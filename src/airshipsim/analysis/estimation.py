"""Parameter estimation: output error on flight records, Gauss-Newton / Levenberg-Marquardt.

Parameters are named by their path in the vehicle description, e.g.
``"aerodynamics[0].parameters.drag_coefficient"`` or ``"thrusters[1].max_thrust"``. The cost is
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

import dataclasses
import re
import warnings
from dataclasses import dataclass

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from scipy.optimize import least_squares

__all__ = ["Parameter", "FitResult", "get_path", "set_path", "fit", "grid_search"]

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")
STATE_CHANNELS = ("north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


@dataclass(frozen=True)
class Parameter:
    """A parameter to estimate: ``path`` in the vehicle spec, bounds, optional start."""

    path: str
    lower: float = -np.inf
    upper: float = np.inf
    start: float | None = None


def _tokens(path):
    out, pos = [], 0
    for m in _TOKEN.finditer(path):
        if m.start() not in (pos, pos + 1):
            raise ValueError(f"bad parameter path {path!r}")
        out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    if not out or pos != len(path):
        raise ValueError(f"bad parameter path {path!r}")
    return out


def get_path(obj, path):
    """The value at ``path`` (attributes, ``[i]`` items, dict keys) of a spec."""
    for t in _tokens(path):
        try:
            obj = obj[t] if isinstance(t, int) or isinstance(obj, dict) else getattr(obj, t)
        except (AttributeError, IndexError, KeyError, TypeError):
            raise ValueError(f"parameter path {path!r}: no {t!r} in {type(obj).__name__}") from None
    return obj


def set_path(obj, path, value):
    """A copy of the spec with ``path`` set to ``value`` (frozen dataclasses replaced)."""
    tokens = _tokens(path)

    def put(o, ts):
        if not ts:
            return value
        t, rest = ts[0], ts[1:]
        child = get_path(o, t if isinstance(t, str) else f"[{t}]")
        new = put(child, rest)
        if isinstance(t, int):
            items = list(o)
            items[t] = new
            return type(o)(items)
        if isinstance(o, dict):
            return {**o, t: new}
        return dataclasses.replace(o, **{t: new})

    return put(obj, tokens)


def _channels(xs, lay, names):
    """Channels of saved states (states only: position, Euler angles, velocities, rates).

    The heading is unwrapped (a spin compares turn by turn), as is the measured one.
    """
    from ..frames import quat_to_euler

    euler = jax.vmap(quat_to_euler)(xs[:, lay.slice("q_nb")])
    cols = {"north": xs[:, 0], "east": xs[:, 1], "down": xs[:, 2]}
    cols.update(phi=euler[:, 0], theta=euler[:, 1], psi=jnp.unwrap(euler[:, 2]))
    nu = xs[:, lay.slice("nu")]
    cols.update(dict(zip(("u", "v", "w", "p", "q", "r"), nu.T, strict=True)))
    return jnp.stack([cols[n] for n in names], axis=1)


@dataclass(frozen=True)
class FitResult:
    """Estimates, their standard errors and 95 % intervals, correlations and the cost."""

    names: tuple
    estimate: np.ndarray
    std_error: np.ndarray
    correlation: np.ndarray
    cost: float
    n_residuals: int
    success: bool
    message: str
    warnings: tuple = ()

    @property
    def interval(self) -> np.ndarray:
        """(p, 2) 95 % confidence intervals, ``estimate -+ 1.96 std_error``."""
        return np.column_stack(
            [self.estimate - 1.96 * self.std_error, self.estimate + 1.96 * self.std_error]
        )

    def as_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "estimates": dict(zip(self.names, map(float, self.estimate), strict=True)),
            "intervals_95": {
                n: list(map(float, iv)) for n, iv in zip(self.names, self.interval, strict=True)
            },
            "cost": self.cost,
            "success": self.success,
            "warnings": list(self.warnings),
        }


class _Problem:
    """Residuals and Jacobians of the output error (see the module docstring)."""

    def __init__(self, spec, records, parameters, env, channels, sigma, substeps, dt=None):
        from ..environment.environment import Environment

        self.spec, self.records, self.parameters = spec, records, parameters
        self.env = env or Environment()
        self.channels = tuple(channels)
        self.sigma = np.array([sigma.get(c, 1.0) for c in self.channels])
        self.substeps, self.dt = substeps, dt
        self.measured = [
            np.column_stack([np.unwrap(r[c]) if c == "psi" else r[c] for c in self.channels])
            for r in records
        ]
        self._run = {}

    def model(self, theta):
        from ..model import build_model

        spec = self.spec
        for par, value in zip(self.parameters, theta, strict=True):
            spec = set_path(spec, par.path, float(value))
        return build_model(spec)

    def _grid(self, record):
        """Simulation step and the step index of each sample (samples may be irregular)."""
        t = record.time - record.time[0]
        step = self.dt if self.dt is not None else float(np.median(np.diff(t))) / self.substeps
        index = np.rint(t / step).astype(int)
        if np.max(np.abs(index * step - t)) > 1e-6 * step:
            raise ValueError(
                f"{record.name}: the sample times are not on a grid of {step:g} s; pass dt= a "
                "step that divides every sample time"
            )
        return step, index

    def _simulate(self, model, record):
        from ..inputs import InputSchedule
        from ..simulate import integrate

        step, index = self._grid(record)
        x0 = record.initial_state().to_state(model)
        t = record.time - record.time[0]
        sched = InputSchedule(t, record.inputs(model)) if model.n_inputs else None
        key = (tuple(index), step)
        if key not in self._run:
            rows = jnp.asarray(index)

            @eqx.filter_jit
            def run(m, x0, sched):
                xs, _, _ = integrate(
                    m, x0, int(index[-1]), step, env=self.env, inputs=sched, save_every=1
                )
                return _channels(xs[rows], m.layout, self.channels)

            self._run[key] = run
        return self._run[key], x0, sched

    def residuals(self, theta):
        model = self.model(theta)
        out = []
        for record, meas in zip(self.records, self.measured, strict=True):
            run, x0, sched = self._simulate(model, record)
            y = np.asarray(run(model, x0, sched))
            e = y - meas
            for k, c in enumerate(self.channels):
                if c == "phi":
                    e[:, k] = (e[:, k] + np.pi) % (2 * np.pi) - np.pi
            out.append((e / self.sigma).ravel())
        return np.concatenate(out)

    def jacobian(self, theta):
        model = self.model(theta)
        arrays, static = eqx.partition(model, eqx.is_inexact_array)
        leaves, treedef = jax.tree_util.tree_flatten(arrays)

        def output(a, x0, sched, run):
            return run(eqx.combine(a, static), x0, sched)

        columns = []
        for i in range(len(self.parameters)):
            h = 1e-6 * max(abs(float(theta[i])), 1e-3)
            bumped = np.array(theta, dtype=float)
            bumped[i] += h
            other = jax.tree_util.tree_leaves(eqx.filter(self.model(bumped), eqx.is_inexact_array))
            tangent = jax.tree_util.tree_unflatten(
                treedef, [(b - a) / h for a, b in zip(leaves, other, strict=True)]
            )
            col = []
            for record in self.records:
                run, x0, sched = self._simulate(model, record)
                _, dy = jax.jvp(
                    lambda a, x0=x0, sched=sched, run=run: output(a, x0, sched, run),
                    (arrays,),
                    (tangent,),
                )
                col.append((np.asarray(dy) / self.sigma).ravel())
            columns.append(np.concatenate(col))
        return np.column_stack(columns)


def _summary(problem, sol, names):
    J = problem.jacobian(sol.x)
    n, p = J.shape
    rss = float(np.sum(sol.fun**2))
    s2 = rss / max(n - p, 1)
    notes = []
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
        names, np.asarray(sol.x), std, corr, rss, n, bool(sol.success), sol.message, tuple(notes)
    )


def fit(
    spec,
    records,
    parameters,
    *,
    env=None,
    channels=("north", "east", "down"),
    sigma=None,
    starts=1,
    seed=0,
    substeps=1,
    dt=None,
):
    """Estimate ``parameters`` of ``spec`` from ``records`` by output error.

    Parameters
    ----------
    spec : VehicleSpec
    records : FlightRecord or a list of them (uniform sampling, velocities and rates)
    parameters : sequence of Parameter
    env : Environment
    channels : compared channels (states: ``STATE_CHANNELS``)
    sigma : ``{channel: measurement standard deviation}`` weights [SI]; default 1
    starts : number of starting points: the spec's values (or ``Parameter.start``), then
        uniform draws within finite bounds from ``numpy.random.default_rng(seed)``
    substeps : RK4 steps per sample of a uniformly sampled record
    dt : simulation step [s] instead: must divide every sample time (irregular records)

    Returns
    -------
    FitResult
    """
    records = [records] if not isinstance(records, list | tuple) else list(records)
    unknown = [c for c in channels if c not in STATE_CHANNELS]
    if unknown:
        raise ValueError(f"fit: channels {unknown} are not states ({STATE_CHANNELS})")
    problem = _Problem(spec, records, tuple(parameters), env, channels, sigma or {}, substeps, dt)
    names = tuple(p.path for p in parameters)
    lo = np.array([p.lower for p in parameters], dtype=float)
    hi = np.array([p.upper for p in parameters], dtype=float)
    first = np.array(
        [p.start if p.start is not None else float(get_path(spec, p.path)) for p in parameters]
    )
    rng = np.random.default_rng(seed)
    points = [first] + [
        np.where(np.isfinite(lo) & np.isfinite(hi), rng.uniform(lo, hi), first)
        for _ in range(starts - 1)
    ]
    best = None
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
    return _summary(problem, best, names)


def grid_search(
    spec,
    records,
    parameters,
    grids,
    *,
    env=None,
    channels=("north", "east", "down"),
    sigma=None,
    substeps=1,
    dt=None,
):
    """Cost ``sum r^2`` on the Cartesian grid of ``grids`` (one 1-D array per parameter), as
    seed 000's calibrations. Returns ``(best values, cost array of the grid's shape)``."""
    records = [records] if not isinstance(records, list | tuple) else list(records)
    problem = _Problem(spec, records, tuple(parameters), env, channels, sigma or {}, substeps, dt)
    mesh = np.meshgrid(*[np.asarray(g, dtype=float) for g in grids], indexing="ij")
    cost = np.empty(mesh[0].shape)
    for index in np.ndindex(cost.shape):
        theta = np.array([m[index] for m in mesh])
        cost[index] = float(np.sum(problem.residuals(theta) ** 2))
    best = np.unravel_index(np.argmin(cost), cost.shape)
    return np.array([m[best] for m in mesh]), cost
