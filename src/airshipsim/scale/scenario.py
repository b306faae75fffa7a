"""The base scenario of a sweep, and the batched inputs of a chunk of its runs.

A dispersed or swept parameter is named by its path in the ``Scenario``, with the spec-path
syntax of ``analysis.output_error`` (``get_path`` / ``set_path``, reused here):

* ``vehicle.<spec path>``: the vehicle description, e.g. ``vehicle.masses[0].mass`` or
  ``vehicle.aerodynamics[0].parameters.drag_coefficient``; the model is rebuilt per run;
* ``initial.<field>[i]``: the ``InitialState``, e.g. ``initial.velocity_b[0]`` [m/s];
* ``inputs[i]``: the constant open-loop input ``i`` (``model.input_names``);
* ``environment.<field>``: the ``EnvironmentSetup``, e.g. ``environment.wind[1]`` [m/s] or
  ``environment.turbulence.seed``;
* ``trim.<field>``: the ``TrimSetup`` of a scenario whose runs start from their own trims,
  e.g. ``trim.airspeed`` [m/s].

Runs of one chunk are stacked leaf by leaf (``batch.stack_models`` / ``stack_trees``) and
integrated by one compiled function: a dispersion changes numbers, never the compiled code.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import equinox as eqx
import numpy as np

from airshipsim.analysis.output_error import get_path, set_path
from airshipsim.build.model import build_model
from airshipsim.core.controller import Controller
from airshipsim.environment import (
    ConstantDensityAtmosphere,
    ConstantGravity,
    DrydenTurbulence,
    Environment,
    StandardAtmosphere,
    SteadyWind,
    SumWind,
)
from airshipsim.frames import euler_to_quat
from airshipsim.sim.batch import stack_models, stack_trees
from airshipsim.sim.inputs import InitialState, InputSchedule
from airshipsim.sim.simulate import METHODS, step_count
from airshipsim.state import RIGID_BODY_LAYOUT
from airshipsim.vehicle import SpecError, VehicleSpec

if TYPE_CHECKING:
    from airshipsim.core.model import Model
    from airshipsim.environment.wind import Wind

__all__ = [
    "Scenario",
    "EnvironmentSetup",
    "TurbulenceSetup",
    "TrimSetup",
    "ChunkInputs",
    "NAMESPACES",
]

NAMESPACES = ("vehicle", "initial", "inputs", "environment", "trim")


@dataclass(frozen=True)
class TurbulenceSetup:
    """Dryden turbulence sampled from ``seed`` (``DrydenTurbulence.sample``).

    Attributes
    ----------
    seed : int
        Seed of the realization (disperse it with ``Integers`` for one field per run).
    altitude : float
        Height above ground for the MIL-F-8785C intensities and scale lengths [m].
    severity : str
        ``"light"``, ``"moderate"`` or ``"severe"``.
    length : float
        Distance the field covers without repeating [m].
    heading_deg : float
        Direction of the field's u axis, clockwise from north [deg].
    offset : float
        Where along the field the run starts [m] (``xi`` at the NED origin): dispersing it
        flies each run through another stretch of one sampled field, without re-sampling
        (about 5 ms a field for the default length).
    """

    seed: int = 0
    altitude: float = 67.0
    severity: str = "moderate"
    length: float = 2000.0
    heading_deg: float = 0.0
    offset: float = 0.0

    def build(self) -> DrydenTurbulence:
        field = _sampled(int(self.seed), self.length, self.altitude, self.severity)
        origin = np.asarray(DrydenTurbulence.origin_at(self.offset, self.heading_deg))
        return DrydenTurbulence(
            field.components,
            field.spacing,
            self.heading_deg,
            origin,
            0.0,
            field.intensities,
            field.scale_lengths,
        )


@functools.lru_cache(maxsize=64)
def _sampled(seed: int, length: float, altitude: float, severity: str) -> DrydenTurbulence:
    """One sampled field per (seed, length, altitude, severity), reused across offsets."""
    return DrydenTurbulence.sample(seed, length, altitude, severity=severity)


@dataclass(frozen=True)
class EnvironmentSetup:
    """The environment as numbers a path can reach.

    Attributes
    ----------
    density : float or None
        Constant air density [kg/m^3] (``ConstantDensityAtmosphere``); None: US 1976.
    gravity : float
        Constant gravity [m/s^2].
    wind : (3,) steady wind the air moves with, NED [m/s].
    turbulence : TurbulenceSetup or None
        Dryden turbulence added to the steady wind.
    """

    density: float | None = None
    gravity: float = 9.80665
    wind: tuple = (0.0, 0.0, 0.0)
    turbulence: TurbulenceSetup | None = None

    def steady(self) -> EnvironmentSetup:
        """This environment without its turbulence: the air trims are flown in, as in
        scenario files."""
        return dataclasses.replace(self, turbulence=None)

    def build(self) -> Environment:
        atmosphere = (
            StandardAtmosphere()
            if self.density is None
            else ConstantDensityAtmosphere(self.density)
        )
        wind: Wind = SteadyWind(list(self.wind))
        if self.turbulence is not None:
            wind = SumWind((wind, self.turbulence.build()))
        return Environment(atmosphere=atmosphere, gravity=ConstantGravity(self.gravity), wind=wind)


@dataclass(frozen=True)
class TrimSetup:
    """Every run starts from its own trim: ``asim.trim`` of the run's model in the run's steady
    air (its wind, no turbulence), so that a dispersed heaviness or drag starts in balance.

    Attributes
    ----------
    kind : str
        ``"level"``, ``"climb"``, ``"turn"`` or ``"hover"`` (``analysis.trim``).
    airspeed : float
        Air-relative speed [m/s].
    altitude : float
        Altitude of the body origin [m].
    heading : float
        Yaw angle [rad].
    gamma : float
        Air-relative flight-path angle [rad] (climb).
    turn_rate : float
        Rate of turn [rad/s] (turn).
    """

    kind: str = "level"
    airspeed: float = 0.0
    altitude: float = 0.0
    heading: float = 0.0
    gamma: float = 0.0
    turn_rate: float = 0.0

    def __post_init__(self) -> None:
        from airshipsim.analysis.trim import KINDS

        if self.kind not in KINDS:
            raise ValueError(f"TrimSetup.kind must be one of {KINDS}, got {self.kind!r}")
        for name in ("airspeed", "altitude", "heading", "gamma", "turn_rate"):
            value = getattr(self, name)
            number = isinstance(value, int | float) and not isinstance(value, bool)
            if not (number and np.isfinite(value)):
                raise ValueError(f"TrimSetup.{name} must be a finite number, got {value!r}")

    def solve(
        self, model: Model, env: Environment
    ) -> tuple[tuple[np.ndarray, np.ndarray] | None, str]:
        """``(x, u)`` of the trim, or ``None`` with the solver's message if there is none."""
        from airshipsim.analysis.trim import trim

        try:
            op = trim(
                model, self.kind, airspeed=self.airspeed, altitude=self.altitude,
                heading=self.heading, gamma=self.gamma, turn_rate=self.turn_rate, env=env,
                raise_on_failure=False,
            )  # fmt: skip
        except ValueError as exc:  # a condition this kind cannot take (an airspeed <= 0, ...)
            return None, str(exc)
        if not op.success:
            return None, op.message
        return (np.asarray(op.x, dtype=float), np.asarray(op.u, dtype=float)), op.message


