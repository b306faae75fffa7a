"""Tests of airshipsim.environment.wind_fields (profiles, shear, gusts, Dryden turbulence).

Sources of the expected values:

* [P] power and log laws, u(h) = U_ref ((h-h0)/h_ref)^alpha and u = (u*/kappa) ln(h/z0)
  (Simiu & Scanlan 1996 §2.3; Stull 1988 §9.7); their slopes are differentiated by hand.
* [G] MIL-F-8785C (1980) §3.7 discrete gust: v = (V_m/2)(1 - cos(pi x/d_m)).
* [D] MIL-F-8785C §3.7 Dryden spectra, low-altitude scale lengths and intensities,
  Figure 7 exceedance table (as digitized in JSBSim FGWinds).

Tolerances: closed-form fields are compared to 1e-12 relative (float64 rounding of a
few operations). Statistical tests use one fixed seed and state their bound and the
standard deviation of the estimator they are checked against.
"""

import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import signal

import airshipsim as asim
from airshipsim.environment.gusts import one_minus_cosine
from airshipsim.environment.turbulence import FOOT, KNOT
from airshipsim.environment.wind import SteadyWind
from airshipsim.environment.wind_fields import (
    DiscreteGust,
    DrydenTurbulence,
    LinearShear,
    LogProfile,
    PowerLawProfile,
    SumWind,
    dryden_parameters,
    dryden_psd,
)

RTOL = 1e-12


def at_height(h, north=0.0, east=0.0):
    return jnp.array([north, east, -h])


# --- profiles ----------------------------------------------------------------------------


def test_power_law_reference_value_and_direction():
    # [P]: at h - h0 = h_ref the speed is U_ref; direction 90 deg (towards east) -> +y NED.
    wind = PowerLawProfile(8.0, 10.0, 1 / 7, direction_deg=90.0, h0=2.0)
    np.testing.assert_allclose(wind.velocity(0.0, at_height(12.0)), [0, 8.0, 0], atol=1e-12)
    np.testing.assert_allclose(
        wind.velocity(0.0, at_height(42.0))[1], 8.0 * 4.0 ** (1 / 7), rtol=RTOL
    )
    for direction, unit in [(0.0, [1, 0, 0]), (180.0, [-1, 0, 0]), (270.0, [0, -1, 0])]:
        v = PowerLawProfile(8.0, 10.0, 0.2, direction).velocity(0.0, at_height(10.0))
        np.testing.assert_allclose(v, 8.0 * np.array(unit), atol=1e-12)
    v45 = PowerLawProfile(1.0, 10.0, 0.2, 45.0).velocity(0.0, at_height(10.0))
    np.testing.assert_allclose(v45, [math.sqrt(0.5), math.sqrt(0.5), 0.0], rtol=RTOL)


def test_power_law_zero_below_origin_with_finite_derivatives():
    wind = PowerLawProfile(8.0, 10.0, 0.3, 30.0, h0=5.0)
    for h in (5.0, 4.0, 0.0, -3.0):
        np.testing.assert_array_equal(wind.velocity(0.0, at_height(h)), 0.0)
        assert np.all(np.isfinite(wind.gradient(0.0, at_height(h))))
        np.testing.assert_array_equal(wind.gradient(0.0, at_height(h)), 0.0)


@given(h=st.floats(0.5, 3000.0), alpha=st.floats(0.05, 0.6), psi=st.floats(-360, 360))
def test_power_law_gradient_is_analytic_shear(h, alpha, psi):
    # [P]: du/dh = alpha u/(h - h0); since h = -p_z, dv/dp_z = -du/dh (cos psi, sin psi, 0).
    h0 = 0.25
    wind = PowerLawProfile(6.0, 10.0, alpha, psi, h0=h0)
    u = 6.0 * ((h - h0) / 10.0) ** alpha
    dudh = alpha * u / (h - h0)
    unit = np.array([math.cos(math.radians(psi)), math.sin(math.radians(psi)), 0.0])
    expected = np.zeros((3, 3))
    expected[:, 2] = -dudh * unit
    jac = wind.gradient(0.0, at_height(h, 30.0, -40.0))
    np.testing.assert_allclose(jac, expected, rtol=1e-11, atol=1e-13 * (1 + abs(dudh)))
    np.testing.assert_array_equal(wind.partial_t(0.0, at_height(h)), 0.0)


