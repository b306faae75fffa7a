"""Closed-form hulls: sphere, prolate spheroid, double ellipsoid, triaxial ellipsoid.

Conventions and quadrature: see :mod:`.hull_base`.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import special

from airshipsim.vehicle.hull_base import (
    PI,
    AxisymmetricHull,
    part_mass,
    positive_field,
    spheroid_area,
    store_field,
)
from airshipsim.vehicle.validation import SpecError

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = ["Sphere", "ProlateSpheroid", "DoubleEllipsoid", "Ellipsoid"]


@dataclass(frozen=True)
class Sphere(AxisymmetricHull):
    """Sphere (seed 000 micro-airship).

    Parameters
    ----------
    diameter : float
        Diameter [m], > 0.
    """

    diameter: float

    def __post_init__(self) -> None:
        positive_field(self, "diameter")

    @property
    def length(self) -> float:
        """Length along the axis = diameter [m]."""
        return self.diameter

    @property
    def _breaks(self) -> tuple[float, float]:
        return (0.0, self.diameter)

    def _r2(self, s: np.ndarray) -> np.ndarray:
        return s * (self.diameter - s)

    def _rdr(self, s: np.ndarray) -> np.ndarray:
        return 0.5 * (self.diameter - 2.0 * s)

    @property
    def max_diameter(self) -> float:
        """Diameter [m]."""
        return self.diameter

    @property
    def volume(self) -> float:
        """``pi d^3 / 6`` [m^3]."""
        return PI * self.diameter**3 / 6.0

    @property
    def surface_area(self) -> float:
        """``pi d^2`` [m^2]."""
        return PI * self.diameter**2

    @property
    def centre_of_volume(self) -> float:
        """``d/2`` [m aft of the nose]."""
        return 0.5 * self.diameter

    @property
    def shell_centroid(self) -> float:
        """``d/2`` [m aft of the nose]."""
        return 0.5 * self.diameter

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """``(2/5) m r^2`` on the diagonal [kg m^2]."""
        return 0.4 * part_mass(self, mass) * (self.diameter / 2) ** 2 * np.eye(3)

    def shell_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """``(2/3) m r^2`` on the diagonal [kg m^2]."""
        return (2.0 / 3.0) * part_mass(self, mass) * (self.diameter / 2) ** 2 * np.eye(3)


@dataclass(frozen=True)
class ProlateSpheroid(AxisymmetricHull):
    """Prolate spheroid: an ellipse of semi-axes ``length/2`` and ``diameter/2`` revolved.

    Parameters
    ----------
    length : float
        Length along the axis [m], > 0.
    diameter : float
        Maximum diameter [m], ``0 < diameter <= length`` (fineness >= 1).
    """

    length: float
    diameter: float

    def __post_init__(self) -> None:
        positive_field(self, "length")
        positive_field(self, "diameter")
        if self.diameter > self.length:
            raise SpecError(
                type(self).__name__,
                "diameter",
                f"must be <= length (fineness >= 1), got diameter={self.diameter} > "
                f"length={self.length}; use Ellipsoid for an oblate body",
            )

    @classmethod
    def from_semi_axes(cls, a: float, b: float) -> ProlateSpheroid:
        """Spheroid from its axial semi-axis ``a`` and equatorial semi-axis ``b`` [m]."""
        return cls(2.0 * a, 2.0 * b)

    @property
    def _breaks(self) -> tuple[float, float]:
        return (0.0, self.length)

    def _r2(self, s: np.ndarray) -> np.ndarray:
        a, b = self.length / 2, self.diameter / 2
        return b * b * (1.0 - ((s - a) / a) ** 2)

    def _rdr(self, s: np.ndarray) -> np.ndarray:
        a, b = self.length / 2, self.diameter / 2
        return -b * b * (s - a) / (a * a)

    @property
    def max_diameter(self) -> float:
        """Diameter [m]."""
        return self.diameter

    @property
    def volume(self) -> float:
        """``pi/6 L D^2`` [m^3]."""
        return PI / 6.0 * self.length * self.diameter**2

    @property
    def surface_area(self) -> float:
        """``2 pi b^2 (1 + a/(b e) asin e)``, ``e = sqrt(1 - b^2/a^2)`` [m^2]."""
        return spheroid_area(self.length / 2, self.diameter / 2)

    @property
    def centre_of_volume(self) -> float:
        """``L/2`` [m aft of the nose]."""
        return self.length / 2

    @property
    def shell_centroid(self) -> float:
        """``L/2`` [m aft of the nose]."""
        return self.length / 2

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """``Ixx = (2/5) m b^2``, ``Iyy = Izz = m (a^2 + b^2)/5`` [kg m^2]."""
        m = part_mass(self, mass)
        a, b = self.length / 2, self.diameter / 2
        return np.diag([0.4 * m * b * b, m * (a * a + b * b) / 5, m * (a * a + b * b) / 5])


@dataclass(frozen=True, init=False)
class DoubleEllipsoid(AxisymmetricHull):
    """Two half-spheroids joined at their common maximum section (UETT hull, docs/papers 002.2).

    The fore half has axial semi-axis ``fore_length`` (nose to maximum section) and the aft half
    ``aft_length`` (maximum section to tail). The UETT hull is
    ``DoubleEllipsoid(3.9, 5.1, 1.1)``. Either half may be oblate (semi-axis < radius).

    Parameters
    ----------
    fore_length : float
        ``a1``: distance from the nose to the maximum section [m], > 0.
    aft_length : float
        ``a2``: distance from the maximum section to the tail [m], > 0.
    radius : float
        ``b``: maximum radius [m], > 0; stored as ``max_radius`` (``radius(s)`` is the
        profile method shared by all axisymmetric hulls).
    """

    fore_length: float
    aft_length: float
    max_radius: float

    def __init__(self, fore_length: float, aft_length: float, radius: float):
        store_field(self, "fore_length", fore_length)
        store_field(self, "aft_length", aft_length)
        store_field(self, "max_radius", radius)
        positive_field(self, "fore_length")
        positive_field(self, "aft_length")
        try:
            positive_field(self, "max_radius")
        except SpecError as err:
            raise SpecError(type(self).__name__, "radius", err.problem) from None

    @property
    def length(self) -> float:
        """``a1 + a2`` [m]."""
        return self.fore_length + self.aft_length

    @property
    def _breaks(self) -> tuple[float, float, float]:
        return (0.0, self.fore_length, self.length)

    def _semi(self, s: np.ndarray) -> np.ndarray:
        return np.where(s <= self.fore_length, self.fore_length, self.aft_length)

    def _r2(self, s: np.ndarray) -> np.ndarray:
        a = self._semi(s)
        return self.max_radius**2 * (1.0 - ((s - self.fore_length) / a) ** 2)

    def _rdr(self, s: np.ndarray) -> np.ndarray:
        a = self._semi(s)
        return -(self.max_radius**2) * (s - self.fore_length) / (a * a)

    @property
    def max_diameter(self) -> float:
        """``2 b`` [m]."""
        return 2.0 * self.max_radius

    @property
    def volume(self) -> float:
        """``(2/3) pi b^2 (a1 + a2)`` [m^3]."""
        return 2.0 / 3.0 * PI * self.max_radius**2 * self.length

    @property
    def centre_of_volume(self) -> float:
        """``a1 + (3/8)(a2 - a1)`` [m aft of the nose]."""
        return self.fore_length + 0.375 * (self.aft_length - self.fore_length)

    @property
    def surface_area(self) -> float:
        """Half the areas of the two spheroids [m^2]."""
        b = self.max_radius
        return 0.5 * (spheroid_area(self.fore_length, b) + spheroid_area(self.aft_length, b))


@dataclass(frozen=True)
class Ellipsoid:
    """Triaxial ellipsoid with semi-axes ``a`` (body x), ``b`` (y), ``c`` (z); not axisymmetric.

    The nose tip is at station 0 and the centre at station ``a``. The cross-sections are
    ellipses of area ``pi b c (1 - ((s - a)/a)^2)``. There is no single radius, so
    ``radius()`` and the hull integrals are absent; use ``semi_axes``.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along body x, y, z [m], > 0.
    """

    a: float
    b: float
    c: float

    def __post_init__(self) -> None:
        for key in ("a", "b", "c"):
            positive_field(self, key)

    @property
    def semi_axes(self) -> tuple[float, float, float]:
        """``(a, b, c)`` [m]."""
        return (self.a, self.b, self.c)

    @property
    def length(self) -> float:
        """``2 a`` [m]."""
        return 2.0 * self.a

    @property
    def max_diameter(self) -> float:
        """Largest cross-section dimension ``2 max(b, c)`` [m]."""
        return 2.0 * max(self.b, self.c)

    @property
    def fineness(self) -> float:
        """``length / max_diameter`` [-]."""
        return self.length / self.max_diameter

    @property
    def volume(self) -> float:
        """``4/3 pi a b c`` [m^3]."""
        return 4.0 / 3.0 * PI * self.a * self.b * self.c

    @property
    def reference_area(self) -> float:
        """``volume^(2/3)`` [m^2]."""
        return self.volume ** (2.0 / 3.0)

    @property
    def surface_area(self) -> float:
        """``4 pi R_G(a^2 b^2, a^2 c^2, b^2 c^2)`` with Carlson's symmetric integral [m^2]."""
        a, b, c = self.a, self.b, self.c
        return 4.0 * PI * float(special.elliprg(a * a * b * b, a * a * c * c, b * b * c * c))

    @property
    def centre_of_volume(self) -> float:
        """``a`` [m aft of the nose]."""
        return self.a

    @property
    def shell_centroid(self) -> float:
        """``a`` [m aft of the nose]."""
        return self.a

    def section_area(self, s: npt.ArrayLike) -> np.ndarray | float:
        """Elliptic cross-section area at stations ``s`` [m^2]; 0 outside ``[0, 2a]``."""
        s = np.asarray(s, dtype=float)
        u = (s - self.a) / self.a
        return np.where(np.abs(u) <= 1.0, PI * self.b * self.c * (1.0 - u * u), 0.0)[()]

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """``m/5 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2)`` about the centre [kg m^2]."""
        m = part_mass(self, mass)
        a2, b2, c2 = self.a**2, self.b**2, self.c**2
        return m / 5.0 * np.diag([b2 + c2, a2 + c2, a2 + b2])

    def shell_inertia(self, mass: float, n: int = 64) -> Float[np.ndarray, "3 3"]:
        """Inertia of a thin uniform shell about the centre [kg m^2] (numerical).

        The unit sphere is mapped by ``diag(a, b, c)``. The area element is
        ``a b c |diag(1/a, 1/b, 1/c) n| dOmega``. The quadrature is Gauss-Legendre in
        ``u = n_x`` and the periodic trapezoid rule in the azimuth, which converges
        spectrally.

        Parameters
        ----------
        mass : float
            Shell mass [kg].
        n : int
            Gauss-Legendre nodes in ``u``; ``2n`` azimuth points.
        """
        m = part_mass(self, mass)
        u, w = np.polynomial.legendre.leggauss(int(n))
        phi = np.linspace(0.0, 2.0 * PI, 2 * int(n), endpoint=False)
        U, PHI = np.meshgrid(u, phi, indexing="ij")
        sq = np.sqrt(1.0 - U * U)
        nx, ny, nz = U, sq * np.cos(PHI), sq * np.sin(PHI)
        dS = (
            self.a
            * self.b
            * self.c
            * np.sqrt((nx / self.a) ** 2 + (ny / self.b) ** 2 + (nz / self.c) ** 2)
        )
        dS = dS * w[:, None] * (2.0 * PI / phi.size)
        p = np.stack((self.a * nx, self.b * ny, self.c * nz))
        second = np.einsum("iuv,iuv,uv->i", p, p, dS)  # ∫ x^2, ∫ y^2, ∫ z^2 over the surface
        # products of inertia vanish by the symmetry of the ellipsoid
        return m / dS.sum() * np.diag(second.sum() - second)
