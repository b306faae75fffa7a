"""Added-mass factors and matrices (``airshipsim.vehicle.added_mass``).

Every test states its tolerance and where the expected value comes from. Sources:
docs/papers 001.1 (Lamb / Tuckerman, Tri-Turbofan numbers), 003.1 (strip theory with fins);
Lamb (1932) §373; closed forms re-evaluated here in 60-digit ``decimal`` arithmetic.
"""

from decimal import Decimal, getcontext

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from airshipsim.frames import transport_mass_matrix
from airshipsim.vehicle.added_mass import (
    cruciform_roll_factor,
    ellipsoid_added_mass,
    ellipsoid_factors,
    spheroid_factors,
    strip_theory_added_mass,
    tuckerman_coefficients,
)

RHO = 1.225


def lamb_decimal(fineness):
    """Textbook closed form (docs/papers 001.1) in 60-digit decimal arithmetic."""
    getcontext().prec = 60
    f = Decimal(fineness)  # the exact binary value of the float
    one, two = Decimal(1), Decimal(2)
    e2 = one - one / (f * f)
    e = e2.sqrt()
    log = ((one + e) / (one - e)).ln()
    alpha = two * (one - e2) / e**3 * (log / two - e)
    beta = one / e2 - (one - e2) / (two * e**3) * log
    d = beta - alpha
    k_rot = e2 * e2 * d / ((two - e2) * (two * e2 - (two - e2) * d))
    return float(alpha / (two - alpha)), float(beta / (two - beta)), float(k_rot)


def spheroid_radius(a, b):
    """Radius of a prolate spheroid of semi-axes a (along the axis) and b, nose at s = 0."""
    return lambda s: b * np.sqrt(np.clip(1.0 - ((s - a) / a) ** 2, 0.0, None))


# --- Lamb's prolate-spheroid factors -----------------------------------------------------


@pytest.mark.parametrize("fineness", [1.0001, 1.01, 1.3, 1.5, 2.0, 4.0, 6.0, 10.0, 50.0])
def test_spheroid_factors_match_closed_form(fineness):
    """1e-12 relative against the closed form in 60 digits (measured max 9e-16)."""
    got = spheroid_factors(fineness)
    want = lamb_decimal(fineness)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0.0)


def test_lamb_table_fineness_4():
    """Lamb's table (docs/papers 001.1): k1 = 0.0816, k2 = 0.8598, k' = 0.6079, printed digits."""
    k1, k2, k_rot = spheroid_factors(4.0)
    assert (round(k1, 4), round(k2, 4), round(k_rot, 4)) == (0.0816, 0.8598, 0.6079)


def test_sphere_limit_is_exact():
    """Fineness exactly 1: k1 = k2 = 0.5, k' = 0 exactly (scalar and array input)."""
    assert spheroid_factors(1.0) == (0.5, 0.5, 0.0)
    k1, k2, k_rot = spheroid_factors(np.array([1.0, 1.0]))
    assert np.all(k1 == 0.5) and np.all(k2 == 0.5) and np.all(k_rot == 0.0)


@pytest.mark.parametrize("delta", [1e-4, 1e-6, 1e-8])
def test_continuous_at_sphere(delta):
    """Near f = 1 (e^2 = 2 delta): the slopes dk1/df = -0.6, dk2/df = 0.3 and k' = e^4/6.

    From the series: alpha0 = 2/3 - (4/15) e^2, beta0 = 2/3 + (2/15) e^2, k' = e^4/6 + O(e^6),
    so the relative error is O(delta): tolerance 10 delta.
    """
    k1, k2, k_rot = spheroid_factors(1.0 + delta)
    assert (k1 - 0.5) / delta == pytest.approx(-0.6, rel=10 * delta)
    assert (k2 - 0.5) / delta == pytest.approx(0.3, rel=10 * delta)
    e2 = (2.0 + delta) * delta / (1.0 + delta) ** 2
    assert k_rot == pytest.approx(e2 * e2 / 6.0, rel=10 * delta)


def test_no_jump_where_series_meets_closed_form():
    """At the series/closed-form switch e^2 = 0.5 (f = sqrt 2) both sides match the
    60-digit closed form to 1e-14 relative (measured 2.7e-15), so there is no jump."""
    for f in np.sqrt(2.0) * np.array([1 - 1e-12, 1 + 1e-12]):
        np.testing.assert_allclose(spheroid_factors(f), lamb_decimal(f), rtol=1e-14, atol=0.0)


