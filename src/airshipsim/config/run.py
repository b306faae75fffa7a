"""Scenario files (TOML): vehicle, environment, initial state, inputs or controller, duration
and outputs of one simulation, for ``airshipsim simulate SCENARIO.toml`` (docs/cli.md).

Example::

    vehicle = "uett"            # preset name, or a vehicle file relative to this file
    duration = 30.0             # [s]
    dt = 0.01                   # [s]
    method = "rk4"

    [environment]
    density = 1.225             # [kg/m^3] constant; omit for the US 1976 atmosphere
    gravity = 9.8               # [m/s^2]; omit for standard gravity
    wind = [0.0, 0.0, 0.0]      # steady wind, NED [m/s]
    gust = { amplitude = 2.0, length = 25.0, direction = [-1.0, 1.0, 0.0], shape = "full",
             start = [40.0, 0.0, 0.0] }
    turbulence = { seed = 1, length = 2000.0, altitude = 67.0, severity = "light" }

    [initial]                   # either a state ...
    altitude = 67.0             # [m]
    euler_deg = [0.0, 0.0, 0.0]
    velocity_b = [8.3, 0.0, 0.0]
    rates_b = [0.0, 0.0, 0.0]
    # ... or a trim in the steady air (no gust, no turbulence):
    # trim = { kind = "level", airspeed = 8.3 }

    [inputs]                    # zero-order-hold schedule, one list per input named
    times = [0.0, 1.0, 3.0]
    surface_starboard = [0.0, 0.087, 0.0]

    [[controller]]              # or PID holds added to the trim (or constant) inputs
    type = "velocity_hold"      # velocity_hold | heading_hold | altitude_hold
    inputs = ["thrust_port", "thrust_starboard"]
    reference = 8.3             # [m/s], [rad] or [m]
    pid = { kp = 2.0, ki = 0.2 }

    [output]
    path = "run.parquet"        # .parquet or .csv, relative to this file
    plot = "run.png"            # time histories
    view = "run_3d.png"         # 3-D path with attitude glyphs
    gif = "run.gif"             # animation
    html = "run.html"           # interactive animation (plotly)

Every error is a ``ScenarioError`` that names the file, the table and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from airshipsim.sim.simulate import METHODS

__all__ = ["Scenario", "ScenarioError", "load_scenario", "run_scenario"]

_TOP = {
    "vehicle",
    "duration",
    "dt",
    "method",
    "environment",
    "initial",
    "inputs",
    "controller",
    "output",
    "save_every",
}
_HOLDS = ("velocity_hold", "heading_hold", "altitude_hold")
_OUTPUTS = ("path", "plot", "view", "gif", "html")


class ScenarioError(ValueError):
    """A scenario file that cannot be read or built; the message names file, table and key."""


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario: what ``simulate`` needs and where to write (absolute paths)."""

    name: str
    model: object
    env: object
    initial: object
    inputs: object
    controller: object
    duration: float
    dt: float
    method: str
    save_every: int
    outputs: dict


def _number(table, key, where, default=None, positive=False):
    value = table.get(key, default)
    if value is None:
        raise ScenarioError(f"{where}: missing key {key!r}")
    if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
        raise ScenarioError(f"{where}.{key}: expected a number, got {value!r}")
    if positive and not value > 0:
        raise ScenarioError(f"{where}.{key}: must be > 0, got {value}")
    return float(value)


def _vector(table, key, where, default):
    value = table.get(key, default)
    try:
        out = np.asarray(value, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}.{key}: expected 3 numbers, got {value!r}") from None
    if not np.all(np.isfinite(out)):
        raise ScenarioError(f"{where}.{key}: must be finite, got {value!r}")
    return out


def _table(data, key, where):
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: [{key}] must be a table")
    return value


