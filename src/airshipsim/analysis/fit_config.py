"""An estimation declared in a TOML file, for ``airshipsim fit CONFIG.toml``.

::

    vehicle = "micro_sphere"        # preset name or vehicle file (relative to this file)
    method = "gradient"             # or "grid"
    channels = ["north"]            # compared state channels
    sigma = { north = 0.01 }        # measurement standard deviations [SI] (default 1)
    dt = 0.01                       # simulation step [s] (or substeps = per sample)
    integrator = "rk4"              # or "euler"
    starts = 1                      # gradient: starting points

    [environment]                   # optional: constant density [kg/m^3], gravity [m/s^2]
    density = 1.225
    gravity = 0.0

    [[records]]                     # one or more CSV files with their column maps
    file = "push.csv"
    time = "video_time_s"           # or sample_rate = 60.0
    columns = { north = "x_ft" }
    units = { north = "ft" }
    constants = { east = 0.0, down = 0.0, phi = 0.0, theta = 0.0, psi = 0.0 }
    initial = { u = 0.774 }         # first-sample states the file does not give
    derive_rates = false            # velocities and rates by Savitzky-Golay (else 0)

    [[parameters]]
    path = "aerodynamics[0].parameters.drag_coefficient"
    lower = 0.01
    upper = 2.0
    start = 0.3
    grid = [0.05, 0.30, 0.0025]     # method "grid": first, last, step

    [contact]                       # optional: contact.k, contact.c ... become parameters
    k = 6.0
    c = 6.0
    law = "seed000_calibration"
    radius = 0.4827                 # sphere about the body origin [m]
    walls = [{ point = [1.27, 0.0, 0.0], normal = [-1.0, 0.0, 0.0] }]

    [outputs]                       # optional, in this file's folder (or --allow DIR)
    json = "fit.json"
    report = "fit-report"

Errors name the file, the table and the key (``ConfigError``).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from airshipsim.paths import FileScope, OutsideScopeError

if TYPE_CHECKING:
    from collections.abc import Iterable

    from airshipsim.analysis.estimation import FitResult, GridResult
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["ConfigError", "FitConfig", "load_fit_config", "run_fit_config"]

_TOP = {"vehicle", "method", "channels", "sigma", "dt", "substeps", "integrator", "starts"}
_TABLES = {"environment", "records", "parameters", "contact", "outputs"}
_RECORD = {"file", "time", "sample_rate", "columns", "units", "constants", "initial",
           "derive_rates", "frame", "euler_order", "time_unit", "name"}  # fmt: skip
_PARAMETER = {"path", "lower", "upper", "start", "grid"}
_CONTACT = {"k", "c", "mu", "law", "radius", "walls"}


class ConfigError(ValueError):
    """A bad fit configuration: ``file: [table] key: problem``."""

    def __init__(self, file: str | Path, table: str, key: str, problem: str):
        where = f"[{table}]" if table else ""
        where = f"{where} {key}".strip() if key else where
        super().__init__(f"{file}: {where}: {problem}" if where else f"{file}: {problem}")


@dataclass(frozen=True)
class FitConfig:
    """A parsed configuration: what ``fit`` / ``grid_search`` take, plus the outputs."""

    source: Path
    spec: object
    records: list
    parameters: list
    options: dict
    method: str
    grids: tuple | None
    starts: int
    json: Path | None
    report: Path | None


def _check_keys(file: Path, table: str, got: Iterable[str], allowed: set[str]) -> None:
    extra = sorted(set(got) - allowed)
    if extra:
        raise ConfigError(file, table, extra[0], f"unknown key (allowed: {sorted(allowed)})")


def _number(file: Path, table: str, key: str, value: object, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(file, table, key, f"must be a number, got {value!r}")
    if positive and not value > 0:
        raise ConfigError(file, table, key, f"must be > 0, got {value!r}")
    return float(value)


def _count(file: Path, key: str, value: object) -> int:
    """A whole number >= 1 (``substeps``, ``starts``)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(file, "", key, f"must be a whole number >= 1, got {value!r}")
    return value