def test_log_profile_reference_values_and_shear():
    # [P]: u* = kappa U_ref / ln(h_ref/z0); u(h) = (u*/kappa) ln(h/z0); du/dh = u*/(kappa h).
    z0, kappa = 0.03, 0.41
    wind = LogProfile(z0, 90.0, speed_ref=10.0, height_ref=10.0)
    u_star = kappa * 10.0 / math.log(10.0 / z0)
    np.testing.assert_allclose(float(wind.friction_velocity), u_star, rtol=RTOL)
    np.testing.assert_allclose(wind.velocity(0.0, at_height(10.0)), [0, 10.0, 0], atol=1e-12)
    u100 = u_star / kappa * math.log(100.0 / z0)
    np.testing.assert_allclose(wind.velocity(0.0, at_height(100.0))[1], u100, rtol=RTOL)
    jac = wind.gradient(0.0, at_height(100.0))
    np.testing.assert_allclose(jac[1, 2], -u_star / (kappa * 100.0), rtol=RTOL)
    np.testing.assert_array_equal(jac[:, :2], 0.0)
    # Given u* directly.
    direct = LogProfile(0.1, 0.0, friction_velocity=0.5)
    np.testing.assert_allclose(
        direct.velocity(0.0, at_height(10.0))[0], 0.5 / 0.41 * math.log(100.0), rtol=RTOL
    )


def test_log_profile_floor_and_mil_form():
    wind = LogProfile(0.5, 0.0, friction_velocity=0.6, displacement=2.0)
    for h in (2.5, 2.2, 1.0, 0.0, -5.0):  # at and below d + z0 = 2.5 m
        np.testing.assert_array_equal(wind.velocity(0.0, at_height(h)), 0.0)
        np.testing.assert_array_equal(wind.gradient(0.0, at_height(h)), 0.0)
    assert float(wind.velocity(0.0, at_height(2.5 + 1e-9))[0]) >= 0.0
    # MIL-F-8785C §3.7 wind shear: u = W20 ln(h/z0)/ln(20/z0), h and z0 in ft (z0 = 2 ft).
    w20, z0 = 15.0, 2.0 * FOOT
    mil = LogProfile(z0, 0.0, speed_ref=w20, height_ref=20.0 * FOOT)
    for h_ft in (20.0, 100.0, 500.0):
        expected = w20 * math.log(h_ft / 2.0) / math.log(20.0 / 2.0)
        np.testing.assert_allclose(
            mil.velocity(0.0, at_height(h_ft * FOOT))[0], expected, rtol=RTOL
        )
    with pytest.raises(ValueError):
        LogProfile(0.1)
    with pytest.raises(ValueError):
        LogProfile(0.1, friction_velocity=0.3, speed_ref=5.0, height_ref=10.0)


# --- linear shear and sums -------------------------------------------------------------


def test_linear_shear_gradient_is_exact(rng):
    v0, grad, p_ref = rng.normal(size=3), rng.normal(size=(3, 3)), rng.normal(size=3) * 50
    wind = LinearShear(v0, grad, p_ref)
    for _ in range(5):
        p = rng.normal(size=3) * 100
        v = v0 + grad @ (p - p_ref)
        np.testing.assert_allclose(wind.velocity(3.0, p), v, rtol=RTOL, atol=1e-12)
        np.testing.assert_allclose(wind.gradient(3.0, p), grad, rtol=0, atol=1e-15)
        _, a = wind(3.0, p)  # steady: the air-particle acceleration is G v
        np.testing.assert_allclose(a, grad @ v, rtol=1e-12, atol=1e-12)


def test_sum_wind_adds_fields_and_gradients(rng):
    shear = LinearShear(rng.normal(size=3), rng.normal(size=(3, 3)))
    profile = PowerLawProfile(5.0, 10.0, 0.2, 60.0)
    steady = SteadyWind([1.0, -2.0, 0.5])
    total = SumWind([shear, profile, steady])
    p = at_height(50.0, 10.0, 20.0)
    v = sum(w.velocity(0.0, p) for w in (shear, profile, steady))
    np.testing.assert_allclose(total.velocity(0.0, p), v, rtol=RTOL)
    jac = sum(w.gradient(0.0, p) for w in (shear, profile, steady))
    np.testing.assert_allclose(total.gradient(0.0, p), jac, rtol=RTOL, atol=1e-15)
    with pytest.raises(TypeError):
        SumWind([shear, 3.0])


