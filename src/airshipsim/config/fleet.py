"""Fleet scenarios in TOML: the world, the airships, their controllers, contacts and the run.

A scenario file declares, in NED (north, east, down) [m] and SI units::

    [run]          duration [s], dt [s], model = "planar" | "6dof", coupling, save_every
    [environment]  gravity [m/s^2] (default 0: seed 000's air; only model = "6dof" feels it, the
                   planar model's forces lie in its plane), density [kg/m^3]
    [contact]      law, k [N/m], c [N s/m], mu [-], v_eps [m/s], broad_phase, skin [m],
                   max_pairs, max_wall_pairs, max_per_cell
    [[walls]]      type = "plane" (point, normal) | "segment" (a, b, two_sided) |
                   "box" (lo, hi) | "room" (lo, hi) | "floor" / "ceiling" (altitude)
    [[fleet]]      one group of airships: vehicle (preset or file, relative to the scenario),
                   positions [[north, east], ...] or grid = {origin, spacing, columns, count},
                   heading [deg], waypoints (shared) or waypoints_each (one list per airship)
                   or random_waypoints = {lo, hi, seed}, collision_radius [m]

Every airship flies seed 000's ``WaypointPD`` law to its waypoints (docs/papers 000.1 eq. 12).
``load_scenario`` validates everything; a bad file raises ``ScenarioError`` whose message
names the file, the table and the key. ``run_scenario`` flies it and ``scenario_summary``
gives the figures of ``summary.json``. Bundled scenarios live in ``airshipsim/scenarios``.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Callable, Iterable, Mapping
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from airshipsim.config.tables import ScenarioError
from airshipsim.paths import FileScope, OutsideScopeError
from airshipsim.vehicle.validation import SpecError, as_choice, as_float, as_matrix

if TYPE_CHECKING:
    from airshipsim.fleet.contacts import FleetContacts
    from airshipsim.fleet.trajectory import FleetTrajectory

__all__ = [
    "Scenario",
    "load_scenario",
    "run_scenario",
    "scenario_names",
]

_TABLES = {
    "scenario": {"name", "description"},
    "run": {"duration", "dt", "model", "coupling", "save_every"},
    "environment": {"gravity", "density"},
    "contact": {"law", "k", "c", "mu", "v_eps", "broad_phase", "skin", "max_pairs",
                "max_wall_pairs", "max_per_cell"},
    "walls": {"type", "point", "normal", "a", "b", "two_sided", "lo", "hi", "altitude"},
    "fleet": {"vehicle", "positions", "grid", "heading", "waypoints", "waypoints_each",
              "random_waypoints", "collision_radius"},
}  # fmt: skip
_WALL_KEYS = {
    "plane": ("point", "normal"),
    "segment": ("a", "b"),
    "box": ("lo", "hi"),
    "room": ("lo", "hi"),
    "floor": ("altitude",),
    "ceiling": ("altitude",),
}


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated fleet scenario (``load_scenario``).

    Attributes
    ----------
    name, source : scenario name and the file it came from
    duration, dt : simulated time and RK4 step [s]
    planar : the planar 3-DOF restriction (else full 6-DOF)
    coupling, save_every : as ``simulate_fleet``
    gravity, density : constant gravity [m/s^2] and air density [kg/m^3]
    contact : keyword arguments of ``ContactParameters`` and ``FleetContacts``
    walls : items for ``make_walls``
    vehicles : per airship vehicle preset name or file path
    positions : (N, 2) initial (north, east) [m];  headings : (N,) [rad]
    waypoints : per airship a (K, 2) array of (north, east) [m]
    radii : (N,) collision sphere radius of each airship [m]
    """

    name: str
    source: str
    duration: float
    dt: float
    planar: bool
    coupling: str
    save_every: int
    gravity: float
    density: float
    contact: dict
    walls: tuple
    vehicles: tuple
    positions: np.ndarray
    headings: np.ndarray
    waypoints: tuple
    radii: np.ndarray


