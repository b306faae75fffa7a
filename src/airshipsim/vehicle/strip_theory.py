"""Strip-theory added mass of an axisymmetric hull with a cruciform fin set (seed 003).

Build-time NumPy/SciPy code; see :mod:`.added_mass` for conventions and references.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import minimize_scalar

from airshipsim.constants import SCALE_FLOOR
from airshipsim.frames import transport_mass_matrix
from airshipsim.vehicle.lamb import ellipsoid_factors, spheroid_factors

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = ["cruciform_roll_factor", "strip_theory_added_mass"]


def _tanh_sinh(
    h: float = 1.0 / 8.0, t_max: float = 3.5
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tanh-sinh nodes on (0, 1) with complements ``1 - u`` (no cancellation) and weights."""
    t = np.arange(-round(t_max / h), round(t_max / h) + 1) * h
    y = 0.5 * np.pi * np.sinh(t)
    u, uc = 1.0 / (1.0 + np.exp(-2.0 * y)), 1.0 / (1.0 + np.exp(2.0 * y))
    return u, uc, h * np.pi * np.cosh(t) * u * uc


_TS = _tanh_sinh()


def _k44(q: float) -> float:
    """``k44`` of one radius ratio ``q = R/b`` in (0, 1) (see :func:`cruciform_roll_factor`)."""
    r2 = q * q
    B = 1.0 + r2 * r2  # slit half-width in the omega plane, b = 1
    th_r = math.acos(2.0 * r2 / B)  # fin root on the unit circle of the t plane

    def fin(tau, tauc):  # theta(tau) = th_r (1 - tau^2); F = d(x^2)/dtau, smooth in tau
        th = th_r * tauc * (1.0 + tau)
        w = B * np.cos(th)  # sq_t = sqrt(w^2 - 4 R^4)/tau, with w - 2R^2 written without 0/0
        sq_t = B * np.sin(0.5 * (th_r + th)) * (w + 2 * r2) * th_r
        sq_t = np.sqrt(sq_t * np.sinc(th_r * tau * tau / (2 * np.pi)))
        return 2.0 * B * np.sin(th) * th_r * 0.5 * (w + tau * sq_t) / sq_t

    u, uc, w = _TS
    F1 = fin(u, uc)
    tau, tauc = u[:, None], uc[:, None]
    total = 0.0
    for tp, tpc, d, wp in (
        (tau * u, tauc + tau * uc, -tau * uc, tau * w),  # tau' in (0, tau)
        (tau + tauc * u, tauc * uc, tauc * u, tauc * w),  # tau' in (tau, 1)
    ):
        kern = np.log(np.sin(th_r * (tauc * (1 + tau) + tpc * (1 + tp)))) - np.log(
            np.abs(np.sin(th_r * d * (tp + tau)))
        )
        total += float(np.sum((w * F1)[:, None] * wp * fin(tp, tpc) * kern))
    return total


def cruciform_roll_factor(ratio: npt.ArrayLike) -> float | np.ndarray:
    """Roll factor ``k44(R/b)`` of a 2-D circle of radius R with 4 fins of semi-span b.

    ``m'_44 = (2/pi) k44 rho b^4`` per unit length (docs/papers 003.1; Bryson 1954), exact in
    potential flow: ``zeta = z^2``, ``omega = zeta + R^4/zeta`` map the section onto a slit where
    the roll stream function is ``-|zeta|/2``; its Dirichlet energy is (docs/added_mass.md)
    ``k44 = int int d(x^2) d(y^2) ln|sin(th_x + th_y)/sin(th_x - th_y)|`` over the fin, ``th`` the
    angle on the unit circle; tanh-sinh quadrature (error < 1e-12). ``k44(0) = 1`` (four plates),
    ``k44(1) = 0`` (bare circle), ``k44 -> pi^2 (1 - R/b)^2`` for small fins, peak 1.026 at 0.30.

    Parameters
    ----------
    ratio : float or array_like
        ``R/b`` in 0..1 [-].

    Returns
    -------
    float or numpy.ndarray
        ``k44`` [-].
    """
    q = np.asarray(ratio, dtype=float)
    if np.any(~np.isfinite(q) | (q < 0.0) | (q > 1.0)):
        raise ValueError(f"R/b must be in [0, 1], got {q[~((q >= 0) & (q <= 1))].flat[0]!r}")
    uniq, inv = np.unique(q, return_inverse=True)
    vals = np.array([1.0 if v < 1e-6 else 0.0 if v >= 1.0 else _k44(float(v)) for v in uniq])
    out = vals[inv].reshape(q.shape)
    return float(out) if q.ndim == 0 else out


