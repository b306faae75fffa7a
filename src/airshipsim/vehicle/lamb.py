"""Lamb / Tuckerman added-mass factors of ellipsoids (spheroid, triaxial, sphere).

Build-time NumPy/SciPy code; see :mod:`.added_mass` for conventions and references.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from scipy.special import ellipeinc, ellipkinc, elliprd

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = [
    "EllipsoidFactors",
    "spheroid_factors",
    "ellipsoid_factors",
    "tuckerman_coefficients",
    "ellipsoid_added_mass",
]

# Series in e^2 of the prolate coefficients (docs/papers 001.1 expanded with
# atanh(e) = sum e^(2n+1)/(2n+1)); 64 terms reach 1e-17 for e^2 < 0.5.
_N = np.arange(1, 65, dtype=float)


_C_ALPHA = 1.0 / (2.0 * _N + 1.0)  # alpha0 = 2 (1 - e^2) sum e^(2n-2)/(2n+1)


_C_BETA = 2.0 / (4.0 * _N**2 - 1.0)  # beta0 = sum 2 e^(2n-2)/(4n^2 - 1)


_C_DIFF = 6.0 / ((2.0 * _N + 1.0) * (2.0 * _N + 3.0))  # (beta0 - alpha0)/e^2, no cancellation


def _horner(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    out = np.zeros_like(x)
    for c in coef[::-1]:
        out = out * x + c
    return out


def spheroid_factors(
    fineness: npt.ArrayLike,
) -> tuple[float, float, float] | tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lamb's added-mass factors of a prolate spheroid (Lamb 1932, §373; docs/papers 001.1).

    With ``e^2 = 1 - 1/f^2`` and ``L = atanh(e) = ln((1 + e) f)``::

        alpha0 = 2 (1 - e^2) (L - e) / e^3,   beta0 = 1/e^2 - (1 - e^2) L / e^3
        k1 = alpha0 / (2 - alpha0),   k2 = beta0 / (2 - beta0)
        k' = e^4 (beta0 - alpha0) / [(2 - e^2) (2 e^2 - (2 - e^2)(beta0 - alpha0))]

    For ``e^2 < 0.5`` they cancel catastrophically; their series in ``e^2`` (positive terms,
    ``beta0 - alpha0 = e^2 sum 6 e^(2m-2)/((2m+1)(2m+3))``) are summed instead. ``f = 1``
    gives ``k1 = k2 = 0.5``, ``k' = 0`` exactly.

    Parameters
    ----------
    fineness : float or array_like
        Length over maximum diameter ``f = a / b >= 1`` [-].

    Returns
    -------
    k1, k2, k_rot : float or numpy.ndarray
        Axial, transverse, rotational factors [-]: ``M11 = k1 rho V``, ``M22 = k2 rho V``,
        ``M55 = k' I_air``, ``I_air = rho V (a^2 + b^2)/5`` about the centre. ``ValueError``
        for a fineness below 1 or not finite.
    """
    f = np.asarray(fineness, dtype=float)
    bad = ~np.isfinite(f) | (f < 1.0)
    if np.any(bad):
        raise ValueError(f"fineness must be finite and >= 1, got {f[bad].flat[0]!r}")
    e2 = (f - 1.0) * (f + 1.0) / (f * f)
    series = e2 < 0.5
    xs = np.where(series, e2, 0.0)
    alpha_s = 2.0 * _horner(_C_ALPHA, xs) / (f * f)  # 1 - e^2 = 1/f^2
    beta_s, diff_s = _horner(_C_BETA, xs), _horner(_C_DIFF, xs)
    fc = np.where(series, 2.0, f)  # dummy f = 2 where the series is used
    xc = (fc - 1.0) * (fc + 1.0) / (fc * fc)
    e = np.sqrt(xc)
    L = np.log((1.0 + e) * fc)  # atanh(e), without the 1 - e cancellation
    alpha_c = 2.0 * (L - e) / (fc * fc * e**3)
    beta_c = (e - L / (fc * fc)) / e**3
    alpha, beta = np.where(series, alpha_s, alpha_c), np.where(series, beta_s, beta_c)
    diff = np.where(series, diff_s, (beta_c - alpha_c) / xc)
    k1 = np.where(e2 == 0.0, 0.5, alpha / (2.0 - alpha))
    k2 = np.where(e2 == 0.0, 0.5, beta / (2.0 - beta))
    k_rot = e2 * e2 * diff / ((2.0 - e2) * (2.0 - (2.0 - e2) * diff))
    return (float(k1), float(k2), float(k_rot)) if f.ndim == 0 else (k1, k2, k_rot)


