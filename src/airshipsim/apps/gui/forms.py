"""Form values of the GUI to public-API objects, with messages that name the field.

Everything the page sends is text or a number that may be missing; each ``parse_*`` function
checks its fields and raises ``FormError`` naming the field, the value and what is allowed,
so the page can show it. Nothing here computes physics: it only builds ``VehicleSpec``,
``Environment``, ``InitialState``, ``InputSchedule`` and controllers through the public API.
Degrees appear only here, at the boundary, with a ``_deg`` suffix (docs/conventions.md).
"""

from __future__ import annotations

import base64
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal, cast, overload

import numpy as np

if TYPE_CHECKING:
    from airshipsim.control import Autopilot
    from airshipsim.control.autopilots import Hold
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment
    from airshipsim.environment.wind import Wind
    from airshipsim.io.c3d import MarkerSet
    from airshipsim.io.records import ColumnMap
    from airshipsim.sim.inputs import InitialState, InputSchedule
    from airshipsim.vehicle import VehicleSpec

__all__ = [
    "FormError",
    "number",
    "vehicle_text",
    "key_parameters",
    "edited_spec",
    "parse_environment",
    "parse_initial",
    "parse_schedule",
    "parse_gains",
    "parse_autopilot",
    "parse_column_map",
    "parse_markers",
    "decode_upload",
]

# Scalar fields offered for editing, per part (the rest stays editable in the file itself).
_PART_FIELDS = {"masses": ("mass",), "thrusters": ("max_thrust",)}


class FormError(ValueError):
    """A form field holds a value the GUI cannot use; the message names the field, and
    ``row`` the table row at fault (from 0), if any."""

    def __init__(self, message: str, row: int | None = None) -> None:
        super().__init__(message)
        self.row = row


@overload
def number(
    value: str | float | None,
    field: str,
    *,
    low: float = ...,
    high: float = ...,
    low_open: bool = ...,
    allow_none: Literal[False] = ...,
) -> float: ...
@overload
def number(
    value: str | float | None,
    field: str,
    *,
    low: float = ...,
    high: float = ...,
    low_open: bool = ...,
    allow_none: bool,
) -> float | None: ...
def number(
    value: str | float | None,
    field: str,
    *,
    low: float = -math.inf,
    high: float = math.inf,
    low_open: bool = False,
    allow_none: bool = False,
) -> float | None:
    """``value`` as a finite float in ``[low, high]`` (``(low, high]`` with ``low_open``)."""
    if value is None or (isinstance(value, str) and not value.strip()):
        if allow_none:
            return None
        raise FormError(f"{field}: a number is required")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise FormError(f"{field}: {value!r} is not a number") from None
    if not math.isfinite(x):
        raise FormError(f"{field}: {value!r} is not a finite number")
    below = x <= low if low_open else x < low
    if below or x > high:
        left = "(" if low_open else "["
        raise FormError(f"{field}: {x:g} is outside {left}{low:g}, {high:g}]")
    return x


def decode_upload(contents: str, filename: str | None) -> bytes:
    """Bytes of a ``dcc.Upload`` payload (``data:<type>;base64,<data>``)."""
    if not contents or "," not in contents:
        raise FormError(f"upload {filename!r}: empty or unreadable file")
    return base64.b64decode(contents.split(",", 1)[1])


def vehicle_text(preset: str | None, upload: str | None, filename: str | None) -> str:
    """Vehicle TOML text of an uploaded file, else of the chosen preset."""
    from airshipsim.vehicle import dump_vehicle, load_vehicle, preset_names

    if upload:
        try:
            return decode_upload(upload, filename).decode("utf-8")
        except UnicodeDecodeError:
            raise FormError(f"vehicle file {filename!r}: not UTF-8 text") from None
    if not preset:
        raise FormError("vehicle: choose a preset or upload a vehicle TOML file")
    if preset not in preset_names():
        names = preset_names()
        raise FormError(f"vehicle: no preset {str(preset)[:80]!r}; the presets are {names}")
    return dump_vehicle(load_vehicle(preset))


