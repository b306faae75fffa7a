"""Tests of airshipsim.environment.atmosphere against the U.S. Standard Atmosphere, 1976.

References (NOAA-S/T 76-1562, also NASA-TM-X-74335, "the standard"):

* Table I and its companion tables are indexed by GEOMETRIC altitude Z. The rows
  below were read from public transcriptions of the printed tables, which give T and
  a to 3 decimals (T to 2 at 86 km), p to 5-6, rho to 4-6 and mu to 5 figures:
  [A] airinnova/ambiance, tests/table_data.py (Z = 0, 1, 2, 11, 15, 20, 25 km; T, p,
      rho, a, mu),
  [B] the test suite of another public US-1976 implementation, "Table I as printed"
      (a, rho, mu at Z = 0, 11, 20 km; T, p, rho at 86 km),
  [C] PyAAT (K. M. Portella), atmosphere.py, Table I at 1 km steps (T to 3 decimals,
      p in mb to 5 figures, the 6th figure truncated).
* Table 4: the layer bases, at GEOPOTENTIAL altitude H_b, with T_M,b and P_b.
* Table 8: the molecular-weight ratio M/M0 from 80 to 86 km.

Tolerance for printed values: one unit in the last printed digit, and for pressure,
density and viscosity never finer than one unit in the 5th significant figure: the
6th figures in [A] differ from an exact evaluation of the standard's equations by up
to 2.2 units (20 km: [A] 5.52929e3 Pa, the equations 5529.312 Pa; the 1976 tables were
produced by the standard's own program), so the 6th figure is not tested.
Independent cross-check: the hydrostatic equation dp/dZ = -rho g(Z) is integrated
numerically in geometric altitude with g(Z) = g0 (r0/(r0+Z))^2 (scipy, DOP853).
"""

import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import airshipsim  # noqa: F401  (enables float64)
from airshipsim.environment.atmosphere import (
    Air,
    ConstantDensityAtmosphere,
    StandardAtmosphere,
    geometric_altitude,
    geopotential_altitude,
    isa,
)

# The standard's constants, restated here so the cross-checks do not reuse the module's.
R0 = 6356766.0  # [m]
G0 = 9.80665  # [m/s^2]
R_STAR = 8.31432  # [J/(mol K)]
M0 = 0.0289644  # [kg/mol]
R = R_STAR / M0  # [J/(kg K)]

# fmt: off
# Table I (geometric Z [m]): printed values, as strings so the printed precision is kept.
TABLE_I = {
    0.0: {"T": "288.150", "p": "1.01325e5", "rho": "1.2250", "a": "340.294", "mu": "1.7894e-5"},
    1000.0: {"T": "281.651", "p": "8.98763e4", "rho": "1.11166", "a": "336.435", "mu": "1.7579e-5"},
    2000.0: {"T": "275.154", "p": "7.95014e4", "rho": "1.00655", "a": "332.532", "mu": "1.7260e-5"},
    11000.0: {"T": "216.774", "p": "2.26999e4", "rho": "3.6480e-1", "a": "295.154",
              "mu": "1.4223e-5"},
    15000.0: {"T": "216.650", "p": "1.21118e4", "rho": "1.94755e-1", "a": "295.069",
              "mu": "1.4216e-5"},
    20000.0: {"T": "216.650", "p": "5.52929e3", "rho": "8.8910e-2", "a": "295.070",
              "mu": "1.4216e-5"},
    25000.0: {"T": "221.552", "p": "2.54921e3", "rho": "4.00837e-2", "a": "298.389",
              "mu": "1.4484e-5"},
    32000.0: {"T": "228.490", "p": "8.8906e2"},
    47000.0: {"T": "269.684", "p": "1.1585e2"},
    70000.0: {"T": "219.585", "p": "5.2209"},
    86000.0: {"T": "186.87", "p": "3.7338e-1", "rho": "6.958e-6"},
}
SOURCE = {0.0: "[A][B]", 1000.0: "[A]", 2000.0: "[A]", 11000.0: "[A][B][C]", 15000.0: "[A][C]",
          20000.0: "[A][B][C]", 25000.0: "[A][C]", 32000.0: "[C]", 47000.0: "[C]", 70000.0: "[C]",
          86000.0: "[B]"}
# fmt: on