def _gauss(lo: float, hi: float, n: int, order: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre rule with ``n`` panels on [lo, hi]: (nodes, weights)."""
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(lo, hi, n + 1)
    half = 0.5 * np.diff(edges)[:, None]
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    return (mid + half * x).ravel(), (half * w).ravel()


def _sample(func: Callable[[np.ndarray], npt.ArrayLike], s: np.ndarray, name: str) -> np.ndarray:
    v = np.broadcast_to(np.asarray(func(s), dtype=float), s.shape)
    bad = ~np.isfinite(v) | (v < 0.0)
    if np.any(bad):
        i = np.flatnonzero(bad)[0]
        raise ValueError(f"{name}(s) must be finite and >= 0, got {v[i]!r} at s = {s[i]!r}")
    return v


def _support(
    fin_height: Callable[[np.ndarray], npt.ArrayLike], length: float, n: int
) -> list[tuple[float, float]]:
    """Intervals of [0, length] where ``fin_height > 0``; edges located by bisection."""
    grid = np.linspace(0.0, length, 8 * n + 1)
    pos = _sample(fin_height, grid, "fin_height") > 0.0
    idx = np.flatnonzero(pos[1:] != pos[:-1])
    lo, hi, rising = grid[idx], grid[idx + 1], ~pos[idx]
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        move_hi = (_sample(fin_height, mid, "fin_height") > 0.0) == rising
        lo, hi = np.where(move_hi, lo, mid), np.where(move_hi, mid, hi)
    edge = 0.5 * (lo + hi)
    starts = ([0.0] if pos[0] else []) + list(edge[rising])
    ends = list(edge[~rising]) + ([length] if pos[-1] else [])
    return list(zip(starts, ends, strict=True))


def _strip_block(m0: float, m1: float, m2: float, m44: float = 0.0) -> Float[np.ndarray, "6 6"]:
    """6x6 of slices with ``int m' = m0``, ``int m' x = m1``, ``int m' x^2 = m2`` (eqs. 20-24)."""
    M = np.zeros((6, 6))
    M[1, 1] = M[2, 2] = m0  # sway, heave
    M[1, 5] = M[5, 1] = m1  # sway-yaw: v + r x
    M[2, 4] = M[4, 2] = -m1  # heave-pitch: w - q x
    M[4, 4] = M[5, 5] = m2
    M[3, 3] = m44
    return M


def strip_theory_added_mass(
    length: float,
    radius: Callable[[np.ndarray], npt.ArrayLike],
    density: float,
    s_ref: float,
    *,
    fin_height: Callable[[np.ndarray], npt.ArrayLike] | None = None,
    fin_efficiency: float = 1.0,
    fin_roll: bool = True,
    n_slices: int = 400,
    correction: str = "lamb",
) -> Float[np.ndarray, "6 6"]:
    """Full 6x6 ``M_A`` of an axisymmetric hull with cruciform fins, by strip theory.

    Seed 003 (docs/papers 003.1, eqs. 20-24). A slice at body ``x = s_ref - s`` moves with sway
    ``v + r x`` and heave ``w - q x``: ``M22 = int m'22``, ``M26 = +int m'22 x``,
    ``M66 = int m'22 x^2``; ``M33 = int m'33``, ``M35 = -int m'33 x``, ``M55 = int m'33 x^2``.

    Hull: ``m'22 = m'33 = rho pi R^2``, ``M11 = k1 rho V`` (Lamb, equivalent spheroid of
    fineness ``length / (2 R_max)``; oblate ones via :func:`ellipsoid_factors`), ``M44 = 0``.
    ``correction="none"``: pure slender-body strip theory (``M22 = rho V``). ``"lamb"``: about
    the centre of volume C the hull terms become ``M22 = M33 = k2 rho V`` and ``M55 = M66 =
    k' I_air``, ``I_air = rho int pi R^2 (x_C^2 + R^2/4) ds``, then move to the reference point
    (exact for a prolate spheroid). Fins, ``b = R + h``: ``m'_F22 = m'_F33 = rho pi
    (b - R^2/b)^2``, ``m'_F44 = (2/pi) k44(R/b) rho b^4``, times ``fin_efficiency``; the fin
    extent (``fin_height > 0``) is located to machine precision and integrated on its own.

    Parameters
    ----------
    length : float
        Hull length [m].
    radius : callable
        Vectorized ``radius(s)``: hull radius [m] at stations ``s`` in [0, length], measured
        aft from the nose tip [m].
    density : float
        Air density [kg/m^3].
    s_ref : float
        Station of the reference point on the axis [m]; the result is about that point.
    fin_height : callable, optional
        Vectorized ``fin_height(s)``: radial height of the 4 fins (+ or X) above the hull [m],
        0 where there are none.
    fin_efficiency : float
        3-D efficiency ``eta_f`` of the fin terms [-].
    fin_roll : bool
        Include the fin roll term ``m_F44``.
    n_slices : int
        Slices (4-point Gauss-Legendre panels) along the hull.
    correction : {"lamb", "none"}
        Hull correction (docs/added_mass.md).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        Symmetric positive semi-definite ``M_A`` about the reference point [kg, kg m, kg m^2].
    """
    L, rho, s_ref, eta = (float(v) for v in (length, density, s_ref, fin_efficiency))
    for name, v, lo in (
        ("length", L, SCALE_FLOOR),
        ("density", rho, 0.0),
        ("fin_efficiency", eta, 0.0),
    ):
        if not (math.isfinite(v) and v >= lo):
            raise ValueError(f"{name} must be finite and {'> 0' if lo else '>= 0'}, got {v!r}")
    if not math.isfinite(s_ref):
        raise ValueError(f"s_ref must be finite, got {s_ref!r}")
    if int(n_slices) != n_slices or n_slices < 1:
        raise ValueError(f"n_slices must be a positive integer, got {n_slices!r}")
    if correction not in ("lamb", "none"):
        raise ValueError(f"correction must be 'lamb' or 'none', got {correction!r}")
    n = int(n_slices)
    s, w = _gauss(0.0, L, n)
    R = _sample(radius, s, "radius")
    area = np.pi * R * R
    vol = float(w @ area)
    if vol <= 0.0:
        raise ValueError("radius(s) is zero everywhere: the hull has no volume")
    x = s_ref - s
    m0 = rho * vol
    M = _strip_block(m0, rho * float(w @ (area * x)), rho * float(w @ (area * x * x)))
    i = int(np.argmax(R))  # equivalent spheroid: maximum radius refined between the samples
    bounds = (max(0.0, s[i] - L / n), min(L, s[i] + L / n))
    neg_r = lambda t: -float(np.ravel(np.asarray(radius(np.array([t])), dtype=float))[0])
    res = minimize_scalar(neg_r, bounds=bounds, method="bounded", options={"xatol": 1e-10 * L})
    r_max = max(float(R[i]), -float(res.fun))
    fineness = L / (2.0 * r_max)
    if fineness >= 1.0:
        k1, k2, k_rot = spheroid_factors(fineness)
    else:
        ef = ellipsoid_factors(0.5 * L, r_max, r_max)
        k1, k2, k_rot = ef.k1, ef.k2, ef.k2_rot
    M[0, 0] = k1 * rho * vol
    if correction == "lamb":
        s_c = float(w @ (area * s)) / vol
        i_strip = rho * float(w @ (area * (s_c - s) ** 2))
        i_air = i_strip + rho * float(w @ (area * R * R)) / 4.0
        dM = _strip_block((k2 - 1.0) * m0, 0.0, k_rot * i_air - i_strip)  # about C
        M += transport_mass_matrix(np.asarray(dM), np.array([s_ref - s_c, 0.0, 0.0]))
    if fin_height is not None:
        F0 = F1 = F2 = F44 = 0.0
        for e0, e1 in _support(fin_height, L, n):
            sf, wf = _gauss(e0, e1, max(1, math.ceil(n * (e1 - e0) / L)))
            Rf, hf = _sample(radius, sf, "radius"), _sample(fin_height, sf, "fin_height")
            bf = Rf + hf
            mf = rho * np.pi * (hf * (2.0 * Rf + hf) / bf) ** 2  # rho pi (b - R^2/b)^2
            xf = s_ref - sf
            F0, F1, F2 = F0 + wf @ mf, F1 + wf @ (mf * xf), F2 + wf @ (mf * xf * xf)
            if fin_roll:
                F44 += wf @ (2.0 / np.pi * rho * cruciform_roll_factor(Rf / bf) * bf**4)
        M += eta * _strip_block(F0, F1, F2, F44)
    return 0.5 * (M + M.T)
