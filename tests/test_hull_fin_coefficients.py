"""The hull_fin coefficients built from geometry, against closed forms and seed 002's tables.

The tests above the force level (test_hull_fin.py) check symmetry, stability and kinematics;
these check the numbers: the hull integrals of the UETT double ellipsoid in closed form,
seed 002's derived coefficients (docs/papers 002.2), the hull force and moment at incidence
against the formulas of 002.1, and the Helmbold, Glauert and Jones-DeLaurier defaults by hand.
"""

import math
from importlib import resources

import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.build.hull_fin import default_x0, flap_effectiveness, helmbold_lift_slope
from airshipsim.vehicle.validation import VehicleFileError

# UETT (docs/papers 002.2): double ellipsoid a1 = 3.9, a2 = 5.1, b = 1.1 m; x0 = 6.43 m;
# Table 4: k1 = 0.085, k2 = 0.865, eta_k = 1.19, C_Dh0 = 0.025, C_Dch = 0.5.
A1, A2, B, X0 = 3.9, 5.1, 1.1, 6.43
K_H = (0.865 - 0.085) * 1.19
CD_CH = 0.5  # C_Dch, Table 4 (not a factor 1/2)
RHO = 1.225


def _closed_forms():
    """Hull integrals of the double ellipsoid from its formulas (stations aft of the nose)."""
    volume = 2.0 / 3.0 * math.pi * B**2 * (A1 + A2)
    S_h, L = volume ** (2.0 / 3.0), A1 + A2
    x_m = A1 + 3.0 * (A2 - A1) / 8.0  # centre of volume of the two half ellipsoids
    t0 = (X0 - A1) / A2  # x0 lies on the aft half
    area_x0 = math.pi * B**2 * (1.0 - t0**2)
    volume_to_x0 = 2.0 / 3.0 * math.pi * B**2 * A1 + math.pi * B**2 * A2 * (t0 - t0**3 / 3.0)
    # I3 S_h L = int_0^x0 A'(x) (x - x_m) dx = A(x0) (x0 - x_m) - int_0^x0 A dx (by parts)
    I3_S_h_L = area_x0 * (X0 - x_m) - volume_to_x0
    # int_x0^L 2 r dx and int_x0^L 2 r (x - A1) dx on r = B sqrt(1 - t^2), x = A1 + A2 t
    width = 2.0 * B * A2 * (math.pi / 4.0 - 0.5 * (t0 * math.sqrt(1 - t0**2) + math.asin(t0)))
    width_moment = 2.0 * B * A2**2 * (1.0 - t0**2) ** 1.5 / 3.0
    J2_S_h_L = width_moment + (A1 - x_m) * width  # int 2 r (x - x_m) dx
    return dict(S_h=S_h, L=L, x_m=x_m, I1=area_x0 / S_h, I3=I3_S_h_L / (S_h * L),
                J1=width / S_h, J2=J2_S_h_L / (S_h * L))  # fmt: skip


def _uett_text():
    return (resources.files("airshipsim") / "presets" / "uett.toml").read_text()


@pytest.fixture(scope="module")
def uett():
    return asim.build_model("uett")


def _hull(model):
    (hull,) = [f for f in model.forces if getattr(f, "name", "") == "aero_hull"]
    return hull


def test_closed_form_hull_integrals_reproduce_table_4():
    """I1 and I3 to the digits of Table 4 (docs/papers 002.2 verified I1 to 4 digits, I3 to
    0.2 %: computed -0.1762 with x_m = 4.35 m); J1 is the 0.433 docs/papers 002.2 computes, not the
    paper's irreproducible 0.9315."""
    c = _closed_forms()
    assert c["x_m"] == pytest.approx(4.35, abs=1e-12)
    assert c["I1"] == pytest.approx(0.3564, abs=1e-4)  # docs/papers 002.2: computed 0.3563-0.3564
    assert c["I3"] == pytest.approx(-0.1758, rel=3e-3)
    assert c["J1"] == pytest.approx(0.433, abs=5e-4)