# Table 4: H_b [m'] and T_M,b [K] are the standard's defining values. P_b [Pa] to 6
# figures are those of Carmichael's PDAS implementation (pressure ratios 2.233611e-1,
# 5.403295e-2, 8.5666784e-3, ... times p0), i.e. the standard's layer equations with
# R* = 8.31432 J/(mol K) and M0 = 28.9644 g/mol. (R = 287.05287 J/(kg K), the ICAO value
# with M0 = 28.96442 g/mol, would give P_b 8e-6 lower at 71 km and fail rel 5e-6.)
TABLE_4 = [
    (0.0, 288.150, 1.01325e5),
    (11000.0, 216.650, 2.26321e4),
    (20000.0, 216.650, 5.47489e3),
    (32000.0, 228.650, 8.68019e2),
    (47000.0, 270.650, 1.10906e2),
    (51000.0, 270.650, 6.69389e1),
    (71000.0, 214.650, 3.95642e0),
    (84852.0, 186.946, 3.73384e-1),
]

# Table 8: M/M0 against Z [m].
TABLE_8 = [
    (80000.0, 1.0),
    (81000.0, 0.999989),
    (83000.0, 0.999870),
    (84500.0, 0.999741),
    (86000.0, 0.999579),
]

FIELDS = {
    "T": "temperature",
    "p": "pressure",
    "rho": "density",
    "a": "speed_of_sound",
    "mu": "viscosity",
}


def last_digit_unit(printed: str) -> float:
    """Value of one unit in the last printed digit of ``printed``."""
    mantissa, _, exponent = printed.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** ((int(exponent) if exponent else 0) - decimals)


def tolerance(quantity: str, printed: str) -> float:
    """One unit in the last printed digit; p, rho, mu at most to 5 significant figures."""
    unit = last_digit_unit(printed)
    if quantity in ("p", "rho", "mu"):
        unit = max(unit, 10.0 ** (math.floor(math.log10(abs(float(printed)))) - 4))
    return unit


# --- Table I, geometric altitude -----------------------------------------------------


@pytest.mark.parametrize("z", sorted(TABLE_I))
def test_table_i_printed_values(z):
    """T, p, rho, a, mu at geometric Z against Table I; see the module docstring for the
    sources (SOURCE[z]) and the tolerance (one unit in the last printed digit, at most
    5 significant figures for p, rho, mu)."""
    air = isa(z)
    for quantity, printed in TABLE_I[z].items():
        value = float(getattr(air, FIELDS[quantity]))
        tol = tolerance(quantity, printed)
        assert abs(value - float(printed)) <= tol * (1 + 1e-9), (z, SOURCE[z], quantity, value)


@pytest.mark.parametrize(
    "z, printed_h",
    [(-2500.0, -2501), (11000.0, 10981), (20000.0, 19937), (25000.0, 24902), (86000.0, 84852)],
)
def test_geopotential_column_of_table_i(z, printed_h):
    """Table I's H column, printed to the metre [A]; Z = 86 km is H = 84.852 km' (Table 4)."""
    assert round(float(geopotential_altitude(z))) == printed_h
    assert float(geometric_altitude(geopotential_altitude(z))) == pytest.approx(z, abs=1e-9)


def test_layer_boundaries_are_geopotential_not_geometric():
    """Table I: at geometric 11 km it is still the troposphere, T = 216.774 K (printed to
    3 decimals, [A][C]), not the tropopause 216.650 K, which is reached at Z = 11.019 km.
    Likewise T = 228.490 K (not 228.650 K) at geometric 32 km [C]."""
    assert float(isa(11000.0).temperature) == pytest.approx(216.774, abs=1e-3)
    assert float(isa(11000.0).temperature) > 216.65 + 0.1
    tropopause = geometric_altitude(11000.0)
    assert float(tropopause) == pytest.approx(11019.07, abs=0.01)
    assert float(isa(tropopause).temperature) == pytest.approx(216.65, abs=1e-9)
    # Still isothermal at geometric 20 km (H = 19 937 m'), warming above Z = 20.063 km.
    assert float(isa(20000.0).temperature) == pytest.approx(216.65, abs=1e-9)
    assert float(isa(20100.0).temperature) > 216.65
    assert float(isa(32000.0).temperature) == pytest.approx(228.490, abs=1e-3)
    # Treating Z as H would put the tropopause pressure 22632 Pa at 11 km: wrong by 0.3 %.
    assert float(isa(11000.0).pressure) / 22632.06 - 1 > 2.5e-3


# --- Table 4, geopotential layer bases -------------------------------------------------


