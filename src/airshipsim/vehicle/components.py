"""``[fins]``, ``[gondola]``, ``[[thrusters]]`` and ``[ballast]``: parts placed on the vehicle.

Each table validates its own numbers; ``mass.py`` turns them into masses, CGs and inertias.
Stations ``s`` are measured aft of the envelope nose along the hull axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.vehicle.fins import FIN_LAYOUTS, Fin, FinSet
from airshipsim.vehicle.parts import Box, EllipsoidBody
from airshipsim.vehicle.validation import (
    MAX_FINS,
    SpecError,
    as_choice,
    as_count,
    as_float,
    as_vector3,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from airshipsim.vehicle.envelope import Envelope

__all__ = ["Fins", "Gondola", "Thruster", "Rotor", "Ballast", "Actuators", "GONDOLA_SHAPES"]

GONDOLA_SHAPES = ("box", "ellipsoid")


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


def _one_mass(table: str, obj: Fins) -> None:
    """Exactly one of ``mass`` [kg] or ``areal_density`` [kg/m^2]."""
    if (obj.mass is None) == (obj.areal_density is None):
        raise SpecError(table, "mass", "give exactly one of mass [kg] or areal_density [kg/m^2]")
    key = "mass" if obj.mass is not None else "areal_density"
    _set(obj, key, as_float(table, key, getattr(obj, key), minimum=0.0))


@dataclass(frozen=True)
class Fins:
    """``[fins]``: identical trapezoidal fins spaced evenly around the hull tail.

    Attributes
    ----------
    root_chord, tip_chord : float
        Chords at the hull surface and at the tip [m].
    span : float
        Radial height from the hull surface to the tip [m].
    root_le_station : float
        Station of the root leading edge, aft of the nose [m].
    sweep_deg : float
        Leading-edge sweep [deg].
    layout : str
        ``"cruciform"`` (top, starboard, bottom, port) or ``"x"`` (rotated 45 deg).
    count : int
        Number of fins.
    mass : float, optional
        Mass of ONE fin [kg]; or ``areal_density`` [kg/m^2] of the fin plate.
    control_surface_fraction : float
        Chord fraction of the movable surface (elevator/rudder) [-], for the aerodynamics.
    added_mass_efficiency : float
        3-D efficiency ``eta_f`` of the strip-theory fin added mass [-] (seed 003).
    """

    root_chord: float
    tip_chord: float
    span: float
    root_le_station: float
    sweep_deg: float = 0.0
    layout: str = "cruciform"
    count: int = 4
    mass: float | None = None
    areal_density: float | None = None
    control_surface_fraction: float = 0.0
    added_mass_efficiency: float = 1.0

    def __post_init__(self) -> None:
        t = "fins"
        as_choice(t, "layout", self.layout, FIN_LAYOUTS)
        as_count(t, "count", self.count, 1, MAX_FINS)
        _one_mass(t, self)
        for key in ("control_surface_fraction", "added_mass_efficiency"):
            _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0))
        if self.control_surface_fraction > 1.0:
            raise SpecError(t, "control_surface_fraction", "must be between 0 and 1")
        _set(self, "sweep_deg", as_float(t, "sweep_deg", self.sweep_deg))
        if not -80.0 < self.sweep_deg < 80.0:
            raise SpecError(t, "sweep_deg", f"must be within (-80, 80) deg, got {self.sweep_deg}")
        try:
            self.fin_set()
        except SpecError as exc:
            raise SpecError(t, exc.key, exc.problem) from None

    def fin_set(self) -> FinSet:
        """The geometry object."""
        fin = Fin(
            self.root_chord,
            self.tip_chord,
            self.span,
            math.radians(self.sweep_deg),
            self.root_le_station,
        )
        return FinSet(fin, self.layout, self.count)

    def check_on_hull(self, envelope: Envelope) -> None:
        """Fins must sit on the hull: the root chord inside its length, not inside the hull."""
        hull = envelope.hull
        if hull is None:
            raise SpecError("fins", "root_le_station", "fins need an [envelope] with a shape")
        end = self.root_le_station + self.root_chord
        if self.root_le_station < 0.0 or end > hull.length + 1e-9:
            raise SpecError(
                "fins",
                "root_le_station",
                f"the root chord [{self.root_le_station:g}, {end:g}] m must lie on "
                f"the hull, stations 0 to {hull.length:g} m",
            )
        if self.span <= 0.0:
            raise SpecError("fins", "span", "fins inside the hull: span must be > 0")


@dataclass(frozen=True)
class Gondola:
    """``[gondola]``: a solid box or ellipsoid.

    Attributes
    ----------
    shape : str
        ``"box"`` or ``"ellipsoid"``.
    length, width, height : float
        Overall dimensions along x, y, z [m].
    position : (3,) centre of the gondola in the datum frame [m].
    mass : float
        Mass [kg], uniform solid.
    """

    length: float
    width: float
    height: float
    position: tuple
    mass: float
    shape: str = "box"

    def __post_init__(self) -> None:
        t = "gondola"
        as_choice(t, "shape", self.shape, GONDOLA_SHAPES)
        _set(self, "position", as_vector3(t, "position", self.position))
        _set(self, "mass", as_float(t, "mass", self.mass, minimum=0.0))
        for key in ("length", "width", "height"):
            _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0, strictly=True))

    def body(self) -> Box | EllipsoidBody:
        """The geometry object."""
        cls = Box if self.shape == "box" else EllipsoidBody
        return cls(self.length, self.width, self.height)


@dataclass(frozen=True)
class Thruster:
    """``[[thrusters]]``: a propulsor's mass and place and, with ``max_thrust``, its thrust.

    Attributes
    ----------
    name : str
    position : (3,) datum position [m].
    mass : float
        Mass [kg] (motor, propeller, mount), a point mass.
    direction : (3,) thrust direction at zero vectoring (body axes); default forward.
    max_thrust : float, optional
        Largest forward thrust [N]; without it (and without ``thrust_curve``) the thruster is
        only a mass. Input ``thrust_<name>`` is the thrust command [N].
    thrust_curve : ((command, thrust [N]), ...), optional
        A measured thrust map, piecewise linear in the command (throttle, PWM, rpm ...), held
        at its end values outside; the input ``thrust_<name>`` is then the command. Reverse
        thrust is its negative rows; ``max_thrust`` defaults to its largest thrust.
    reverse_gain : float
        A negative command gives ``reverse_gain * command`` (seed 001's fans are weaker in
        reverse), down to ``-reverse_gain * max_thrust``; 0 for a non-reversible propulsor.
    vector_axis : (3,) optional axis of the vectoring rotation (body axes); adds the input
        ``vector_<name>`` [rad].
    vector_limits_deg : (2,) vectoring range [deg].
    torque_ratio : float
        Propeller reaction torque per newton of thrust [m], about the thrust axis.
    spin : int
        +1 or -1: sense of the propeller rotation about the thrust direction.
    """

    name: str
    position: tuple
    mass: float = 0.0
    direction: tuple = (1.0, 0.0, 0.0)
    max_thrust: float | None = None
    thrust_curve: tuple | None = None
    reverse_gain: float = 1.0
    vector_axis: tuple | None = None
    vector_limits_deg: tuple = (-90.0, 90.0)
    torque_ratio: float = 0.0
    spin: int = 1

    def __post_init__(self) -> None:
        t = f"thrusters.{self.name}"
        _set(self, "position", as_vector3(t, "position", self.position))
        _set(self, "mass", as_float(t, "mass", self.mass, minimum=0.0))
        _set(self, "direction", _unit(t, "direction", self.direction))
        if self.max_thrust is not None:
            _set(self, "max_thrust", as_float(t, "max_thrust", self.max_thrust, minimum=0.0))
        if self.thrust_curve is not None:
            curve = (
                np.asarray(self.thrust_curve, dtype=float) if _is_table(self.thrust_curve) else None
            )
            if curve is None or curve.ndim != 2 or curve.shape[1] != 2 or curve.shape[0] < 2:
                raise SpecError(t, "thrust_curve", "must be rows [command, thrust] (at least two)")
            if not np.all(np.isfinite(curve)) or np.any(np.diff(curve[:, 0]) <= 0):
                raise SpecError(t, "thrust_curve", "commands must be finite and increasing")
            _set(self, "thrust_curve", tuple(map(tuple, curve.tolist())))
            if self.max_thrust is None:
                _set(self, "max_thrust", float(curve[:, 1].max()))
        _set(self, "reverse_gain", as_float(t, "reverse_gain", self.reverse_gain, minimum=0.0))
        if self.vector_axis is not None:
            _set(self, "vector_axis", _unit(t, "vector_axis", self.vector_axis))
        lo, hi = (as_float(t, "vector_limits_deg", v) for v in _pair(t, self.vector_limits_deg))
        if not lo <= hi:
            raise SpecError(t, "vector_limits_deg", f"need min <= max, got [{lo}, {hi}]")
        _set(self, "vector_limits_deg", (lo, hi))
        _set(self, "torque_ratio", as_float(t, "torque_ratio", self.torque_ratio))
        if self.spin not in (1, -1):
            raise SpecError(t, "spin", f"must be 1 or -1, got {self.spin!r}")


@dataclass(frozen=True)
class Rotor:
    """``[[rotors]]``: a rotor with thrust ``k_f w^2`` and reaction torque ``k_q w^2`` (seed 003).

    Attributes
    ----------
    name : str
    position : (3,) datum position of the rotor hub [m].
    axis : (3,) thrust direction (body axes), e.g. ``[0, 0, -1]`` for lift.
    k_f : thrust coefficient [N/(rad/s)^2]
    k_q : torque coefficient [N m/(rad/s)^2]
    spin : +1 or -1, sense of rotation about ``axis``
    max_speed : speed limit [rad/s]; input ``speed_<name>`` [rad/s]
    mass : point mass [kg]
    """

    name: str
    position: tuple
    k_f: float
    max_speed: float
    axis: tuple = (0.0, 0.0, -1.0)
    k_q: float = 0.0
    spin: int = 1
    mass: float = 0.0

    def __post_init__(self) -> None:
        t = f"rotors.{self.name}"
        _set(self, "position", as_vector3(t, "position", self.position))
        _set(self, "axis", _unit(t, "axis", self.axis))
        for key in ("k_f", "k_q", "mass"):
            _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0))
        _set(
            self, "max_speed", as_float(t, "max_speed", self.max_speed, minimum=0.0, strictly=True)
        )
        if self.spin not in (1, -1):
            raise SpecError(t, "spin", f"must be 1 or -1, got {self.spin!r}")


def _is_table(value: object) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def _unit(table: str, key: str, value: object) -> tuple[float, ...]:
    vector = as_vector3(table, key, value)
    norm = math.sqrt(sum(c * c for c in vector))
    if norm == 0.0:
        raise SpecError(table, key, "must not be the zero vector")
    return tuple(c / norm for c in vector)


def _pair(table: str, value: object) -> Sequence[object]:
    if not isinstance(value, tuple | list) or len(value) != 2:
        raise SpecError(table, "vector_limits_deg", f"must be [min, max], got {value!r}")
    return value


@dataclass(frozen=True)
class Ballast:
    """``[ballast]``: a point mass, given or sized for neutral buoyancy.

    Attributes
    ----------
    position : (3,) datum position [m].
    mass : float, optional
        Ballast mass [kg].
    neutral_altitude : float, optional
        Instead of ``mass``: size the ballast so that weight equals gross buoyancy at this
        geometric altitude (US 1976) [m]; an envelope too small for that is an error.
    """

    position: tuple
    mass: float | None = None
    neutral_altitude: float | None = None

    def __post_init__(self) -> None:
        t = "ballast"
        _set(self, "position", as_vector3(t, "position", self.position))
        if (self.mass is None) == (self.neutral_altitude is None):
            raise SpecError(t, "mass", "give exactly one of mass [kg] or neutral_altitude [m]")
        if self.mass is not None:
            _set(self, "mass", as_float(t, "mass", self.mass, minimum=0.0))
        else:
            h = as_float(t, "neutral_altitude", self.neutral_altitude, minimum=-2000.0)
            if h > 86000.0:
                raise SpecError(t, "neutral_altitude", f"must be <= 86000 m, got {h}")
            _set(self, "neutral_altitude", h)


@dataclass(frozen=True)
class Actuators:
    """``[actuators]``: first-order lags and rate limits of inputs, as extra states.

    The state ``actuator_<input>`` follows its command ``c`` as
    ``a_dot = clip((c - a) / tau, -rate, rate)``; the force models see ``a`` instead of ``c``.
    Actuator states start at 0 unless the initial state says otherwise.

    Attributes
    ----------
    time_constants : dict
        ``{input name: tau [s]}``, tau > 0.
    rate_limits : dict
        ``{input name: largest |a_dot| [input unit / s]}``; only for inputs with a time
        constant.
    """

    time_constants: dict
    rate_limits: dict | None = None

    def __post_init__(self) -> None:
        t = "actuators"
        if not isinstance(self.time_constants, dict) or not self.time_constants:
            raise SpecError(t, "time_constants", "must be a table {input = tau [s]}")
        taus = {
            k: as_float(t, f"time_constants.{k}", v, minimum=0.0, strictly=True)
            for k, v in self.time_constants.items()
        }
        rates = dict(self.rate_limits or {})
        for k, v in rates.items():
            if k not in taus:
                raise SpecError(t, f"rate_limits.{k}", "needs a time constant for the same input")
            rates[k] = as_float(t, f"rate_limits.{k}", v, minimum=0.0, strictly=True)
        _set(self, "time_constants", taus)
        _set(self, "rate_limits", rates)
