"""Tabulated and analytic-family hulls: ``ProfileHull`` and Gertler's series (GNVR, NPL).

Conventions and quadrature: see :mod:`.hull_base`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import interpolate

from airshipsim.vehicle.hull_base import (
    PI,
    AxisymmetricHull,
    nonnegative_field,
    positive_field,
    store_field,
)
from airshipsim.vehicle.validation import SpecError, as_float

__all__ = ["ProfileHull", "GertlerHull", "GERTLER_PROFILES", "standard_hull"]


@dataclass(frozen=True)
class ProfileHull(AxisymmetricHull):
    """Axisymmetric hull from a table of radii at stations.

    Between the stations the radius is a shape-preserving monotone cubic
    (``scipy.interpolate.PchipInterpolator``, ``interpolation="pchip"``) or straight lines
    (``"linear"``). PCHIP never overshoots the tabulated radii, so the largest radius is a table
    value. Non-zero end radii are allowed and give flat end discs.

    Parameters
    ----------
    stations : sequence of float
        Stations [m aft of the nose]: the first is 0, and they strictly increase. The last
        is the length.
    radii : sequence of float
        Radii at the stations [m], >= 0, not all zero.
    interpolation : str
        ``"pchip"`` (default) or ``"linear"``.
    """

    stations: tuple
    radii: tuple
    interpolation: str = "pchip"
    _spline: object = field(init=False, repr=False, compare=False)
    _slope: object = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        name = type(self).__name__
        s = self._array("stations")
        r = self._array("radii")
        if s.size != r.size:
            raise SpecError(
                name, "radii", f"must have one radius per station ({s.size}), got {r.size}"
            )
        if s[0] != 0.0:
            raise SpecError(name, "stations", f"must start at 0 (the nose), got {s[0]}")
        steps = np.diff(s)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0))
            raise SpecError(
                name,
                "stations",
                f"must be strictly increasing, got {s[i]} then {s[i + 1]} at index {i + 1}",
            )
        if np.any(r < 0.0):
            i = int(np.argmax(r < 0.0))
            raise SpecError(name, "radii", f"must be >= 0, got {r[i]} at index {i}")
        if not np.any(r > 0.0):
            raise SpecError(name, "radii", "must not all be zero")
        if self.interpolation == "pchip":
            spline = interpolate.PchipInterpolator(s, r, extrapolate=False)
        elif self.interpolation == "linear":
            spline = interpolate.make_interp_spline(s, r, k=1)
        else:
            raise SpecError(
                name, "interpolation", f"must be 'pchip' or 'linear', got {self.interpolation!r}"
            )
        store_field(self, "stations", tuple(s.tolist()))
        store_field(self, "radii", tuple(r.tolist()))
        store_field(self, "_spline", spline)
        store_field(self, "_slope", spline.derivative())

    def _array(self, key: str) -> np.ndarray:
        name = type(self).__name__
        try:
            arr = np.asarray(getattr(self, key), dtype=float)
        except (TypeError, ValueError):
            raise SpecError(name, key, "must be a sequence of numbers") from None
        if arr.ndim != 1 or arr.size < 2:
            raise SpecError(
                name, key, f"must be a 1-D sequence of >= 2 numbers, got shape {arr.shape}"
            )
        if not np.all(np.isfinite(arr)):
            raise SpecError(name, key, "must contain only finite numbers")
        return arr

    @classmethod
    def from_hull(
        cls,
        hull: AxisymmetricHull,
        n: int = 201,
        *,
        spacing: str = "cosine",
        interpolation: str = "pchip",
    ) -> ProfileHull:
        """Tabulate another axisymmetric hull at ``n`` stations.

        Parameters
        ----------
        hull : AxisymmetricHull
            The hull to sample.
        n : int
            Number of stations (>= 2).
        spacing : str
            ``"cosine"`` clusters the stations at the nose and tail; ``"uniform"`` does not.
        interpolation : str
            Passed to the new ``ProfileHull``.
        """
        if n < 2:
            raise SpecError(cls.__name__, "n", f"must be >= 2, got {n}")
        t = np.linspace(0.0, 1.0, int(n))
        if spacing == "cosine":
            t = 0.5 * (1.0 - np.cos(PI * t))
        elif spacing != "uniform":
            raise SpecError(
                cls.__name__, "spacing", f"must be 'cosine' or 'uniform', got {spacing!r}"
            )
        s = hull.length * t
        return cls(tuple(s), tuple(np.asarray(hull.radius(s), dtype=float)), interpolation)

    @property
    def length(self) -> float:
        """Last station [m]."""
        return self.stations[-1]

    @property
    def _breaks(self) -> tuple[float, ...]:
        return self.stations

    def _r2(self, s):
        return np.nan_to_num(self._spline(s)) ** 2

    def _rdr(self, s):
        return np.nan_to_num(self._spline(s)) * np.nan_to_num(self._slope(s))

    @property
    def max_diameter(self) -> float:
        """``2 max(radii)`` [m] (the interpolants do not overshoot the table)."""
        return 2.0 * max(self.radii)


@dataclass(frozen=True)
class GertlerHull(AxisymmetricHull):
    """Gertler (1950) Series-58 body of revolution: ``(r/D)^2`` is a 6th-degree polynomial.

    ``(r/D)^2 = P(x) = sum_{i=1..6} a_i x^i`` with ``x = s/L``, so ``P(0) = 0``. The six
    ``a_i`` solve ``P(1) = 0``, ``P(m) = 1/4``, ``P'(m) = 0``, ``P'(0) = 2 r0``,
    ``P'(1) = -2 r1`` and ``∫_0^1 P dx = cp/4``. Here ``r0 = R0 L / D^2`` and
    ``r1 = R1 L / D^2`` are the nose and tail radii of curvature made non-dimensional.
    ``cp = V / (pi/4 D^2 L)`` is the prismatic coefficient. The volume is
    ``cp pi/4 D^2 L`` exactly.

    Source: M. Gertler, "Resistance experiments on a systematic series of streamlined bodies
    of revolution - for application to the design of high-speed submarines", DTMB Report
    C-297 (1950). Airship studies use the same parametrisation for envelopes (e.g. Manikandan,
    Shah, Priyan, Singh & Pant, "A parametric design approach for multi-lobed hybrid airships",
    The Aeronautical Journal, 2023, "Gertler shape coefficients"). ``GERTLER_PROFILES`` lists
    fitted parameters of named envelopes.

    Parameters
    ----------
    length : float
        Length [m], > 0.
    diameter : float
        Maximum diameter D [m], > 0.
    m : float
        Station of the maximum section as a fraction of the length, in (0, 1).
    r0 : float
        Non-dimensional nose radius ``R0 L / D^2``, >= 0.
    r1 : float
        Non-dimensional tail radius ``R1 L / D^2``, >= 0.
    cp : float
        Prismatic coefficient, in (0, 1).
    """

    length: float
    diameter: float
    m: float
    r0: float
    r1: float
    cp: float
    coefficients: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        name = type(self).__name__
        for key in ("length", "diameter", "m", "cp"):
            positive_field(self, key)
        for key in ("r0", "r1"):
            nonnegative_field(self, key)
        for key in ("m", "cp"):
            if getattr(self, key) >= 1.0:
                raise SpecError(name, key, f"must be < 1, got {getattr(self, key)}")
        m = self.m
        A = np.array(
            [
                [1.0, 0, 0, 0, 0, 0],
                [1.0] * 6,
                [m**i for i in range(1, 7)],
                [i * m ** (i - 1) for i in range(1, 7)],
                [float(i) for i in range(1, 7)],
                [1.0 / (i + 1) for i in range(1, 7)],
            ]
        )
        rhs = np.array([2 * self.r0, 0.0, 0.25, 0.0, -2 * self.r1, self.cp / 4])
        coeffs = np.linalg.solve(A, rhs)
        x = np.linspace(0.0, 1.0, 2001)
        p = np.polynomial.polynomial.polyval(x, np.concatenate(([0.0], coeffs)))
        if p.min() < -1e-9 or p.max() > 0.25 * (1 + 1e-6):
            raise SpecError(
                name,
                "m, r0, r1, cp",
                f"give no valid profile: (r/D)^2 ranges over [{p.min():.4g}, {p.max():.4g}], "
                f"outside [0, 1/4] (m={m}, r0={self.r0}, r1={self.r1}, cp={self.cp})",
            )
        store_field(self, "coefficients", tuple(coeffs.tolist()))

    @property
    def _breaks(self) -> tuple[float, float, float]:
        return (0.0, self.m * self.length, self.length)

    def _r2(self, s: np.ndarray) -> np.ndarray:
        c = np.concatenate(([0.0], self.coefficients))
        return self.diameter**2 * np.polynomial.polynomial.polyval(s / self.length, c)

    def _rdr(self, s: np.ndarray) -> np.ndarray:
        dc = np.array([i * a for i, a in enumerate(self.coefficients, start=1)])
        dp = np.polynomial.polynomial.polyval(s / self.length, dc)
        return 0.5 * self.diameter**2 * dp / self.length

    @property
    def max_diameter(self) -> float:
        """D [m] (``P(m) = 1/4`` and ``P <= 1/4`` was checked)."""
        return self.diameter

    @property
    def volume(self) -> float:
        """``cp pi/4 D^2 L`` [m^3]."""
        return self.cp * PI / 4.0 * self.diameter**2 * self.length


#: Gertler parameters ``(m, r0, r1, cp, fineness L/D)`` of named envelope profiles. These are
#: fits of the published profiles. They were taken from public envelope-design code that
#: tabulates them as ``STANDARD_ENVELOPES`` (Gertler envelope generator, ``(m1, r0, r1, cp,
#: l2d)``). They were not checked against the primary papers. A second tabulation of GNVR in
#: the same code family reads (0.4143, 0.5999, 0.1762, 0.6163, 3.05).
#: GNVR: the Indian aerostat envelope of G. N. V. Rao (NAL), used by IIT Bombay studies.
#: NPL: the National Physical Laboratory (UK) low-drag envelope.
GERTLER_PROFILES = {
    "GNVR": (0.415, 0.600, 0.180, 0.615, 3.044),
    "NPL": (0.432, 0.589, 0.425, 0.667, 4.000),
}


def standard_hull(name: str, length: float) -> GertlerHull:
    """A named standard envelope profile as a ``GertlerHull`` of the given length.

    Parameters
    ----------
    name : str
        A key of ``GERTLER_PROFILES`` (``"GNVR"``, ``"NPL"``).
    length : float
        Envelope length [m]; the diameter follows from the profile's fineness ratio.

    Returns
    -------
    GertlerHull
    """
    if name not in GERTLER_PROFILES:
        allowed = ", ".join(repr(k) for k in GERTLER_PROFILES)
        raise SpecError("standard_hull", "name", f"must be one of {allowed}, got {name!r}")
    m, r0, r1, cp, fineness = GERTLER_PROFILES[name]
    length = as_float("standard_hull", "length", length, minimum=0, strictly=True)
    return GertlerHull(length, length / fineness, m, r0, r1, cp)
