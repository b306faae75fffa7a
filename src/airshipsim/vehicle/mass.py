"""Mass properties of a vehicle from its parts, or from measured totals.

Parts: ``[[masses]]`` (point masses or bodies with inertia), the envelope fabric (a thin
shell of uniform areal density), the lifting gas (a uniform solid filling the envelope), the
fins (thin plates), the gondola (a uniform solid box or ellipsoid), the thrusters (point
masses) and the ballast (a point mass, possibly sized for neutral buoyancy).

Assumptions: rigid parts; the gas moves with the envelope; the parallel-axis theorem
``I_O = I_G + m (|d|^2 I - d d^T)`` for each part (Fossen 2021, eq. 3.37).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple, cast

import numpy as np

from airshipsim.vehicle.validation import SpecError

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

    # from the package, not from .spec or .components: they import this module (no cycle)
    from airshipsim.vehicle import Ballast, VehicleSpec
    from airshipsim.vehicle.envelope import Envelope
    from airshipsim.vehicle.hull_base import AxisymmetricHull
    from airshipsim.vehicle.hulls import Ellipsoid

__all__ = [
    "Part",
    "parallel_axis",
    "parts",
    "rigid_body_properties",
    "origin_in_datum",
    "neutral_ballast_mass",
    "ballonet_fill_air_density",
]


class Part(NamedTuple):
    """One mass item: name, mass [kg], datum position of its CG [m], inertia about it."""

    name: str
    mass: float
    position: np.ndarray
    inertia: np.ndarray


def parallel_axis(
    inertia_g: npt.ArrayLike, mass: float, d: npt.ArrayLike
) -> Float[np.ndarray, "3 3"]:
    """Inertia about a point O of a part with inertia ``inertia_g`` about its CG.

    Parameters
    ----------
    inertia_g : array_like, shape (3, 3)
        Inertia tensor about the part's CG [kg m^2].
    mass : float
        Part mass [kg].
    d : array_like, shape (3,)
        Position of the part's CG relative to O [m].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Inertia tensor about O [kg m^2].
    """
    d = np.asarray(d, dtype=float)
    return np.asarray(inertia_g, dtype=float) + mass * (d @ d * np.eye(3) - np.outer(d, d))


def _part(
    name: str, mass: float, position: npt.ArrayLike, inertia: npt.ArrayLike | None = None
) -> Part:
    inertia = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
    return Part(name, float(mass), np.asarray(position, dtype=float), inertia)


def _fixed_parts(spec: VehicleSpec) -> list[Part]:
    """Every part except a neutral-buoyancy ballast."""
    out = [_part(m.name, m.mass, m.position, m.inertia) for m in spec.masses]
    env = spec.envelope
    if env is not None:
        gas_mass = env.lifting_gas_mass(spec.gas)
        if spec.ballonets and env.gas_mass is None:
            # the gas fills the envelope less the ballonets' air at the fill condition
            filled = sum(b.fill_volume for b in spec.ballonets)
            gas_mass *= 1.0 - filled / env.displaced_volume
        if gas_mass > 0.0:
            out.append(
                _part(
                    "lifting gas",
                    gas_mass,
                    env.centre_of_volume,
                    env.gas_inertia_about_centre(gas_mass),
                )
            )
        fabric = env.fabric()
        if fabric is not None:
            out.append(_part("envelope fabric", *fabric))
    if spec.fins is not None:
        fins = spec.fins
        kwargs = (
            {"fin_mass": fins.mass}
            if fins.mass is not None
            else {"areal_density": fins.areal_density}
        )
        # fins need an [envelope] with a shape (VehicleSpec checks)
        shaped = cast("Envelope", env)
        hull = cast("AxisymmetricHull | Ellipsoid", shaped.hull)
        for fin in fins.fin_set().fin_mass_properties(hull, nose=shaped.nose_position, **kwargs):
            out.append(_part(f"fin {fin.name}", fin.mass, fin.position, fin.inertia))
    if spec.gondola is not None:
        g = spec.gondola
        out.append(_part("gondola", g.mass, g.position, g.body().solid_inertia(g.mass)))
    out.extend(_part(f"thruster {t.name}", t.mass, t.position) for t in spec.thrusters)
    out.extend(_part(f"rotor {r.name}", r.mass, r.position) for r in spec.rotors)
    if spec.ballast is not None and spec.ballast.mass is not None:
        out.append(_part("ballast", spec.ballast.mass, spec.ballast.position))
    out.extend(_part(f"tank {t.name}", t.mass, t.position) for t in spec.tanks)
    out.extend(_part(f"payload {p.name}", p.mass, p.position, p.inertia) for p in spec.payloads)
    if spec.ballonets:
        rho_air = ballonet_fill_air_density(spec)
        out.extend(
            _part(f"ballonet {b.name}", rho_air * b.fill_volume, b.position) for b in spec.ballonets
        )
    out.extend(_part(f"moving mass {m.name}", m.mass, m.position) for m in spec.moving_masses)
    return [p for p in out if p.mass > 0.0]


def ballonet_fill_air_density(spec: VehicleSpec) -> float:
    """Density of the ballonets' air at the gas fill condition [kg/m^3].

    The air is at the gas pressure, ambient plus the fill superpressure (``[gas]``, else the
    ``[pressure]`` set point, else 0), and at the ambient temperature of the fill altitude
    (``[gas] altitude``, else sea level), US 1976.
    """
    from airshipsim.environment.atmosphere import isa
    from airshipsim.vehicle.envelope import gas_density

    gas, pressure = spec.gas, spec.pressure
    altitude = gas.altitude if gas is not None else 0.0
    if gas is not None:
        dp = gas.superpressure
    else:
        dp = pressure.superpressure if pressure is not None and pressure.superpressure else 0.0
    air = isa(altitude)
    return gas_density("air", float(air.pressure) + dp, float(air.temperature))


def neutral_ballast_mass(spec: VehicleSpec, fixed: list[Part] | None = None) -> float:
    """Ballast [kg] that makes weight equal gross buoyancy at ``[ballast] neutral_altitude``.

    Raises
    ------
    SpecError
        The envelope is too small: the vehicle is heavier than the air it displaces even
        without ballast. The message gives both masses.
    """
    from airshipsim.environment.atmosphere import isa

    fixed = _fixed_parts(spec) if fixed is None else fixed
    # called with [ballast] neutral_altitude, which needs an [envelope] (VehicleSpec checks)
    h = cast(float, cast("Ballast", spec.ballast).neutral_altitude)
    displaced = float(isa(h).density) * cast("Envelope", spec.envelope).displaced_volume
    structure = sum(p.mass for p in fixed)
    ballast = displaced - structure
    if ballast < 0.0:
        raise SpecError(
            "ballast",
            "neutral_altitude",
            f"the envelope is too small for neutral buoyancy at {h:g} m: it displaces "
            f"{displaced:.6g} kg of air but the vehicle without ballast has {structure:.6g} kg "
            f"({-ballast:.4g} kg too heavy)",
        )
    return ballast


def parts(spec: VehicleSpec) -> list[Part]:
    """All mass items of the vehicle, the lifting gas and a sized ballast included."""
    fixed = _fixed_parts(spec)
    if spec.ballast is not None and spec.ballast.neutral_altitude is not None:
        fixed.append(_part("ballast", neutral_ballast_mass(spec, fixed), spec.ballast.position))
    return fixed


def rigid_body_properties(
    spec: VehicleSpec,
) -> tuple[float, Float[np.ndarray, " 3"], Float[np.ndarray, "3 3"]]:
    """Total mass [kg], CG in the datum frame [m] and inertia about the CG [kg m^2].

    The lifting gas is included (docs/conventions.md). ``[mass_properties]``, when present, replaces
    the sum of the parts.
    """
    if spec.mass_properties is not None:
        mp = spec.mass_properties
        return mp.mass, np.asarray(mp.cg, dtype=float), np.asarray(mp.inertia, dtype=float)
    items = parts(spec)
    mass = sum(p.mass for p in items)
    # sums of arrays over the non-empty items: arrays (sum's type allows the 0 of no items)
    cg = cast(np.ndarray, sum(p.mass * p.position for p in items)) / mass
    inertia = cast(
        np.ndarray, sum(parallel_axis(p.inertia, p.mass, p.position - cg) for p in items)
    )
    return mass, cg, inertia


def origin_in_datum(
    spec: VehicleSpec, cg_datum: npt.ArrayLike | None = None
) -> Float[np.ndarray, " 3"]:
    """Position of the body origin chosen by ``[body] origin`` in the datum frame [m]."""
    origin = spec.body.origin
    # these origins need an [envelope] (VehicleSpec checks)
    if origin == "centre_of_volume":
        return cast("Envelope", spec.envelope).centre_of_volume
    if origin == "nose":
        return cast("Envelope", spec.envelope).nose_position
    if origin == "datum":
        return np.zeros(3)
    if cg_datum is None:
        cg_datum = rigid_body_properties(spec)[1]
    return np.asarray(cg_datum, dtype=float)