# --- discrete gust -----------------------------------------------------------------------


def test_one_minus_cosine_shape_values():
    # [G]: f(d/2) = 1/2, f(d) = 1; "ramp" holds 1, "full" returns to 0 at 2d.
    d = 25.0
    x = jnp.array([-10.0, 0.0, d / 2, d, 1.5 * d, 2 * d, 5 * d])
    np.testing.assert_allclose(one_minus_cosine(x, d, "ramp"), [0, 0, 0.5, 1, 1, 1, 1], atol=1e-15)
    np.testing.assert_allclose(
        one_minus_cosine(x, d, "full"), [0, 0, 0.5, 1, 0.5, 0, 0], atol=1e-15
    )


@pytest.mark.parametrize("shape", ["ramp", "full"])
def test_gust_is_c1_at_its_ends(shape):
    # f'(x) = (pi/(2d)) sin(pi x/d) -> 0 at x = 0, d (and 2d): the derivative from either
    # side vanishes; peak slope pi/(2d) at d/2.
    d = 30.0
    df = jax.grad(lambda x: one_minus_cosine(x, d, shape))
    ends = [0.0, d] + ([2 * d] if shape == "full" else [])
    eps = 1e-6 * d
    peak = math.pi / (2 * d)
    for x_end in ends:
        left, right = float(df(x_end - eps)), float(df(x_end + eps))
        assert abs(left) < 1e-5 * peak and abs(right) < 1e-5 * peak
        assert abs(float(df(x_end))) < 1e-12
    np.testing.assert_allclose(float(df(d / 2)), peak, rtol=RTOL)


def test_space_frame_gust():
    # An updraft (NED -z) of 4 m/s building over 20 m, front at north = 100 m.
    gust = DiscreteGust(4.0, 20.0, [0, 0, -1], travel_direction=[1, 0, 0], start=[100, 0, 0])
    for north, w in [(50.0, 0.0), (100.0, 0.0), (110.0, -2.0), (120.0, -4.0), (500.0, -4.0)]:
        np.testing.assert_allclose(
            gust.velocity(7.0, jnp.array([north, 3.0, -40.0])), [0, 0, w], atol=1e-12
        )
    jac = gust.gradient(0.0, jnp.array([110.0, 0.0, -40.0]))
    expected = np.zeros((3, 3))
    expected[2, 0] = -4.0 * math.pi / (2 * 20.0)
    np.testing.assert_allclose(jac, expected, rtol=RTOL, atol=1e-15)
    np.testing.assert_array_equal(gust.partial_t(0.0, jnp.array([110.0, 0.0, -40.0])), 0.0)
    full = DiscreteGust(4.0, 20.0, [0, 0, -2], shape="full", start=[100, 0, 0])
    np.testing.assert_allclose(full.velocity(0.0, jnp.array([140.0, 0, 0])), 0.0, atol=1e-12)
    np.testing.assert_allclose(full.velocity(0.0, jnp.array([130.0, 0, 0]))[2], -2.0, rtol=RTOL)


@pytest.mark.parametrize("shape", ["ramp", "full"])
def test_time_frame_gust_is_the_space_gust_seen_in_flight(shape):
    # Flying at V along e through the frozen gust gives the time-frame gust's history;
    # its rate equals the space gust's rate along that path.
    d, speed, t_start = 15.0, 8.0, 2.0
    e = np.array([math.cos(0.4), math.sin(0.4), 0.0])
    start = np.array([30.0, -10.0, -50.0])
    space = DiscreteGust(3.0, d, [1, 1, 0], shape=shape, travel_direction=e, start=start)
    timed = DiscreteGust(
        3.0, d, [1, 1, 0], shape=shape, frame="time", speed=speed, start_time=t_start
    )
    for t in np.linspace(0.0, t_start + 3 * d / speed, 23):
        p = start + speed * (t - t_start) * e
        np.testing.assert_allclose(timed.velocity(t, p + 7.0), space.velocity(t, p), atol=1e-12)
        np.testing.assert_allclose(
            timed.partial_t(t, p), space.rate_along(t, p, speed * e), atol=1e-12
        )
        np.testing.assert_array_equal(timed.gradient(t, p), 0.0)
    t_half = t_start + d / (2 * speed)
    np.testing.assert_allclose(
        timed.velocity(t_half, start), 1.5 * np.array([1, 1, 0]) / math.sqrt(2), rtol=RTOL
    )
    with pytest.raises(ValueError):
        DiscreteGust(1.0, 10.0, frame="time")
    with pytest.raises(ValueError):
        DiscreteGust(1.0, 10.0, shape="sine")