def load_spec(text: str, source: str = "vehicle file") -> VehicleSpec:
    """``load_vehicle_text`` and ``check_vehicle`` with their errors as ``FormError``.

    A vehicle in the page has no folder on the server: one that names a file (a ``table``
    aerodynamic model) is refused, so that a page cannot make the server read its files."""
    import tempfile

    from airshipsim.build import check_vehicle
    from airshipsim.vehicle import VehicleFileError, load_vehicle_text

    try:
        with tempfile.TemporaryDirectory() as nowhere:
            spec = load_vehicle_text(text, source=source, folder=nowhere)
        named = [a for a in spec.aerodynamics if getattr(a, "model", None) in ("table", "jsbsim")]
        if named:
            raise FormError(
                f"{source}: [aerodynamics] parameters.file: a vehicle in the GUI cannot name "
                "other files; run a vehicle with a coefficient table from the CLI"
            )
        check_vehicle(spec, source=source)
    except VehicleFileError as exc:
        raise FormError(str(exc)) from None
    return spec


def key_parameters(spec: VehicleSpec) -> list[dict]:
    """Editable rows ``{"parameter": path, "value": float}`` of the main numbers of ``spec``:
    envelope volume, element masses, thruster limits and aerodynamic coefficients."""
    from airshipsim.analysis.estimation import get_path

    paths = []
    if spec.envelope is not None and getattr(spec.envelope, "volume", None) is not None:
        paths.append("envelope.volume")
    for part, fields in _PART_FIELDS.items():
        for i, item in enumerate(getattr(spec, part)):
            paths += [f"{part}[{i}].{f}" for f in fields if hasattr(item, f)]
    for i, aero in enumerate(spec.aerodynamics):
        parameters = getattr(aero, "parameters", None)
        if isinstance(parameters, dict):
            paths += [
                f"aerodynamics[{i}].parameters.{k}"
                for k, v in parameters.items()
                if isinstance(v, int | float) and not isinstance(v, bool)
            ]
    return [{"parameter": p, "value": float(get_path(spec, p))} for p in paths]


def edited_spec(text: str, rows: list[dict] | None) -> VehicleSpec:
    """The vehicle of ``text`` with the table's edited values, validated as a vehicle file.

    The edited description is written back to TOML and loaded again, so every check of a
    vehicle file (masses, inertia, buoyancy) applies to the edit, with its message.
    """
    from airshipsim.analysis.estimation import set_path
    from airshipsim.build import check_vehicle
    from airshipsim.vehicle import VehicleFileError, dump_vehicle

    spec = load_spec(text)
    for row in rows or []:
        # text, or None from a cleared cell (set_path then fails and it is reported)
        path = cast(str, row.get("parameter"))
        value = number(row.get("value"), path)
        try:
            spec = set_path(spec, path, value)
        except (ValueError, TypeError) as exc:
            raise FormError(f"{path}: {exc}") from None
    try:
        check_vehicle(spec, source="edited vehicle")
    except VehicleFileError as exc:
        raise FormError(str(exc)) from None
    return load_spec(dump_vehicle(spec), source="edited vehicle")


def _vector(values: Sequence[str | float | None], field: str, n: int = 3) -> list[float]:
    return [number(v, f"{field}[{i}]") for i, v in enumerate(values[:n])]