@dataclass(frozen=True)
class Scenario:
    """One run of a sweep before dispersion.

    Attributes
    ----------
    vehicle : VehicleSpec or str
        Description or bundled preset name / TOML path (loaded on creation).
    duration : float
        Simulated time [s]; a whole number of steps.
    dt : float
        Integration step [s]; 0.01 by default, as ``simulate`` and sweep files.
    initial : InitialState
    inputs : tuple of float, optional
        Constant open-loop inputs (default zeros; None with a ``trim``, whose runs fly their
        own trims' inputs); ignored with a controller.
    environment : EnvironmentSetup
    controller : Controller, optional
        The same controller for every run (designed on the nominal vehicle).
    save_every : int
        Steps between the samples the metrics see.
    method : str
        Integrator (``simulate.METHODS``).
    trim : TrimSetup, optional
        Start every run from its own trim instead of ``initial`` and ``inputs`` (which must
        then be left out): the runs of a dispersed vehicle or environment start in balance.
        The nominal trim is solved here (no trim: ``ValueError``); a run whose own trim
        fails starts from NaN and is reported failed at t = 0.
    """

    vehicle: VehicleSpec | str
    duration: float
    dt: float = 0.01
    initial: InitialState = dataclasses.field(default_factory=InitialState)
    inputs: tuple | None = None
    environment: EnvironmentSetup = dataclasses.field(default_factory=EnvironmentSetup)
    controller: Controller | None = None
    save_every: int = 1
    method: str = "rk4"
    trim: TrimSetup | None = None

    def __post_init__(self):
        if not isinstance(self.vehicle, VehicleSpec):
            from airshipsim.vehicle import load_vehicle

            object.__setattr__(self, "vehicle", load_vehicle(self.vehicle))
        if self.method not in METHODS:
            raise ValueError(f"Scenario.method must be one of {METHODS}, got {self.method!r}")
        step_count(self.duration, self.dt, self.save_every, self.controller)
        n_u = self.nominal_model().n_inputs
        if self.trim is not None:
            if self.initial != InitialState() or self.inputs is not None:
                raise ValueError("Scenario: give a trim, or an initial state and inputs, not both")
            solved, message = self.trim.solve(self.nominal_model(), self.steady_environment())
            if solved is None:
                raise ValueError(f"Scenario.trim: the nominal vehicle does not trim: {message}")
            return  # inputs stay None: every run flies its own trim's
        inputs = (0.0,) * n_u if self.inputs is None else tuple(map(float, self.inputs))
        if len(inputs) != n_u:
            raise ValueError(f"Scenario.inputs: {len(inputs)} values for {n_u} model inputs")
        object.__setattr__(self, "inputs", inputs)

    def nominal_model(self) -> Model:
        """The undispersed model (built once per process and scenario object)."""
        model = self.__dict__.get("_model")
        if model is None:
            model = build_model(self.vehicle)
            object.__setattr__(self, "_model", model)
        return model

    def steady_environment(self, setup: EnvironmentSetup | None = None) -> Environment:
        """The environment of ``setup`` (default this scenario's) without its turbulence:
        where trims are flown, as in scenario files."""
        setup = self.environment if setup is None else setup
        return setup.steady().build()

    def __getstate__(self):
        return {k: v for k, v in self.__dict__.items() if k != "_model"}

    def __setstate__(self, state):
        self.__dict__.update(state)

    @property
    def n_saves(self) -> int:
        return int(round(self.duration / self.dt)) // self.save_every

    def check_path(self, path: str) -> None:
        """Raise ``ValueError`` naming ``path`` if it does not reach a number or choice here."""
        head, _ = _split(path)
        if head not in NAMESPACES:
            raise ValueError(f"parameter path {path!r}: must start with one of {NAMESPACES}")
        if head == "trim" and self.trim is None:
            raise ValueError(f"parameter path {path!r}: this scenario has no Scenario.trim")
        if head in ("initial", "inputs") and self.trim is not None:
            raise ValueError(
                f"{path}: the runs start from their trims (Scenario.trim); "
                "disperse trim.* (e.g. trim.airspeed) instead"
            )
        value = get_path(self, path)
        if not isinstance(value, int | float | str) or isinstance(value, bool):
            raise ValueError(
                f"parameter path {path!r} reaches a {type(value).__name__}, not a number"
            )
        if head == "vehicle" and not isinstance(value, str):
            self._check_effect(path, value)

    def _check_effect(self, path, value):
        """Refuse a vehicle number the built model does not depend on (a dispersion of it
        would change nothing), e.g. a part's mass under a ``[mass_properties]`` table. The
        number is moved by 1 % of itself (at least 0.01) up, or down if the vehicle refuses
        that; an integer by one."""
        rest = _split(path)[1]
        step = 1 if isinstance(value, int) else 0.01 * max(abs(value), 1.0)
        refusal = None
        for other in (value + step, value - step):
            try:
                changed = build_model(set_path(self.vehicle, rest, other))
            except (SpecError, ValueError) as exc:
                refusal = refusal or exc
                continue
            if not eqx.tree_equal(changed, self.nominal_model()):
                return
            hint = ""
            mass_field = any(k in rest for k in ("mass", "position", "inertia", "areal_density"))
            if self.vehicle.mass_properties is not None and mass_field:
                hint = (
                    "; the vehicle's [mass_properties] holds the measured totals and overrides "
                    "the parts' masses and positions: disperse vehicle.mass_properties.mass, "
                    ".cg or .inertia instead"
                )
            raise ValueError(
                f"parameter path {path!r}: the built model is the same with {other:g} as with "
                f"{value:g}, so dispersing it would change nothing{hint}"
            )
        raise ValueError(
            f"parameter path {path!r}: the vehicle refuses any other value than {value:g}: "
            f"{refusal}"
        )


