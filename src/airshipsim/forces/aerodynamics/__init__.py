"""Aerodynamic force models.

Each model is a pure function of the air-relative state returning a body wrench about the
origin; several tables are summed (e.g. ``hull_fin`` plus a table correction).
"""

from __future__ import annotations

from airshipsim.forces.aerodynamics.coefficients import CoefficientAero
from airshipsim.forces.aerodynamics.common import air_data
from airshipsim.forces.aerodynamics.derivatives import DerivativeAero
from airshipsim.forces.aerodynamics.hull_fin import FinAero, GondolaAero, HullAero, SurfaceAero
from airshipsim.forces.aerodynamics.jsbsim_aero import JSBSimAero
from airshipsim.forces.aerodynamics.polynomial import PolynomialAero
from airshipsim.forces.aerodynamics.sphere import (
    SphereAero,
    morrison_sphere_drag,
    sphere_drag_curve,
)
from airshipsim.forces.aerodynamics.tables import AeroTableError, TableAero

__all__ = [
    "AeroTableError",
    "CoefficientAero",
    "DerivativeAero",
    "FinAero",
    "GondolaAero",
    "HullAero",
    "JSBSimAero",
    "PolynomialAero",
    "SphereAero",
    "SurfaceAero",
    "TableAero",
    "air_data",
    "morrison_sphere_drag",
    "sphere_drag_curve",
]
