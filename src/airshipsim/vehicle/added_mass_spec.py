"""The ``[added_mass]`` table turned into a 6x6 matrix: explicit, ellipsoid or strip theory."""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from airshipsim.constants import SCALE_FLOOR
from airshipsim.vehicle.validation import (
    MAX_STRIPS,
    SpecError,
    as_choice,
    as_count,
    as_float,
    as_matrix,
    as_vector3,
)

if TYPE_CHECKING:
    from jaxtyping import Float

    # from the package, not from .spec: spec.py imports this module (no import cycle)
    from airshipsim.vehicle import VehicleSpec
    from airshipsim.vehicle.envelope import Envelope
    from airshipsim.vehicle.hull_base import AxisymmetricHull
    from airshipsim.vehicle.hulls import Ellipsoid

__all__ = ["AddedMass", "ADDED_MASS_METHODS", "added_mass_matrix"]


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


ADDED_MASS_METHODS = ("explicit", "ellipsoid", "strip_theory")


@dataclass(frozen=True, slots=True)
class AddedMass:
    """``[added_mass]``: the added-mass matrix ``M_A`` (Fossen sign, positive semi-definite).

    Attributes
    ----------
    method : str
        ``"explicit"``: the 6x6 ``matrix`` as given. ``"ellipsoid"``: Lamb/Tuckerman factors
        of the envelope (sphere, prolate spheroid or triaxial ellipsoid). ``"strip_theory"``:
        slices of an axisymmetric envelope plus the fins' cruciform increment (seed 003).
    matrix : 6x6 tuple, optional
        ``M_A = -[[X_udot, X_vdot, ...], ...]`` about ``point`` [kg, kg m, kg m^2]; only for
        ``"explicit"``.
    point : tuple of 3 float, optional
        Point about which ``matrix`` is given, datum frame [m]; default the centre of volume.
    reference_altitude : float
        The geometric methods scale with the air density, taken from US 1976 at this
        altitude [m] (a named simplification: ``M_A`` is constant in flight).
    correction : str
        Strip theory: ``"lamb"`` (hull terms scaled to Lamb's spheroid factors of the same
        fineness) or ``"none"`` (slender-body strip theory).
    n_slices : int
        Strip theory: number of slices.
    """

    method: str = "explicit"
    matrix: tuple | None = None
    point: tuple | None = None
    reference_altitude: float = 0.0
    correction: str = "lamb"
    n_slices: int = 400

    def _check_unused(self, t: str) -> None:
        """Keys the method does not read are refused, not ignored (as ``matrix`` is)."""
        used = {
            "explicit": ("point",),
            "ellipsoid": ("reference_altitude",),
            "strip_theory": ("reference_altitude", "correction", "n_slices"),
        }[self.method]
        defaults = {"point": None, "reference_altitude": 0.0, "correction": "lamb", "n_slices": 400}
        for key, default in defaults.items():
            if key not in used and getattr(self, key) != default:
                raise SpecError(t, key, f"is not used by method {self.method!r}")

    def __post_init__(self) -> None:
        t = "added_mass"
        as_choice(t, "method", self.method, ADDED_MASS_METHODS)
        if (self.method == "explicit") != (self.matrix is not None):
            raise SpecError(t, "matrix", "is required for method 'explicit' and only for it")
        as_choice(t, "correction", self.correction, ("lamb", "none"))
        as_count(t, "n_slices", self.n_slices, 10, MAX_STRIPS)
        _set(
            self,
            "reference_altitude",
            as_float(t, "reference_altitude", self.reference_altitude, minimum=-2000.0),
        )
        if self.point is not None:
            _set(self, "point", as_vector3(t, "point", self.point))
        self._check_unused(t)
        if self.matrix is None:
            return
        _set(self, "matrix", as_matrix(t, "matrix", self.matrix, (6, 6)))
        M = np.asarray(self.matrix)
        scale = max(float(np.max(np.abs(M))), SCALE_FLOOR)
        if not np.allclose(M, M.T, rtol=0.0, atol=1e-9 * scale):
            raise SpecError(t, "matrix", "added-mass matrix must be symmetric")
        smallest = float(np.linalg.eigvalsh(M)[0])
        if smallest < -1e-9 * scale:
            raise SpecError(
                t,
                "matrix",
                f"added-mass matrix must be positive semi-definite "
                f"(smallest eigenvalue {smallest:.6g}; Fossen sign M_A = -[X_udot ...])",
            )


def added_mass_matrix(
    spec: VehicleSpec,
) -> tuple[Float[np.ndarray, "6 6"], Float[np.ndarray, " 3"]]:
    """``M_A`` of a vehicle and the datum point it is about.

    Returns
    -------
    M_A : numpy.ndarray, shape (6, 6)
        Added-mass matrix (Fossen sign) about ``point`` [kg, kg m, kg m^2].
    point : numpy.ndarray, shape (3,)
        Datum position of the reference point [m]: ``[added_mass] point`` or the centre of
        volume for ``"explicit"``, the centre of volume for ``"ellipsoid"``, the nose for
        ``"strip_theory"``.
    """
    from airshipsim.environment.atmosphere import isa

    # for a vehicle with an [added_mass] table; an [envelope] unless the explicit matrix has
    # a point, with a shape unless the method is explicit (VehicleSpec checks): the casts
    table, env = cast("AddedMass", spec.added_mass), spec.envelope
    if table.method == "explicit":
        point = table.point if table.point is not None else cast("Envelope", env).centre_of_volume
        return np.asarray(table.matrix, dtype=float), np.asarray(point, dtype=float)
    from airshipsim.vehicle import added_mass as am

    density = float(isa(table.reference_altitude).density)
    env = cast("Envelope", env)
    hull = cast("AxisymmetricHull | Ellipsoid", env.hull)
    if table.method == "ellipsoid":
        if env.shape == "ellipsoid":
            a, b, c = cast("Ellipsoid", hull).semi_axes
        else:
            a, b = 0.5 * hull.length, 0.5 * hull.max_diameter
            c = b
        return am.ellipsoid_added_mass(a, b, c, density), env.centre_of_volume
    fin_height = None
    efficiency = 1.0
    if spec.fins is not None:
        fin = spec.fins.fin_set().fin

        def fin_height(s):
            lo, hi = fin.local_span_bounds(s)
            return np.where(np.asarray(hi) > np.asarray(lo), hi, 0.0)

        efficiency = spec.fins.added_mass_efficiency
    M_A = am.strip_theory_added_mass(
        hull.length,
        cast("AxisymmetricHull", hull).radius,  # not an ellipsoid (VehicleSpec checks)
        density,
        0.0,
        fin_height=fin_height,
        fin_efficiency=efficiency,
        n_slices=table.n_slices,
        correction=table.correction,
    )
    return M_A, env.nose_position
