"""``[envelope]`` and ``[gas]``: the lifting volume, its shape and its gas.

The envelope is given either by its shape (volume, centre of volume, surface, inertias and
added mass then follow from the geometry) or, as in the foundation, by an explicit volume and
centre. The hull axis lies along the datum x axis; ``nose`` is the datum position of the nose
tip, so the axis point at station ``s`` (aft of the nose) is ``nose - (s, 0, 0)``.

Gas bookkeeping (docs/conventions.md): buoyancy is gross, ``B = rho_air(h) g V``, and the lifting
gas is part of the vehicle's mass, fixed once the envelope is filled (a sealed envelope of
fixed volume).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, cast

import numpy as np

from airshipsim.vehicle.hulls import DoubleEllipsoid, Ellipsoid, ProlateSpheroid, Sphere
from airshipsim.vehicle.profiles import ProfileHull, standard_hull
from airshipsim.vehicle.validation import (
    SpecError,
    as_choice,
    as_float,
    as_matrix,
    as_vector3,
    check_inertia,
)

if TYPE_CHECKING:
    from jaxtyping import Float

    from airshipsim.vehicle.hull_base import AxisymmetricHull

__all__ = ["Envelope", "Gas", "SHAPES", "GASES", "MOLAR_MASS", "gas_density"]

SHAPES = ("sphere", "prolate_spheroid", "ellipsoid", "double_ellipsoid", "profile", "gnvr", "npl")
GASES = ("helium", "hydrogen", "air", "none")
# Molar masses [kg/mol]: IUPAC standard atomic weights; dry air as in US 1976 (M0).
MOLAR_MASS = {"helium": 4.002602e-3, "hydrogen": 2.01588e-3, "air": 28.9644e-3}
R_STAR = 8.31432  # universal gas constant as in US 1976 [J/(mol K)]

_SHAPE_KEYS = {
    "sphere": ("diameter",),
    "prolate_spheroid": ("length", "diameter"),
    "ellipsoid": ("semi_axes",),
    "double_ellipsoid": ("fore_length", "aft_length", "radius"),
    "profile": ("stations", "radii"),
    "gnvr": ("length",),
    "npl": ("length",),
}
_ALL_SHAPE_KEYS = {k for keys in _SHAPE_KEYS.values() for k in keys}


def gas_density(species: str, pressure: float, temperature: float, purity: float = 1.0) -> float:
    """Ideal-gas density [kg/m^3] of a lifting gas mixed with air.

    Parameters
    ----------
    species : str
        ``"helium"``, ``"hydrogen"`` or ``"air"``.
    pressure : float
        Gas pressure [Pa].
    temperature : float
        Gas temperature [K].
    purity : float
        Mole fraction of the lifting gas; the rest is air [-].
    """
    molar = purity * MOLAR_MASS[species] + (1.0 - purity) * MOLAR_MASS["air"]
    return pressure * molar / (R_STAR * temperature)


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class Gas:
    """``[gas]``: the lifting gas from its fill condition (ideal gas, sealed afterwards).

    Attributes
    ----------
    species : str
        ``"helium"`` or ``"hydrogen"``.
    purity : float
        Mole fraction of lifting gas, the rest air, in (0, 1].
    altitude : float
        Geometric altitude of the fill (US 1976 ambient) [m].
    superpressure : float
        Gas pressure above ambient at the fill [Pa].
    superheat : float
        Gas temperature above ambient at the fill [K].
    """

    species: str = "helium"
    purity: float = 1.0
    altitude: float = 0.0
    superpressure: float = 0.0
    superheat: float = 0.0

    def __post_init__(self) -> None:
        as_choice("gas", "species", self.species, ("helium", "hydrogen"))
        _set(self, "purity", as_float("gas", "purity", self.purity, minimum=0.0, strictly=True))
        if self.purity > 1.0:
            raise SpecError("gas", "purity", f"must be <= 1, got {self.purity}")
        from airshipsim.environment.atmosphere import MAX_ALTITUDE, MIN_ALTITUDE

        altitude = as_float("gas", "altitude", self.altitude, minimum=MIN_ALTITUDE)
        if altitude > MAX_ALTITUDE:
            raise SpecError(
                "gas", "altitude", f"must be <= {MAX_ALTITUDE:g} m (US 1976), got {altitude:g}"
            )
        _set(self, "altitude", altitude)
        _set(self, "superpressure", as_float("gas", "superpressure", self.superpressure))
        _set(self, "superheat", as_float("gas", "superheat", self.superheat))

    def density(self) -> float:
        """Gas density at the fill condition [kg/m^3]."""
        from airshipsim.environment.atmosphere import isa

        air = isa(self.altitude)
        pressure = float(air.pressure) + self.superpressure
        temperature = float(air.temperature) + self.superheat
        if pressure <= 0:
            raise SpecError(
                "gas", "superpressure", f"gives a gas pressure of {pressure:g} Pa; it must be > 0"
            )
        if temperature <= 0:
            raise SpecError(
                "gas", "superheat", f"gives a gas temperature of {temperature:g} K; it must be > 0"
            )
        return gas_density(self.species, pressure, temperature, self.purity)


@dataclass(frozen=True)
class Envelope:
    """``[envelope]``: the gas-filled volume that gives buoyancy.

    Attributes
    ----------
    shape : str, optional
        One of ``SHAPES``; without it ``volume`` and ``centre`` are given directly.
    diameter, length, semi_axes, fore_length, aft_length, radius, stations, radii
        Shape parameters [m]: sphere (diameter), prolate_spheroid (length, diameter),
        ellipsoid (semi_axes a, b, c along x, y, z), double_ellipsoid (fore_length,
        aft_length, radius), profile (stations aft of the nose, radii), gnvr / npl (length).
    nose : (3,) datum position of the nose tip [m]; default puts the centre of volume at the
        datum origin.
    volume : float
        Envelope volume [m^3], only without ``shape``.
    centre : (3,) centre of volume (= centre of buoyancy) in the datum frame [m], only
        without ``shape``.
    fabric_areal_density : float
        Areal density of the envelope fabric [kg/m^2]: a thin shell (0: not modelled).
    gas : str
        Label of the gas for ``gas_mass``/``gas_density`` (``[gas]`` computes it instead).
    gas_mass, gas_density : float, optional
        Lifting-gas mass [kg] or density [kg/m^3]; give one, or a ``[gas]`` table.
    gas_inertia : 3x3, optional
        Gas inertia about the centre of volume [kg m^2]; default a uniform solid filling the
        shape (zero, i.e. a point mass, without a shape).
    """

    shape: str | None = None
    diameter: float | None = None
    length: float | None = None
    semi_axes: tuple | None = None
    fore_length: float | None = None
    aft_length: float | None = None
    radius: float | None = None
    stations: tuple | None = None
    radii: tuple | None = None
    nose: tuple | None = None
    volume: float | None = None
    centre: tuple | None = None
    fabric_areal_density: float = 0.0
    gas: str = "helium"
    gas_mass: float | None = None
    gas_density: float | None = None
    gas_inertia: tuple | None = None

    def __post_init__(self) -> None:
        t = "envelope"
        if self.shape is None:
            given = sorted(k for k in _ALL_SHAPE_KEYS if getattr(self, k) is not None)
            if given:
                raise SpecError(t, given[0], "shape parameters need `shape = ...`")
            if self.volume is None:
                raise SpecError(
                    t, "shape", f"give `shape` (one of {', '.join(SHAPES)}) or `volume`"
                )
            _set(self, "volume", as_float(t, "volume", self.volume, minimum=0.0, strictly=True))
            _set(self, "centre", as_vector3(t, "centre", self.centre or (0.0, 0.0, 0.0)))
        else:
            as_choice(t, "shape", self.shape, SHAPES)
            for key in ("volume", "centre"):
                if getattr(self, key) is not None:
                    raise SpecError(t, key, "is computed from the shape; do not give it")
            self._check_shape_keys()
        if self.nose is not None:
            _set(self, "nose", as_vector3(t, "nose", self.nose))
        _set(
            self,
            "fabric_areal_density",
            as_float(t, "fabric_areal_density", self.fabric_areal_density, minimum=0.0),
        )
        if self.shape is None and self.fabric_areal_density != 0.0:
            raise SpecError(
                t, "fabric_areal_density", "needs a shape (the fabric's area comes from it)"
            )
        as_choice(t, "gas", self.gas, GASES)
        if self.gas_mass is not None and self.gas_density is not None:
            raise SpecError(t, "gas_mass", "give only one of gas_mass [kg] or gas_density")
        for key in ("gas_mass", "gas_density"):
            if getattr(self, key) is not None:
                _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0))
        if self.gas_inertia is not None:
            _set(self, "gas_inertia", as_matrix(t, "gas_inertia", self.gas_inertia, (3, 3)))
            check_inertia(t, "gas_inertia", self.gas_inertia, allow_zero=True)

    def _check_shape_keys(self):
        needed = _SHAPE_KEYS[self.shape]
        for key in sorted(_ALL_SHAPE_KEYS - set(needed)):
            if getattr(self, key) is not None:
                raise SpecError("envelope", key, f"is not a parameter of shape '{self.shape}'")
        for key in needed:
            value = getattr(self, key)
            if value is None:
                raise SpecError("envelope", key, f"is required for shape '{self.shape}'")
            if key == "semi_axes":
                _set(self, key, as_vector3("envelope", key, value))
            elif key in ("stations", "radii"):
                _set(self, key, tuple(np.asarray(value, dtype=float).tolist()))
            else:
                _set(self, key, as_float("envelope", key, value, minimum=0.0, strictly=True))
        try:
            self.hull  # noqa: B018 - builds and validates the geometry
        except SpecError as exc:
            raise SpecError("envelope", exc.key, exc.problem) from None

    @cached_property
    def hull(self) -> AxisymmetricHull | Ellipsoid | None:
        """The geometry object of the shape (``None`` without a shape)."""
        # The keys of the shape are not None (``_check_shape_keys``): the ignores below.
        s = self.shape
        if s is None:
            return None
        if s == "sphere":
            return Sphere(self.diameter)  # type: ignore[arg-type]
        if s == "prolate_spheroid":
            if self.diameter > self.length:  # type: ignore[operator]
                raise SpecError(
                    "envelope",
                    "diameter",
                    f"a prolate spheroid needs diameter <= length (fineness >= 1), "
                    f"got diameter {self.diameter} > length {self.length}",
                )
            return ProlateSpheroid(self.length, self.diameter)  # type: ignore[arg-type]
        if s == "ellipsoid":
            return Ellipsoid(*self.semi_axes)  # type: ignore[misc]
        if s == "double_ellipsoid":
            return DoubleEllipsoid(self.fore_length, self.aft_length, self.radius)  # type: ignore[arg-type]
        if s == "profile":
            return ProfileHull(self.stations, self.radii)  # type: ignore[arg-type]
        return standard_hull(s.upper(), self.length)  # type: ignore[arg-type]

    # The properties below use ``hull`` where a shape is given, so it is not None there.

    @property
    def nose_position(self) -> Float[np.ndarray, " 3"]:
        """Datum position of the nose tip [m] (shape given)."""
        if self.nose is not None:
            return np.asarray(self.nose, dtype=float)
        return np.array([self.hull.centre_of_volume, 0.0, 0.0])  # type: ignore[union-attr]

    def station_position(self, s: float) -> Float[np.ndarray, " 3"]:
        """Datum position of the axis point at station ``s`` aft of the nose [m]."""
        return self.nose_position - np.array([float(s), 0.0, 0.0])

    @property
    def displaced_volume(self) -> float:
        """Envelope volume [m^3]."""
        return self.volume if self.shape is None else self.hull.volume  # type: ignore[return-value, union-attr]

    @property
    def centre_of_volume(self) -> Float[np.ndarray, " 3"]:
        """Centre of volume (= centre of buoyancy) in the datum frame [m]."""
        if self.shape is None:
            return np.asarray(self.centre, dtype=float)
        return self.station_position(self.hull.centre_of_volume)  # type: ignore[union-attr]

    def lifting_gas_mass(self, gas: Gas | None = None) -> float:
        """Mass of the lifting gas [kg]: given, from its density, or from ``[gas]``."""
        if self.gas_mass is not None:
            return self.gas_mass
        if self.gas_density is not None:
            return self.gas_density * self.displaced_volume
        if gas is None:
            raise SpecError("envelope", "gas_mass", "give gas_mass, gas_density or a [gas] table")
        return gas.density() * self.displaced_volume

    def gas_inertia_about_centre(self, gas_mass: float) -> Float[np.ndarray, "3 3"]:
        """Gas inertia about the centre of volume [kg m^2]."""
        if self.gas_inertia is not None:
            return np.asarray(self.gas_inertia, dtype=float)
        if self.shape is None:
            return np.zeros((3, 3))
        return np.asarray(self.hull.solid_inertia(gas_mass), dtype=float)  # type: ignore[union-attr]

    def fabric(self) -> tuple[float, Float[np.ndarray, " 3"], Float[np.ndarray, "3 3"]] | None:
        """(mass [kg], datum centroid [m], inertia about it [kg m^2]) of the fabric shell."""
        if self.shape is None or self.fabric_areal_density == 0.0:
            return None
        hull = cast("AxisymmetricHull | Ellipsoid", self.hull)
        mass = self.fabric_areal_density * hull.surface_area
        return (
            mass,
            self.station_position(hull.shell_centroid),
            np.asarray(hull.shell_inertia(mass)),
        )
