"""Geometry: hull shapes, hull integrals, fins, gondolas, inertia utilities.

Each test gives its reference and tolerance. "Closed form" means a textbook result; the
quadrature paths (``AxisymmetricHull.<property>.fget``) are checked against those closed forms.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from airshipsim.vehicle.geometry import (
    GERTLER_PROFILES,
    AxisymmetricHull,
    Box,
    DoubleEllipsoid,
    Ellipsoid,
    EllipsoidBody,
    Fin,
    FinSet,
    GertlerHull,
    ProfileHull,
    ProlateSpheroid,
    Sphere,
    rotate_inertia,
    rotation_matrix,
    solid_box_inertia,
    standard_hull,
    thin_plate_inertia,
)
from airshipsim.vehicle.mass import parallel_axis
from airshipsim.vehicle.spec import MassElement

PI = math.pi


def generic(hull, name, *args):
    """The base-class quadrature value of a property or method, bypassing closed forms."""
    attr = getattr(AxisymmetricHull, name)
    return attr.fget(hull) if isinstance(attr, property) else attr(hull, *args)


# ---------------------------------------------------------------------------- UETT (seed 002)

UETT = DoubleEllipsoid(3.9, 5.1, 1.1)
X0 = 6.43  # docs/papers 002.2 Table 3: end of the potential-flow region [m aft of the nose]


def test_uett_volume_centre_reference_area():
    # docs/papers 002.2: Vol = (2/3) pi b^2 (a1 + a2) = 22.808 m^3, CV 4.350 m aft of the nose,
    # S_h = Vol^(2/3) = 8.04 (8.0425) m^2.
    h = UETT
    assert h.volume == pytest.approx(2 / 3 * PI * 1.1**2 * 9.0, rel=1e-14)
    assert h.volume == pytest.approx(22.808, abs=5e-4)
    assert h.centre_of_volume == pytest.approx(4.350, abs=1e-12)
    assert h.reference_area == pytest.approx(8.0425, abs=5e-5)
    assert (h.length, h.max_diameter) == (9.0, 2.2)
    assert h.fineness == pytest.approx(4.09, abs=5e-3)  # docs/papers 002.2 comparison table
    # the closed forms agree with the quadrature (exact for the piecewise-polynomial r^2)
    assert generic(h, "volume") == pytest.approx(h.volume, rel=1e-13)
    assert generic(h, "centre_of_volume") == pytest.approx(h.centre_of_volume, rel=1e-13)
    assert generic(h, "surface_area") == pytest.approx(h.surface_area, rel=1e-12)
    assert generic(h, "max_diameter") == pytest.approx(2.2, rel=1e-9)


def test_uett_hull_integrals_I1_I3():
    # docs/papers 002.2 Table 4: I1 = 0.3564, I3 = -0.1758 at x0 = 6.43 m; 0.5 % tolerance (the
    # notes report the computed I3 as -0.1762, 0.2 % from the printed value).
    hi = UETT.hull_integrals(X0)
    assert hi.I1 == pytest.approx(0.3564, rel=5e-3)
    assert hi.I3 == pytest.approx(-0.1758, rel=5e-3)
    # hand check: A(x0) = pi b^2 (1 - ((x0 - a1)/a2)^2), and the integral by parts
    # ∫_0^x0 A'(s)(s - x_m) ds = A(x0)(x0 - x_m) - V(0..x0)
    a1, a2, b = 3.9, 5.1, 1.1
    u0 = X0 - a1
    a_x0 = PI * b * b * (1 - (u0 / a2) ** 2)
    v_part = 2 / 3 * PI * b * b * a1 + PI * b * b * (u0 - u0**3 / (3 * a2 * a2))
    sh = UETT.volume ** (2 / 3)
    assert hi.I1 == pytest.approx(a_x0 / sh, rel=1e-12)
    assert hi.I3 == pytest.approx((a_x0 * (X0 - 4.35) - v_part) / (sh * 9.0), rel=1e-12)


def test_hull_integrals_are_kept_per_hull_and_station():
    """The cached integrals are those of the quadrature, and a different hull or station is
    computed afresh (the cache keys on the frozen hull's fields and on x0)."""
    from airshipsim.vehicle.hull_base import _cached_hull_integrals

    fresh = UETT._hull_integrals(X0)
    assert UETT.hull_integrals(X0) == fresh
    hits = _cached_hull_integrals.cache_info().hits
    assert UETT.hull_integrals(X0) is UETT.hull_integrals(X0)  # the kept object
    assert _cached_hull_integrals.cache_info().hits == hits + 2
    assert DoubleEllipsoid(3.9, 5.1, 1.1).hull_integrals(X0) == fresh  # equal hull: shared
    assert DoubleEllipsoid(4.0, 5.1, 1.1).hull_integrals(X0) != fresh
    assert UETT.hull_integrals(X0 + 0.1) != fresh
    assert UETT.hull_integrals(X0 + 0.1) == UETT._hull_integrals(X0 + 0.1)


def test_uett_J1_J2_are_the_geometric_values_not_the_papers():
    # docs/papers 002.2 / 002.4 item 6: the paper's J1 = 0.9315 and J2 = -0.1086 are NOT
    # reproducible from this geometry. The [x0, L] integrals of the definitions give
    # J1 = 0.433 and J2 = +0.151, and those are what this code must return.
    hi = UETT.hull_integrals(X0)
    assert hi.J1 == pytest.approx(0.433, abs=5e-4)
    assert hi.J2 == pytest.approx(0.151, abs=5e-4)
    assert abs(hi.J1 - 0.9315) > 0.4 and abs(hi.J2 - (-0.1086)) > 0.2
    # closed form on the aft half, t = (x0 - a1)/a2: ∫ 2r ds = 2 b a2 (pi/4 - F(t)) with
    # F(t) = (t sqrt(1-t^2) + asin t)/2, and ∫ 2 r u du = (2/3) b a2^2 (1 - t^2)^(3/2)
    a1, a2, b, xm = 3.9, 5.1, 1.1, 4.35
    t = (X0 - a1) / a2
    side = 2 * b * a2 * (PI / 4 - 0.5 * (t * math.sqrt(1 - t * t) + math.asin(t)))
    first = 2 / 3 * b * a2**2 * (1 - t * t) ** 1.5
    sh = UETT.volume ** (2 / 3)
    assert hi.J1 == pytest.approx(side / sh, rel=1e-9)
    assert hi.J2 == pytest.approx((first + (a1 - xm) * side) / (sh * 9.0), rel=1e-9)


def test_uett_solid_inertia():
    # docs/papers 002.2 Table 1: J_x = (2/5) m b^2 = 11.6513 kg m^2 with m = 24.073 kg.
    m = 24.073
    inertia = UETT.solid_inertia(m)
    assert inertia[0, 0] == pytest.approx(11.6513, abs=1e-4)
    # hand formula about the CV: Iyy = m[(b^2 + (a1^3 + a2^3)/(a1 + a2))/5 - (3/8 (a2 - a1))^2]
    # (the paper's 103.32 uses a single spheroid a = 4.5; the double ellipsoid gives 103.65)
    a1, a2, b = 3.9, 5.1, 1.1
    iyy = m * ((b * b + (a1**3 + a2**3) / (a1 + a2)) / 5 - (0.375 * (a2 - a1)) ** 2)
    np.testing.assert_allclose(inertia, np.diag([0.4 * m * b * b, iyy, iyy]), rtol=1e-12)


def test_hull_integral_limits():
    # x0 = 0: nothing upstream; x0 = L (closed tail): I1 = 0, I3 = -V/(S_h L), no J region
    h = UETT
    sh, L = h.reference_area, h.length
    at0, atL = h.hull_integrals(0.0), h.hull_integrals(L)
    assert at0.I1 == 0.0 and at0.I3 == 0.0
    assert at0.J1 == pytest.approx(h.side_area / sh, rel=1e-10)
    assert atL.I1 == pytest.approx(0.0, abs=1e-15)
    assert atL.I3 == pytest.approx(-h.volume / (sh * L), rel=1e-12)
    assert atL.J1 == 0.0 and atL.J2 == 0.0
    # ∫_0^L 2r ds/S_h = 1.934 (docs/papers 002.2, the "not reproducible" note)
    assert at0.J1 == pytest.approx(1.934, abs=5e-4)


# ---------------------------------------------------------------------------- sphere (seed 000)


def test_seed000_sphere():
    # docs/papers 000.2: b = 38 in = (38/12)/3.28 m (the code uses 3.28 ft/m) = 0.96545 m,
    # Vol = 0.47118 m^3 (paper 0.4712), m = 0.18 Vol + 0.1 = 0.18481 kg, I = (2/5) m r^2 =
    # 0.017226 kg m^2 (paper 0.0172).
    s = Sphere((38 / 12) / 3.28)
    assert s.diameter == pytest.approx(0.96545, abs=5e-6)
    assert s.volume == pytest.approx(0.47118, abs=5e-6)
    assert s.volume == pytest.approx(0.4712, abs=5e-5)
    m = 0.18 * s.volume + 0.1
    assert m == pytest.approx(0.18481, abs=5e-6)
    inertia = s.solid_inertia(m)
    np.testing.assert_allclose(inertia, 0.017226 * np.eye(3), atol=5e-7)
    assert inertia[2, 2] == pytest.approx(0.0172, abs=5e-5)
    # quadrature paths reproduce the sphere's closed forms
    assert generic(s, "volume") == pytest.approx(s.volume, rel=1e-13)
    np.testing.assert_allclose(generic(s, "solid_inertia", m), inertia, rtol=1e-12)


def test_sphere_shell_and_profile():
    # closed form: thin spherical shell I = (2/3) m r^2, area pi d^2, centroids at d/2
    s = Sphere(2.0)
    np.testing.assert_allclose(s.shell_inertia(3.0), 2.0 * np.eye(3), rtol=1e-15)
    np.testing.assert_allclose(generic(s, "shell_inertia", 3.0), 2.0 * np.eye(3), rtol=1e-12)
    assert generic(s, "surface_area") == pytest.approx(4 * PI, rel=1e-13)
    assert generic(s, "shell_centroid") == pytest.approx(1.0, rel=1e-13)
    r = s.radius(np.array([[-0.5, 0.0, 0.5], [1.0, 2.0, 2.5]]))
    np.testing.assert_allclose(r, [[0.0, 0.0, math.sqrt(0.75)], [1.0, 0.0, 0.0]], atol=1e-15)
    assert np.ndim(s.radius(1.0)) == 0 and s.section_area(1.0) == pytest.approx(PI)
    np.testing.assert_allclose(s.axis_point(0.5, nose=(1.0, 2.0, 3.0)), [0.5, 2.0, 3.0])


# ---------------------------------------------------------------------------- spheroid, ellipsoid


def test_prolate_spheroid_closed_forms():
    # volume pi/6 L D^2; area 2 pi b^2 (1 + a/(b e) asin e); Ixx = 2/5 m b^2,
    # Iyy = m (a^2 + b^2)/5 (textbook closed forms)
    L, D, m = 9.0, 2.2, 10.0
    h = ProlateSpheroid(L, D)
    a, b = L / 2, D / 2
    e = math.sqrt(1 - (b / a) ** 2)
    assert h.volume == pytest.approx(PI / 6 * L * D * D, rel=1e-15)
    assert h.surface_area == pytest.approx(2 * PI * b * b * (1 + a / (b * e) * math.asin(e)))
    iyy = m * (a * a + b * b) / 5
    np.testing.assert_allclose(h.solid_inertia(m), np.diag([0.4 * m * b * b, iyy, iyy]))
    assert (h.centre_of_volume, h.shell_centroid, h.fineness) == (4.5, 4.5, L / D)
    for name in ("volume", "surface_area", "centre_of_volume", "shell_centroid"):
        assert generic(h, name) == pytest.approx(getattr(h, name), rel=1e-12), name
    np.testing.assert_allclose(generic(h, "solid_inertia", m), h.solid_inertia(m), rtol=1e-12)
    # independent path: Carlson R_G surface area of the triaxial ellipsoid with b = c
    assert Ellipsoid(a, b, b).surface_area == pytest.approx(h.surface_area, rel=1e-12)
    assert ProlateSpheroid.from_semi_axes(a, b) == h


def test_ellipsoid_closed_forms_and_shell():
    # m/5 (b^2 + c^2) etc. (closed form); volume 4/3 pi abc
    E = Ellipsoid(3.0, 2.0, 1.0)
    np.testing.assert_allclose(E.solid_inertia(5.0), np.diag([5.0, 10.0, 13.0]), rtol=1e-15)
    assert E.volume == pytest.approx(8 * PI, rel=1e-15)
    assert E.semi_axes == (3.0, 2.0, 1.0) and E.length == 6.0 and E.max_diameter == 4.0
    assert not hasattr(E, "radius")
    np.testing.assert_allclose(E.section_area([0.0, 3.0, 6.5]), [0.0, 2 * PI, 0.0], atol=1e-15)

    # surface area: Carlson R_G against a direct 2-D quadrature of |r_theta x r_phi|
    def dS(phi, theta):
        # x = a cos t, y = b sin t cos p, z = c sin t sin p:
        # r_t x r_p = (b c sin t cos t, a c sin^2 t cos p, a b sin^2 t sin p)
        s_, c_ = math.sin(theta), math.cos(theta)
        n = (2.0 * s_ * c_, 3.0 * s_ * s_ * math.cos(phi), 6.0 * s_ * s_ * math.sin(phi))
        return math.hypot(*n)

    area, _ = integrate.dblquad(dS, 0.0, PI, 0.0, 2 * PI, epsabs=1e-11, epsrel=1e-11)
    assert E.surface_area == pytest.approx(area, rel=1e-9)
    # shell: a sphere gives 2/3 m r^2; a b = c ellipsoid equals the axisymmetric quadrature
    np.testing.assert_allclose(Ellipsoid(2, 2, 2).shell_inertia(3.0), 8.0 * np.eye(3), rtol=1e-12)
    spheroid = ProlateSpheroid(6.0, 2.0)
    np.testing.assert_allclose(
        Ellipsoid(3.0, 1.0, 1.0).shell_inertia(2.0), spheroid.shell_inertia(2.0), rtol=1e-10
    )


# ---------------------------------------------------------------------------- profile hulls


def test_profile_hull_converges_to_spheroid():
    # a tabulated spheroid converges to the spheroid's volume, CV and area (PCHIP ~ 4th order,
    # linear ~ 2nd order, cosine-spaced stations)
    sph = ProlateSpheroid(8.0, 2.0)
    errs = []
    for n in (21, 81, 321):
        p = ProfileHull.from_hull(sph, n)
        errs.append(abs(p.volume / sph.volume - 1))
        assert p.centre_of_volume == pytest.approx(4.0, abs=1e-9)
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-7
    fine = ProfileHull.from_hull(sph, 321)
    assert fine.surface_area == pytest.approx(sph.surface_area, rel=1e-6)
    np.testing.assert_allclose(fine.solid_inertia(3.0), sph.solid_inertia(3.0), rtol=1e-6)
    lin = ProfileHull.from_hull(sph, 641, interpolation="linear")
    assert lin.volume == pytest.approx(sph.volume, rel=1e-4)
    assert fine.max_diameter == pytest.approx(2.0, rel=1e-4)
    assert fine.hull_integrals(5.0).I1 == pytest.approx(sph.hull_integrals(5.0).I1, rel=1e-6)


def test_profile_hull_blunt_cylinder_by_hand():
    # a closed cylinder r = 1, L = 2 (linear table): V = 2 pi, S = 4 pi + 2 pi; solid
    # Ixx = m r^2/2, Iyy = m (3 r^2 + L^2)/12; shell = lateral tube + two end discs
    c = ProfileHull((0.0, 2.0), (1.0, 1.0), interpolation="linear")
    assert c.volume == pytest.approx(2 * PI) and c.surface_area == pytest.approx(6 * PI)
    assert c.centre_of_volume == pytest.approx(1.0) and c.shell_centroid == pytest.approx(1.0)
    np.testing.assert_allclose(c.solid_inertia(6.0), np.diag([3.0, 3.5, 3.5]), rtol=1e-12)
    m, sigma = 6.0, 6.0 / (6 * PI)
    tube, disc = sigma * 4 * PI, sigma * PI
    ixx = tube * 1.0 + 2 * disc * 0.5
    iyy = tube * (0.5 + 4 / 12) + 2 * disc * (0.25 + 1.0)
    np.testing.assert_allclose(c.shell_inertia(m), np.diag([ixx, iyy, iyy]), rtol=1e-12)
    # blunt nose: I1 = A(x0)/S_h, I3 by parts includes the nose-disc jump
    hi = c.hull_integrals(1.0)
    sh = (2 * PI) ** (2 / 3)
    assert hi.I1 == pytest.approx(PI / sh) and hi.I3 == pytest.approx((0.0 - PI) / (sh * 2))


def test_gertler_constraints_and_standard_profiles():
    # Gertler (1950) conditions: r(mL) = D/2 with zero slope, r^2 ~ 2 R0 s at the nose with
    # R0 = r0 D^2/L, volume cp pi/4 D^2 L
    g = standard_hull("GNVR", 10.0)
    m, r0, r1, cp, fineness = GERTLER_PROFILES["GNVR"]
    D = 10.0 / fineness
    assert g.diameter == pytest.approx(D) and g.fineness == pytest.approx(3.044)
    assert float(g.radius(m * 10.0)) == pytest.approx(D / 2, rel=1e-12)
    eps = 1e-6
    assert float(g.radius(m * 10 + eps) - g.radius(m * 10 - eps)) == pytest.approx(0, abs=1e-9)
    assert float(g.radius(eps) ** 2) / eps == pytest.approx(2 * r0 * D * D / 10, rel=1e-4)
    assert float(g.radius(10 - eps) ** 2) / eps == pytest.approx(2 * r1 * D * D / 10, rel=1e-4)
    assert g.volume == pytest.approx(cp * PI / 4 * D * D * 10, rel=1e-15)
    assert generic(g, "volume") == pytest.approx(g.volume, rel=1e-12)
    assert generic(g, "max_diameter") == pytest.approx(D, rel=1e-9)
    npl = standard_hull("NPL", 4.0)
    assert npl.fineness == pytest.approx(4.0) and npl.centre_of_volume < 2.0
    # a table of the Gertler hull converges to it
    p = ProfileHull.from_hull(g, 401)
    assert p.volume == pytest.approx(g.volume, rel=1e-7)
    assert p.centre_of_volume == pytest.approx(g.centre_of_volume, rel=1e-7)


# ---------------------------------------------------------------------------- property checks


@pytest.mark.slow
@given(
    a1=st.floats(0.3, 10.0),
    a2=st.floats(0.3, 10.0),
    b=st.floats(0.1, 3.0),
)
def test_double_ellipsoid_quadrature_matches_closed_forms(a1, a2, b):
    h = DoubleEllipsoid(a1, a2, b)
    for name in ("volume", "centre_of_volume", "surface_area"):
        assert generic(h, name) == pytest.approx(getattr(h, name), rel=1e-9), name
    m = 2.0
    iyy = m * ((b * b + (a1**3 + a2**3) / (a1 + a2)) / 5 - (0.375 * (a2 - a1)) ** 2)
    np.testing.assert_allclose(h.solid_inertia(m), np.diag([0.4 * m * b * b, iyy, iyy]), rtol=1e-9)
    # J1 S_h is the side area aft of x0; the closed-form half-ellipse areas give the whole
    x0 = 0.37 * h.length
    upstream = 2 * integrate.quad(h.radius, 0, x0, points=[a1] if a1 < x0 else None)[0]
    assert h.side_area == pytest.approx(PI / 2 * b * (a1 + a2), rel=1e-9)
    assert h.hull_integrals(x0).J1 * h.reference_area == pytest.approx(
        h.side_area - upstream, rel=1e-8
    )


@given(
    cr=st.floats(0.2, 3.0),
    taper=st.floats(0.0, 1.5),
    span=st.floats(0.2, 3.0),
    sweep=st.floats(-1.2, 1.2),
)
def test_fin_local_height_integrates_to_area(cr, taper, span, sweep):
    fin = Fin(cr, taper * cr, span, sweep, 5.0)
    lo = 5.0 + min(0.0, span * math.tan(sweep)) - 0.1
    hi = 5.0 + max(cr, span * math.tan(sweep) + taper * cr) + 0.1
    s = np.linspace(lo, hi, 200001)
    assert np.trapezoid(fin.local_height(s), s) == pytest.approx(fin.area, rel=1e-4)
    assert np.all(fin.local_height(s) <= span + 1e-12)


# ---------------------------------------------------------------------------- fins


def _polygon_moments(xs, ys):
    """Area, centroid and central second moments of a polygon (shoelace formulas)."""
    x, y = np.asarray(xs), np.asarray(ys)
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    A = cross.sum() / 2
    cx, cy = ((x + x1) * cross).sum() / (6 * A), ((y + y1) * cross).sum() / (6 * A)
    ixx = (cross * (y * y + y * y1 + y1 * y1)).sum() / 12 - A * cy * cy  # ∫ y'^2
    iyy = (cross * (x * x + x * x1 + x1 * x1)).sum() / 12 - A * cx * cx  # ∫ x'^2
    ixy = (cross * (x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y)).sum() / 24 - A * cx * cy
    return A, cx, cy, ixx, iyy, ixy


def test_fin_planform_known_answers():
    # area (c_r + c_t)/2 * b; MAC (2/3) c_r (1 + l + l^2)/(1 + l) = (1/S) ∫_0^b c^2 d(eta);
    # AC at the MAC quarter chord; centroid and plate inertia against the shoelace formulas
    fin = Fin(2.0, 1.0, 1.5, math.radians(30.0), 7.0)
    assert fin.area == pytest.approx(2.25)
    assert fin.mean_aerodynamic_chord == pytest.approx(2 / 3 * 2 * (1 + 0.5 + 0.25) / 1.5)
    eta = np.linspace(0, 1.5, 100001)
    chord = 2.0 - eta / 1.5
    assert fin.mean_aerodynamic_chord == pytest.approx(np.trapezoid(chord**2, eta) / 2.25, rel=1e-9)
    t = math.tan(math.radians(30.0))
    assert fin.aerodynamic_centre == pytest.approx(7.0 + fin.mac_height * t + 1.5555555 / 4)
    assert fin.mac_height == pytest.approx(1.5 / 3 * 2 / 1.5)
    assert fin.aspect_ratio == pytest.approx(1.5**2 / 2.25)
    assert fin.tip_le_offset == pytest.approx(1.5 * t)
    xs = [0.0, 2.0, 1.5 * t + 1.0, 1.5 * t]  # (xi, eta) corners counter-clockwise
    ys = [0.0, 0.0, 1.5, 1.5]
    A, cx, cy, i_eta2, i_xi2, ixy = _polygon_moments(xs, ys)
    assert fin.centroid_station == pytest.approx(7.0 + cx, rel=1e-12)
    assert fin.centroid_height == pytest.approx(cy, rel=1e-12)
    sigma = 3.0 / A
    expect = sigma * np.array([[i_eta2, -ixy, 0], [-ixy, i_xi2, 0], [0, 0, i_eta2 + i_xi2]])
    np.testing.assert_allclose(fin.plate_inertia(3.0), expect, rtol=1e-12, atol=1e-15)
    same = Fin.from_tip_offset(2.0, 1.0, 1.5, 1.5 * t, 7.0)
    assert same.sweep == pytest.approx(fin.sweep)


def test_rectangular_fin_and_local_height():
    # an unswept rectangle: MAC = c, AC at c/4, plate inertia = thin_plate_inertia
    fin = Fin(1.0, 1.0, 0.5, 0.0, 8.0)
    assert fin.mean_aerodynamic_chord == pytest.approx(1.0)
    assert fin.aerodynamic_centre == pytest.approx(8.25)
    np.testing.assert_allclose(
        fin.plate_inertia(2.0), thin_plate_inertia(2.0, 1.0, 0.5), rtol=1e-12
    )
    h = fin.local_height(np.array([7.9, 8.0, 8.5, 9.0, 9.1]))
    np.testing.assert_allclose(h, [0.0, 0.5, 0.5, 0.5, 0.0])
    # swept, tapered fin (FinSet delegates): height grows along the leading edge
    fs = FinSet(Fin(2.0, 1.0, 1.5, math.radians(30), 7.0))
    t = math.tan(math.radians(30))
    np.testing.assert_allclose(fs.local_height([6.9, 7.5, 8.0, 9.5]), [0, 0.5 / t, 1.5, 0])
    assert fs.planform_area == pytest.approx(9.0) and fs.fin_area == pytest.approx(2.25)


def test_finset_layouts_positions_and_parallel_axis_by_hand():
    fin = Fin(1.0, 1.0, 0.6, 0.0, 3.0)  # rectangle, stations 3..4, height 0.6
    hull = ProfileHull((0.0, 2.0, 5.0), (0.5, 0.5, 0.5), interpolation="linear")  # cylinder r 0.5
    cru = FinSet(fin, "cruciform")
    xset = FinSet(fin, layout="x")
    assert cru.names == ("top", "starboard", "bottom", "port")
    np.testing.assert_allclose(np.degrees(xset.roll_angles), [45, 135, 225, 315])
    fins = cru.fin_mass_properties(hull, fin_mass=2.0, nose=(10.0, 0.0, 0.0))
    d = 0.5 + 0.3  # root radius + centroid height
    expect = {"top": (0, 0, -d), "starboard": (0, d, 0), "bottom": (0, 0, d), "port": (0, -d, 0)}
    for f in fins:
        np.testing.assert_allclose(f.position, np.array([6.5, 0, 0]) + expect[f.name], atol=1e-12)
        MassElement(f.name, f.mass, f.position, f.inertia)  # accepted as a vehicle part
    xf = xset.fin_mass_properties(hull, areal_density=2.0 / 0.6)
    q = d / math.sqrt(2)
    np.testing.assert_allclose(xf[0].position, [-3.5, q, -q], atol=1e-12)  # top-starboard
    # parallel axis by hand for the top fin about the nose tip O = (10, 0, 0):
    # d = (-3.5, 0, -0.8): I_O = I_c + m [[dz^2, 0, -dx dz], [0, dx^2 + dz^2, 0], [-dx dz, 0, dx^2]]
    top = fins[0]
    i_c = thin_plate_inertia(2.0, 1.0, 0.6)  # plate 1.0 along xi, 0.6 along eta; top: eta = -z
    own = np.diag([i_c[0, 0], i_c[2, 2], i_c[1, 1]])  # x <- xi, y <- zeta, z <- eta
    np.testing.assert_allclose(top.inertia, own, atol=1e-15)
    m, dx, dz = 2.0, -3.5, -0.8
    hand = own + m * np.array(
        [[dz * dz, 0, -dx * dz], [0, dx * dx + dz * dz, 0], [-dx * dz, 0, dx * dx]]
    )
    np.testing.assert_allclose(
        parallel_axis(top.inertia, m, top.position - [10, 0, 0]), hand, rtol=1e-12
    )
    # whole cruciform set about its centroid (on the axis): Ixx = 4(I_xi + m d^2),
    # Iyy = Izz = 2(I_xi + I_eta + m d^2) + 2 I_eta, products cancel
    mass, cg, inertia = cru.mass_properties(hull, fin_mass=2.0)
    i_xi, i_eta = i_c[0, 0], i_c[1, 1]  # about xi: ∫ eta'^2 dm; about eta: ∫ xi'^2 dm
    assert mass == 8.0
    np.testing.assert_allclose(cg, [-3.5, 0, 0], atol=1e-12)
    iyy = 2 * (i_xi + i_eta + m * d * d) + 2 * i_eta
    np.testing.assert_allclose(inertia, np.diag([4 * (i_xi + m * d * d), iyy, iyy]), atol=1e-12)


def test_finset_root_radius_follows_hull():
    # mean hull radius over the root chord; an Ellipsoid with b = c matches the spheroid
    fs = FinSet(Fin(1.2, 0.6, 0.9, 0.5, 7.2))
    spheroid = ProlateSpheroid(9.0, 2.2)
    expect = integrate.quad(spheroid.radius, 7.2, 8.4)[0] / 1.2
    assert fs.root_radius(spheroid) == pytest.approx(expect, rel=1e-10)
    assert fs.root_radius(Ellipsoid(4.5, 1.1, 1.1)) == pytest.approx(expect, rel=1e-10)
    wide = Ellipsoid(4.5, 2.2, 1.1)  # y semi-axis twice z: starboard fins sit further out
    assert fs.root_radius(wide, PI / 2) == pytest.approx(2 * fs.root_radius(wide, 0.0))


# ---------------------------------------------------------------------------- utilities, gondolas


def test_box_and_gondola_bodies():
    # m/12 (ly^2 + lz^2, ...): m = 12, (1, 2, 3) -> diag(13, 10, 5)
    np.testing.assert_allclose(solid_box_inertia(12.0, 1, 2, 3), np.diag([13.0, 10.0, 5.0]))
    b = Box(1.0, 2.0, 3.0)
    assert (b.volume, b.surface_area, b.frontal_area) == (6.0, 22.0, 6.0)
    np.testing.assert_allclose(b.solid_inertia(12.0), np.diag([13.0, 10.0, 5.0]))
    g = EllipsoidBody(2.0, 1.0, 0.5)  # semi-axes (1, 0.5, 0.25): m/5 (b^2 + c^2, a^2 + c^2, ...)
    assert g.volume == pytest.approx(PI / 6)
    np.testing.assert_allclose(g.solid_inertia(5.0), np.diag([0.3125, 1.0625, 1.25]), rtol=1e-14)
    assert g.surface_area == pytest.approx(Ellipsoid(1.0, 0.5, 0.25).surface_area)


def test_rotate_inertia_of_a_rod():
    # thin rod of mass m, length l along x: m l^2/12 diag(0, 1, 1). Rotated 90 deg about z it
    # lies along y; rotated 45 deg it lies along u = (1, 1, 0)/sqrt 2: m l^2/12 (I - u u^T)
    k = 3.0 * 2.0**2 / 12
    rod = k * np.diag([0.0, 1.0, 1.0])
    np.testing.assert_allclose(
        rotate_inertia(rod, rotation_matrix([0, 0, 1], PI / 2)),
        k * np.diag([1.0, 0.0, 1.0]),
        atol=1e-15,
    )
    u = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)
    np.testing.assert_allclose(
        rotate_inertia(rod, rotation_matrix([0, 0, 1], PI / 4)),
        k * (np.eye(3) - np.outer(u, u)),
        atol=1e-15,
    )
    with pytest.raises(ValueError, match="orthogonal"):
        rotate_inertia(rod, 2 * np.eye(3))


