"""The output-error problem behind ``estimation.fit``: residuals and their Jacobian.

``r(theta) = (y_sim(theta) - y_meas) / sigma`` over the chosen state channels of one or more
records, each simulated open loop from its first sample with its inputs. A parameter is named
by a path into the vehicle spec (``"aerodynamics[0].parameters.drag_coefficient"``) or into a
named scenario object (``"contact.k"`` with ``scenario={"contact": ContactParameters(...)}``):
scenario objects describe what is not the vehicle's (walls, contact law) and become force
models through ``forces(scenario)``, added to every record's model (``build_model``'s
``extra_forces``). ``vehicle(spec, record)`` adapts the spec to one record (a flight's
gondola position, say).

Jacobians: ``jax.jvp`` of the jitted simulation along each parameter's direction in the
model's leaves; that direction, the model's dependence on the vehicle file (``build_model``,
NumPy), is a forward difference of the built leaves, recomputed at every iterate.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import dataclasses
import re
from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence
    from typing import Protocol, TypeVar

    import numpy.typing as npt
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.inputs import InputSchedule
    from airshipsim.state import StateLayout
    from airshipsim.vehicle.spec import VehicleSpec

    class _Named(Protocol):
        """What ``OutputError`` reads of an ``estimation.Parameter`` (not imported:
        ``estimation`` imports this module)."""

        @property
        def path(self) -> str: ...

        @property
        def tied(self) -> tuple[tuple[str, float], ...]: ...

    # ``run(model, x0, schedule)``: the simulated channels (n_samples, n_channels)
    Run = Callable[[Model, jax.Array, InputSchedule | None], jax.Array]

    _T = TypeVar("_T")

__all__ = ["STATE_CHANNELS", "OutputError", "get_path", "set_path", "set_parameter"]

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")
STATE_CHANNELS = ("north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


def _tokens(path: str) -> list[str | int]:
    out: list[str | int] = []
    pos = 0
    for m in _TOKEN.finditer(path):
        if m.start() not in (pos, pos + 1):
            raise ValueError(f"bad parameter path {path!r}")
        out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    if not out or pos != len(path):
        raise ValueError(f"bad parameter path {path!r}")
    return out


def get_path(obj: Any, path: str) -> Any:
    """The value at ``path`` (attributes, ``[i]`` items, dict keys) of a spec."""
    for t in _tokens(path):
        try:
            obj = obj[t] if isinstance(t, int) or isinstance(obj, dict) else getattr(obj, t)
        except (AttributeError, IndexError, KeyError, TypeError):
            raise ValueError(f"parameter path {path!r}: no {t!r} in {type(obj).__name__}") from None
    return obj


def set_path(obj: _T, path: str, value: Any) -> _T:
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


def set_parameter(obj: _T, parameter: _Named, value: float) -> _T:
    """A copy of the spec with ``parameter``'s path at ``value`` and each of its ``tied``
    paths at its factor times ``value``."""
    obj = set_path(obj, parameter.path, value)
    for path, factor in parameter.tied:
        obj = set_path(obj, path, factor * value)
    return obj


def saved_channels(
    xs: Float[Array, "n n_x"], lay: StateLayout, names: Sequence[str]
) -> Float[Array, "n n_channels"]:
    """Channels of saved states (position, Euler angles, velocities, rates); the heading
    unwrapped (a spin compares turn by turn), as is the measured one."""
    from airshipsim.frames import quat_to_euler

    euler = jax.vmap(quat_to_euler)(xs[:, lay.slice("q_nb")])
    cols = {"north": xs[:, 0], "east": xs[:, 1], "down": xs[:, 2]}
    cols.update(phi=euler[:, 0], theta=euler[:, 1], psi=jnp.unwrap(euler[:, 2]))
    nu = xs[:, lay.slice("nu")]
    cols.update(dict(zip(("u", "v", "w", "p", "q", "r"), nu.T, strict=True)))
    return jnp.stack([cols[n] for n in names], axis=1)


class OutputError:
    """Residuals and Jacobians of the output error (see the module docstring).

    Parameters
    ----------
    spec : VehicleSpec
    records : list of FlightRecord
    parameters : sequence of ``estimation.Parameter``
    env : Environment or None (default ``Environment()``)
    channels : compared state channels
    sigma : ``{channel: standard deviation}`` [SI]; default 1
    substeps : integration steps per sample (uniform records)
    dt : simulation step [s] instead; must divide every sample time
    scenario : ``{name: object}`` of parameters that are not the vehicle's
    forces : ``scenario -> sequence of force models`` (``extra_forces``)
    vehicle : ``(spec, record) -> spec`` for one record
    method : fixed-step integrator, ``"rk4"`` or ``"euler"``
    """

    def __init__(
        self,
        spec: VehicleSpec,
        records: Sequence[FlightRecord],
        parameters: Sequence[_Named],
        env: Environment | None,
        channels: Sequence[str],
        sigma: Mapping[str, float] | None,
        substeps: int,
        dt: float | None = None,
        *,
        scenario: Mapping[str, Any] | None = None,
        forces: Callable[[dict[str, Any]], Sequence[Any]] | None = None,
        vehicle: Callable[[VehicleSpec, FlightRecord], VehicleSpec] | None = None,
        method: str = "rk4",
    ):
        from airshipsim.environment.environment import Environment

        unknown = [c for c in channels if c not in STATE_CHANNELS]
        if unknown:
            raise ValueError(f"fit: channels {unknown} are not states ({STATE_CHANNELS})")
        self.spec, self.records, self.parameters = spec, list(records), tuple(parameters)
        self.scenario = dict(scenario or {})
        if self.scenario and forces is None:
            raise ValueError("fit: scenario given without forces(scenario) to use it")
        self.forces, self.vehicle, self.method = forces, vehicle, method
        self.env = env or Environment()
        self.channels = tuple(channels)
        self.sigma = np.array([(sigma or {}).get(c, 1.0) for c in self.channels])
        self.substeps, self.dt = substeps, dt
        self.measured = [
            np.column_stack([np.unwrap(r[c]) if c == "psi" else r[c] for c in self.channels])
            for r in self.records
        ]
        for p in self.parameters:
            self.value(p.path)  # a bad path fails here, naming it
        self._run: dict[tuple[tuple[int, ...], float], Run]  # (sample steps, step) -> run
        self._vehicles: tuple[list[float], list[Model]] | None  # (spec values, models)
        self._run, self._vehicles = {}, None

    def _root(self, path: str) -> str:
        head = _tokens(path)[0]
        return "scenario" if head in self.scenario else "spec"

    def value(self, path: str) -> float:
        """Current value of a parameter path in the spec or the scenario."""
        root = self.scenario if self._root(path) == "scenario" else self.spec
        return float(np.asarray(get_path(root, path)))

    def models(self, theta: Sequence[float] | np.ndarray) -> list[Model]:
        """One model per record at ``theta``. The vehicle models are rebuilt only when a
        spec parameter changed; scenario forces are appended to them (they do not touch the
        mass properties), so a scenario-only grid builds the vehicle once."""
        from airshipsim.build.model import build_model

        spec, scenario, key = self.spec, self.scenario, []
        for par, v in zip(self.parameters, theta, strict=True):
            if self._root(par.path) == "scenario":
                scenario = set_path(scenario, par.path, float(v))
            else:
                spec = set_parameter(spec, par, float(v))
                key.append(float(v))
        if self._vehicles is None or self._vehicles[0] != key:
            specs = [spec if self.vehicle is None else self.vehicle(spec, r) for r in self.records]
            self._vehicles = (key, [build_model(s) for s in specs])
        extra = tuple(self.forces(scenario)) if self.forces is not None else ()
        models = [dataclasses.replace(m, forces=m.forces + extra) for m in self._vehicles[1]]
        names = [getattr(f, "name", type(f).__name__) for f in models[0].forces]
        if len(set(names)) != len(names):
            raise ValueError(f"force models need distinct names, got {names}")
        return models

    def _grid(self, record: FlightRecord) -> tuple[float, np.ndarray]:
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

    def simulation(
        self, model: Model, record: FlightRecord
    ) -> tuple[Run, Float[Array, " n_x"], InputSchedule | None]:
        """``(run, x0, schedule)``: ``run(model, x0, schedule)`` gives the channels."""
        from airshipsim.sim.inputs import InputSchedule
        from airshipsim.sim.simulate import integrate

        step, index = self._grid(record)
        x0 = record.initial_state().to_state(model)
        t = record.time - record.time[0]
        sched = InputSchedule(t, record.inputs(model)) if model.n_inputs else None
        key = (tuple(index), step)
        if key not in self._run:
            rows = jnp.asarray(index)
            n, env, method, channels = int(index[-1]), self.env, self.method, self.channels

            @eqx.filter_jit
            def run(m, x0, sched):
                xs, _, _ = integrate(
                    m, x0, n, step, env=env, inputs=sched, save_every=1, method=method
                )
                return saved_channels(xs[rows], m.layout, channels)

            self._run[key] = run
        return self._run[key], x0, sched

    def _error(self, y: np.ndarray, meas: np.ndarray) -> np.ndarray:
        e = y - meas
        for k, c in enumerate(self.channels):
            if c == "phi":
                e[:, k] = (e[:, k] + np.pi) % (2 * np.pi) - np.pi
        return (e / self.sigma).ravel()

    def predictions(self, theta: Sequence[float] | np.ndarray) -> list[np.ndarray]:
        """Simulated channels of every record at ``theta``: list of (n_samples, n_channels)."""
        out = []
        for model, record in zip(self.models(theta), self.records, strict=True):
            run, x0, sched = self.simulation(model, record)
            out.append(np.asarray(run(model, x0, sched)))
        return out

    def batch_costs(self, thetas: npt.ArrayLike, chunk: int = 256) -> np.ndarray:
        """``sum r^2`` at each row of ``thetas`` (m, p): the models of a chunk stacked and the
        simulation vmapped over them (one compiled loop per record and chunk size)."""
        thetas = np.atleast_2d(np.asarray(thetas, dtype=float))
        costs = np.zeros(len(thetas))
        for start in range(0, len(thetas), chunk):
            block = thetas[start : start + chunk]
            per_theta = [self.models(th) for th in block]
            for k, (record, meas) in enumerate(zip(self.records, self.measured, strict=True)):
                models = [ms[k] for ms in per_theta]
                arrays = [eqx.filter(m, eqx.is_inexact_array) for m in models]
                static = eqx.partition(models[0], eqx.is_inexact_array)[1]
                stacked = jax.tree_util.tree_map(lambda *a: jnp.stack(a), *arrays)
                run, x0, sched = self.simulation(models[0], record)
                ys = np.asarray(
                    eqx.filter_vmap(
                        lambda a, x0=x0, sched=sched, run=run, static=static: run(
                            eqx.combine(a, static), x0, sched
                        )
                    )(stacked)
                )
                costs[start : start + len(block)] += [
                    float(np.sum(self._error(y, meas) ** 2)) for y in ys
                ]
        return costs

    def residuals(self, theta: Sequence[float] | np.ndarray) -> np.ndarray:
        ys = self.predictions(theta)
        return np.concatenate([self._error(y, m) for y, m in zip(ys, self.measured, strict=True)])

    def jacobian(self, theta: Sequence[float] | np.ndarray) -> np.ndarray:
        models = self.models(theta)
        columns = []
        for i in range(len(self.parameters)):
            h = 1e-6 * max(abs(float(theta[i])), 1e-3)
            bumped = np.array(theta, dtype=float)
            bumped[i] += h
            col = []
            for model, other, record in zip(models, self.models(bumped), self.records, strict=True):
                arrays, static = eqx.partition(model, eqx.is_inexact_array)
                leaves, treedef = jax.tree_util.tree_flatten(arrays)
                moved = jax.tree_util.tree_leaves(eqx.filter(other, eqx.is_inexact_array))
                tangent = jax.tree_util.tree_unflatten(
                    treedef, [(b - a) / h for a, b in zip(leaves, moved, strict=True)]
                )
                run, x0, sched = self.simulation(model, record)
                _, dy = jax.jvp(
                    lambda a, x0=x0, sched=sched, run=run, static=static: run(
                        eqx.combine(a, static), x0, sched
                    ),
                    (arrays,),
                    (tangent,),
                )
                col.append((np.asarray(dy) / self.sigma).ravel())
            columns.append(np.concatenate(col))
        return np.column_stack(columns)