# --- Dryden parameters ---------------------------------------------------------------


def test_low_altitude_parameters_hand_calculation():
    # [D] at h = 100 ft, W20 = 30 kt (hand calculation, ft and kt):
    #   a = 0.177 + 0.000823*100 = 0.2593
    #   sigma_w = 0.1*30 kt = 3 kt = 1.543333 m/s
    #   sigma_u = sigma_v = sigma_w / a^0.4 = 1.543333 / 0.5828020 = 2.648127 m/s
    #   L_u = L_v = 100 / a^1.2 = 100 / 0.1979534 = 505.1693 ft = 153.9756 m
    #   L_w = h = 100 ft = 30.48 m
    p = dryden_parameters(100 * FOOT, w20=30 * KNOT)
    np.testing.assert_allclose(p.sigma_w, 1.543333, rtol=1e-6)
    np.testing.assert_allclose([p.sigma_u, p.sigma_v], 2.648127, rtol=1e-6)
    np.testing.assert_allclose([p.L_u, p.L_v], 153.9756, rtol=1e-6)
    np.testing.assert_allclose(p.L_w, 30.48, rtol=1e-12)
    assert dryden_parameters(100 * FOOT, severity="moderate") == pytest.approx(tuple(p))
    light = dryden_parameters(100 * FOOT, severity="light")
    np.testing.assert_allclose(light.sigma_w, 1.5 * KNOT, rtol=1e-12)


def test_medium_high_altitude_parameters():
    # [D] Figure 7: moderate (1e-3) at 10 000 ft, between 7500 ft (10.1 ft/s) and
    # 15 000 ft (8.0 ft/s): 10.1 - 2.1/3 = 9.4 ft/s; L = 1750 ft = 533.4 m.
    p = dryden_parameters(10000 * FOOT, severity="moderate")
    np.testing.assert_allclose(p[:3], 9.4 * FOOT, rtol=1e-12)
    np.testing.assert_allclose(p[3:], 533.4, rtol=1e-12)
    severe = dryden_parameters(5000 * FOOT, severity="severe")  # 23.0 + 0.6/3 ft/s
    np.testing.assert_allclose(severe.sigma_u, 23.2 * FOOT, rtol=1e-12)
    given_sigma = dryden_parameters(8000.0, sigma=2.5)
    np.testing.assert_allclose(given_sigma[:3], 2.5, rtol=1e-12)
    # Above 2000 ft W20 plays no part; an exceedance probability selects a Figure 7 curve
    # (1e-4 at 8000 m = 26 247 ft: 9.7 - 1.6 * 1247/10000 ft/s).
    poe = dryden_parameters(8000.0, severity=1e-4)
    assert dryden_parameters(8000.0, severity=1e-4, w20=1.0) == poe
    np.testing.assert_allclose(poe.sigma_w, (9.7 - 1.6 * (8000 / FOOT - 25000) / 10000) * FOOT)


def test_transition_altitude_interpolates_and_is_continuous():
    # 1000 ft, W20 = 30 kt: a = 1, so L = 1000 ft and sigma = 0.1 W20 = 5.0634 ft/s for
    # all three; 2000 ft moderate: L = 1750 ft, sigma = 9.6 + 0.125 = 9.725 ft/s.
    w20 = 30 * KNOT
    low = np.array([0.1 * w20] * 3 + [1000 * FOOT] * 3)
    high = np.array([9.725 * FOOT] * 3 + [1750 * FOOT] * 3)
    np.testing.assert_allclose(dryden_parameters(1000 * FOOT, w20=w20), low, rtol=1e-12)
    np.testing.assert_allclose(dryden_parameters(2000 * FOOT, w20=w20), high, rtol=1e-12)
    np.testing.assert_allclose(
        dryden_parameters(1500 * FOOT, w20=w20), 0.5 * (low + high), rtol=1e-12
    )
    for h_ft in (1000.0, 2000.0):
        below = np.array(dryden_parameters((h_ft - 1e-6) * FOOT, w20=w20))
        above = np.array(dryden_parameters((h_ft + 1e-6) * FOOT, w20=w20))
        np.testing.assert_allclose(below, above, rtol=1e-8)
    # Below 10 ft the formulas are held at 10 ft.
    assert dryden_parameters(0.5, w20=w20) == dryden_parameters(10 * FOOT, w20=w20)
    with pytest.raises(ValueError):
        dryden_parameters(100.0, severity="extreme")