class EllipsoidFactors(NamedTuple):
    """Inertia factors of a triaxial ellipsoid (semi-axes a, b, c along body x, y, z) [-]."""

    k1: float
    k2: float
    k3: float
    k1_rot: float
    k2_rot: float
    k3_rot: float
    alpha0: float
    beta0: float
    gamma0: float


def _axes(a: float, b: float, c: float) -> Float[np.ndarray, " 3"]:
    for name, v in zip("abc", (a, b, c), strict=True):
        if not (math.isfinite(float(v)) and float(v) > 0.0):
            raise ValueError(f"semi-axis {name} must be finite and > 0, got {float(v)!r}")
    return np.array([a, b, c], dtype=float)


def _g_integral(x: float, y: float, z: float, h: float = 1.0 / 32.0, t_max: float = 4.5) -> float:
    """``int_0^inf dl / [(x+l)^(1/2) (y+l)^(3/2) (z+l)^(3/2)]`` by the exp-sinh rule.

    ``l = l0 exp((pi/2) sinh t)`` makes the integrand decay double-exponentially at both ends,
    so the trapezoidal rule in ``t`` converges to ~1e-15 (checked against R_D differences).
    """
    t = np.arange(-round(t_max / h), round(t_max / h) + 1) * h
    lam = math.sqrt(min(x, y, z) * max(x, y, z)) * np.exp(0.5 * np.pi * np.sinh(t))
    dlam = lam * 0.5 * np.pi * np.cosh(t) * h
    return float(np.sum(dlam / np.sqrt((x + lam) * ((y + lam) * (z + lam)) ** 3)))


def ellipsoid_factors(a: float, b: float, c: float) -> EllipsoidFactors:
    """Lamb's inertia factors of a triaxial ellipsoid, any ordering of the axes (Lamb §§114, 373).

    ``alpha0 = abc int_0^inf dl / ((a^2 + l) Delta) = (2/3) abc R_D(b^2, c^2, a^2)`` (Carlson's
    integral: robust for any axes, equal ones included), ``beta0``, ``gamma0`` cyclically, sum 2;
    ``k_i = alpha_i / (2 - alpha_i)``. Rotation about x (docs/papers 001.1, sign-corrected)::

        e1 = (b^2 - c^2)/(b^2 + c^2),   k'_1 = e1^2 (gamma0 - beta0) / (2 e1 + (beta0 - gamma0))

    cyclically ``(c, a; alpha0 - gamma0)`` about y, ``(a, b; beta0 - alpha0)`` about z. As
    ``k'_1 = e1^2 rho1/(2 - rho1)``, ``rho1 = (gamma0 - beta0)/e1 = abc (b^2 + c^2) int dl /
    [(a^2+l)^(1/2) (b^2+l)^(3/2) (c^2+l)^(3/2)]``, the integral (no 0/0) is used for
    ``|e1| < 0.1``; ``k'_1 = 0`` for ``b = c`` (rotation about an axis of symmetry).

    Parameters
    ----------
    a, b, c : float
        Semi-axes along body x, y, z [m], any positive values.

    Returns
    -------
    EllipsoidFactors
        ``k1, k2, k3`` (translation along x, y, z), ``k1_rot, k2_rot, k3_rot`` (rotation about
        x, y, z) and ``alpha0, beta0, gamma0`` [-].
    """
    axes = _axes(a, b, c)
    if axes[0] == axes[1] == axes[2]:
        return EllipsoidFactors(0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 2 / 3, 2 / 3, 2 / 3)
    s = axes / axes.max()
    x = s * s
    abc = float(np.prod(s))
    coef = [
        (2.0 / 3.0) * abc * float(elliprd(x[(i + 1) % 3], x[(i + 2) % 3], x[i])) for i in (0, 1, 2)
    ]
    k = [ci / (2.0 - ci) for ci in coef]
    k_rot = []
    for i in (0, 1, 2):
        j, m = (i + 1) % 3, (i + 2) % 3  # pairs (b, c), (c, a), (a, b)
        p, r = axes[j] / axes.max(), axes[m] / axes.max()
        e = (axes[j] - axes[m]) / axes.max() * (p + r) / (p * p + r * r)  # raw difference: exact
        if e == 0.0:
            k_rot.append(0.0)
            continue
        if abs(e) >= 0.1:
            rho = (coef[m] - coef[j]) / e
        else:
            rho = abc * (x[j] + x[m]) * _g_integral(x[i], x[j], x[m])
        k_rot.append(float(e * e * rho / (2.0 - rho)))
    return EllipsoidFactors(*k, *k_rot, *coef)