def parse_environment(
    f: dict, *, altitude: float, duration: float, heading_deg: float = 0.0
) -> Environment:
    """``Environment`` from the environment form ``f`` (US 1976, standard gravity).

    Keys: ``wind_n, wind_e, wind_d`` [m/s]; ``gust`` (bool), ``gust_amplitude`` [m/s],
    ``gust_length`` [m], ``gust_direction_{n,e,d}``, ``gust_start_n`` [m]; ``dryden``
    (bool), ``dryden_severity``, ``dryden_seed`` (int), ``dryden_speed`` [m/s] (the
    distance the frozen field must cover is ``speed * duration``). The Dryden field varies
    along ``heading_deg`` [deg] (the initial heading: the MIL model is one-dimensional, along
    the flight path), so a run at any heading flies through it.
    """
    from airshipsim.environment import (
        DiscreteGust,
        DrydenTurbulence,
        Environment,
        SteadyWind,
        SumWind,
    )

    winds: list[Wind] = [
        SteadyWind(_vector([f.get(k) for k in ("wind_n", "wind_e", "wind_d")], "wind"))
    ]
    if f.get("gust"):
        direction = _vector([f.get(f"gust_direction_{k}") for k in "ned"], "gust direction")
        if not any(direction):
            raise FormError("gust direction: must not be the zero vector")
        winds.append(
            DiscreteGust(
                number(f.get("gust_amplitude"), "gust amplitude [m/s]"),
                number(f.get("gust_length"), "gust build-up length [m]", low=0.0, low_open=True),
                direction,
                start=(number(f.get("gust_start_n"), "gust front at north [m]"), 0.0, 0.0),
            )
        )
    if f.get("dryden"):
        seed = number(f.get("dryden_seed"), "turbulence seed", low=0)
        if seed != int(seed):
            raise FormError(f"turbulence seed: {seed:g} is not a whole number")
        speed = number(f.get("dryden_speed"), "flight speed through the field [m/s]", low=0.0)
        try:
            winds.append(
                DrydenTurbulence.sample(
                    int(seed),
                    length=max(speed * duration, 1.0),
                    altitude=max(altitude, 1.0),
                    severity=f.get("dryden_severity") or "moderate",
                    heading_deg=heading_deg,
                )
            )
        except ValueError as exc:
            raise FormError(f"turbulence: {exc}") from None
    wind = winds[0] if len(winds) == 1 else SumWind(winds)
    return Environment(wind=wind)


def parse_initial(f: dict) -> InitialState:
    """``InitialState`` from altitude [m], speed u [m/s], roll/pitch/heading [deg]."""
    from airshipsim.sim.inputs import InitialState

    altitude = number(f.get("altitude"), "initial altitude [m]", low=0.0, high=80_000.0)
    euler_deg = [
        number(f.get("roll_deg"), "roll [deg]", low=-180, high=180),
        number(f.get("pitch_deg"), "pitch [deg]", low=-90, high=90),
        number(f.get("heading_deg"), "heading [deg]", low=-360, high=360),
    ]
    speed = number(f.get("speed"), "initial speed u [m/s]", low=-200, high=200)
    return InitialState(
        position_n=(0.0, 0.0, -altitude),
        euler=tuple(np.deg2rad(euler_deg)),
        velocity_b=(speed, 0.0, 0.0),
    )


def parse_schedule(rows: list[dict] | None, input_names: Sequence[str]) -> InputSchedule | None:
    """``InputSchedule`` from table rows ``{"time": t, name: value, ...}`` (None: no inputs)."""
    from airshipsim.sim.inputs import InputSchedule

    if not input_names:
        return None
    filled = [
        (i, r)
        for i, r in enumerate(rows or [])
        if any(str(v).strip() for v in r.values() if v is not None)
    ]
    if not filled:
        return None
    times, values = [], []
    for i, r in filled:
        try:
            times.append(number(r.get("time"), f"input table row {i + 1}: time [s]", low=0.0))
            values.append(
                [number(r.get(n, 0.0) or 0.0, f"input table row {i + 1}: {n}") for n in input_names]
            )
        except FormError as exc:
            raise FormError(str(exc), row=i) from None
    try:
        return InputSchedule(times, values)
    except ValueError as exc:
        raise FormError(f"input table: {exc}") from None


def parse_gains(text: str | None, input_names: Sequence[str], field: str) -> dict:
    """``"thrust_left: 1, thrust_right: -1"`` (or bare names, gain 1) to ``{name: gain}``."""
    gains = {}
    for item in (text or "").split(","):
        if not item.strip():
            continue
        name, _, gain = item.partition(":")
        name = name.strip()
        if name not in input_names:
            raise FormError(f"{field}: no input {name!r}; the vehicle has {list(input_names)}")
        gains[name] = number(gain if gain.strip() else 1.0, f"{field}: gain of {name}")
    if not gains:
        raise FormError(f"{field}: name at least one input, e.g. '{input_names[0]}: 1'")
    return gains