def test_large_fineness_is_sensible():
    """Up to f = 50: finite, k1 falls to ~0, k2 and k' rise to ~1 (Lamb 1932, §373 table)."""
    f = np.linspace(1.0, 50.0, 400)
    k1, k2, k_rot = spheroid_factors(f)
    assert np.all(np.isfinite(k1) & np.isfinite(k2) & np.isfinite(k_rot))
    assert np.all(np.diff(k1) < 0) and np.all(np.diff(k2) > 0) and np.all(np.diff(k_rot) > 0)
    assert k1[-1] < 2e-3 and k2[-1] > 0.997 and k_rot[-1] > 0.99


@pytest.mark.parametrize("bad", [0.99, -1.0, np.nan, np.inf])
def test_spheroid_factors_rejects_bad_fineness(bad):
    with pytest.raises(ValueError, match="fineness"):
        spheroid_factors(bad)
    with pytest.raises(ValueError, match=str(bad)):
        spheroid_factors([2.0, bad])


# --- triaxial ellipsoid -------------------------------------------------------------------

axis = st.floats(min_value=0.02, max_value=50.0, allow_nan=False)


@given(axis, axis, axis)
def test_ellipsoid_coefficients_sum_to_two(a, b, c):
    """alpha0 + beta0 + gamma0 = 2 (Lamb §114) to 1e-13; factors finite and positive."""
    f = ellipsoid_factors(a, b, c)
    assert f.alpha0 + f.beta0 + f.gamma0 == pytest.approx(2.0, abs=1e-13)
    assert all(np.isfinite(v) and v >= 0.0 for v in f)


@given(axis, axis, axis)
def test_tuckerman_elliptic_form_matches_carlson(a, b, c):
    """Tuckerman's elliptic-integral form equals the R_D form (1e-9 abs, measured 8e-14)."""
    assume(min(abs(a - b), abs(b - c), abs(a - c)) > 1e-3 * max(a, b, c))  # divides by them
    f = ellipsoid_factors(a, b, c)
    np.testing.assert_allclose(tuckerman_coefficients(a, b, c), f[6:], rtol=0, atol=1e-9)


@pytest.mark.parametrize("fineness", [1.0001, 1.01, 1.1, 1.2, 2.0, 4.0, 10.0, 50.0])
def test_ellipsoid_reduces_to_prolate_spheroid(fineness):
    """b = c: k1, k2 = k3 and k'_2 = k'_3 equal spheroid_factors, k'_1 = 0 (1e-9 relative).

    The cases below f = 1.15 use the integral branch of k', the others the R_D difference.
    The prolate axis may be any body axis: the permuted ellipsoid gives permuted factors.
    """
    k1, k2, k_rot = spheroid_factors(fineness)
    f = ellipsoid_factors(fineness, 1.0, 1.0)
    np.testing.assert_allclose(f[:6], [k1, k2, k2, 0.0, k_rot, k_rot], rtol=1e-9, atol=0.0)
    g = ellipsoid_factors(2.0, 2.0 * fineness, 2.0)  # long axis along y
    np.testing.assert_allclose(g[:6], [k2, k1, k2, k_rot, 0.0, k_rot], rtol=1e-9, atol=0.0)


def test_sphere_and_oblate_cases():
    """Sphere exactly (0.5, 0.5, 0.5, 0, 0, 0); oblate / disk-like cases finite (no NaN).

    Thin disk of radius 1 (c = 1e-4): K3 -> (8/3) rho and K'_1 -> (16/45) rho (Lamb 1932, the
    circular-disk limit), 1e-3 relative (measured 3e-5).
    """
    assert ellipsoid_factors(3.0, 3.0, 3.0)[:6] == (0.5, 0.5, 0.5, 0.0, 0.0, 0.0)
    for axes in [(2, 2, 1), (1, 2, 2), (2, 1, 2), (1, 1, 1e-3), (5, 3, 3 + 1e-12)]:
        assert np.all(np.isfinite(ellipsoid_factors(*axes)))
    M = ellipsoid_added_mass(1.0, 1.0, 1e-4, 1.0)
    assert M[2, 2] == pytest.approx(8.0 / 3.0, rel=1e-3)
    assert M[3, 3] == pytest.approx(16.0 / 45.0, rel=1e-3)


