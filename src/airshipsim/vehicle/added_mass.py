"""Added mass of airship hulls: Lamb / Tuckerman ellipsoid factors and strip theory with fins.

Build-time NumPy/SciPy code (run once by ``build_model``, not in the JAX hot loop). Matrices are
``M_A`` in the Fossen sign convention (docs/conventions.md): symmetric positive semi-definite,
``M_A = -[[X_udot, ...], ...]``, body axes FRD, ``nu = [u, v, w, p, q, r]``, [kg, kg m, kg m^2].
Methods, equations and their derivations: docs/added_mass.md.

References: Lamb (1932) *Hydrodynamics* §§114-115, 373; Tuckerman (1925) NACA Rep. 210;
Munk (1924) NACA Rep. 184; Bryson (1954) J. Aeronaut. Sci. 21(6) 424-427; Carlson (1995)
Numer. Algorithms 10, 13-26; Fossen (2021) *Handbook of Marine Craft Hydrodynamics*, 2nd ed.
"""

from __future__ import annotations

from airshipsim.vehicle.lamb import (
    EllipsoidFactors,
    ellipsoid_added_mass,
    ellipsoid_factors,
    spheroid_factors,
    tuckerman_coefficients,
)
from airshipsim.vehicle.strip_theory import cruciform_roll_factor, strip_theory_added_mass

__all__ = [
    "EllipsoidFactors",
    "spheroid_factors",
    "ellipsoid_factors",
    "tuckerman_coefficients",
    "ellipsoid_added_mass",
    "cruciform_roll_factor",
    "strip_theory_added_mass",
]
