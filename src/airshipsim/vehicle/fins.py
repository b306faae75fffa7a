"""Fins, fin sets, gondola bodies and inertia utilities (NumPy, build time).

Conventions as in :mod:`airshipsim.vehicle.hulls`: SI units, FRD body axes, stations ``s``
measured aft of the nose tip (datum ``x = x_nose - s``), full 3x3 inertia tensors.

A fin's roll angle is measured about the hull axis from the top. 0 is the top fin (pointing
up, -z), 90 deg starboard (+y), 180 deg bottom (+z) and 270 deg port (-y). The outward radial
unit vector at roll ``phi`` is ``(0, sin phi, -cos phi)``.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple, cast

import numpy as np
from scipy import integrate

from airshipsim.vehicle.hull_base import finite_field, nonnegative_field, part_mass, positive_field
from airshipsim.vehicle.hulls import Ellipsoid
from airshipsim.vehicle.mass import parallel_axis
from airshipsim.vehicle.parts import rotate_inertia
from airshipsim.vehicle.validation import MAX_FINS, SpecError, as_choice, as_count, as_float

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

    from airshipsim.vehicle.hull_base import AxisymmetricHull

__all__ = ["Fin", "FinSet", "FinMass", "FIN_LAYOUTS"]


FIN_LAYOUTS = ("cruciform", "x")


_FIN_NAMES = {
    "cruciform": ("top", "starboard", "bottom", "port"),
    "x": ("top_starboard", "bottom_starboard", "bottom_port", "top_port"),
}


@dataclass(frozen=True)
class Fin:
    """A trapezoidal fin panel: planform in the plane through the hull axis.

    Local planform coordinates: ``xi`` aft from the root leading edge and ``eta`` radially out
    from the root chord. The root chord runs along ``eta = 0`` from ``xi = 0`` to ``c_r``. The
    tip chord runs along ``eta = span`` from ``xi = span tan(sweep)`` to that plus ``c_t``.

    Parameters
    ----------
    root_chord : float
        Root chord ``c_r`` [m], > 0.
    tip_chord : float
        Tip chord ``c_t`` [m], >= 0 (0 gives a triangular fin).
    span : float
        Radial height ``b`` from the root chord (hull surface) to the tip [m], > 0.
    sweep : float
        Leading-edge sweep, positive aft [rad], ``|sweep| < pi/2``.
    root_le_station : float
        Station of the root leading edge ``s_le`` [m aft of the nose].
    """

    root_chord: float
    tip_chord: float
    span: float
    sweep: float = 0.0
    root_le_station: float = 0.0

    def __post_init__(self) -> None:
        positive_field(self, "root_chord")
        nonnegative_field(self, "tip_chord")
        positive_field(self, "span")
        finite_field(self, "root_le_station")
        if not abs(finite_field(self, "sweep")) < math.pi / 2:
            raise SpecError("Fin", "sweep", f"must satisfy |sweep| < pi/2 rad, got {self.sweep}")

    @classmethod
    def from_tip_offset(
        cls,
        root_chord: float,
        tip_chord: float,
        span: float,
        tip_le_offset: float,
        root_le_station: float = 0.0,
    ) -> Fin:
        """Fin whose tip leading edge lies ``tip_le_offset`` [m] aft of the root leading edge."""
        span = as_float("Fin", "span", span, minimum=0.0, strictly=True)
        offset = as_float("Fin", "tip_le_offset", tip_le_offset)
        return cls(root_chord, tip_chord, span, math.atan2(offset, span), root_le_station)

    @property
    def tip_le_offset(self) -> float:
        """Axial offset of the tip leading edge aft of the root leading edge [m]."""
        return self.span * math.tan(self.sweep)

    @property
    def taper_ratio(self) -> float:
        """``lambda = c_t / c_r`` [-]."""
        return self.tip_chord / self.root_chord

    @property
    def area(self) -> float:
        """Planform area ``(c_r + c_t)/2 * span`` [m^2]."""
        return 0.5 * (self.root_chord + self.tip_chord) * self.span

    @property
    def aspect_ratio(self) -> float:
        """Panel aspect ratio ``span^2 / area`` [-] (double it for a fin pair reflected by the
        hull)."""
        return self.span**2 / self.area

    @property
    def mean_aerodynamic_chord(self) -> float:
        """``(2/3) c_r (1 + l + l^2)/(1 + l)`` with ``l`` the taper ratio [m]."""
        t = self.taper_ratio
        return 2.0 / 3.0 * self.root_chord * (1 + t + t * t) / (1 + t)

    @property
    def mac_height(self) -> float:
        """Height of the mean aerodynamic chord above the root ``(b/3)(1 + 2l)/(1 + l)`` [m]."""
        t = self.taper_ratio
        return self.span / 3.0 * (1 + 2 * t) / (1 + t)

    @property
    def mac_le_station(self) -> float:
        """Station of the leading edge of the mean aerodynamic chord [m aft of the nose]."""
        return self.root_le_station + self.mac_height * math.tan(self.sweep)

    @property
    def aerodynamic_centre(self) -> float:
        """Station of the quarter-chord point of the mean aerodynamic chord [m aft of nose]."""
        return self.mac_le_station + 0.25 * self.mean_aerodynamic_chord

    @property
    def centroid_height(self) -> float:
        """Height of the planform centroid above the root ``(b/3)(c_r + 2 c_t)/(c_r + c_t)``."""
        cr, ct = self.root_chord, self.tip_chord
        return self.span / 3.0 * (cr + 2 * ct) / (cr + ct)

    @property
    def centroid_station(self) -> float:
        """Station of the planform centroid [m aft of the nose]."""
        cr, ct, b = self.root_chord, self.tip_chord, self.span
        xi = (math.tan(self.sweep) * b * (cr + 2 * ct) + cr * cr + cr * ct + ct * ct) / (
            3.0 * (cr + ct)
        )
        return self.root_le_station + xi

    def local_span_bounds(self, s: npt.ArrayLike) -> tuple[np.ndarray | float, np.ndarray | float]:
        """Inner and outer heights of the planform above the root at stations ``s`` [m].

        A cut at station ``s`` crosses the planform for ``inner <= eta <= outer``. Both are 0
        where the cut misses the fin. For a fin whose trailing edge is not swept forward
        of the root trailing edge, ``inner`` is 0.
        """
        xi = np.asarray(s, dtype=float) - self.root_le_station
        cr, b = self.root_chord, self.span
        t = math.tan(self.sweep)
        k = t + (self.tip_chord - cr) / b  # trailing-edge slope d(xi)/d(eta)
        lo = np.zeros_like(xi)
        hi = np.full_like(xi, b)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if t > 0.0:  # leading edge: eta tan(sweep) <= xi
                hi = np.minimum(hi, xi / t)
            elif t < 0.0:
                lo = np.maximum(lo, xi / t)
            else:
                hi = np.where(xi >= 0.0, hi, -1.0)
            d = xi - cr  # trailing edge: eta k >= xi - c_r
            if k > 0.0:
                lo = np.maximum(lo, d / k)
            elif k < 0.0:
                hi = np.minimum(hi, d / k)
            else:
                hi = np.where(d <= 0.0, hi, -1.0)
        covered = hi > lo
        return np.where(covered, lo, 0.0)[()], np.where(covered, hi, 0.0)[()]

    def local_height(self, s: npt.ArrayLike) -> np.ndarray | float:
        """Radial height of the planform covering stations ``s`` [m]; 0 outside the fin.

        Vectorized. Used by strip-theory added mass.
        """
        lo, hi = self.local_span_bounds(s)
        return (np.asarray(hi) - np.asarray(lo))[()]

    def plate_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of the fin as a thin uniform plate about its centroid, local axes [kg m^2].

        Local axes: ``xi`` aft, ``eta`` radially out, ``zeta = xi x eta`` normal to the plate.
        The inertia is exact, by 8-point Gauss-Legendre in ``eta`` of the analytic chordwise
        moments.

        Parameters
        ----------
        mass : float
            Fin mass [kg].
        """
        sigma = part_mass(self, mass) / self.area
        x, w = np.polynomial.legendre.leggauss(8)
        b = self.span
        eta, w = 0.5 * b * (x + 1.0), 0.5 * b * w
        le = eta * math.tan(self.sweep)
        te = le + self.root_chord + (self.tip_chord - self.root_chord) * eta / b
        m0, m1, m2 = te - le, (te**2 - le**2) / 2, (te**3 - le**3) / 3
        xc = self.centroid_station - self.root_le_station
        ec = self.centroid_height
        i_xi = np.dot(w, (eta - ec) ** 2 * m0)
        i_eta = np.dot(w, m2 - 2 * xc * m1 + xc * xc * m0)
        p = np.dot(w, (eta - ec) * (m1 - xc * m0))
        return sigma * np.array([[i_xi, -p, 0.0], [-p, i_eta, 0.0], [0.0, 0.0, i_xi + i_eta]])