def test_uett_hull_coefficients_are_table_4s(uett):
    """``K_h I1 S_h`` and ``K_h I3 S_h L`` from the model against the closed forms with Table
    4's k1, k2 (1e-4: the model integrates the hull section numerically) and against
    docs/papers 002.2's derived 2.660 m^2 and -11.80 m^3 (the latter from the printed
    I3 = -0.1758, 0.2 % from the exact one: 0.4 %)."""
    hull, c = _hull(uett), _closed_forms()
    K_h_I1_S_h = float(hull.K_h_I1_S_h)
    K_h_I3_S_h_L = float(hull.K_h_I3_S_h_L)
    assert K_h_I1_S_h == pytest.approx(K_H * c["I1"] * c["S_h"], rel=1e-4)
    assert K_h_I3_S_h_L == pytest.approx(K_H * c["I3"] * c["S_h"] * c["L"], rel=1e-4)
    assert K_h_I1_S_h == pytest.approx(2.660, abs=1e-3)
    assert -K_h_I3_S_h_L == pytest.approx(11.80, rel=4e-3)
    assert float(hull.CD0_S_h) == pytest.approx(0.025 * c["S_h"], rel=1e-12)
    # Gauss-Legendre crossflow strips: their weights integrate C_Dch 2 r over [x0, L]; the
    # sqrt-type end at the tail limits 12 points to ~1e-3 (measured 4e-4)
    assert float(jnp.sum(hull.strip_weight)) == pytest.approx(CD_CH * c["J1"] * c["S_h"], rel=1e-3)


@pytest.mark.slow
def test_uett_hull_wrench_at_incidence_follows_eq_002_1(uett):
    """Z and M of ``aero_hull`` at alpha = 10 deg, V = 8.3 m/s, no rotation, calm air, against
    docs/papers 002.1 with the closed-form integrals::

        Z = -q [K_h I1 S_h cos(a/2) sin 2a + C_Dch J1 S_h sin a |sin a|]
        M = q [-K_h I3 S_h L cos(a/2) sin 2a - C_Dch J2 S_h L sin a |sin a|] - (m33 - m11) u w

    (the last term: ``potential_moment = "jones_delaurier"`` takes out the ideal Munk moment
    that ``C_A`` adds, aero_spec). Tolerance 2e-3 relative: the strips' quadrature (above)."""
    alpha, V = math.radians(10.0), 8.3
    u, w = V * math.cos(alpha), V * math.sin(alpha)
    env = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(RHO))
    x = asim.InitialState(position_n=[0, 0, -67.0], velocity_b=[u, 0.0, w]).to_state(uett)
    tau = np.asarray(asim.wrenches(0.0, x, jnp.zeros(uett.n_inputs), uett, env)["aero_hull"])
    c = _closed_forms()
    q = 0.5 * RHO * V**2
    S_h, L = c["S_h"], c["L"]
    sin_a = math.sin(alpha)
    Z = -q * (K_H * c["I1"] * S_h * math.cos(alpha / 2) * math.sin(2 * alpha)
              + CD_CH * c["J1"] * S_h * sin_a * abs(sin_a))  # fmt: skip
    M_A = np.asarray(uett.M_A)
    munk = (M_A[2, 2] - M_A[0, 0]) * u * w
    M = q * (-K_H * c["I3"] * S_h * L * math.cos(alpha / 2) * math.sin(2 * alpha)
             - CD_CH * c["J2"] * S_h * L * sin_a * abs(sin_a)) - munk  # fmt: skip
    assert tau[2] == pytest.approx(Z, rel=2e-3)
    assert tau[4] == pytest.approx(M, rel=2e-3)
    assert np.allclose(tau[[1, 3, 5]], 0.0, atol=1e-9)


def test_hull_k1_k2_default_to_lamb_and_are_checked(uett):
    """Without ``hull_k1``/``hull_k2`` the factors are Lamb's at the hull's fineness (docs/papers
    002.2: 0.0790, 0.8636 at L/d = 4.09, printed to 4 digits); ``k2 < k1`` and one of the
    two alone are refused, and the message names the file and the key."""
    text = _uett_text()
    lamb = asim.build_model(
        asim.load_vehicle_text(text.replace("hull_k1 = 0.085\nhull_k2 = 0.865\n", ""))
    )
    ratio = float(_hull(lamb).K_h_I1_S_h) / float(_hull(uett).K_h_I1_S_h)
    assert ratio * (0.865 - 0.085) == pytest.approx(0.8636 - 0.0790, abs=1e-4)
    with pytest.raises(VehicleFileError, match=r"bad\.toml: \[aerodynamics\] hull_k2"):
        asim.load_vehicle_text(text.replace("hull_k2 = 0.865", "hull_k2 = 0.05"), "bad.toml")
    with pytest.raises(VehicleFileError, match="both hull_k1 and hull_k2"):
        asim.load_vehicle_text(text.replace("hull_k2 = 0.865\n", ""), "bad.toml")