def _record(file, base, i, table):
    from airshipsim.io.records import ColumnMap, derive_rates, read_record

    where = f"records[{i}]"
    _check_keys(file, where, table, _RECORD)
    if "file" not in table:
        raise ConfigError(file, where, "file", "is required")
    path = _inside(file, where, "file", base, table["file"])
    if not path.is_file():
        raise ConfigError(file, where, "file", f"no such file {path}")
    try:
        cmap = ColumnMap(
            columns=dict(table.get("columns", {})), units=dict(table.get("units", {})),
            frame=table.get("frame", "ned"), euler_order=table.get("euler_order", "ZYX"),
            time=table.get("time", None if "sample_rate" in table else "time"),
            time_unit=table.get("time_unit", "s"), sample_rate=table.get("sample_rate"),
            constants=dict(table.get("constants", {})),
        )  # fmt: skip
        record = read_record(path, cmap, name=table.get("name"))
    except ValueError as exc:
        raise ConfigError(file, where, "columns", str(exc)) from None
    if table.get("derive_rates", False):
        record = derive_rates(record)
    data = record.data
    for c in ("u", "v", "w", "p", "q", "r"):
        if c not in data:
            data[c] = 0.0
    for c, v in dict(table.get("initial", {})).items():
        if c not in data.columns or c == "time":
            raise ConfigError(file, f"{where}.initial", c, "is not a state channel")
        data.loc[0, c] = _number(file, f"{where}.initial", c, v)
    return record


def _parameter(file, i, table, method):
    from airshipsim.analysis.estimation import Parameter

    where = f"parameters[{i}]"
    _check_keys(file, where, table, _PARAMETER)
    if "path" not in table:
        raise ConfigError(file, where, "path", "is required")
    lo = _number(file, where, "lower", table.get("lower", -np.inf))
    hi = _number(file, where, "upper", table.get("upper", np.inf))
    if not lo < hi:
        raise ConfigError(file, where, "upper", f"must be above lower ({lo})")
    start = table.get("start")
    par = Parameter(
        table["path"], lo, hi, None if start is None else _number(file, where, "start", start)
    )
    grid = None
    if method == "grid":
        g = table.get("grid")
        if not (isinstance(g, list) and len(g) == 3):
            raise ConfigError(file, where, "grid", "method 'grid' needs [first, last, step]")
        first, last = (_number(file, where, "grid", v) for v in g[:2])
        step = _number(file, where, "grid", g[2], positive=True)
        grid = np.round(np.arange(first, last + 1e-9 * step, step), 12)
    return par, grid


def _contact(file, table):
    from airshipsim.forces.contact import ContactParameters, WallContact
    from airshipsim.forces.contact_geometry import make_walls, plane, sphere_shape, stack_shapes

    _check_keys(file, "contact", table, _CONTACT)
    try:
        params = ContactParameters(
            **{k: table[k] for k in ("k", "c", "mu") if k in table},
            law=table.get("law", "kelvin_voigt"),
        )
        shape = stack_shapes([sphere_shape(_number(file, "contact", "radius", table["radius"]))])
        walls = make_walls(*[plane(w["point"], w["normal"]) for w in table.get("walls", [])])
    except KeyError as exc:
        raise ConfigError(file, "contact", exc.args[0], "is required") from None
    except (ValueError, TypeError) as exc:
        raise ConfigError(file, "contact", "", str(exc)) from None

    def forces(scenario):
        return [WallContact(shape, walls, scenario["contact"])]

    return {"contact": params}, forces