def _split(path: str) -> tuple[str, str]:
    """``"vehicle.masses[0].mass"`` -> ``("vehicle", "masses[0].mass")``; ``"inputs[4]"`` ->
    ``("inputs", "[4]")``."""
    head = path.split(".")[0].split("[")[0]
    return head, path[len(head) :].lstrip(".")


class _Run:
    """The four parts of one run's scenario, set path by path (no ``Scenario`` rebuild)."""

    def __init__(self, scenario):
        self.vehicle, self.initial = scenario.vehicle, scenario.initial
        self.inputs, self.environment = scenario.inputs, scenario.environment
        self.trim = scenario.trim


class ChunkInputs:
    """The stacked inputs of a chunk: which parts vary per run, and their leaves.

    ``model``, ``env`` and ``schedule`` are stacked along a leading axis when ``batched``
    names them, else shared; ``x0`` is always (B, n_x).
    """

    def __init__(self, scenario: Scenario, values: dict, n_runs: int):
        heads = {_split(p)[0] for p in values}
        nominal = scenario.nominal_model()
        runs = [_Run(scenario) for _ in range(n_runs)]
        for path, column in values.items():
            head, rest = _split(path)
            for run, value in zip(runs, column, strict=True):
                setattr(run, head, set_path(getattr(run, head), rest, value))
        per_run_inputs = scenario.trim is not None and scenario.controller is None
        self.batched = frozenset(h for h in heads if h not in ("initial", "trim"))
        if per_run_inputs:
            self.batched |= {"inputs"}  # each run flies its own trim's inputs
        if "vehicle" in heads:
            built = {}  # runs with the same drawn vehicle (choices) share one build
            models = []
            for s in runs:
                key = repr(s.vehicle)
                if key not in built:
                    built[key] = build_model(s.vehicle)
                models.append(built[key])
            self.model = stack_models(models)
        else:
            models = [nominal] * n_runs
            self.model = nominal
        self.env = (
            stack_trees([s.environment.build() for s in runs], "environments")
            if "environment" in heads
            else scenario.environment.build()
        )
        n_u = nominal.n_inputs
        if scenario.trim is not None:
            self.x0, trim_inputs = _trimmed_starts(runs, models, scenario)
            for run, u in zip(runs, trim_inputs, strict=True):
                run.inputs = tuple(u)
        if scenario.controller is not None:
            self.schedule = None
        elif "inputs" in self.batched:
            rows = np.array([s.inputs for s in runs], dtype=float).reshape(n_runs, 1, n_u)
            if scenario.trim is None and not np.all(np.isfinite(rows)):  # (a failed trim: NaN)
                raise ValueError("dispersed inputs: a drawn value is not finite")
            base = InputSchedule([0.0], np.zeros((1, n_u)))  # its values: the rows below
            self.schedule = eqx.tree_at(  # the stack of B one-row schedules, built at once
                lambda sc: (sc.times, sc.values), base, (np.zeros((n_runs, 1)), rows)
            )
        else:
            inputs = cast("tuple[float, ...]", scenario.inputs)  # set without a trim
            self.schedule = InputSchedule([0.0], np.reshape(inputs, (1, n_u)))
        if scenario.trim is None:
            self.x0 = _initial_states([r.initial for r in runs], models, scenario)