def test_dryden_psd_integrates_to_variance():
    omega = np.logspace(-6, 6, 400001)
    for comp in "uvw":
        phi = np.asarray(dryden_psd(omega, 1.7, 40.0, comp))
        np.testing.assert_allclose(np.trapezoid(phi, omega), 1.7**2, rtol=1e-4)


# --- Dryden turbulence field -------------------------------------------------------------

SIGMA = np.array([1.5, 1.0, 0.7])
SCALE = np.array([25.0, 25.0, 10.0])
N_LONG = 2**18  # samples, spacing 1 m


@pytest.fixture(scope="module")
def long_field():
    return DrydenTurbulence.sample(
        20260101,
        N_LONG,
        intensities=SIGMA,
        scale_lengths=SCALE,
        spacing=1.0,
        heading_deg=30.0,
        origin=[5.0, -7.0, -60.0],
    )


@pytest.fixture(scope="module")
def long_series(long_field):
    # Evaluate velocity() at the grid nodes (NED), project back onto (u, v, w) axes.
    xi = np.arange(N_LONG) * 1.0
    axes = np.asarray(long_field.axes())
    points = np.asarray(long_field.origin) + xi[:, None] * axes[0] + 3.0 * axes[1]
    v_ned = jax.jit(jax.vmap(lambda p: long_field.velocity(0.0, p)))(jnp.asarray(points))
    return np.asarray(v_ned) @ axes.T  # (N, 3): u, v, w


def test_nodes_reproduce_the_samples(long_field, long_series):
    # Catmull-Rom interpolates: at the nodes velocity() returns the samples. Tolerance
    # 1e-9 m/s: xi up to 2.6e5 m round-trips through NED positions with ~3e-11 m error.
    np.testing.assert_allclose(long_series.T, long_field.components, rtol=0, atol=1e-9)


def test_sample_variance(long_field, long_series):
    # Bound 5 %. Standard deviation of the sample variance of a record of length P:
    # sqrt(2 int rho^2 / P), with int rho^2 dxi = L (u) and 5L/8 (v, w) over the whole
    # line -> 1.4 %, 1.1 %, 0.7 % here: the bound is over 3.5 standard deviations.
    var = long_series.var(axis=0)
    rel = var / SIGMA**2 - 1.0
    std = np.sqrt(2.0 * np.array([1.0, 5 / 8, 5 / 8]) * SCALE / N_LONG)
    print("relative variance error", rel, "estimator std", std)
    assert np.all(np.abs(rel) < 0.05)
    assert np.all(np.abs(long_series.mean(axis=0)) < 0.05 * SIGMA)


def test_band_averaged_psd_matches_mil_spectrum(long_series):
    # Welch PSD (per cycle/m, one-sided) -> per rad/m: Phi = P / (2 pi), Omega = 2 pi f.
    # Bands of a quarter decade over 0.3 <= Omega L <= 10 (1.5 decades); bound 20 %.
    f, pxx = signal.welch(long_series.T, fs=1.0, nperseg=4096, axis=-1)
    omega, phi = 2 * np.pi * f, pxx / (2 * np.pi)
    worst = []
    for i, comp in enumerate("uvw"):
        edges = np.logspace(np.log10(0.3), 1.0, 7) / SCALE[i]
        target = np.asarray(dryden_psd(omega, SIGMA[i], SCALE[i], comp))
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            band = (omega >= lo) & (omega < hi)
            assert band.sum() >= 3
            err = phi[i, band].mean() / target[band].mean() - 1.0
            worst.append(abs(err))
            assert abs(err) < 0.2, (comp, lo, hi, err)
    print("worst band error", max(worst))