def load_fit_config(path: str | Path, allow: Iterable[str | Path] = ()) -> FitConfig:
    """Parse and check a fit configuration (see the module docstring). The vehicle and record
    files it names must lie in its folder or in a folder of ``allow`` (airshipsim.paths)."""
    from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment
    from airshipsim.vehicle import load_vehicle

    file = Path(path)
    try:
        doc = tomllib.loads(file.read_text())
    except OSError as exc:
        raise ConfigError(file, "", "", f"cannot read: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(file, "", "", f"not valid TOML: {exc}") from None
    _check_keys(file, "", doc, _TOP | _TABLES)
    base = FileScope.of(file.parent, allow)
    if "vehicle" not in doc:
        raise ConfigError(file, "", "vehicle", "is required (a preset name or a vehicle file)")
    try:
        spec = load_vehicle(doc["vehicle"], base=file.parent, allow=allow)
    except (ValueError, OSError) as exc:
        raise ConfigError(file, "", "vehicle", str(exc)) from None
    method = doc.get("method", "gradient")
    if method not in ("gradient", "grid"):
        raise ConfigError(file, "", "method", f"must be 'gradient' or 'grid', got {method!r}")
    if not doc.get("records"):
        raise ConfigError(file, "records", "", "at least one [[records]] table is required")
    if not doc.get("parameters"):
        raise ConfigError(file, "parameters", "", "at least one [[parameters]] is required")
    records = [_record(file, base, i, t) for i, t in enumerate(doc["records"])]
    pairs = [_parameter(file, i, t, method) for i, t in enumerate(doc["parameters"])]
    options: dict[str, Any] = {"channels": tuple(doc.get("channels", ("north", "east", "down")))}
    options["sigma"] = {k: _number(file, "", f"sigma.{k}", v, True) for k, v in
                        dict(doc.get("sigma", {})).items()}  # fmt: skip
    if "dt" in doc:
        options["dt"] = _number(file, "", "dt", doc["dt"], positive=True)
    options["substeps"] = _count(file, "substeps", doc.get("substeps", 1))
    options["method"] = doc.get("integrator", "rk4")
    if options["method"] not in ("rk4", "euler"):
        raise ConfigError(file, "", "integrator", "must be 'rk4' or 'euler'")
    env = dict(doc.get("environment", {}))
    _check_keys(file, "environment", env, {"density", "gravity"})
    if env:
        options["env"] = Environment(
            atmosphere=ConstantDensityAtmosphere(
                _number(file, "environment", "density", env.get("density", 1.225), True)
            ),
            gravity=ConstantGravity(
                _number(file, "environment", "gravity", env.get("gravity", 9.80665))
            ),
        )
    if "contact" in doc:
        options["scenario"], options["forces"] = _contact(file, dict(doc["contact"]))
    outputs = dict(doc.get("outputs", {}))
    _check_keys(file, "outputs", outputs, {"json", "report"})
    written = {key: _inside(file, "outputs", key, base, name) for key, name in outputs.items()}
    return FitConfig(
        file, spec, records, [p for p, _ in pairs], options, method,
        tuple(g for _, g in pairs) if method == "grid" else None,
        _count(file, "starts", doc.get("starts", 1)),
        written.get("json"), written.get("report"),
    )  # fmt: skip


def _inside(file: Path, table: str, key: str, scope: FileScope, name: object) -> Path:
    try:
        return scope.resolve(name)
    except OutsideScopeError as exc:
        raise ConfigError(file, table, key, str(exc)) from None


def run_fit_config(config: FitConfig) -> tuple[FitResult, GridResult | None]:
    """``(FitResult, GridResult or None)`` of a parsed configuration."""
    from airshipsim.analysis.estimation import fit, grid_search

    try:
        if config.method == "grid":
            # FitConfig declares spec as an object; grids are set for method "grid"
            return grid_search(
                cast("VehicleSpec", config.spec), config.records, config.parameters,
                cast("tuple", config.grids), result=True, **config.options,
            )  # fmt: skip
        result = fit(
            cast("VehicleSpec", config.spec), config.records, config.parameters,
            starts=config.starts, **config.options,
        )  # fmt: skip
    except ValueError as exc:
        raise ConfigError(config.source, "parameters", "", str(exc)) from None
    return result, None