# ---------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("make", "pattern"),
    [
        (lambda: Sphere(-1), r"\[Sphere\] diameter: must be > 0, got -1"),
        (lambda: Sphere("big"), "diameter"),
        (lambda: ProlateSpheroid(2.0, 3.0), r"diameter.*length \(fineness >= 1\)"),
        (lambda: ProlateSpheroid(-2.0, 1.0), "length: must be > 0"),
        (lambda: Ellipsoid(0.0, 1.0, 1.0), r"\[Ellipsoid\] a: must be > 0"),
        (lambda: DoubleEllipsoid(3.9, 5.1, -1.1), r"radius: must be > 0, got -1.1"),
        (lambda: DoubleEllipsoid(0, 5.1, 1.1), "fore_length"),
        (lambda: ProfileHull((0, 2, 2, 3), (0, 1, 1, 0)), "stations: must be strictly incr"),
        (lambda: ProfileHull((0, 3, 2), (0, 1, 0)), "stations"),
        (lambda: ProfileHull((1, 2, 3), (0, 1, 0)), "stations: must start at 0"),
        (lambda: ProfileHull((0, 1, 2), (0, -1, 0)), "radii: must be >= 0, got -1"),
        (lambda: ProfileHull((0, 1, 2), (0, 1)), "radii"),
        (lambda: ProfileHull((0, 1), (0, 0)), "radii: must not all be zero"),
        (lambda: ProfileHull((0, 1), (1, 1), "cubic"), "interpolation"),
        (lambda: GertlerHull(10, 2, 0.4, 0.6, 0.2, 1.2), "cp: must be < 1"),
        (lambda: GertlerHull(10, 2, 0.1, 3.0, 0.0, 0.9), "m, r0, r1, cp"),
        (lambda: standard_hull("zeppelin", 10), "name"),
        (lambda: UETT.hull_integrals(9.5), "x0: must be <= length"),
        (lambda: UETT.hull_integrals(-1.0), "x0"),
        (lambda: UETT.solid_inertia(-1.0), "mass"),
        (lambda: Fin(1.0, 0.5, -0.3), r"\[Fin\] span: must be > 0, got -0.3"),
        (lambda: Fin(1.0, -0.5, 0.3), "tip_chord"),
        (lambda: Fin(1.0, 0.5, 0.3, 2.0), "sweep"),
        (lambda: FinSet(Fin(1, 1, 1), layout="y"), "layout"),
        (lambda: FinSet(Fin(1, 1, 1), count=0), "count"),
        (lambda: FinSet(Fin(1, 1, 1)).fin_mass_properties(UETT), "fin_mass"),
        (lambda: Box(1.0, 0.0, 1.0), r"\[Box\] width"),
        (lambda: solid_box_inertia(1.0, 1.0, -1.0, 1.0), "ly"),
    ],
)
def test_validation_errors_name_the_field(make, pattern):
    with pytest.raises(ValueError, match=pattern):
        make()


def test_shapes_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        UETT.fore_length = 1.0
    assert DoubleEllipsoid(3.9, 5.1, radius=1.1) == UETT