def scenario_names() -> list[str]:
    """Names of the scenarios bundled in ``airshipsim/scenarios``."""
    folder = resources.files("airshipsim") / "scenarios"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_scenario(name_or_path: Path | str, allow: Iterable[Path | str] = ()) -> Scenario:
    """A bundled scenario by name (``"seed000-mission1"``) or a TOML file, validated. The
    vehicle files it names must lie in its folder or a folder of ``allow`` (airshipsim.paths).
    """
    path = Path(name_or_path)
    if path.suffix != ".toml" and not path.exists():
        if str(name_or_path) not in scenario_names():
            raise ScenarioError(
                f"no such file and no bundled scenario of that name ({scenario_names()})",
                str(name_or_path),
            )
        path = Path(str(resources.files("airshipsim") / "scenarios" / f"{name_or_path}.toml"))
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"cannot read: {exc.strerror}", str(path)) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"not valid TOML: {exc}", str(path)) from None
    try:
        return _scenario(data, path, FileScope.of(path.parent, allow))
    except SpecError as exc:
        raise ScenarioError(str(exc), str(path)) from None


def _table(data: Mapping[str, Any], name: str, array: bool = False) -> Any:
    value = data.get(name, [] if array else {})
    rows = value if array else [value]
    if array and not isinstance(value, list):
        raise SpecError(name, "", "must be an array of tables ([[...]])")
    for k, row in enumerate(rows):
        where = f"{name}[{k}]" if array else name
        if not isinstance(row, dict):
            raise SpecError(where, "", "must be a table")
        unknown = sorted(set(row) - _TABLES[name])
        if unknown:
            raise SpecError(where, unknown[0], f"unknown key (allowed: {sorted(_TABLES[name])})")
    return value


def _array(table: str, key: str, value: object, shape: tuple[int | None, ...]) -> np.ndarray:
    """A finite float array of ``shape``; a ``None`` dimension takes any length."""
    rows = len(value) if isinstance(value, list | tuple) else 0
    full = tuple(rows if n is None else n for n in shape)
    return np.asarray(as_matrix(table, key, value, full), dtype=float).reshape(full)