@pytest.mark.parametrize("h_b, t_b, p_b", TABLE_4)
def test_table_4_layer_bases(h_b, t_b, p_b):
    """At each layer base H_b (converted to geometric Z) T_M equals Table 4's T_M,b (3
    decimals, abs 5e-4 K) and p the 6-figure P_b (rel 5e-6, half a unit in the 6th
    figure of the smallest mantissa)."""
    air = isa(geometric_altitude(h_b))
    ratio = 0.999579 if h_b == 84852.0 else 1.0  # Table 8: T = T_M M/M0 at 86 km
    assert float(air.temperature) / ratio == pytest.approx(t_b, abs=5e-4)
    assert float(air.pressure) == pytest.approx(p_b, rel=5e-6)


# --- the 80-86 km molecular-weight transition (Table 8) --------------------------------


@pytest.mark.parametrize("z, ratio", TABLE_8)
def test_table_8_molecular_weight_ratio(z, ratio):
    """Above 80 km the kinetic T = T_M M/M0 (Table 8, 6 decimals); density and speed of
    sound use T_M, as in the standard: exact to float64 rounding."""
    air = isa(z)
    t_m = float(air.temperature) / ratio
    assert float(air.density) == pytest.approx(float(air.pressure) / (R * t_m), rel=1e-13)
    assert float(air.speed_of_sound) == pytest.approx(math.sqrt(1.4 * R * t_m), rel=1e-13)
    h = geopotential_altitude(z)
    expected_t_m = 214.65 - 2.0e-3 * (float(h) - 71000.0)  # layer 6 of Table 4
    assert t_m == pytest.approx(expected_t_m, rel=1e-12)


def test_86_km_end():
    """At the top, 86 km: Table I [B] prints T = 186.87 K (so T_M = 186.946 K is NOT the
    printed temperature), p = 3.7338e-1 Pa, rho = 6.958e-6 kg/m^3 (one unit in the last
    printed digit)."""
    air = isa(86000.0)
    assert float(air.temperature) == pytest.approx(186.87, abs=0.01)
    assert abs(float(air.temperature) - 186.946) > 0.05
    assert float(air.pressure) == pytest.approx(0.37338, abs=1e-5)
    assert float(air.density) == pytest.approx(6.958e-6, abs=1e-9)


def test_minus_2_km_end():
    """At -2 km: T = 288.15 + 6.5e-3 K/m' * 2000.63 m' = 301.154 K (Table I's first
    layer extended, 3 decimals); p, rho, a, mu against the 4-figure SI table of
    Carmichael's PDAS implementation of the standard (one unit in the 4th figure)."""
    air = isa(-2000.0)
    assert float(air.temperature) == pytest.approx(301.154, abs=1e-3)
    assert float(air.pressure) == pytest.approx(1.278e5, abs=1e2)
    assert float(air.density) == pytest.approx(1.478, abs=1e-3)
    assert float(air.speed_of_sound) == pytest.approx(347.9, abs=0.1)
    assert float(air.viscosity) == pytest.approx(18.51e-6, abs=0.01e-6)


# --- independent cross-check: numerical hydrostatics ------------------------------------

# fmt: off
CHECK_Z = [-2000.0, 0.0, 5000.0, 11000.0, 15000.0, 20000.0, 25000.0, 32000.0, 40000.0,
           47000.0, 51000.0, 60000.0, 70000.0, 71000.0, 78000.0, 80000.0, 83000.0, 86000.0]
# fmt: on


def _molecular_temperature(z):
    """T_M [K] from Table 4, linear in H between the layer bases; end layers extended."""
    h = R0 * z / (R0 + z)
    h_b = [row[0] for row in TABLE_4]
    t_b = [row[1] for row in TABLE_4]
    inner = np.interp(h, h_b, t_b)
    return np.where(
        h < 0.0, 288.15 - 6.5e-3 * h, np.where(h > 71000.0, 214.65 - 2.0e-3 * (h - 71000.0), inner)
    )