def test_between_nodes_variance_is_close(long_field):
    # Catmull-Rom midpoints keep the variance (spacing = L_w/10 here): within 5 %.
    mid = (np.arange(N_LONG // 4) + 0.5) * 4.0
    comps = jax.jit(jax.vmap(long_field.components_at))(jnp.asarray(mid))
    rel = np.asarray(comps).var(axis=0) / SIGMA**2 - 1.0
    print("midpoint variance error", rel)
    assert np.all(np.abs(rel) < 0.05)


def test_seed_reproducibility():
    kw = dict(intensities=SIGMA, scale_lengths=SCALE, spacing=2.0)
    a = DrydenTurbulence.sample(7, 2000.0, **kw)
    b = DrydenTurbulence.sample(7, 2000.0, **kw)
    c = DrydenTurbulence.sample(8, 2000.0, **kw)
    g = DrydenTurbulence.sample(np.random.default_rng(7), 2000.0, **kw)
    np.testing.assert_array_equal(a.components, b.components)
    np.testing.assert_array_equal(a.components, g.components)
    assert float(jnp.max(jnp.abs(a.components - c.components))) > 0.5 * SIGMA.min()
    # Period covers the request and ten scale lengths; a power-of-two grid.
    assert float(a.period) >= 2000.0 and a.components.shape[1] == 1024


def test_sample_from_altitude_model():
    turb = DrydenTurbulence.sample(3, 5000.0, altitude=100 * FOOT, w20=30 * KNOT)
    p = dryden_parameters(100 * FOOT, w20=30 * KNOT)
    np.testing.assert_allclose(turb.intensities, p[:3], rtol=1e-12)
    np.testing.assert_allclose(turb.scale_lengths, p[3:], rtol=1e-12)
    np.testing.assert_allclose(float(turb.spacing), p.L_w / 20, rtol=1e-12)
    with pytest.raises(ValueError):
        DrydenTurbulence.sample(3, 5000.0)


@pytest.fixture(scope="module")
def small_field():
    return DrydenTurbulence.sample(
        11,
        4000.0,
        intensities=SIGMA,
        scale_lengths=SCALE,
        spacing=2.5,
        heading_deg=-70.0,
        origin=[1.0, 2.0, -30.0],
        advection_speed=4.0,
    )


@pytest.mark.slow
def test_velocity_jit_grad_and_finite_differences(small_field):
    p = jnp.array([13.3, -4.1, -35.0])
    v = small_field.velocity(1.25, p)
    np.testing.assert_allclose(
        jax.jit(lambda t, q: small_field.velocity(t, q))(1.25, p), v, rtol=1e-13
    )
    np.testing.assert_allclose(
        eqx.filter_jit(lambda w, t, q: w.velocity(t, q))(small_field, 1.25, p), v, rtol=1e-13
    )
    g = jax.grad(lambda q: jnp.sum(small_field.velocity(1.25, q)))(p)
    gt = jax.grad(lambda t: jnp.sum(small_field.velocity(t, p)))(1.25)
    assert np.all(np.isfinite(g)) and np.isfinite(gt)
    # Central differences inside a cell (the field is a cubic there): 1e-6 relative.
    jac = np.asarray(small_field.gradient(1.25, p))
    h = 1e-4
    fd = np.stack(
        [
            (small_field.velocity(1.25, p + h * e) - small_field.velocity(1.25, p - h * e))
            / (2 * h)
            for e in np.eye(3)
        ],
        axis=1,
    )
    np.testing.assert_allclose(jac, fd, rtol=1e-6, atol=1e-9)
    # The field varies only along e: J = g'(xi) e^T (rank one), no vertical variation.
    e = np.asarray(small_field.axes()[0])
    np.testing.assert_allclose(jac, np.outer(jac @ e, e), atol=1e-12)


def test_interpolant_is_c1_at_nodes(small_field):
    d = jax.vmap(jax.jacfwd(small_field.components_at))
    nodes = jnp.arange(5.0, 40.0) * small_field.spacing
    eps = 1e-9
    left, right = np.asarray(d(nodes - eps)), np.asarray(d(nodes + eps))
    scale = np.abs(left).max()
    np.testing.assert_allclose(left, right, atol=1e-6 * scale)


def test_interpolant_equals_the_catmull_rom_weights_of_the_nodes(small_field):
    """Independent form: the node weights of Catmull & Rom (1974), evaluated in NumPy from
    ``components``, against the stored per-interval coefficients, including the wrap."""
    comps = np.asarray(small_field.components)
    n, h = comps.shape[1], float(small_field.spacing)
    xi = np.random.default_rng(3).uniform(-2.0 * n * h, 3.0 * n * h, 200)
    xi[:4] = [0.0, (n - 1) * h, (n - 0.5) * h, -0.25 * h]  # last interval and before zero
    s = xi / h
    i0 = np.floor(s)
    f = s - i0
    idx = np.mod(i0.astype(int)[:, None] + np.arange(-1, 3), n)
    w = 0.5 * np.stack(
        [-f + 2 * f**2 - f**3, 2 - 5 * f**2 + 3 * f**3, f + 4 * f**2 - 3 * f**3, f**3 - f**2],
        axis=1,
    )
    expected = np.einsum("cnk,nk->nc", comps[:, idx], w)
    got = np.asarray(jax.vmap(small_field.components_at)(jnp.asarray(xi)))
    # rounding of a cubic in f in [0, 1) of values O(sigma): 1e-12 of the field's scale
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(comps).max())


def test_field_built_inside_jit_equals_the_eager_one(small_field):
    """The interval coefficients from traced nodes (JAX) = from concrete ones (NumPy)."""
    xi = jnp.linspace(-30.0, 400.0, 37)

    def lookups(components):
        field = asim.DrydenTurbulence(components, small_field.spacing)
        return jax.vmap(field.components_at)(xi)

    eager = np.asarray(lookups(small_field.components))
    traced = np.asarray(jax.jit(lookups)(small_field.components))
    np.testing.assert_allclose(traced, eager, rtol=0, atol=1e-13 * np.abs(eager).max())


def test_periodic_wrap_and_advection(small_field):
    e = np.asarray(small_field.axes()[0])
    p = np.array([40.0, 25.0, -80.0])
    period = float(small_field.period)
    np.testing.assert_allclose(
        small_field.velocity(0.0, p + period * e), small_field.velocity(0.0, p), atol=1e-10
    )
    # Frozen, advected at U along e: a point moving with U e sees a constant velocity.
    u_adv = float(small_field.advection_speed)
    for t in (0.5, 3.0, 17.0):
        np.testing.assert_allclose(
            small_field.velocity(t, p + u_adv * t * e), small_field.velocity(0.0, p), atol=1e-10
        )
    np.testing.assert_allclose(small_field.rate_along(3.0, p, u_adv * e), 0.0, atol=1e-12)


def test_material_acceleration_of_advected_turbulence(small_field):
    # Mean wind U e plus turbulence g(xi), xi = e.(p - p0) - U t. Then dv/dt = -U g',
    # J v = g' (e . v) = g' (U + u'), so a = dv/dt + J v = u'(xi) g'(xi): only the
    # turbulence's own along-e component advects it. g' by central differences in xi.
    u_adv = float(small_field.advection_speed)
    e = np.asarray(small_field.axes()[0])
    wind = SumWind((SteadyWind(u_adv * e), small_field))
    axes = np.asarray(small_field.axes())
    for t, p in [(0.0, [13.3, -4.1, -35.0]), (2.7, [-50.0, 80.0, -10.0])]:
        p = np.asarray(p)
        v, a = wind(t, p)
        xi = float(small_field.along_track(t, p))
        h = 1e-5
        dg = (small_field.components_at(xi + h) - small_field.components_at(xi - h)) / (2 * h)
        u_turb = float(small_field.components_at(xi)[0])
        np.testing.assert_allclose(a, u_turb * (axes.T @ np.asarray(dg)), rtol=1e-6, atol=1e-10)
        np.testing.assert_allclose(e @ np.asarray(v), u_adv + u_turb, rtol=1e-12)


def test_environment_accepts_wind_fields(spheroid_model):
    # The new fields plug into Environment and the dynamics under jit.
    wind = SumWind(
        (
            LogProfile(0.03, 90.0, speed_ref=5.0, height_ref=10.0),
            DiscreteGust(2.0, 20.0, [0, 0, -1], start=[10.0, 0, 0]),
            DrydenTurbulence.sample(5, 2000.0, altitude=80.0, severity="light"),
        )
    )
    env = asim.Environment(wind=wind)
    x = asim.InitialState(position_n=[15.0, 0.0, -80.0], velocity_b=[3.0, 0.0, 0.0]).to_state(
        spheroid_model
    )
    f = jax.jit(lambda x: asim.derivatives(0.0, x, jnp.zeros(0), spheroid_model, env))(x)
    assert np.all(np.isfinite(np.asarray(f)))