def test_tri_turbofan_hull():
    """Seed 001 hull a, b, c = 22, 12.75, 10.5 in (docs/papers 001.1), printed digits.

    In Frye's pairing (b = 12.75 in along y) the k's are as printed. With the physical axes
    (12.75 in is the half-height, along z in FRD) the y and z values swap.
    """
    f = ellipsoid_factors(22.0, 12.75, 10.5)
    assert np.round(f[6:], 4).tolist() == [0.3652, 0.7289, 0.9058]
    assert np.round(f[:3], 4).tolist() == [0.2234, 0.5735, 0.8279]
    assert np.round(f[3:6], 4).tolist() == [0.0315, 0.2981, 0.1426]
    g = ellipsoid_factors(22.0, 10.5, 12.75)
    assert np.round([g.k2, g.k3, g.k2_rot, g.k3_rot], 4).tolist() == [
        0.8279,
        0.5735,
        0.1426,
        0.2981,
    ]
    inch = 0.0254
    M = ellipsoid_added_mass(22 * inch, 12.75 * inch, 10.5 * inch, RHO)
    assert np.round(np.diag(M)[:3], 4).tolist() == [0.0553, 0.1420, 0.2050]
    np.testing.assert_allclose(np.diag(M)[3:], [2.74e-4, 5.66e-3, 2.95e-3], rtol=2e-3)
    assert np.count_nonzero(M - np.diag(np.diag(M))) == 0


@pytest.mark.parametrize("bad", [(0, 1, 1), (1, -2, 1), (1, 1, np.nan), (np.inf, 1, 1)])
def test_ellipsoid_rejects_bad_axes(bad):
    with pytest.raises(ValueError, match="semi-axis"):
        ellipsoid_factors(*bad)


# --- fin roll factor ----------------------------------------------------------------------