def _trimmed_starts(runs, models, scenario):
    """``(B, n_x)`` trimmed states and ``(B, n_u)`` trim inputs: one ``TrimSetup.solve`` per
    distinct (model, steady air, trim) of the chunk; a run without a trim gets NaN."""
    solved = {}
    xs, us = [], []
    for run, model in zip(runs, models, strict=True):
        key = (id(model), repr(run.environment.steady()), run.trim)
        if key not in solved:
            env = scenario.steady_environment(run.environment)
            solved[key] = run.trim.solve(model, env)[0]
        if solved[key] is None:
            xs.append(np.full(model.n_states, np.nan))
            us.append(np.full(model.n_inputs, np.nan))
        else:
            xs.append(solved[key][0])
            us.append(solved[key][1])
    return np.stack(xs), np.stack(us)


def _initial_states(initials, models, scenario):
    """(B, n_x) initial states, ``InitialState.to_state`` of each run.

    Runs that share the base initial state (dispersed vehicles) share its rigid-body part
    and take the extra states of their own model; runs that share the nominal model and
    differ from the base only in position, Euler angles, velocity or rates take a vectorized
    path (one ``euler_to_quat`` over the batch instead of B calls, 3 ms each); the rest call
    ``to_state`` one by one.
    """
    nominal = scenario.nominal_model()
    base = scenario.initial
    x_base = np.asarray(base.to_state(nominal))
    if all(i is base for i in initials):
        if all(m is nominal for m in models):
            return np.tile(x_base, (len(initials), 1))
        rigid = x_base[: RIGID_BODY_LAYOUT.size]  # checked planar with the nominal model
        return np.stack([np.concatenate([rigid, base.extra_state(m)]) for m in models])
    simple = all(
        m is nominal and i.quaternion is None and i.extra == base.extra
        for i, m in zip(initials, models, strict=True)
    )
    if not simple or nominal.options.planar:
        return np.stack([np.asarray(i.to_state(m)) for i, m in zip(initials, models, strict=True)])
    lay = nominal.layout
    x0 = np.tile(x_base, (len(initials), 1))
    field = {k: np.array([getattr(i, k) for i in initials], dtype=float) for k in
             ("position_n", "euler", "velocity_b", "rates_b")}  # fmt: skip
    x0[:, lay.slice("p_n")] = field["position_n"]
    x0[:, lay.slice("q_nb")] = np.asarray(euler_to_quat(*field["euler"].T)).T
    x0[:, lay.slice("nu")] = np.hstack([field["velocity_b"], field["rates_b"]])
    return x0