def _int(table: str, key: str, value: object, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise SpecError(table, key, f"must be an integer >= {minimum}, got {value!r}")
    return value


def _scenario(data: Mapping[str, Any], path: Path, scope: FileScope) -> Scenario:
    from airshipsim.fleet.contacts import BROAD_PHASES
    from airshipsim.forces.contact import LAWS
    from airshipsim.forces.contact_geometry import box, ceiling, floor, plane, room, segment

    unknown = sorted(set(data) - set(_TABLES))
    if unknown:
        raise SpecError(unknown[0], "", f"unknown table (allowed: {sorted(_TABLES)})")
    meta, run, env = _table(data, "scenario"), _table(data, "run"), _table(data, "environment")
    contact = _table(data, "contact")
    duration = as_float("run", "duration", run.get("duration", 100.0), minimum=0, strictly=True)
    dt = as_float("run", "dt", run.get("dt", 0.01), minimum=0, strictly=True)
    if abs(round(duration / dt) * dt - duration) > 1e-9 * duration:
        raise SpecError("run", "duration", f"must be a whole number of steps dt = {dt} s")
    model = as_choice("run", "model", run.get("model", "planar"), ("planar", "6dof"))
    coupling = as_choice("run", "coupling", run.get("coupling", "synchronous"),
                       ("synchronous", "frozen"))  # fmt: skip
    save_every = _int("run", "save_every", run.get("save_every", 1))
    if round(duration / dt) % save_every:
        raise SpecError("run", "save_every", f"must divide the {round(duration / dt)} steps")
    kw: dict[str, Any] = {
        "law": as_choice("contact", "law", contact.get("law", "kelvin_voigt"), LAWS)
    }
    for key, default in (("k", 5.95), ("c", 5.90), ("mu", 0.0), ("v_eps", 1e-3), ("skin", 0.2)):
        strictly = key in ("v_eps", "skin")
        kw[key] = as_float("contact", key, contact.get(key, default), minimum=0, strictly=strictly)
    kw["broad_phase"] = as_choice("contact", "broad_phase",
                                contact.get("broad_phase", "all_pairs"), BROAD_PHASES)  # fmt: skip
    kw["max_per_cell"] = _int("contact", "max_per_cell", contact.get("max_per_cell", 8))
    for key in ("max_pairs", "max_wall_pairs"):
        if key in contact:
            kw[key] = _int("contact", key, contact[key])

    walls = []
    makers: dict[str, Callable[..., Any]] = {
        "plane": plane,
        "segment": segment,
        "box": box,
        "room": room,
    }
    for k, w in enumerate(_table(data, "walls", array=True)):
        where = f"walls[{k}]"
        kind = as_choice(where, "type", w.get("type"), tuple(_WALL_KEYS))
        for key in _WALL_KEYS[kind]:
            if key not in w:
                raise SpecError(where, key, f"missing (a {kind} needs {list(_WALL_KEYS[kind])})")
        if kind in ("floor", "ceiling"):
            h = as_float(where, "altitude", w["altitude"])
            walls.append(floor(h) if kind == "floor" else ceiling(h))
            continue
        width = 2 if kind == "segment" else 3
        args: list[Any] = [_array(where, key, w[key], (width,)) for key in _WALL_KEYS[kind]]
        if kind == "segment":
            args.append(bool(w.get("two_sided", False)))
        try:
            walls.append(makers[kind](*args))
        except ValueError as exc:
            raise SpecError(where, _WALL_KEYS[kind][0], str(exc)) from None

    groups = [_group(g, k, scope) for k, g in enumerate(_table(data, "fleet", array=True))]
    if not groups:
        raise SpecError("fleet", "", "needs at least one [[fleet]] group of airships")
    return Scenario(
        name=str(meta.get("name", path.stem)),
        source=str(path),
        duration=duration,
        dt=dt,
        planar=model == "planar",
        coupling=coupling,
        save_every=save_every,
        gravity=as_float("environment", "gravity", env.get("gravity", 0.0), minimum=0),
        density=as_float(
            "environment", "density", env.get("density", 1.225), minimum=0, strictly=True
        ),  # fmt: skip
        contact=kw,
        walls=tuple(walls),
        vehicles=tuple(v for g in groups for v in g["vehicles"]),
        positions=np.concatenate([g["positions"] for g in groups]),
        headings=np.concatenate([g["headings"] for g in groups]),
        waypoints=tuple(w for g in groups for w in g["waypoints"]),
        radii=np.concatenate([g["radii"] for g in groups]),
    )


def _group(g: Mapping[str, Any], k: int, scope: FileScope) -> dict[str, Any]:
    from airshipsim.vehicle.io import load_vehicle, preset_names

    where = f"fleet[{k}]"
    vehicle = str(g.get("vehicle", "micro_sphere"))
    try:  # a file beside the scenario first, as load_vehicle(base=)
        file = scope.resolve(vehicle)
    except OutsideScopeError as exc:
        if vehicle not in preset_names():
            raise SpecError(where, "vehicle", str(exc)) from None
        file = None
    if file is not None and file.is_file():
        vehicle = str(file)
    elif vehicle not in preset_names():
        raise SpecError(where, "vehicle", f"no preset and no file {vehicle!r}")
    if ("positions" in g) == ("grid" in g):
        raise SpecError(where, "positions", "give either positions or grid")
    if "positions" in g:
        positions = _array(where, "positions", g["positions"], (None, 2))
    else:
        grid = g["grid"]
        if not isinstance(grid, dict) or set(grid) - {"origin", "spacing", "columns", "count"}:
            raise SpecError(where, "grid", "must be {origin, spacing, columns, count}")
        origin = _array(where, "grid.origin", grid.get("origin", (0.0, 0.0)), (2,))
        spacing = as_float(where, "grid.spacing", grid.get("spacing"), minimum=0, strictly=True)
        columns = _int(where, "grid.columns", grid.get("columns"))
        idx = np.arange(_int(where, "grid.count", grid.get("count")))
        positions = origin + spacing * np.c_[idx // columns, idx % columns]
    n = len(positions)
    if n == 0:
        raise SpecError(where, "positions", "needs at least one airship")
    heading = math.radians(as_float(where, "heading", g.get("heading", 0.0)))
    given = [key for key in ("waypoints", "waypoints_each", "random_waypoints") if key in g]
    if len(given) != 1:
        raise SpecError(where, "waypoints", "give one of waypoints, waypoints_each, "
                        "random_waypoints")  # fmt: skip
    if given[0] == "waypoints":
        waypoints = [_array(where, "waypoints", g["waypoints"], (None, 2))] * n
    elif given[0] == "waypoints_each":
        each = g["waypoints_each"]
        if not isinstance(each, list) or len(each) != n:
            raise SpecError(where, "waypoints_each", f"must be a list of {n} waypoint lists")
        waypoints = [_array(where, "waypoints_each", w, (None, 2)) for w in each]
        if len({len(w) for w in waypoints}) != 1:
            raise SpecError(where, "waypoints_each", "every airship needs as many waypoints")
    else:
        rnd = g["random_waypoints"]
        if not isinstance(rnd, dict) or set(rnd) != {"lo", "hi", "seed"}:
            raise SpecError(where, "random_waypoints", "must be {lo, hi, seed}")
        lo = _array(where, "random_waypoints.lo", rnd["lo"], (2,))
        hi = _array(where, "random_waypoints.hi", rnd["hi"], (2,))
        rng = np.random.default_rng(_int(where, "random_waypoints.seed", rnd["seed"], 0))
        waypoints = list(rng.uniform(lo, hi, size=(n, 1, 2)))
    if any(len(w) == 0 for w in waypoints):
        raise SpecError(where, "waypoints", "needs at least one waypoint")
    if "collision_radius" in g:
        radius = as_float(where, "collision_radius", g["collision_radius"], minimum=0,
                          strictly=True)  # fmt: skip
    else:
        envelope = load_vehicle(vehicle).envelope
        if envelope is None or envelope.shape != "sphere":
            raise SpecError(where, "collision_radius", "needed for a vehicle that is no sphere")
        radius = 0.5 * float(cast(float, envelope.diameter))  # a sphere has one (validated)
    return {
        "vehicles": [vehicle] * n,
        "positions": positions,
        "headings": np.full(n, heading),
        "waypoints": waypoints,
        "radii": np.full(n, radius),
    }


def run_scenario(scenario: Scenario) -> tuple[FleetTrajectory, FleetContacts]:
    """Fly a scenario: ``(FleetTrajectory, FleetContacts)``."""
    from airshipsim.build.model import build_model
    from airshipsim.control import WaypointPD
    from airshipsim.core.model import ModelOptions
    from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment
    from airshipsim.fleet.contacts import FleetContacts
    from airshipsim.fleet.simulate import simulate_fleet
    from airshipsim.forces.contact import ContactParameters
    from airshipsim.forces.contact_geometry import make_walls, sphere_shape, stack_shapes
    from airshipsim.sim.inputs import InitialState

    options = ModelOptions(planar=scenario.planar)
    built = {v: build_model(v, options=options) for v in sorted(set(scenario.vehicles))}
    models = [built[v] for v in scenario.vehicles]
    model = models[0] if len(built) == 1 else models
    env = Environment(
        gravity=ConstantGravity(scenario.gravity),
        atmosphere=ConstantDensityAtmosphere(scenario.density),
    )
    kw = dict(scenario.contact)
    params = ContactParameters(**{k: kw.pop(k) for k in ("law", "k", "c", "mu", "v_eps")})
    contacts = FleetContacts(
        stack_shapes([sphere_shape(float(r)) for r in scenario.radii]),
        make_walls(*scenario.walls) if scenario.walls else None,
        params,
        planar=scenario.planar,
        **kw,
    )
    controllers = [
        WaypointPD(m, w, dt=scenario.dt) for m, w in zip(models, scenario.waypoints, strict=True)
    ]
    template = np.asarray(InitialState().to_state(models[0]))
    initial = np.tile(template, (len(models), 1))  # level, at rest; rows of model.layout
    initial[:, 0:2] = scenario.positions
    initial[:, 3] = np.cos(0.5 * scenario.headings)  # q_nb of a yaw psi: [cos psi/2, 0, 0, sin]
    initial[:, 6] = np.sin(0.5 * scenario.headings)
    fleet = simulate_fleet(
        model, scenario.duration, scenario.dt, initial, controllers, env, contacts,
        scenario.save_every, coupling=scenario.coupling,
    )  # fmt: skip
    return fleet, contacts