def test_helmbold_lift_slope_by_hand():
    """Helmbold (1942) ``2 pi A / (2 + sqrt(A^2 + 4))``: a fin of span^2 / area = 1 doubled by
    the hull (reflection plane) to A = 2 gives 4 pi / (2 + sqrt 8) = 2.60258 /rad; the slender
    limit pi A / 2 and the 2-D limit 2 pi."""
    assert helmbold_lift_slope(2.0) == pytest.approx(4 * math.pi / (2 + math.sqrt(8)), rel=1e-12)
    assert helmbold_lift_slope(2.0) == pytest.approx(2.60258, abs=5e-6)
    assert helmbold_lift_slope(1e-4) == pytest.approx(math.pi * 1e-4 / 2, rel=1e-4)
    assert helmbold_lift_slope(1e6) == pytest.approx(2 * math.pi, rel=1e-5)


def test_glauert_flap_effectiveness_by_hand():
    """Glauert's ``tau = 1 - (theta_f - sin theta_f)/pi``, ``cos theta_f = 2E - 1``: 0.660746
    at E = 0.3 (theta_f = acos(-0.4) = 1.982313 rad, sin theta_f = 0.916515); at E = 0.5,
    theta_f = pi/2 and tau = 1/2 + 1/pi; 0 and 1 at the ends."""
    assert flap_effectiveness(0.3) == pytest.approx(0.660746, abs=1e-6)
    assert flap_effectiveness(0.5) == pytest.approx(0.5 + 1.0 / math.pi, abs=1e-12)
    assert flap_effectiveness(0.0) == pytest.approx(0.0, abs=1e-12)
    assert flap_effectiveness(1.0) == pytest.approx(1.0, abs=1e-12)


def test_default_fin_slopes_and_x0_of_a_cruciform_airship():
    """A UETT-shaped hull with four fins (span 1.5 m, area 2.25 m^2) and no slopes given:
    each fin's ``a_L eta_f`` is Helmbold's at A = 2 span^2/area = 2, times eta_f = 1; the
    flap slope is Glauert's tau(0.3) times it; x0 is Jones & DeLaurier's
    ``0.378 L + 0.527 x1`` with x1 = L (the double ellipsoid's area falls fastest at the
    tail): 8.145 m, capped at the fin root leading edge, 6.8 m."""
    text = (
        _uett_text().replace("fin_lift_slope = 5.73\n", "").replace("flap_lift_slope = 1.24\n", "")
    )
    text = text.replace("fin_efficiency = 0.29\n", "").replace("x0 = 6.43\n", "")
    spec = asim.load_vehicle_text(text)
    model = asim.build_model(spec)
    named = {getattr(f, "name", ""): f for f in model.forces}
    fin = spec.fins.fin_set().fin
    aspect = 2.0 * fin.span**2 / fin.area
    assert aspect == pytest.approx(2.0, rel=1e-12)
    slope = 4 * math.pi / (2 + math.sqrt(8))  # Helmbold at A = 2, written out
    theta_f = math.acos(2 * 0.3 - 1)  # Glauert at the preset's 30 % chord
    assert float(named["aero_fins"].lift_slope_eta) == pytest.approx(slope, rel=1e-12)
    assert float(named["aero_surfaces"].flap_slope_eta) == pytest.approx(
        slope * (1 - (theta_f - math.sin(theta_f)) / math.pi), rel=1e-12
    )
    hull = spec.envelope.hull
    assert default_x0(hull) == pytest.approx(0.378 * 9.0 + 0.527 * 9.0, abs=9.0 / 2000)
    assert default_x0(hull, fin) == pytest.approx(min(8.145, fin.root_le_station), abs=1e-12)