def parse_autopilot(f: dict, model: Model, env: Environment, dt: float) -> Autopilot | None:
    """``Autopilot`` of the enabled holds in form ``f``; ``None`` if none is enabled.

    Each hold ``velocity``, ``heading``, ``altitude`` has keys ``<hold>`` (bool),
    ``<hold>_reference`` ([m/s], [deg], [m]), ``<hold>_kp``, ``<hold>_ki``, ``<hold>_kd`` and
    ``<hold>_inputs`` (``parse_gains``). The PID output is the input command before the
    gains; the autopilot runs at the simulation step ``dt`` around zero trim inputs.
    """
    from airshipsim.control import PID, AltitudeHold, Autopilot, HeadingHold, VelocityHold

    names = model.input_names
    holds: list[Hold] = []
    for hold, unit in (("velocity", "m/s"), ("heading", "deg"), ("altitude", "m")):
        if not f.get(hold):
            continue
        if not names:
            raise FormError(f"{hold} hold: the vehicle has no inputs to drive")
        ref = number(f.get(f"{hold}_reference"), f"{hold} hold reference [{unit}]")
        gains = [number(f.get(f"{hold}_{k}"), f"{hold} hold {k}") for k in ("kp", "ki", "kd")]
        pid = PID(*gains)  # type: ignore[arg-type]  # kp, ki, kd: three, not any number
        inputs = parse_gains(f.get(f"{hold}_inputs"), names, f"{hold} hold inputs")
        if hold == "velocity":
            holds.append(VelocityHold(model, pid, inputs, ref, env=env, dt=dt))
        elif hold == "heading":
            holds.append(HeadingHold(model, pid, inputs, math.radians(ref), dt=dt))
        else:
            # mypy gives AltitudeHold a dataclass __init__; equinox gives it Hold's
            holds.append(AltitudeHold(model, pid, inputs, ref, dt=dt))  # type: ignore[misc, call-arg, arg-type]
    if not holds:
        return None
    return Autopilot(holds, np.zeros(len(names)), dt=dt)


def _pairs(text: str | None, field: str) -> dict:
    out = {}
    for n, line in enumerate((text or "").splitlines(), start=1):
        if not line.strip() or line.strip().startswith("#"):
            continue
        key, sep, value = line.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise FormError(f"{field} line {n}: {line.strip()!r} is not 'channel = column'")
        out[key.strip()] = value.strip()
    return out


def parse_column_map(
    columns: str | None,
    units: str | None,
    frame: str | None,
    time: str | None,
    rate: str | float | None,
) -> ColumnMap:
    """``ColumnMap`` from ``channel = column`` lines, ``channel = unit`` lines, the frame,
    and the time column or (with an empty time column) the sample rate [Hz]."""
    from airshipsim.io.records import ColumnMap

    time = (time or "").strip() or None
    sample_rate = None if time else number(rate, "sample rate [Hz]", low=0.0, low_open=True)
    try:
        return ColumnMap(
            columns=_pairs(columns, "column map"),
            units=_pairs(units, "units"),
            frame=frame or "ned",
            time=time,
            sample_rate=sample_rate,
        )
    except ValueError as exc:
        raise FormError(str(exc)) from None


def parse_markers(text: str | None) -> MarkerSet:
    """``MarkerSet`` from lines ``label x y z`` (body axes FRD [m])."""
    from airshipsim.io.c3d import MarkerSet

    labels, positions = [], []
    for n, line in enumerate((text or "").splitlines(), start=1):
        parts = line.split()
        if not parts:
            continue
        if len(parts) != 4:
            raise FormError(f"markers line {n}: {line.strip()!r} is not 'label x y z'")
        labels.append(parts[0])
        positions.append([number(p, f"markers line {n}") for p in parts[1:]])
    try:
        return MarkerSet(tuple(labels), tuple(map(tuple, positions)))
    except ValueError as exc:
        raise FormError(str(exc)) from None