def _environment(data, where):
    """``(environment, steady environment)``: the second without gust and turbulence, for a
    trimmed start (the trim flies the steady air; the run then meets the gusts)."""
    import airshipsim as asim

    t = _table(data, "environment", where)
    w = f"{where} [environment]"
    unknown = set(t) - {"density", "gravity", "wind", "gust", "turbulence"}
    if unknown:
        raise ScenarioError(f"{w}: unknown keys {sorted(unknown)}")
    atmosphere = (
        asim.ConstantDensityAtmosphere(_number(t, "density", w, positive=True))
        if "density" in t
        else asim.StandardAtmosphere()
    )
    gravity = asim.ConstantGravity(_number(t, "gravity", w)) if "gravity" in t else None
    winds = [asim.SteadyWind(list(_vector(t, "wind", w, (0.0, 0.0, 0.0))))]
    try:
        if "gust" in t:
            winds.append(asim.DiscreteGust(**_table(t, "gust", w)))
        if "turbulence" in t:
            winds.append(_turbulence(dict(_table(t, "turbulence", w))))
    except ScenarioError:
        raise
    except (TypeError, ValueError) as exc:
        raise ScenarioError(f"{w}: {exc}") from None
    kwargs = {"atmosphere": atmosphere}
    if gravity is not None:
        kwargs["gravity"] = gravity
    wind = winds[0] if len(winds) == 1 else asim.SumWind(winds)
    return asim.Environment(wind=wind, **kwargs), asim.Environment(wind=winds[0], **kwargs)


def _turbulence(table):
    """``DrydenTurbulence.sample(**table)``; ``offset`` [m] (where along the field the run
    starts, as in sweep files) becomes the field's origin ``-offset e``."""
    import airshipsim as asim

    seed = table.get("seed")
    if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool)):
        raise ValueError(f"turbulence.seed: must be an integer, got {seed!r}")
    for key in ("length", "altitude", "heading_deg", "offset"):
        value = table.get(key, 0.0)
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not number or not math.isfinite(value):
            raise ValueError(f"turbulence.{key}: must be a finite number, got {value!r}")
    offset = table.pop("offset", None)
    if offset is not None:
        if "origin" in table:
            raise ValueError("give the turbulence an offset or an origin, not both")
        table["origin"] = asim.DrydenTurbulence.origin_at(offset, table.get("heading_deg", 0.0))
    return asim.DrydenTurbulence.sample(**table)


def _initial(data, model, steady_env, where):
    import airshipsim as asim

    t = _table(data, "initial", where)
    w = f"{where} [initial]"
    if "trim" in t:
        if len(t) > 1:
            raise ScenarioError(
                f"{w}: give a trim or a state, not both ({sorted(set(t) - {'trim'})})"
            )
        spec = dict(t["trim"]) if isinstance(t["trim"], dict) else None
        if spec is None:
            raise ScenarioError(f"{w}.trim: must be a table, e.g. {{ kind = 'level' }}")
        kind = spec.pop("kind", "level")
        try:
            op = asim.trim(model, kind, env=steady_env, **spec)  # TrimError: the caller's
        except TypeError as exc:
            raise ScenarioError(f"{w}.trim: {exc}") from None
        return op.initial_state(model), np.asarray(op.u)
    unknown = set(t) - {"altitude", "position_n", "euler_deg", "velocity_b", "rates_b"}
    if unknown:
        raise ScenarioError(f"{w}: unknown keys {sorted(unknown)}")
    if "altitude" in t and "position_n" in t:
        raise ScenarioError(f"{w}: give altitude or position_n, not both")
    position = _vector(t, "position_n", w, (0.0, 0.0, -_number(t, "altitude", w, 0.0)))
    initial = asim.InitialState(
        position_n=tuple(position),
        euler=tuple(np.deg2rad(_vector(t, "euler_deg", w, (0.0, 0.0, 0.0)))),
        velocity_b=tuple(_vector(t, "velocity_b", w, (0.0, 0.0, 0.0))),
        rates_b=tuple(_vector(t, "rates_b", w, (0.0, 0.0, 0.0))),
    )
    return initial, np.zeros(model.n_inputs)


def _numbers(value, where):
    """``value`` (a number or a list of them) as a 1-D float array, or a ScenarioError."""
    try:
        return np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError(
            f"{where}: must be a number or a list of numbers, got {value!r}"
        ) from None


def _schedule(data, model, u0, where):
    import airshipsim as asim

    t = _table(data, "inputs", where)
    w = f"{where} [inputs]"
    if not t:
        return u0
    unknown = set(t) - {"times", *model.input_names}
    if unknown:
        raise ScenarioError(
            f"{w}: unknown inputs {sorted(unknown)}; {model.name} has {list(model.input_names)}"
        )
    times = _numbers(t.get("times", [0.0]), f"{w}.times")
    values = np.tile(u0, (times.size, 1))
    for name in model.input_names:
        if name in t:
            column = _numbers(t[name], f"{w}.{name}")
            if column.size not in (1, times.size):
                raise ScenarioError(f"{w}.{name}: {column.size} values for {times.size} times")
            values[:, model.input_names.index(name)] = column
    try:
        return asim.InputSchedule(times, values)
    except ValueError as exc:
        raise ScenarioError(f"{w}: {exc}") from None