def tuckerman_coefficients(a: float, b: float, c: float) -> tuple[float, ...]:
    """``(alpha0, beta0, gamma0)`` by Tuckerman's incomplete elliptic integrals (NACA Rep. 210).

    docs/papers 001.1 for ``A > B > C`` (sorted internally, mapped back to ``a, b, c``), with
    ``sin(phi0) = sqrt(A^2 - C^2)/A`` and SciPy's parameter ``m = k_e^2 = (A^2-B^2)/(A^2-C^2)``::

        alpha0 = 2ABC (F - E) / [(A^2 - B^2) sqrt(A^2 - C^2)],   F, E = F(phi0|m), E(phi0|m)
        beta0  = 2ABC sqrt(A^2-C^2) / [(A^2-B^2)(B^2-C^2)] [E - (B^2-C^2)/(A^2-C^2) F
                 - (A^2-B^2) C / (A B sqrt(A^2-C^2))]
        gamma0 = 2 [1 - A C E / (B sqrt(A^2 - C^2))] / (1 - C^2/B^2)

    Parameters
    ----------
    a, b, c : float
        Three distinct semi-axes along body x, y, z [m].

    Returns
    -------
    tuple of float
        ``(alpha0, beta0, gamma0)`` belonging to ``a, b, c`` [-].
    """
    axes = _axes(a, b, c)
    if len(set(axes.tolist())) < 3:
        raise ValueError(
            f"needs three distinct semi-axes, got {tuple(axes)}; use ellipsoid_factors"
        )
    order = np.argsort(-axes)
    A, B, C = axes[order] / axes.max()
    a2, b2, c2, two_abc = A * A, B * B, C * C, 2.0 * A * B * C
    root = math.sqrt(a2 - c2)
    phi0, m = math.asin(root / A), (a2 - b2) / (a2 - c2)
    F, E = float(ellipkinc(phi0, m)), float(ellipeinc(phi0, m))
    alpha0 = two_abc * (F - E) / ((a2 - b2) * root)
    beta0 = two_abc * root / ((a2 - b2) * (b2 - c2))
    beta0 *= E - (b2 - c2) / (a2 - c2) * F - (a2 - b2) * C / (A * B * root)
    gamma0 = 2 * (1 - A * C * E / (B * root)) / (1 - c2 / b2)
    out = np.empty(3)
    out[order] = (alpha0, beta0, gamma0)
    return tuple(float(v) for v in out)


def ellipsoid_added_mass(a: float, b: float, c: float, density: float) -> Float[np.ndarray, "6 6"]:
    """Diagonal 6x6 ``M_A`` of a triaxial ellipsoid about its centre (docs/papers 001.1).

    ``M_A = diag(K1, K2, K3, K'1, K'2, K'3)``, ``K_i = rho (4 pi/3) abc k_i``,
    ``K'_1 = rho (4 pi/3) abc (b^2 + c^2)/5 k'_1`` (cyclically); Frye's missing ``rho`` and his
    ``K3`` typo (printed with ``k1``) are corrected. No couplings about the centre.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along body x, y, z [m].
    density : float
        Air density [kg/m^3].

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        ``M_A`` [kg, kg m^2].
    """
    rho = float(density)
    if not (math.isfinite(rho) and rho >= 0.0):
        raise ValueError(f"density must be finite and >= 0, got {rho!r}")
    f = ellipsoid_factors(a, b, c)
    a, b, c = _axes(a, b, c)
    mass = rho * 4.0 / 3.0 * math.pi * a * b * c
    inertia = mass * np.array([b * b + c * c, c * c + a * a, a * a + b * b]) / 5.0  # of the air
    return np.diag(np.concatenate([mass * np.array(f[:3]), inertia * np.array(f[3:6])]))
