"""Sweep files (TOML): a scenario, dispersions, grids, metrics; bundled examples by name.

The scenario is written as a scenario file of ``airshipsim simulate`` (``airshipsim.config.run``,
docs/cli.md), either inline under ``[scenario]`` or as a path, ``[sweep] scenario =
"run.toml"`` (relative to the sweep file; its ``[output]`` table is ignored). Tables and keys
(docs/scale.md has a full example)::

    [scenario]      vehicle, duration, dt, save_every, method
    [scenario.initial]      altitude | position_n, euler_deg, velocity_b, rates_b;
                            or trim = {kind = "level", airspeed, altitude, ...}
    [scenario.environment]  density, gravity, wind, turbulence = {seed, altitude, severity,
                            length, heading_deg, offset}
    [scenario.inputs]       one constant per input name (over the trim's, or zeros)
    [[scenario.controller]] type, inputs, reference, pid (PID holds, as in scenario files)
    [sweep]         name, runs, seed, chunk_size, vmap_size, metrics = ["max:altitude", ...],
                    scenario (a scenario file instead of the [scenario] table)
    [[dispersion]]  path, distribution (normal | uniform | lognormal | choice | integers), its
                    parameters (mean, std | low, high | mu, sigma | values, weights | low, high)
    [[grid]]        path, values

``trim`` replaces the initial state and inputs by a trim (``asim.trim``, ``kind`` "level" by
default) in the steady air of the scenario (its wind, no turbulence), solved once on the
nominal vehicle; with ``each_run = true`` every run starts from its own trim (``TrimSetup``:
``kind``, ``airspeed``, ``altitude``, ``heading``, ``gamma``, ``turn_rate``; ``trim.*``
paths). What a scenario file can hold and a sweep cannot, each refused by name: an input
schedule (``times``: a sweep's inputs are constants, ``inputs[i]``) and a discrete gust.
Every error names the file, the table and the key.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from airshipsim.build.model import build_model
from airshipsim.config.tables import ScenarioError, read_controller, read_initial, read_schedule
from airshipsim.paths import FileScope, OutsideScopeError
from airshipsim.scale.distributions import DISTRIBUTIONS, Dispersion, Grid, RunPlan
from airshipsim.scale.metrics import Metric, parse_metric
from airshipsim.scale.scenario import EnvironmentSetup, Scenario, TrimSetup, TurbulenceSetup
from airshipsim.scale.sweep import Sweep
from airshipsim.sim.inputs import InitialState

if TYPE_CHECKING:
    from airshipsim.core.model import Model

__all__ = ["bundled_sweeps", "load_sweep"]

_KEYS = {
    "": {"scenario", "sweep", "dispersion", "grid"},
    "scenario": {"vehicle", "duration", "dt", "save_every", "method", "initial", "environment",
                 "inputs", "controller"},
    "scenario.initial": {"altitude", "position_n", "euler_deg", "velocity_b", "rates_b", "trim"},
    "scenario.environment": {"density", "gravity", "wind", "turbulence"},
    "scenario.environment.turbulence": {f.name for f in dataclasses.fields(TurbulenceSetup)},
    "sweep": {"name", "runs", "seed", "chunk_size", "vmap_size", "metrics", "scenario"},
}  # fmt: skip
_TRIM_KEYS = {f.name for f in dataclasses.fields(TrimSetup)}
_TURBULENCE_KINDS = {"seed": "int", "length": "number", "altitude": "number", "severity": "str",
                     "heading_deg": "number", "offset": "number"}  # fmt: skip
_NOT_IN_SWEEPS = {
    "scenario": {"trim": "write it as [scenario.initial] trim = {kind = 'level', ...}"},
    "scenario.environment": {
        "gust": "a discrete gust is not available in sweeps",
        "wind_n": "the key is called wind, as in scenario files",
    },
    "scenario.environment.turbulence": {
        key: "not available in sweeps (seed, length, altitude, severity, heading_deg, offset)"
        for key in (
            "w20",
            "sigma",
            "intensities",
            "scale_lengths",
            "spacing",
            "origin",
            "advection_speed",
            "max_points",
        )
    },
    "scenario.inputs": {"times": "a sweep's inputs are constants (inputs[i]), not a schedule"},
}


def bundled_sweeps() -> dict[str, Path]:
    """``{name: path}`` of the sweep files shipped with the package."""
    folder = resources.files("airshipsim.scale") / "examples"
    return {Path(p.name).stem: Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml")}


def load_sweep(
    source: Path | str, runs: int | None = None, allow: Iterable[Path | str] = ()
) -> Sweep:
    """A ``Sweep`` from a sweep file path or a bundled name; ``runs`` overrides ``[sweep] runs``.

    The scenario file and the vehicle file it names must lie in the folder of the file that
    names them, or in a folder of ``allow`` (airshipsim.paths).

    Raises
    ------
    ScenarioError
        The file is missing, is not TOML, or a table or key is unknown, missing or invalid.
    """
    bundled = bundled_sweeps()
    path = bundled.get(str(source), Path(source))
    if not path.exists():
        raise ScenarioError(
            f"no such file, nor a bundled sweep ({', '.join(sorted(bundled))})", source
        )
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"not valid TOML: {exc}", path) from None
    return _Reader(path, allow=tuple(allow)).sweep(data, runs)


class _Reader:
    def __init__(
        self, path: Path, scenario_file: Path | None = None, allow: tuple[Path | str, ...] = ()
    ) -> None:
        self.path = path
        self.allow = allow
        self.scenario_file = scenario_file  # a referenced scenario file: its own table names

    def error(self, table: str, key: str, message: str) -> ScenarioError:
        if self.scenario_file is not None and table.split(".")[0] == "scenario":
            table = table.partition(".")[2] or "top level"
            return ScenarioError(message, self.scenario_file, table, key)
        return ScenarioError(message, self.path, table, key)

    def table(
        self,
        data: Mapping[str, Any],
        name: str,
        required: bool = False,
        keys: Iterable[str] | None = None,
    ) -> dict[str, Any]:
        value = data.get(name.rsplit(".", 1)[-1], None)
        if value is None:
            if required:
                raise self.error(name, "", "missing table")
            return {}
        if not isinstance(value, dict):
            raise self.error(name, "", "must be a table")
        for key, why in _NOT_IN_SWEEPS.get(name, {}).items():
            if key in value:
                raise self.error(name, key, why)
        allowed = _KEYS[name] if keys is None else set(keys)
        unknown = sorted(set(value) - allowed)
        if unknown:
            raise self.error(name, unknown[0], f"unknown key (allowed: {sorted(allowed)})")
        return value

    def get(
        self,
        table: Mapping[str, Any],
        name: str,
        key: str,
        kind: str,
        default: Any = None,
        required: bool = False,
    ) -> Any:
        if key not in table:
            if required:
                raise self.error(name, key, "missing")
            return default
        value = table[key]
        ok = {
            "number": isinstance(value, int | float) and not isinstance(value, bool),
            "int": isinstance(value, int) and not isinstance(value, bool),
            "str": isinstance(value, str),
            "vector": isinstance(value, list)
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value),
            "list": isinstance(value, list),
        }[kind]
        if not ok:
            article = "an" if kind == "int" else "a"
            raise self.error(name, key, f"must be {article} {kind}, got {value!r}")
        return value

    def sweep(self, data: dict[str, Any], runs: int | None) -> Sweep:
        unknown = sorted(set(data) - _KEYS[""])
        if unknown:
            allowed = ", ".join(f"[{k}]" for k in sorted(_KEYS[""]))
            if isinstance(data[unknown[0]], dict | list):
                raise self.error(unknown[0], "", f"unknown table (allowed: {allowed})")
            raise self.error("", unknown[0], f"unknown top-level key (the file holds {allowed})")
        meta = self.table(data, "sweep", required=True)
        scenario = self.scenario(self.scenario_table(data, meta))
        dispersions = self.rows(data, "dispersion")
        plan_kwargs = dict(
            dispersions=tuple(self.dispersion(d, k) for k, d in enumerate(dispersions)),
            grids=tuple(self.grid(g, k) for k, g in enumerate(self.rows(data, "grid"))),
            runs=runs if runs is not None else self.get(meta, "sweep", "runs", "int", 1),
            seed=self.get(meta, "sweep", "seed", "int", 0),
        )  # fmt: skip
        try:
            plan = RunPlan(**plan_kwargs)
        except ValueError as exc:
            raise self.error("sweep", "", str(exc)) from None
        texts = self.get(meta, "sweep", "metrics", "list", required=True)
        metrics = []
        for text in texts:
            try:
                metric = parse_metric(str(text))
                Metric(metric.name, metric.channel, metric.statistic)
            except ValueError as exc:
                raise self.error("sweep", "metrics", str(exc)) from None
            metrics.append(metric)
        try:
            return Sweep(
                scenario,
                plan,
                tuple(metrics),
                chunk_size=self.get(meta, "sweep", "chunk_size", "int"),
                vmap_size=self.get(meta, "sweep", "vmap_size", "int", 100),
                name=self.get(meta, "sweep", "name", "str", self.path.stem),
            )
        except ValueError as exc:
            raise self.error(
                *_where(str(exc), dispersions, data.get("grid", [])), str(exc)
            ) from None

    def rows(self, data: Mapping[str, Any], name: str) -> list[dict[str, Any]]:
        rows = data.get(name, [])
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            raise self.error(name, "", f"write [[{name}]] tables")
        return rows

    def dispersion(self, row: Mapping[str, Any], k: int) -> Dispersion:
        name = f"dispersion {k}"
        path = self.get(row, name, "path", "str", required=True)
        law = self.get(row, name, "distribution", "str", required=True)
        if law not in DISTRIBUTIONS:
            raise self.error(name, "distribution", f"{law!r} not in {sorted(DISTRIBUTIONS)}")
        cls = DISTRIBUTIONS[law]
        fields = {f.name for f in dataclasses.fields(cls)}
        given = {key: v for key, v in row.items() if key not in ("path", "distribution")}
        unknown = sorted(set(given) - fields)
        if unknown:
            raise self.error(name, unknown[0], f"not a parameter of {law} ({sorted(fields)})")
        if "values" in given:
            given["values"] = tuple(given["values"])
        if "weights" in given:
            given["weights"] = tuple(given["weights"])
        try:
            return Dispersion(path, cls(**given))
        except (TypeError, ValueError) as exc:
            raise self.error(name, "", f"{law}: {exc}") from None

    def grid(self, row: Mapping[str, Any], k: int) -> Grid:
        name = f"grid {k}"
        unknown = sorted(set(row) - {"path", "values"})
        if unknown:
            raise self.error(name, unknown[0], "unknown key (allowed: path, values)")
        values = self.get(row, name, "values", "list", required=True)
        try:
            return Grid(self.get(row, name, "path", "str", required=True), tuple(values))
        except ValueError as exc:
            raise self.error(name, "values", str(exc)) from None

    def scenario_table(self, data: Mapping[str, Any], meta: Mapping[str, Any]) -> dict[str, Any]:
        """The ``[scenario]`` table, or the scenario file ``[sweep] scenario`` names."""
        file = self.get(meta, "sweep", "scenario", "str")
        if file is None:
            return self.table(data, "scenario", required=True)
        if "scenario" in data:
            raise self.error("sweep", "scenario", "give a [scenario] table or a file, not both")
        try:
            path = FileScope.of(self.path.parent, self.allow).resolve(file)
        except OutsideScopeError as exc:
            raise self.error("sweep", "scenario", str(exc)) from None
        try:
            scenario = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise self.error("sweep", "scenario", f"cannot read {path}: {exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise self.error("sweep", "scenario", f"{path}: not valid TOML: {exc}") from None
        scenario.pop("output", None)
        self.scenario_file = path
        return self.table({"scenario": scenario}, "scenario", required=True)

    def scenario(self, s: dict[str, Any]) -> Scenario:
        vehicle = self.get(s, "scenario", "vehicle", "str", required=True)
        try:
            from airshipsim.vehicle import load_vehicle

            spec = load_vehicle(
                vehicle, base=(self.scenario_file or self.path).parent, allow=self.allow
            )
        except (ValueError, OSError) as exc:
            raise self.error("scenario", "vehicle", str(exc)) from None
        model = build_model(spec)
        env = self.environment(self.table(s, "scenario.environment"))
        self.table(s, "scenario.initial")
        self.table(s, "scenario.inputs", keys=model.input_names)
        trim = self.trim_each_run(s)
        if trim is None:
            state, inputs = self.initial_and_inputs(s, model, env)
        else:
            solved, message = trim.solve(model, env.steady().build())
            if solved is None:
                raise self.error("scenario.initial", "trim", f"trim failed: {message}")
            state, inputs = InitialState(), tuple(solved[1])  # the nominal trim: for holds
        dt = self.get(s, "scenario", "dt", "number", 0.01)
        duration = self.get(s, "scenario", "duration", "number", required=True)
        save_every = self.get(s, "scenario", "save_every", "int", 1)
        method = self.get(s, "scenario", "method", "str", "rk4")
        controller = None
        if s.get("controller"):
            if "inputs" in s:
                raise self.error("scenario", "inputs", "give [inputs] or [[controller]], not both")
            try:
                built = env.build()
                controller = read_controller(s, model, built, np.asarray(inputs), dt, "")
            except (ScenarioError, ValueError, TypeError, AttributeError) as exc:
                raise self.error("scenario.controller", "", str(exc).strip(" :")) from None
        try:
            return Scenario(
                spec,
                duration=duration,
                dt=dt,
                initial=state,
                inputs=None if trim is not None else inputs,
                environment=env,
                controller=controller,
                save_every=save_every,
                method=method,
                trim=trim,
            )
        except ValueError as exc:
            raise self.error("scenario", "", str(exc)) from None

    def trim_each_run(self, s: dict[str, Any]) -> TrimSetup | None:
        """The ``TrimSetup`` of ``trim = {..., each_run = true}``, else None (a trim solved
        once on the nominal vehicle, or a state)."""
        where = "scenario.initial"
        initial = s.get("initial", {})
        spec = initial.get("trim") if isinstance(initial, dict) else None
        if not isinstance(spec, dict) or "each_run" not in spec:
            return None
        spec = dict(spec)
        each_run = spec.pop("each_run")
        if not isinstance(each_run, bool):
            raise self.error(where, "trim", f"each_run must be true or false, got {each_run!r}")
        if not each_run:
            s["initial"] = {**initial, "trim": spec}  # as a scenario file reads it
            return None
        if len(initial) > 1:
            extra = sorted(set(initial) - {"trim"})
            raise self.error(where, "", f"give a trim or a state, not both ({extra})")
        if "inputs" in s:
            raise self.error(
                "scenario", "inputs", "the runs fly their own trims' inputs (each_run)"
            )
        unknown = sorted(set(spec) - _TRIM_KEYS)
        if unknown:
            raise self.error(
                where,
                f"trim.{unknown[0]}",
                f"not available with each_run (only {sorted(_TRIM_KEYS)})",
            )
        values = {
            k: self.get(spec, f"{where}.trim", k, "str" if k == "kind" else "number") for k in spec
        }
        try:
            return TrimSetup(**values)
        except ValueError as exc:
            raise self.error(where, "trim", str(exc)) from None

    def initial_and_inputs(
        self, s: Mapping[str, Any], model: Model, env: EnvironmentSetup
    ) -> tuple[InitialState, tuple[float, ...]]:
        """The initial state and constant inputs, read as scenario files read them
        (``tables.read_initial`` over the steady air, ``tables.read_schedule``)."""
        steady = env.steady().build()
        try:
            state, u0 = read_initial(s, model, steady, "")
        except ScenarioError as exc:
            raise self.error("scenario.initial", "", str(exc).strip()) from None
        except Exception as exc:  # TrimError and bad trim conditions: name the table
            raise self.error("scenario.initial", "trim", f"trim failed: {exc}") from None
        try:
            schedule = read_schedule(s, model, np.asarray(u0, dtype=float), "")
        except (ScenarioError, ValueError) as exc:
            raise self.error("scenario.inputs", "", str(exc).strip()) from None
        values = schedule if isinstance(schedule, np.ndarray) else schedule.values[0]
        return state, tuple(map(float, np.asarray(values)))

    def check_turbulence(self, t: Mapping[str, Any]) -> None:
        """Each key typed as in scenario files; ``seed``, ``length``, ``altitude`` required."""
        where = "scenario.environment.turbulence"
        for key, kind in _TURBULENCE_KINDS.items():
            value = self.get(t, where, key, kind, required=key in ("seed", "length", "altitude"))
            if kind == "number" and value is not None and not np.isfinite(value):
                raise self.error(where, key, f"must be finite, got {value!r}")

    def environment(self, e: Mapping[str, Any]) -> EnvironmentSetup:
        name = "scenario.environment"
        turbulence = self.table(e, f"{name}.turbulence")
        if "turbulence" in e:
            self.check_turbulence(turbulence)
        wind = self.get(e, name, "wind", "vector", [0.0, 0.0, 0.0])
        if len(wind) != 3:
            raise self.error(name, "wind", "must have 3 numbers")
        density = self.get(e, name, "density", "number")
        if density is not None and not density > 0:
            raise self.error(name, "density", f"must be > 0 [kg/m^3], got {density}")
        try:
            setup = EnvironmentSetup(
                density=density,
                gravity=self.get(e, name, "gravity", "number", 9.80665),
                wind=tuple(map(float, wind)),
                turbulence=TurbulenceSetup(**turbulence) if "turbulence" in e else None,
            )
            setup.build()  # checks the turbulence (its field is cached for the runs)
        except (TypeError, ValueError) as exc:
            raise self.error(name, "turbulence" if "turbulence" in e else "", str(exc)) from None
        return setup


def _where(
    message: str, dispersions: Sequence[Mapping[str, Any]], grids: Sequence[Mapping[str, Any]]
) -> tuple[str, str]:
    """``(table, key)`` of the sweep file that a ``Sweep`` refusal ``message`` is about: a
    ``[sweep]`` setting it names, else the first dispersion or grid whose path it names."""
    for key in ("vmap_size", "chunk_size", "metrics"):
        if message.startswith(f"Sweep.{key}"):
            return "sweep", key
    rows = [(f"dispersion {k}", r) for k, r in enumerate(dispersions)]
    rows += [(f"grid {k}", r) for k, r in enumerate(grids)]
    for name, row in rows:  # named as 'path' or at the start, "path: ..." (not a prefix)
        path = str(row.get("path"))
        if repr(path) in message or message.startswith(f"{path}:"):
            return name, "path"
    return "sweep", ""