@pytest.fixture(scope="module")
def hydrostatic_pressure():
    """p(Z) from dp/dZ = -p M0 g(Z) / (R* T_M), g = g0 (r0/(r0+Z))^2, from p(0) = p0."""

    def rhs(z, log_p):
        return -M0 * G0 * (R0 / (R0 + z)) ** 2 / (R_STAR * _molecular_temperature(z))

    def integrate(z0, z1, log_p0):
        """ln p from z0 to z1 [m], sampled at z1 and at the CHECK_Z in between."""
        points = sorted(
            {z1, *[z for z in CHECK_Z if min(z0, z1) <= z <= max(z0, z1)]}, reverse=z1 < z0
        )
        sol = solve_ivp(
            rhs, (z0, z1), [log_p0], method="DOP853", rtol=1e-13, atol=1e-13, t_eval=points
        )
        return dict(zip(points, np.exp(sol.y[0]), strict=True)), sol.y[0, -1]

    log_p = math.log(101325.0)
    result, _ = integrate(0.0, -2000.0, log_p)
    # Upward layer by layer: T_M has kinks at the layer bases.
    edges = [0.0, *[R0 * hb / (R0 - hb) for hb, _, _ in TABLE_4[1:-1]], 86000.0]
    for z0, z1 in zip(edges[:-1], edges[1:], strict=True):
        part, log_p = integrate(z0, z1, log_p)
        result.update(part)
    return result


@pytest.mark.parametrize("z", CHECK_Z)
def test_against_numerical_hydrostatic_integration(z, hydrostatic_pressure):
    """Pressure and density (rho = p M0/(R* T_M)) agree with the numerical integration to
    rel 1e-9, far below the tables' 5-6 figures."""
    air = isa(z)
    p_ref = hydrostatic_pressure[z]
    assert float(air.pressure) == pytest.approx(p_ref, rel=1e-9)
    rho_ref = p_ref / (R * float(_molecular_temperature(z)))
    assert float(air.density) == pytest.approx(rho_ref, rel=1e-9)


# --- temperature offset (ISA + dT) ----------------------------------------------------


@pytest.mark.parametrize("d_t", [-15.0, 10.0, 25.0])
def test_temperature_offset(d_t):
    """ISA+dT: T = T_std + dT, p = p_std, rho = p/(R T), a = sqrt(gamma R T) (to float64
    rounding, rel 1e-13)."""
    z = jnp.array([-2000.0, 0.0, 5000.0, 11000.0, 30000.0, 60000.0, 86000.0])
    std, hot = isa(z), isa(z, temperature_offset=d_t)
    np.testing.assert_allclose(hot.temperature, std.temperature + d_t, rtol=1e-13)
    np.testing.assert_allclose(hot.pressure, std.pressure, rtol=1e-13)
    below_80_km = z < 80000.0  # above, T_M = T / (M/M0), Table 8
    np.testing.assert_allclose(
        hot.density[below_80_km], (hot.pressure / (R * hot.temperature))[below_80_km], rtol=1e-13
    )
    np.testing.assert_allclose(
        hot.density / std.density, std.temperature / hot.temperature, rtol=1e-6
    )
    np.testing.assert_allclose(
        hot.speed_of_sound[below_80_km],
        np.sqrt(1.4 * R * hot.temperature)[below_80_km],
        rtol=1e-13,
    )
    model = StandardAtmosphere(temperature_offset=d_t)
    for a, b in zip(jax.tree.leaves(model(z)), jax.tree.leaves(hot), strict=True):
        np.testing.assert_array_equal(a, b)


def test_default_offset_is_the_standard():
    assert StandardAtmosphere().temperature_offset == 0.0
    assert float(StandardAtmosphere()(0.0).density) == float(isa(0.0).density)


def test_gradient_with_respect_to_offset():
    """d rho / d dT = -rho / T at constant pressure (rel 1e-10)."""
    air = isa(3000.0)
    grad = jax.grad(lambda d_t: StandardAtmosphere(d_t)(3000.0).density)(0.0)
    assert float(grad) == pytest.approx(-float(air.density / air.temperature), rel=1e-10)


# --- constant-density atmosphere --------------------------------------------------------


def test_constant_density_atmosphere():
    """Same air everywhere; a and mu from T = 288.15 K give Table I's sea-level 340.294 m/s
    and 1.7894e-5 Pa s (one unit in the last printed digit)."""
    model = ConstantDensityAtmosphere()
    z = jnp.array([[-2000.0, 0.0, 1000.0], [20000.0, 50000.0, 86000.0]])
    air = model(z)
    for leaf in jax.tree.leaves(air):
        assert leaf.shape == z.shape
    np.testing.assert_array_equal(air.density, 1.225)
    np.testing.assert_array_equal(air.pressure, 101325.0)
    np.testing.assert_array_equal(air.temperature, 288.15)
    np.testing.assert_allclose(air.speed_of_sound, 340.294, atol=1e-3)
    np.testing.assert_allclose(air.viscosity, 1.7894e-5, atol=1e-9)
    assert model(0.0).density.shape == ()
    assert float(ConstantDensityAtmosphere(density=1.0)(500.0).density) == 1.0
    assert float(jax.jit(model)(123.0).density) == 1.225