class FinMass(NamedTuple):
    """Mass properties of one fin of a ``FinSet``.

    Attributes
    ----------
    name : str
        ``"top"``, ``"starboard"``, ... (``"fin0"``, ... for other counts).
    roll_angle : float
        Roll angle of the fin from the top, about the hull axis [rad].
    mass : float
        Fin mass [kg].
    position : numpy.ndarray, shape (3,)
        Centroid in the datum frame, ``nose`` + offset from the nose tip [m].
    inertia : numpy.ndarray, shape (3, 3)
        Plate inertia about the centroid, body axes [kg m^2].
    """

    name: str
    roll_angle: float
    mass: float
    position: np.ndarray
    inertia: np.ndarray


def _surface_radius(hull: AxisymmetricHull | Ellipsoid, s: float, roll: float) -> float:
    """Distance from the hull axis to the surface at station ``s`` towards roll angle ``roll``."""
    if isinstance(hull, Ellipsoid):
        u = (s - hull.a) / hull.a
        if abs(u) > 1.0:
            return 0.0
        return math.sqrt(1 - u * u) / math.hypot(math.sin(roll) / hull.b, math.cos(roll) / hull.c)
    return float(hull.radius(s))


@dataclass(frozen=True)
class FinSet:
    """Identical fins spaced evenly around the hull.

    Parameters
    ----------
    fin : Fin
        The fin panel.
    layout : str
        ``"cruciform"``: the first fin on top (roll angles 0, 90, 180, 270 deg for 4 fins: top,
        starboard, bottom, port). ``"x"``: rotated by half a spacing (45, 135, 225, 315 deg).
    count : int
        Number of fins, >= 1.
    """

    fin: Fin
    layout: str = "cruciform"
    count: int = 4

    def __post_init__(self) -> None:
        if not isinstance(self.fin, Fin):
            raise SpecError("FinSet", "fin", f"must be a Fin, got {type(self.fin).__name__}")
        as_choice("FinSet", "layout", self.layout, FIN_LAYOUTS)
        as_count("FinSet", "count", self.count, 1, MAX_FINS)

    @property
    def roll_angles(self) -> tuple[float, ...]:
        """Roll angle of each fin from the top [rad]."""
        step = 2.0 * math.pi / self.count
        offset = 0.5 * step if self.layout == "x" else 0.0
        return tuple(offset + k * step for k in range(self.count))

    @property
    def names(self) -> tuple[str, ...]:
        """Fin names in ``roll_angles`` order."""
        if self.count == 4:
            return _FIN_NAMES[self.layout]
        return tuple(f"fin{k}" for k in range(self.count))

    @property
    def planform_area(self) -> float:
        """Total planform area of all fins [m^2]."""
        return self.count * self.fin.area

    @property
    def fin_area(self) -> float:
        """Planform area of one fin [m^2]."""
        return self.fin.area

    @property
    def mean_aerodynamic_chord(self) -> float:
        """Mean aerodynamic chord of a fin [m]."""
        return self.fin.mean_aerodynamic_chord

    @property
    def aspect_ratio(self) -> float:
        """Panel aspect ratio of a fin ``span^2 / area`` [-]."""
        return self.fin.aspect_ratio

    @property
    def aerodynamic_centre(self) -> float:
        """Station of the fins' aerodynamic centre (MAC quarter chord) [m aft of the nose]."""
        return self.fin.aerodynamic_centre

    def local_height(self, s: npt.ArrayLike) -> np.ndarray | float:
        """Radial height of one fin's planform at stations ``s`` [m]; 0 outside (vectorized)."""
        return self.fin.local_height(s)

    @staticmethod
    def radial_direction(roll: float) -> Float[np.ndarray, " 3"]:
        """Outward unit vector at roll angle ``roll`` [rad]: ``(0, sin roll, -cos roll)``."""
        return np.array([0.0, math.sin(roll), -math.cos(roll)])

    def root_radius(self, hull: AxisymmetricHull | Ellipsoid, roll: float = 0.0) -> float:
        """Radial position of the fin root: the hull radius averaged over the root chord [m].

        Parameters
        ----------
        hull : AxisymmetricHull or Ellipsoid
            The hull the fins sit on (its nose tip at station 0).
        roll : float
            Roll angle [rad]; matters only for a non-axisymmetric ``Ellipsoid``.
        """
        a = self.fin.root_le_station
        b = a + self.fin.root_chord
        value, _ = integrate.quad(lambda s: _surface_radius(hull, s, roll), a, b, limit=200)
        return value / self.fin.root_chord

    def fin_mass_properties(
        self,
        hull: AxisymmetricHull | Ellipsoid,
        *,
        fin_mass: float | None = None,
        areal_density: float | None = None,
        nose: npt.ArrayLike = (0, 0, 0),
    ) -> tuple[FinMass, ...]:
        """Mass, centroid and plate inertia of each fin, as thin flat plates.

        Give one of ``fin_mass`` [kg] or ``areal_density`` [kg/m^2]. The fin root sits at
        ``root_radius(hull, roll)`` from the axis. The centroid of the fin at roll ``phi`` is
        ``nose + (-s_c, 0, 0) + (r_root + eta_c) e_r(phi)``.

        Parameters
        ----------
        hull : AxisymmetricHull or Ellipsoid
            The hull carrying the fins.
        fin_mass : float, optional
            Mass of one fin [kg].
        areal_density : float, optional
            Fin areal density [kg/m^2].
        nose : array_like, shape (3,)
            Datum-frame position of the hull nose tip [m].

        Returns
        -------
        tuple of FinMass
            One entry per fin in ``roll_angles`` order; ``MassElement(name, mass, position,
            inertia)`` takes them as they are.
        """
        if (fin_mass is None) == (areal_density is None):
            raise SpecError(
                "FinSet", "fin_mass", "give exactly one of fin_mass [kg] or areal_density [kg/m^2]"
            )
        if fin_mass is None:
            m = as_float("FinSet", "areal_density", areal_density, minimum=0.0) * self.fin.area
        else:
            m = as_float("FinSet", "fin_mass", fin_mass, minimum=0.0)
        nose = np.asarray(nose, dtype=float)
        local = self.fin.plate_inertia(m)
        xi = np.array([-1.0, 0.0, 0.0])
        out = []
        for name, roll in zip(self.names, self.roll_angles, strict=True):
            er = self.radial_direction(roll)
            arm = self.root_radius(hull, roll) + self.fin.centroid_height
            pos = nose + np.array([-self.fin.centroid_station, 0.0, 0.0]) + arm * er
            R = np.column_stack((xi, er, np.cross(xi, er)))
            out.append(FinMass(name, roll, m, pos, rotate_inertia(local, R)))
        return tuple(out)

    def mass_properties(
        self, hull: AxisymmetricHull | Ellipsoid, **kwargs: Any
    ) -> tuple[float, Float[np.ndarray, " 3"], Float[np.ndarray, "3 3"]]:
        """Total mass [kg], centroid [m] and inertia about it [kg m^2] of all fins.

        Takes the same keyword arguments as ``fin_mass_properties``. The fins are combined
        with ``airshipsim.vehicle.mass.parallel_axis``.
        """
        fins = self.fin_mass_properties(hull, **kwargs)
        mass = sum(f.mass for f in fins)
        if mass == 0.0:
            return 0.0, np.mean([f.position for f in fins], axis=0), np.zeros((3, 3))
        # sums of arrays over the fins (count >= 1): arrays (sum's type allows the 0 of none)
        cg = cast(np.ndarray, sum(f.mass * f.position for f in fins)) / mass
        inertia = cast(
            np.ndarray, sum(parallel_axis(f.inertia, f.mass, f.position - cg) for f in fins)
        )
        return mass, cg, inertia
