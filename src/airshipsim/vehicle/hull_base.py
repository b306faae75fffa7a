"""Hull shapes: volume, surface, centroids, inertias and hull integrals (NumPy/SciPy, build time).

Conventions: SI units; FRD body axes with the hull axis along body x;
the axial station ``s`` is measured AFT from the nose tip, ``s`` in ``[0, length]``, so the
axis point at station ``s`` has datum-frame ``x = x_nose - s``. Inertia tensors are full 3x3
numpy arrays (off-diagonals ``-∫ x y dm``). Every hull is symmetric about its axis in the
x-y and x-z planes, so its products of inertia about its own centroids are zero.

Integrals of an axisymmetric hull are taken over its radius ``r(s)``. Some integrands are
smooth on each piece between breakpoints: those of ``r^2`` (volume, centroid, solid inertia,
``I1``, ``I3``) and the surface element ``r sqrt(1 + r'^2) = sqrt(r^2 + (r r')^2)``. They use
composite 64-point Gauss-Legendre on sub-intervals graded towards the ends of each piece,
which is exact for the polynomial ``r^2`` of ellipsoidal and Gertler hulls. Integrals of ``r``
itself (``J1``, ``J2``) have a square-root endpoint singularity at a rounded tail. They use
adaptive ``scipy.integrate.quad``. Closed forms replace the quadrature where they exist. The
tests check each closed form against the quadrature.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, NamedTuple, TypeVar

import numpy as np
from scipy import integrate, optimize

from airshipsim.vehicle.validation import SpecError, as_float

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = ["AxisymmetricHull", "HullIntegrals"]


_GL_X, _GL_W = np.polynomial.legendre.leggauss(64)


PI = math.pi

_T = TypeVar("_T")


def store_field(obj: object, key: str, value: _T) -> _T:
    object.__setattr__(obj, key, value)
    return value


def positive_field(obj: object, key: str) -> float:
    """Validate ``obj.key`` as a finite float > 0 and store it back as a float."""
    value = as_float(type(obj).__name__, key, getattr(obj, key), minimum=0, strictly=True)
    return store_field(obj, key, value)


def nonnegative_field(obj: object, key: str) -> float:
    value = as_float(type(obj).__name__, key, getattr(obj, key), minimum=0)
    return store_field(obj, key, value)


def finite_field(obj: object, key: str) -> float:
    return store_field(obj, key, as_float(type(obj).__name__, key, getattr(obj, key)))


def part_mass(owner: object, mass: float) -> float:
    return as_float(type(owner).__name__, "mass", mass, minimum=0.0)


_GRADING = np.array([0.0, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0])


def _gauss(
    f: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, breaks: Sequence[float] = ()
) -> float:
    """Composite 64-point Gauss-Legendre of a vectorized ``f`` over ``[lo, hi]``.

    Each piece between breakpoints is cut into sub-intervals that shrink geometrically
    towards both of its ends. This resolves the near-singular surface element of a
    slender, rounded end.
    """
    if hi <= lo:
        return 0.0
    edges = np.unique(np.concatenate(([lo, hi], [b for b in breaks if lo < b < hi])))
    pieces = (edges[:-1, None] + np.diff(edges)[:, None] * _GRADING[None, :]).ravel()
    a, b = pieces[:-1], pieces[1:]
    keep = b > a
    a, b = a[keep], b[keep]
    half = 0.5 * (b - a)
    nodes = a[:, None] + half[:, None] * (_GL_X[None, :] + 1.0)
    return float(np.sum(half * (f(nodes.ravel()).reshape(nodes.shape) @ _GL_W)))


@functools.lru_cache(maxsize=256)
def _cached_hull_integrals(hull: AxisymmetricHull, x0: float) -> HullIntegrals:
    """``hull.hull_integrals(x0)`` kept per (frozen, hashable) hull and ``x0``: the adaptive
    quadratures cost about 6 ms, and a sweep over other vehicle parameters rebuilds the
    model of the same hull once per run."""
    return hull._hull_integrals(x0)


def spheroid_area(a: float, b: float) -> float:
    """Surface area of a spheroid with axial semi-axis ``a`` and equatorial ``b`` [m^2]."""
    if math.isclose(a, b, rel_tol=1e-12):
        return 4.0 * PI * b * b
    if a > b:  # prolate
        e = math.sqrt(1.0 - (b / a) ** 2)
        return 2.0 * PI * b * b * (1.0 + a / (b * e) * math.asin(e))
    e = math.sqrt(1.0 - (a / b) ** 2)  # oblate
    return 2.0 * PI * b * b * (1.0 + (1.0 - e * e) / e * math.atanh(e))


class HullIntegrals(NamedTuple):
    """Hull integrals of the Mueller / Jones-DeLaurier hull model (docs/papers 002.1).

    Attributes
    ----------
    I1 : float
        ``A(x0) / S_h`` [-].
    I3 : float
        ``(1/(S_h L)) ∫_0^x0 (dA/ds)(s - x_m) ds`` [-].
    J1 : float
        ``(1/S_h) ∫_x0^L 2 r ds`` [-].
    J2 : float
        ``(1/(S_h L)) ∫_x0^L 2 r (s - x_m) ds`` [-].
    """

    I1: float
    I3: float
    J1: float
    J2: float


class AxisymmetricHull:
    """Properties shared by hulls of revolution about body x, computed from ``r(s)``.

    A subclass defines ``length`` [m], ``_r2(s)`` (``r^2`` for ``s`` in ``[0, L]``), ``_rdr(s)``
    (``r dr/ds``) and ``_breaks`` (stations where ``r`` is not smooth, including 0 and L).
    It overrides a property where a closed form exists.

    A hull whose profile does not close at an end (``r(0) > 0`` or ``r(L) > 0``) gets a flat end
    disc there. The disc counts in the surface area and the shell properties.
    """

    __slots__ = ()

    if TYPE_CHECKING:  # what a subclass defines (class docstring)

        @property
        def length(self) -> float: ...

        @property
        def _breaks(self) -> Sequence[float]: ...

        def _r2(self, s: np.ndarray) -> np.ndarray: ...

        def _rdr(self, s: np.ndarray) -> np.ndarray: ...

    # -- shape ---------------------------------------------------------------------------
    def radius(self, s: npt.ArrayLike) -> np.ndarray | float:
        """Hull radius at stations ``s`` [m]; 0 outside ``[0, length]``.

        Parameters
        ----------
        s : array_like
            Stations aft of the nose tip [m].

        Returns
        -------
        numpy.ndarray or numpy.float64
            Radius [m], same shape as ``s``.
        """
        return np.sqrt(self._r2_outside_zero(s))[()]

    def section_area(self, s: npt.ArrayLike) -> np.ndarray | float:
        """Cross-section area ``A(s) = pi r(s)^2`` [m^2]; 0 outside ``[0, length]``."""
        return (PI * self._r2_outside_zero(s))[()]

    def _r2_outside_zero(self, s: npt.ArrayLike) -> np.ndarray:
        s = np.asarray(s, dtype=float)
        inside = (s >= 0.0) & (s <= self.length)
        return np.where(inside, np.maximum(self._r2(np.clip(s, 0.0, self.length)), 0.0), 0.0)

    @property
    def max_diameter(self) -> float:
        """Largest diameter [m] (dense sampling refined by a bounded scalar search)."""
        s = np.unique(np.concatenate((np.linspace(0.0, self.length, 4097), self._breaks)))
        r2 = self._r2(s)
        i = int(np.argmax(r2))
        lo, hi = s[max(i - 1, 0)], s[min(i + 1, s.size - 1)]
        best = float(r2[i])
        if hi > lo:
            res = optimize.minimize_scalar(
                lambda x: -float(self._r2(np.asarray(x))), bounds=(lo, hi), method="bounded"
            )
            best = max(best, -float(res.fun))
        return 2.0 * math.sqrt(best)

    @property
    def fineness(self) -> float:
        """Fineness ratio ``length / max_diameter`` [-]."""
        return self.length / self.max_diameter

    def axis_point(
        self, s: float, nose: npt.ArrayLike = (0.0, 0.0, 0.0)
    ) -> Float[np.ndarray, " 3"]:
        """Datum-frame position of the axis point at station ``s`` [m]: ``nose + (-s, 0, 0)``."""
        return np.asarray(nose, dtype=float) + np.array([-float(s), 0.0, 0.0])

    # -- volume ----------------------------------------------------------------------------
    def _integral(
        self, f: Callable[[np.ndarray], np.ndarray], lo: float = 0.0, hi: float | None = None
    ) -> float:
        return _gauss(f, lo, self.length if hi is None else hi, self._breaks)

    @property
    def volume(self) -> float:
        """Enclosed volume ``pi ∫ r^2 ds`` [m^3]."""
        return PI * self._integral(self._r2)

    @property
    def reference_area(self) -> float:
        """Volumetric reference area ``S_h = volume^(2/3)`` [m^2]."""
        return self.volume ** (2.0 / 3.0)

    @property
    def centre_of_volume(self) -> float:
        """Station of the centre of volume (= centre of buoyancy) [m aft of the nose]."""
        return PI * self._integral(lambda s: s * self._r2(s)) / self.volume

    @property
    def side_area(self) -> float:
        """Side-projected (planform) area ``∫ 2 r ds`` [m^2]."""
        return self._r_integral(lambda s: 2.0 * self.radius(s), 0.0, self.length)

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of a uniform solid of ``mass`` filling the hull, about the CV [kg m^2].

        Slices are discs: ``Ixx = rho pi/2 ∫ r^4 ds`` and
        ``Iyy = Izz = rho pi ∫ (r^4/4 + (s - s_cv)^2 r^2) ds``.

        Parameters
        ----------
        mass : float
            Mass of the solid (e.g. the lifting gas) [kg].

        Returns
        -------
        numpy.ndarray, shape (3, 3)
            Diagonal inertia tensor about the centre of volume, body axes [kg m^2].
        """
        rho = part_mass(self, mass) / self.volume
        sc = self.centre_of_volume
        ixx = rho * PI / 2.0 * self._integral(lambda s: self._r2(s) ** 2)
        iyy = (
            rho * PI * self._integral(lambda s: self._r2(s) ** 2 / 4 + (s - sc) ** 2 * self._r2(s))
        )
        return np.diag([ixx, iyy, iyy])

    # -- surface ---------------------------------------------------------------------------
    def _area_density(self, s: np.ndarray) -> np.ndarray:
        """Surface area per unit station ``2 pi r sqrt(1 + r'^2)`` [m]."""
        return 2.0 * PI * np.sqrt(np.maximum(self._r2(s), 0.0) + self._rdr(s) ** 2)

    def _end_discs(self) -> list[tuple[float, float]]:
        """(station, radius) of the flat end discs of an open profile."""
        discs = []
        for s_end in (0.0, self.length):
            r2 = float(self._r2(np.asarray(s_end)))
            if r2 > 1e-24 * self.length**2:
                discs.append((s_end, math.sqrt(r2)))
        return discs

    @property
    def surface_area(self) -> float:
        """Wetted surface area, end discs of an open profile included [m^2]."""
        return self._integral(self._area_density) + sum(PI * r * r for _, r in self._end_discs())

    @property
    def shell_centroid(self) -> float:
        """Station of the centroid of the surface (thin uniform shell) [m aft of the nose]."""
        lateral = self._integral(lambda s: s * self._area_density(s))
        ends = sum(PI * r * r * s for s, r in self._end_discs())
        return (lateral + ends) / self.surface_area

    def shell_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of a thin shell of uniform areal density, about ``shell_centroid`` [kg m^2].

        A ring of area ``dS`` at radius ``r`` contributes ``r^2 dS`` to ``Ixx`` and
        ``(r^2/2 + (s - s_c)^2) dS`` to ``Iyy``.

        Parameters
        ----------
        mass : float
            Mass of the shell (envelope fabric) [kg].

        Returns
        -------
        numpy.ndarray, shape (3, 3)
            Diagonal inertia tensor about the shell centroid, body axes [kg m^2].
        """
        sigma = part_mass(self, mass) / self.surface_area
        sc = self.shell_centroid
        ixx = self._integral(lambda s: self._area_density(s) * self._r2(s))
        iyy = self._integral(lambda s: self._area_density(s) * (self._r2(s) / 2 + (s - sc) ** 2))
        for s_end, r in self._end_discs():
            ixx += PI * r**4 / 2.0
            iyy += PI * r**4 / 4.0 + PI * r * r * (s_end - sc) ** 2
        return sigma * np.diag([ixx, iyy, iyy])

    # -- hull integrals --------------------------------------------------------------------
    def _r_integral(self, f: Callable[[float], np.ndarray | float], lo: float, hi: float) -> float:
        if hi <= lo:
            return 0.0
        pts = [b for b in self._breaks if lo < b < hi]
        limit = max(200, 10 * len(pts))
        value, _ = integrate.quad(f, lo, hi, points=pts or None, limit=limit, epsrel=1e-11)
        return float(value)

    def hull_integrals(self, x0: float) -> HullIntegrals:
        """Hull integrals ``I1, I3, J1, J2`` of docs/papers 002.1 for a potential-flow end ``x0``.

        ``S_h = volume^(2/3)``, ``L = length``, ``x_m = centre_of_volume``; stations are aft of
        the nose, so ``(s - x_m)`` is positive aft of the CV. ``I3`` is evaluated in its
        integrated-by-parts form ``(A(x0)(x0 - x_m) - ∫_0^x0 A ds) / (S_h L)``. This is exact,
        and it is consistent with ``I1 = A(x0)/S_h`` when the nose is blunt.

        Parameters
        ----------
        x0 : float
            Station where the potential-flow region ends [m aft of the nose], in ``[0, L]``.

        Returns
        -------
        HullIntegrals
            ``(I1, I3, J1, J2)`` [-].
        """
        x0 = as_float(type(self).__name__, "x0", x0, minimum=0.0)
        if x0 > self.length:
            raise SpecError(type(self).__name__, "x0", f"must be <= length {self.length}, got {x0}")
        try:
            return _cached_hull_integrals(self, x0)
        except TypeError:  # a hull with unhashable fields: computed every time
            return self._hull_integrals(x0)

    def _hull_integrals(self, x0: float) -> HullIntegrals:
        sh, L, xm = self.reference_area, self.length, self.centre_of_volume
        a0 = float(self.section_area(x0))
        i3 = (a0 * (x0 - xm) - PI * self._integral(self._r2, 0.0, x0)) / (sh * L)
        j1 = self._r_integral(lambda s: 2.0 * self.radius(s), x0, L) / sh
        j2 = self._r_integral(lambda s: 2.0 * self.radius(s) * (s - xm), x0, L) / (sh * L)
        return HullIntegrals(a0 / sh, float(i3), j1, j2)