def _controller(data, model, env, u0, dt, where):
    import airshipsim as asim

    entries = data.get("controller", [])
    if not entries:
        return None
    if not isinstance(entries, list):
        raise ScenarioError(f"{where}: write the controller as [[controller]] tables")
    holds = []
    for k, entry in enumerate(entries):
        w = f"{where} [[controller]] {k + 1}"
        if not isinstance(entry, dict):
            raise ScenarioError(f"{w}: must be a table, got {entry!r}")
        unknown = set(entry) - {"type", "inputs", "reference", "pid"}
        if unknown:
            raise ScenarioError(f"{w}: unknown keys {sorted(unknown)}")
        kind = entry.get("type")
        if kind not in _HOLDS:
            raise ScenarioError(f"{w}.type: must be one of {_HOLDS}, got {kind!r}")
        cls = {
            "velocity_hold": asim.VelocityHold,
            "heading_hold": asim.HeadingHold,
            "altitude_hold": asim.AltitudeHold,
        }[kind]
        extra = {"env": env} if kind == "velocity_hold" else {}
        if not isinstance(entry.get("pid", {}), dict):
            raise ScenarioError(f"{w}.pid: must be a table, e.g. {{ kp = 1.0 }}")
        try:
            pid = asim.PID(**entry.get("pid", {}))
            holds.append(
                cls(model, pid, entry["inputs"], _number(entry, "reference", w), dt=dt, **extra)
            )
        except ScenarioError:
            raise
        except KeyError as exc:
            raise ScenarioError(f"{w}: missing key {exc}") from None
        except (TypeError, ValueError) as exc:
            raise ScenarioError(f"{w}: {exc}") from None
    return asim.Autopilot(holds, u0)


def load_scenario(path) -> Scenario:
    """Read and build a scenario file (raises ``ScenarioError``, ``VehicleFileError``,
    ``SpecError`` or ``TrimError``, each naming what is wrong)."""
    import airshipsim as asim

    path = Path(path)
    where = str(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(f"{where}: no such file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{where}: invalid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ScenarioError(f"{where}: cannot read: {exc.strerror}") from None
    unknown = set(data) - _TOP
    if unknown:
        raise ScenarioError(f"{where}: unknown keys {sorted(unknown)}")
    if not isinstance(data.get("vehicle"), str):
        raise ScenarioError(f"{where}: 'vehicle' must name a preset or a vehicle file")
    model = asim.build_model(asim.load_vehicle(data["vehicle"], base=path.parent))
    duration = _number(data, "duration", where, positive=True)
    dt = _number(data, "dt", where, 0.01, positive=True)
    env, steady_env = _environment(data, where)
    initial, u0 = _initial(data, model, steady_env, where)
    inputs = _schedule(data, model, u0, where)
    controller = _controller(data, model, env, u0, dt, where)
    if controller is not None and "inputs" in data:
        raise ScenarioError(f"{where}: give [inputs] or [[controller]], not both")
    out = _table(data, "output", where)
    bad = set(out) - set(_OUTPUTS)
    if bad:
        raise ScenarioError(f"{where} [output]: unknown keys {sorted(bad)}; use {_OUTPUTS}")
    outputs = {k: path.parent / str(v) for k, v in out.items()}
    method = data.get("method", "rk4")
    if method not in METHODS:
        raise ScenarioError(f"{where}.method: must be one of {METHODS}, got {method!r}")
    save_every = data.get("save_every", 1)
    if isinstance(save_every, bool) or not isinstance(save_every, int) or save_every < 1:
        raise ScenarioError(f"{where}.save_every: expected an integer >= 1, got {save_every!r}")
    return Scenario(
        path.stem,
        model,
        env,
        initial,
        inputs,
        controller,
        duration,
        dt,
        method,
        save_every,
        outputs,
    )


def run_scenario(scenario: Scenario, progress=None):
    """Simulate a loaded scenario; returns the ``Trajectory`` (outputs are not written)."""
    import airshipsim as asim

    kwargs = (
        {"controller": scenario.controller}
        if scenario.controller is not None
        else {"inputs": scenario.inputs}
    )
    return asim.simulate(
        scenario.model,
        scenario.duration,
        scenario.dt,
        initial=scenario.initial,
        env=scenario.env,
        method=scenario.method,
        save_every=scenario.save_every,
        progress=progress,
        **kwargs,
    )