def k44_fourier(q, n=2**20):
    """Independent check: Fourier energy of the roll stream function on the unit circle.

    k44 = (pi^2/4) sum_n n C_n^2 with C_n the cosine coefficients of g(B cos theta);
    converges like 1/n (about 1e-6 relative at n = 2^20).
    """
    r2, B = q * q, 1.0 + q**4
    w = np.abs(B * np.cos(2 * np.pi * np.arange(n) / n))
    g = np.where(w > 2 * r2, 0.5 * (w + np.sqrt(np.maximum(w * w - 4 * r2 * r2, 0))), r2)
    c = np.fft.rfft(g)[1 : n // 2] / n
    return np.pi**2 * np.sum(np.arange(1, n // 2) * np.abs(c) ** 2)


def test_cruciform_roll_factor_limits_and_fourier_check():
    """k44: four plates k44(0) = 1 (m'44 = 2 rho b^4/pi, exact); bare circle k44(1) = 0;
    small fins k44 -> pi^2 (1 - q)^2 (flat-wall image, error O(1 - q)); the independent
    Fourier evaluation agrees to 1e-5 at q = 0.25, 0.5, 0.75 (measured 1.2e-6)."""
    assert cruciform_roll_factor(0.0) == 1.0 and cruciform_roll_factor(1.0) == 0.0
    assert cruciform_roll_factor(1e-3) == pytest.approx(1.0, abs=1e-9)
    for q in (0.999, 0.9999):
        assert cruciform_roll_factor(q) / (np.pi**2 * (1 - q) ** 2) == pytest.approx(
            1, abs=3 * (1 - q)
        )
    for q in (0.25, 0.5, 0.75):
        assert cruciform_roll_factor(q) == pytest.approx(k44_fourier(q), rel=1e-5)
    assert cruciform_roll_factor(0.0) == pytest.approx(k44_fourier(0.0), rel=1e-9)
    with pytest.raises(ValueError, match="R/b"):
        cruciform_roll_factor(1.5)


# --- strip theory -------------------------------------------------------------------------


@pytest.mark.parametrize("n_slices", [1, 4, 400])
def test_strip_theory_on_prolate_spheroid(n_slices):
    """Spheroid a = 5, b = 1 about its centre (Lamb §373), 1e-12 relative at every n_slices:
    the integrands R^2 and R^4 are polynomials, integrated exactly by 4-point Gauss panels.

    "lamb": M22 = M33 = k2 rho V, M55 = M66 = k' rho V (a^2 + b^2)/5, M11 = k1 rho V;
    "none": M22 = rho V (slender body), M55 = rho V a^2/5; no couplings about the centre.
    """
    a, b = 5.0, 1.0
    V = 4.0 / 3.0 * np.pi * a * b * b
    k1, k2, kr = spheroid_factors(a / b)
    lamb = strip_theory_added_mass(2 * a, spheroid_radius(a, b), RHO, a, n_slices=n_slices)
    I_air = RHO * V * (a * a + b * b) / 5.0
    want = (
        RHO * V * np.array([k1, k2, k2, 0.0, 0.0, 0.0]) + np.array([0, 0, 0, 0, 1, 1]) * kr * I_air
    )
    np.testing.assert_allclose(np.diag(lamb), want, rtol=1e-12, atol=1e-12)
    none = strip_theory_added_mass(
        2 * a, spheroid_radius(a, b), RHO, a, n_slices=n_slices, correction="none"
    )
    want = RHO * V * np.array([k1, 1.0, 1.0, 0.0, a * a / 5.0, a * a / 5.0])
    np.testing.assert_allclose(np.diag(none), want, rtol=1e-12, atol=1e-12)
    for M in (lamb, none):
        assert np.max(np.abs(M - np.diag(np.diag(M)))) < 1e-12 * M[4, 4]


def test_strip_theory_converges_with_n_slices():
    """Non-polynomial hull R = sin(pi s / L) and a triangular fin (kink mid-panel):
    the error falls with n_slices (hand integrals below): hull below 1e-9 at 400 panels
    (smooth integrand), fin below 1e-4 (the kink inside a panel limits the order).

    Hull: int pi R^2 = pi L/2, int pi R^2 (s - L/2)^2 = pi L^3 (1/24 - 1/(4 pi^2)).
    Fin h = 0.5 - |s - 7.31| on [6.9, 7.8] over a cylinder R = 1 (radius held at 1 there),
    against a 2e6-point trapezoid of the exact integrand.
    """
    L = 10.0
    radius = lambda s: np.where((s > 6.0) & (s < 8.5), 1.0, np.sin(np.pi * s / L))
    errs = []
    for n in (8, 32, 128, 400):
        M = strip_theory_added_mass(
            L, lambda s: np.sin(np.pi * s / L), 1.0, L / 2, n_slices=n, correction="none"
        )
        errs.append(abs(M[5, 5] / (np.pi * L**3 * (1 / 24 - 1 / (4 * np.pi**2))) - 1))
    assert errs[0] > errs[1] > 1e-15 and errs[-1] < 1e-9

    def fin(s):
        return np.where((s >= 6.9) & (s <= 7.8), 0.5 - np.abs(s - 7.31), 0.0)

    def hand():  # fine trapezoid of the exact integrand, b = 1 + h
        s = np.linspace(6.9, 7.8, 2_000_001)
        h = fin(s)
        return np.trapezoid(np.pi * (h * (2 + h) / (1 + h)) ** 2, s)

    want = hand()
    fin_err = []
    for n in (5, 20, 80, 400):
        kw = dict(fin_roll=False, n_slices=n, correction="none")
        d = strip_theory_added_mass(L, radius, 1.0, 0.0, fin_height=fin, **kw)
        d0 = strip_theory_added_mass(L, radius, 1.0, 0.0, **kw)
        fin_err.append(abs((d - d0)[1, 1] / want - 1))
    assert fin_err[0] > fin_err[1] > fin_err[2] > fin_err[3] and fin_err[-1] < 1e-4


def test_fins_against_hand_computation():
    """Rectangular fins of height h on a cylinder R over [s1, s2] (edges not on slice edges):
    m_F22 = eta rho pi (b - R^2/b)^2 (s2 - s1), b = R + h, moments of x = s_ref - s by hand,
    m_F44 = eta (2/pi) k44(R/b) rho b^4 (s2 - s1); 1e-12 relative (the fin extent is found
    to machine precision and the piecewise-constant integrand integrated exactly)."""
    L, R, h, s1, s2, s_ref, eta = 12.0, 0.8, 0.45, 9.137, 11.291, 4.2, 0.7
    radius = lambda s: np.full_like(s, R)
    fin = lambda s: np.where((s >= s1) & (s <= s2), h, 0.0)
    full = strip_theory_added_mass(L, radius, RHO, s_ref, fin_height=fin, fin_efficiency=eta)
    bare = strip_theory_added_mass(L, radius, RHO, s_ref)
    b = R + h
    m = eta * RHO * np.pi * (b - R * R / b) ** 2
    x1, x2 = s_ref - s2, s_ref - s1  # x range of the fins
    F0, F1, F2 = m * (s2 - s1), m * (x2**2 - x1**2) / 2, m * (x2**3 - x1**3) / 3
    want = np.zeros((6, 6))
    want[1, 1] = want[2, 2] = F0
    want[1, 5] = want[5, 1] = F1
    want[2, 4] = want[4, 2] = -F1
    want[4, 4] = want[5, 5] = F2
    want[3, 3] = eta * 2 / np.pi * cruciform_roll_factor(R / b) * RHO * b**4 * (s2 - s1)
    np.testing.assert_allclose(full - bare, want, rtol=1e-12, atol=1e-12 * F2)
    assert F1 < 0  # fins aft of the reference point: M26 < 0, M35 > 0
    no_roll = strip_theory_added_mass(L, radius, RHO, s_ref, fin_height=fin, fin_roll=False)
    assert no_roll[3, 3] == 0.0


@pytest.mark.parametrize("correction", ["lamb", "none"])
def test_nose_equals_centre_transported(correction):
    """About the nose = the centred matrix transported by frames.transport_mass_matrix
    (Fossen 2021 eq. 3.43), 1e-9 relative; m26 = -m35 = 0 about the centre of a symmetric hull
    with symmetric fins, and non-zero about the nose."""
    a, b = 6.0, 1.5
    fin = lambda s: np.where((s < 1.0) | (s > 11.0), 0.4, 0.0)  # fore and aft fins
    kw = dict(fin_height=fin, correction=correction)
    centre = strip_theory_added_mass(2 * a, spheroid_radius(a, b), RHO, a, **kw)
    nose = strip_theory_added_mass(2 * a, spheroid_radius(a, b), RHO, 0.0, **kw)
    assert abs(centre[1, 5]) < 1e-12 * centre[5, 5] and abs(centre[2, 4]) < 1e-12 * centre[4, 4]
    assert nose[1, 5] == pytest.approx(-nose[2, 4], rel=1e-14)
    assert abs(nose[1, 5]) > 0.1 * nose[1, 1] * a
    moved = np.asarray(transport_mass_matrix(centre, np.array([-a, 0.0, 0.0])))
    np.testing.assert_allclose(nose, moved, rtol=0, atol=1e-9 * np.max(np.abs(nose)))


@given(
    length=st.floats(1.0, 100.0),
    slender=st.floats(0.3, 12.0),
    power=st.floats(0.3, 1.0),
    fin_h=st.floats(0.0, 1.0),
    fin_start=st.floats(0.5, 0.98),
    s_ref=st.floats(-1.0, 2.0),
    correction=st.sampled_from(["lamb", "none"]),
)
def test_strip_theory_is_symmetric_psd(length, slender, power, fin_h, fin_start, s_ref, correction):
    """Random hulls R = R_max (4 s (L - s)/L^2)^p (oblate ones included), random aft fins and
    reference points: exactly symmetric, eigenvalues >= -1e-12 max|M| (Fossen sign, PSD)."""
    r_max = length / (2 * slender)
    radius = lambda s: r_max * np.clip(4 * s * (length - s) / length**2, 0, None) ** power
    fin = lambda s: np.where(s > fin_start * length, fin_h * r_max, 0.0)
    M = strip_theory_added_mass(
        length, radius, RHO, s_ref * length, fin_height=fin, n_slices=40, correction=correction
    )
    assert np.array_equal(M, M.T)
    assert np.linalg.eigvalsh(M)[0] >= -1e-12 * np.max(np.abs(M))
    assert M[0, 0] > 0 and M[1, 1] > 0


def test_strip_theory_rejects_bad_input():
    radius = spheroid_radius(5.0, 1.0)
    with pytest.raises(ValueError, match="correction"):
        strip_theory_added_mass(10.0, radius, RHO, 5.0, correction="munk")
    with pytest.raises(ValueError, match="radius"):
        strip_theory_added_mass(10.0, lambda s: s - 5.0, RHO, 5.0)
    with pytest.raises(ValueError, match="n_slices"):
        strip_theory_added_mass(10.0, radius, RHO, 5.0, n_slices=0)
    with pytest.raises(ValueError, match="length"):
        strip_theory_added_mass(-1.0, radius, RHO, 5.0)
    with pytest.raises(ValueError, match="fin_height"):
        strip_theory_added_mass(
            10.0, radius, RHO, 5.0, fin_height=lambda s: np.full_like(s, np.nan)
        )