# --- vectorization, jit, vmap, grad -----------------------------------------------------


def test_array_input_matches_scalar_calls():
    z = np.array([[-2000.0, 0.0, 11000.0], [32000.0, 71000.0, 86000.0]])
    air = isa(z)
    assert isinstance(air, Air)
    for name in FIELDS.values():
        field = getattr(air, name)
        assert field.shape == z.shape and field.dtype == jnp.float64
        expected = [[float(getattr(isa(v), name)) for v in row] for row in z]
        np.testing.assert_allclose(field, expected, rtol=1e-14)
    assert isa(0).temperature.dtype == jnp.float64  # integer input


@pytest.mark.slow
def test_jit_and_vmap_match_eager():
    z = jnp.linspace(-2000.0, 86000.0, 97)
    eager = isa(z)
    for other in (jax.jit(isa)(z), jax.vmap(isa)(z), eqx.filter_jit(StandardAtmosphere())(z)):
        for a, b in zip(jax.tree.leaves(other), jax.tree.leaves(eager), strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-13)


@pytest.mark.parametrize(
    "z", [-1500.0, 500.0, 9000.0, 15000.0, 25000.0, 40000.0, 49000.0, 60000.0, 75000.0, 82000.0]
)
def test_density_gradient_matches_finite_differences(z):
    """jit(grad) of rho(h) against a central difference with a 0.5 m step (rel 1e-6)."""
    d_rho = jax.jit(jax.grad(lambda h: isa(h).density))(z)
    step = 0.5
    fd = (float(isa(z + step).density) - float(isa(z - step).density)) / (2 * step)
    assert float(d_rho) == pytest.approx(fd, rel=1e-6)


LAYER_BASES_Z = [R0 * hb / (R0 - hb) for hb in (11000.0, 20000.0, 32000.0, 47000.0, 71000.0)]


@pytest.mark.parametrize("z", [-2000.0, 0.0, 30000.0, 79000.0, 86000.0, *LAYER_BASES_Z])
def test_pressure_gradient_is_hydrostatic(z):
    """dp/dh = -rho g0 (r0/(r0+h))^2, the equation the standard is built on (rel 1e-10);
    finite also exactly at the layer bases."""
    grad = jax.grad(lambda h: isa(h).pressure)(z)
    expected = -float(isa(z).density) * G0 * (R0 / (R0 + z)) ** 2
    assert float(grad) == pytest.approx(expected, rel=1e-10)


# --- range check ----------------------------------------------------------------------


@pytest.mark.parametrize("bad", [-2000.5, 86000.001, 1.0e5, float("nan")])
def test_out_of_range_raises(bad):
    with pytest.raises(ValueError, match=r"outside the valid range \[-2000, 86000\] m") as err:
        isa(bad)
    assert repr(bad) in str(err.value)


def test_out_of_range_in_an_array_names_the_value():
    with pytest.raises(ValueError, match=r"geometric altitude 90000\.0 m"):
        isa(jnp.array([0.0, 90000.0, 1000.0]))


def test_range_ends_are_accepted_and_traced_values_are_not_checked():
    assert np.isfinite(float(isa(-2000.0).pressure))
    assert np.isfinite(float(isa(86000.0).pressure))
    assert np.isfinite(float(jax.jit(isa)(90000.0).pressure))  # traced: no check
    assert np.isfinite(float(jax.grad(lambda h: isa(h).density)(90000.0)))


def test_seed002_flight_condition_at_67_m():
    """docs/papers 002.1 (VERIFIED-NUM): at h = 67 m, T = 287.714 K, P = 100522.7 Pa,
    rho = 1.21714 kg/m^3, a = 340.035 m/s, from the troposphere formulas with R = 287.05 and
    gamma = 1.4; each to its last printed digit. US 1976's R = 8314.32/28.9644 = 287.0531
    J/(kg K) raises a by the factor sqrt(287.0531/287.05) (+0.0018 m/s)."""
    air = isa(67.0)
    assert float(air.temperature) == pytest.approx(287.714, abs=1e-3)
    assert float(air.pressure) == pytest.approx(100522.7, abs=0.1)
    assert float(air.density) == pytest.approx(1.21714, abs=1e-5)
    r_ratio = (8314.32 / 28.9644) / 287.05
    assert float(air.speed_of_sound) == pytest.approx(340.035 * math.sqrt(r_ratio), abs=1e-3)
