"""Geometry to aerodynamic coefficients: the ``hull_fin`` force modules of a vehicle.

Everything here runs once, at ``build_model``: hull integrals, strip stations, fin centres,
normals, lift slopes and the surface mixing matrix.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, cast

import jax.numpy as jnp
import numpy as np

from airshipsim.forces.aerodynamics.hull_fin import FinAero, GondolaAero, HullAero, SurfaceAero
from airshipsim.vehicle.lamb import spheroid_factors

if TYPE_CHECKING:
    import equinox as eqx
    import numpy.typing as npt

    from airshipsim.vehicle.aero_spec import HullFin
    from airshipsim.vehicle.components import Fins
    from airshipsim.vehicle.envelope import Envelope
    from airshipsim.vehicle.fins import Fin, FinSet
    from airshipsim.vehicle.hull_base import AxisymmetricHull
    from airshipsim.vehicle.hulls import Ellipsoid
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = [
    "hull_fin_modules",
    "default_x0",
    "helmbold_lift_slope",
    "flap_effectiveness",
    "surface_input_names",
]


def helmbold_lift_slope(aspect_ratio: float) -> float:
    """Lift slope of a low-aspect-ratio wing, ``2 pi A / (2 + sqrt(A^2 + 4))`` [1/rad].

    Helmbold (1942); tends to ``pi A / 2`` (slender wing) and ``2 pi`` (2-D) at the limits.
    """
    A = float(aspect_ratio)
    return 2.0 * math.pi * A / (2.0 + math.sqrt(A * A + 4.0))


def flap_effectiveness(chord_fraction: float) -> float:
    """Thin-airfoil flap effectiveness ``tau = 1 - (theta_f - sin theta_f) / pi`` [-].

    ``cos theta_f = 2 E - 1`` for a flap of chord fraction ``E`` (Glauert 1927); ``tau = 0`` at
    ``E = 0`` and 1 at ``E = 1``.
    """
    theta = math.acos(2.0 * float(chord_fraction) - 1.0)
    return 1.0 - (theta - math.sin(theta)) / math.pi


def default_x0(hull: AxisymmetricHull | Ellipsoid, fins: Fin | None = None) -> float:
    """End of the potential-flow region: ``0.378 L + 0.527 x1`` (Jones & DeLaurier 1983).

    ``x1`` is the station where the cross-section area falls fastest. The result is capped at
    the fin root leading edge, where the fins take over.
    """
    s = np.linspace(0.0, hull.length, 2001)
    dA = np.gradient(np.asarray(hull.section_area(s)), s)
    x1 = float(s[np.argmin(dA)])
    x0 = min(0.378 * hull.length + 0.527 * x1, hull.length)
    if fins is not None:
        x0 = min(x0, fins.root_le_station)
    return x0


def surface_input_names(fin_set: FinSet, mode: str) -> tuple[str, ...]:
    """Input names of the control surfaces."""
    if mode == "mixed":
        return ("elevator", "rudder", "aileron")
    return tuple(f"surface_{name}" for name in fin_set.names)


def _mixing(normals: np.ndarray, mode: str) -> np.ndarray:
    if mode == "individual":
        return np.eye(len(normals))
    # delta_i = c_e delta_e + c_r delta_r + delta_a, c_e = n.z, c_r = -n.y (module docstring)
    return np.stack([normals[:, 2], -normals[:, 1], np.ones(len(normals))], axis=1)


def hull_fin_modules(
    spec: VehicleSpec,
    table: HullFin,
    origin: np.ndarray,
    M_A: npt.ArrayLike,
    first_input: int = 0,
) -> tuple[list[eqx.Module], tuple[str, ...]]:
    """Force modules of ``[[aerodynamics]] model = "hull_fin"``.

    Parameters
    ----------
    spec : VehicleSpec
    table : HullFin
    origin : (3,) datum position of the body origin [m]
    M_A : (6, 6) added-mass matrix about the origin (its translational block is needed)
    first_input : index of the first control-surface input in ``u``

    Returns
    -------
    modules : list of force modules (hull, fins, surfaces, gondola)
    input_names : tuple of the control-surface input names (empty without surfaces)
    """
    # validated (VehicleSpec): hull_fin has an envelope with an axisymmetric hull
    env = cast("Envelope", spec.envelope)
    hull = cast("AxisymmetricHull", env.hull)
    nose_b = env.nose_position - origin
    fins = spec.fins.fin_set() if spec.fins is not None else None
    x0 = table.x0 if table.x0 is not None else default_x0(hull, fins.fin if fins else None)
    k1: float | np.ndarray  # Lamb's factors of a scalar fineness are floats
    k2: float | np.ndarray
    if table.hull_k1 is None:
        k1, k2, _ = spheroid_factors(max(hull.fineness, 1.0))
    else:
        k1, k2 = table.hull_k1, cast("float", table.hull_k2)  # given together (HullFin)
    integrals = hull.hull_integrals(x0)
    S_h, L = hull.reference_area, hull.length
    K_h = (k2 - k1) * table.hull_efficiency
    nodes, weights = np.polynomial.legendre.leggauss(table.n_strips)
    s_strip = x0 + 0.5 * (L - x0) * (nodes + 1.0)
    ds = 0.5 * (L - x0) * weights
    strip_r = np.stack([nose_b - np.array([s, 0.0, 0.0]) for s in s_strip])
    modules: list[eqx.Module] = [
        HullAero(
            r_cv=jnp.asarray(env.centre_of_volume - origin),
            K_h_I1_S_h=jnp.asarray(K_h * integrals.I1 * S_h),
            K_h_I3_S_h_L=jnp.asarray(K_h * integrals.I3 * S_h * L),
            CD0_S_h=jnp.asarray(table.cd_hull_axial * S_h),
            strip_r=jnp.asarray(strip_r),
            strip_weight=jnp.asarray(
                table.cd_hull_cross * 2.0 * np.asarray(hull.radius(s_strip)) * ds
            ),
            M_A11=jnp.asarray(np.asarray(M_A)[:3, :3]),
            subtract_ideal_munk=table.potential_moment == "jones_delaurier",
        )
    ]
    names: tuple[str, ...] = ()
    if fins is not None:
        fin = fins.fin
        normals: list[np.ndarray] | np.ndarray
        centres: list[np.ndarray] | np.ndarray
        normals, centres = [], []
        for roll in fins.roll_angles:
            e_r = fins.radial_direction(roll)
            normals.append(np.cross([1.0, 0.0, 0.0], e_r))
            radial = fins.root_radius(hull, roll) + fin.mac_height
            centres.append(nose_b - np.array([fin.aerodynamic_centre, 0.0, 0.0]) + radial * e_r)
        normals, centres = np.asarray(normals), np.asarray(centres)
        slope = table.fin_lift_slope or helmbold_lift_slope(2.0 * fin.aspect_ratio)
        stall = jnp.asarray(math.radians(table.fin_stall_deg))
        common: dict[str, Any] = dict(
            r_ac=jnp.asarray(centres),
            normal=jnp.asarray(normals),
            area=jnp.asarray(fin.area),
            alpha_stall=stall,
        )
        modules.append(
            FinAero(
                lift_slope_eta=jnp.asarray(slope * table.fin_efficiency),
                cd_cross=jnp.asarray(table.cd_fin_cross),
                cd_skin=jnp.asarray(table.cd_fin_skin),
                **common,
            )
        )
        surfaces = spec.control_surfaces
        fraction = cast("Fins", spec.fins).control_surface_fraction  # fins is not None
        if surfaces is not None and fraction > 0.0:
            flap = table.flap_lift_slope or slope * flap_effectiveness(fraction)
            names = surface_input_names(fins, surfaces.mode)
            modules.append(
                SurfaceAero(
                    flap_slope_eta=jnp.asarray(flap * table.fin_efficiency),
                    mixing=jnp.asarray(_mixing(normals, surfaces.mode)),
                    max_deflection=jnp.asarray(math.radians(surfaces.max_deflection_deg)),
                    input_slice=(first_input, first_input + len(names)),
                    **common,
                )
            )
    if spec.gondola is not None:
        g = spec.gondola
        modules.append(
            GondolaAero(
                r_g=jnp.asarray(np.asarray(g.position) - origin),
                area=jnp.asarray([g.width * g.height, g.length * g.height, g.length * g.width]),
                cd_axial=jnp.asarray(table.cd_gondola_axial),
                cd_cross=jnp.asarray(table.cd_gondola_cross),
            )
        )
    return modules, names
