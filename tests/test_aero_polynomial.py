"""The ``polynomial`` aerodynamic model: a hand-computed wrench, hover and V = 0, the vehicle-file
table (forms, errors, combination with other tables).

The hand calculation uses ``math`` only, with the rotation from velocity to body axes written
out from its definition (the columns are the wind axes in body coordinates, Stevens, Lewis &
Johnson 2016, ch. 2; the ``R_bv`` of the RGBlimp authors' ``models/RGBlimp_dynamics.py``).
"""

import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.core.dynamics import flight_state as dynamics_flight_state
from airshipsim.forces.aerodynamics.polynomial import PolynomialAero, fade
from test_aero_simple import flight_state

RHO = 1.2187  # [kg/m^3], the RGBlimp tests' density

# The RGBlimp polynomials (data/reference/rgblimp/README.md), as (c, i, j) terms.
RGBLIMP_TERMS = {
    "D": [(0.2425, 0, 0), (4.4195, 2, 0), (7.5080, 0, 2)],
    "S": [(0.0083, 0, 0), (-0.0744, 2, 0), (-2.1140, 0, 1)],
    "L": [(0.1594, 0, 0), (2.9375, 1, 0), (4.5537, 0, 2)],
    "M1": [(0.0131, 0, 0), (-0.0301, 1, 0), (-0.5256, 0, 1)],
    "M2": [(0.0568, 0, 0), (0.0933, 1, 0), (5.2357, 0, 4)],
    "M3": [(0.0006, 0, 0), (-0.0012, 1, 0), (-0.0936, 0, 1)],
}
K = (-0.0503, -0.0264, -0.0137)  # [N m s]
AREA = 0.25  # [m^2]


def rgblimp_polynomial(**kw):
    args = dict(terms=RGBLIMP_TERMS, reference_area=AREA, damping=K)
    args.update(kw)
    return PolynomialAero(**args)


def velocity_to_body(a, b):
    """Columns x_w = v/V, y_w, z_w in body axes (by hand, math only)."""
    x_w = [math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)]
    y_w = [-math.cos(a) * math.sin(b), math.cos(b), -math.sin(a) * math.sin(b)]
    z_w = [-math.sin(a), 0.0, math.cos(a)]
    return np.array([x_w, y_w, z_w]).T


def hand_wrench(a, b, V, omega, r_ref, damping_axes="body", length=1.0):
    """The RGBlimp formulas of the README, evaluated by hand, about the body origin."""
    q = 0.5 * RHO * V * V * AREA
    D = q * (0.2425 + 4.4195 * a**2 + 7.5080 * b**2)
    S = q * (0.0083 - 0.0744 * a**2 - 2.1140 * b)
    L = q * (0.1594 + 2.9375 * a + 4.5537 * b**2)
    M = (
        length
        * q
        * np.array(
            [
                0.0131 - 0.0301 * a - 0.5256 * b,
                0.0568 + 0.0933 * a + 5.2357 * b**4,
                0.0006 - 0.0012 * a - 0.0936 * b,
            ]
        )
    )
    C = velocity_to_body(a, b)
    F = C @ np.array([-D, S, -L])
    damping = np.array(K) * np.asarray(omega)
    M_ref = C @ (M + damping) if damping_axes == "velocity" else C @ M + damping
    return np.concatenate([F, M_ref + np.cross(r_ref, F)])


def nu_for(a, b, V, omega, r_ref):
    """Body velocity of the origin that gives the reference point alpha, beta and V."""
    v_ref = V * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    return np.concatenate([v_ref - np.cross(omega, r_ref), omega])


@pytest.mark.slow
@pytest.mark.parametrize("damping_axes", ["body", "velocity"])
@pytest.mark.parametrize("length", [1.0, 0.7])
def test_hand_computed_wrench(damping_axes, length):
    """alpha = 0.31 rad, beta = -0.12 rad, V = 0.83 m/s at a reference point off the origin,
    with body rates: the model's body wrench about the origin equals the hand calculation to
    1e-12 (absolute, on forces of order 1e-2 N; float64 rounding is about 1e-17)."""
    a, b, V = 0.31, -0.12, 0.83
    omega = np.array([0.05, -0.2, 0.4])
    r_ref = np.array([0.02, -0.01, 0.03])
    model = rgblimp_polynomial(
        r_ref=r_ref, damping_axes=damping_axes, reference_length=length, v_min=0.05
    )
    got = np.asarray(model(flight_state(nu_for(a, b, V, omega, r_ref), density=RHO)))
    expected = hand_wrench(a, b, V, omega, r_ref, damping_axes, length)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
    # The rotation convention: at beta = 0 drag is exactly opposite the velocity and lift
    # is perpendicular to it (in the x-z plane), whatever alpha.
    C = np.asarray(velocity_to_body(a, 0.0))
    assert np.dot(C[:, 0], C[:, 2]) == pytest.approx(0.0, abs=1e-16)


def test_body_axes_hand_value_and_wind_sampled_at_the_point():
    """axes = "body": F = qbar S [C_X, C_Y, C_Z], M = qbar S l [C_M1..3] + K omega, to 1e-12;
    a steady wind enters through the air-relative velocity."""
    terms = {"X": [(-0.1, 0, 0), (0.3, 1, 1)], "Z": [(-1.2, 1, 0)], "M2": [(-0.4, 1, 0)]}
    model = PolynomialAero(terms, reference_area=2.0, reference_length=1.5, axes="body")
    wind = (0.5, -0.2, 0.1)
    v_r = np.array([3.0, 0.4, 0.6])
    s = flight_state(np.concatenate([v_r + np.array(wind), np.zeros(3)]), wind=wind)
    V = float(np.linalg.norm(v_r))
    a, b = math.atan2(0.6, 3.0), math.asin(0.4 / V)
    qS = 0.5 * 1.225 * V * V * 2.0
    expected = [qS * (-0.1 + 0.3 * a * b), 0.0, qS * (-1.2 * a), 0.0, qS * 1.5 * (-0.4 * a), 0.0]
    np.testing.assert_allclose(np.asarray(model(s)), expected, rtol=0, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("v_min", [0.0, 0.05])
def test_zero_airspeed_is_finite_with_finite_gradients(v_min):
    """V = 0 (beta = asin(v/V) undefined): the wrench is exactly the rate damping K omega,
    and jax.grad, jacfwd and jacrev with respect to the velocity are finite (no NaN); at rest
    they are zero for the coefficient part (it vanishes like V^2). Also at rest with zero rates,
    at 90 deg sideslip and at rest in a wind."""
    model = rgblimp_polynomial(v_min=v_min)
    omega = np.array([0.1, -0.3, 0.2])
    at_rest = np.concatenate([np.zeros(3), omega])
    np.testing.assert_allclose(
        np.asarray(model(flight_state(at_rest, density=RHO))),
        np.concatenate([np.zeros(3), np.array(K) * omega]),
        rtol=0,
        atol=1e-15,
    )
    f = lambda nu: model(flight_state(nu, density=RHO))
    for nu in (at_rest, np.zeros(6), np.array([0.0, 0.7, 0.0, 0.0, 0.0, 0.0])):
        nu = jnp.asarray(nu)
        for jac in (jax.jacfwd(f)(nu), jax.jacrev(f)(nu)):
            assert np.all(np.isfinite(np.asarray(jac)))
        g = jax.grad(lambda n: jnp.sum(f(n) ** 2) + f(n)[1])(nu)
        assert np.all(np.isfinite(np.asarray(g)))
    J = np.asarray(jax.jacfwd(f)(jnp.asarray(at_rest)))
    np.testing.assert_allclose(J[:, :3], 0.0, atol=1e-15)
    np.testing.assert_allclose(J[3:, 3:], np.diag(K), atol=1e-15)
    wind_state = lambda nu: model(flight_state(nu, density=RHO, wind=(0.3, 0.0, 0.0)))
    nu_wind = jnp.asarray([0.3, 0.0, 0.0, 0.0, 0.0, 0.0])  # moving with the wind
    assert np.all(np.isfinite(np.asarray(jax.jacfwd(wind_state)(nu_wind))))
    np.testing.assert_allclose(np.asarray(wind_state(nu_wind)), 0.0, atol=1e-15)


def test_fade_below_v_min():
    """Below v_min the coefficient wrench is multiplied by s = x^2 (3 - 2x), x = V/v_min
    (exactly, to 1e-14 relative); above it s = 1; s is C^1 at v_min; damping does not fade."""
    v_min = 0.2
    faded, plain = rgblimp_polynomial(v_min=v_min), rgblimp_polynomial(v_min=0.0)
    direction = np.array([math.cos(0.3), 0.0, math.sin(0.3)])
    for V in (0.01, 0.1, 0.15, 0.2, 0.5):
        nu = np.concatenate([V * direction, [0.0, 0.0, 0.0]])
        x = min(V / v_min, 1.0)
        ratio = x * x * (3.0 - 2.0 * x)
        np.testing.assert_allclose(
            np.asarray(faded(flight_state(nu, density=RHO))),
            ratio * np.asarray(plain(flight_state(nu, density=RHO))),
            rtol=1e-14,
            atol=1e-20,
        )
    slope = jax.grad(lambda V: fade(V, v_min))
    assert float(slope(v_min - 1e-9)) == pytest.approx(0.0, abs=1e-6)
    assert float(slope(v_min + 1e-9)) == 0.0
    assert float(fade(0.0, 0.0)) == 1.0


@pytest.mark.slow
def test_gradient_with_respect_to_the_coefficients_matches_finite_differences():
    """The coefficients are pytree leaves: d wrench / d coefficient by autodiff equals a
    central difference to 1e-9 relative (the wrench is linear in them: the difference is
    exact up to rounding)."""
    model = rgblimp_polynomial()
    s = flight_state(nu_for(0.4, 0.05, 0.7, np.zeros(3), np.zeros(3)), density=RHO)

    def wrench(c):
        return eqx.tree_at(lambda m: m.coefficients, model, c)(s)

    c0 = model.coefficients
    J = np.asarray(jax.jacfwd(wrench)(c0))
    h = 1e-2  # linear in the coefficients: any step is exact, a large one rounds less
    for k in [(0, 0), (2, 1), (4, 3)]:
        e = jnp.zeros_like(c0).at[k].set(h)
        fd = (np.asarray(wrench(c0 + e)) - np.asarray(wrench(c0 - e))) / (2 * h)
        np.testing.assert_allclose(J[(slice(None), *k)], fd, rtol=1e-9, atol=1e-15)


# --- the vehicle-file table --------------------------------------------------------------------

BOX = """
name = "polynomial box"
[body]
origin = "cg"
[[masses]]
name = "box"
mass = 2.0
position = [0.0, 0.0, 0.0]
inertia = [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.25]]
"""

TABLE = """
[[aerodynamics]]
model = "polynomial"
reference_area = 0.25
damping = [-0.0503, -0.0264, -0.0137]
[aerodynamics.coefficients]
D = [[0.2425, 0, 0], {{ coefficient = 4.4195, alpha = 2 }}, [7.5080, 0, 2]]
L = [[0.1594, 0, 0], [2.9375, 1, 0]]
M2 = [{{ coefficient = 0.0568 }}, [0.0933, 1, 0]]
{extra}
"""


def test_file_table_terms_round_trip_and_match_the_module():
    """Inline-table terms equal [c, i, j] triples; the file round-trips through TOML; the
    built force model is the module with the same numbers (wrench equal to 1e-15)."""
    spec = asim.load_vehicle_text(BOX + TABLE.format(extra=""))
    table = spec.aerodynamics[0]
    assert table.coefficients["D"] == ((0.2425, 0, 0), (4.4195, 2, 0), (7.508, 0, 2))
    assert table.coefficients["M2"] == ((0.0568, 0, 0), (0.0933, 1, 0))
    assert asim.load_vehicle_text(asim.dump_vehicle(spec)) == spec
    model = asim.build_model(spec)
    (aero,) = [f for f in model.forces if f.name == "aero_polynomial"]
    direct = PolynomialAero(
        {k: list(v) for k, v in table.coefficients.items()}, reference_area=0.25, damping=K
    )
    s = flight_state(nu_for(0.2, 0.1, 1.1, np.array([0.1, 0.2, 0.3]), np.zeros(3)))
    np.testing.assert_allclose(np.asarray(aero(s)), np.asarray(direct(s)), rtol=0, atol=1e-15)


def test_tables_combine_and_get_distinct_names():
    """Two polynomial tables and a constant drag add up: the total aerodynamic wrench is the
    sum of the parts to 1e-15, the contributions have distinct output names."""
    extra = """
[[aerodynamics]]
model = "polynomial"
axes = "body"
reference_area = 1.0
coefficients = { Y = [[-0.5, 0, 1]] }
[[aerodynamics]]
model = "polynomial"
name = "wing"
reference_area = 0.1
coefficients = { L = [[1.0, 1, 0]] }
[[aerodynamics]]
model = "constant_drag"
reference_area = 0.1
drag_coefficient = 0.3
"""
    model = asim.build_model(asim.load_vehicle_text(BOX + TABLE.format(extra=extra)))
    names = [f.name for f in model.forces]
    assert names[:4] == ["aero_polynomial", "aero_polynomial_2", "aero_wing", "aerodynamics"]
    x = jnp.asarray([0, 0, 0, 1, 0, 0, 0, 0.9, 0.1, 0.2, 0.1, 0.0, 0.3])
    tau = asim.wrenches(0.0, x, jnp.zeros(0), model, asim.Environment())
    s = dynamics_flight_state(0.0, x, jnp.zeros(0), model, asim.Environment())[0]
    for force in model.forces:
        np.testing.assert_allclose(np.asarray(tau[force.name]), np.asarray(force(s)), atol=1e-15)
    assert np.abs(np.asarray(tau["aero_polynomial_2"])[1]) > 0.0


@pytest.mark.parametrize(
    "extra, message",
    [
        ("axes = 'wind'", "[aerodynamics] axes: must be one of 'velocity', 'body'"),
        ("coefficients = { X = [[1.0, 0, 0]] }", "[aerodynamics] coefficients.X: unknown channel"),
        ("coefficients = { D = [[1.0, 0]] }", "[aerodynamics] coefficients.D[0]: a term is"),
        ("coefficients = { D = [[1.0, 0.5, 0]] }", "coefficients.D[0]: powers must be integers"),
        ("coefficients = { D = [[1.0, 0, 13]] }", "coefficients.D[0]: powers must be within"),
        ("coefficients = { D = [{ c = 1.0 }] }", "coefficients.D[0]: a term table needs"),
        ("damping = [1.0, 2.0]", "[aerodynamics] damping: must be 3 numbers or a 3x3 matrix"),
        ("axes = 'body'\ndamping_axes = 'velocity'", "damping_axes: 'velocity' needs axes"),
        ("v_min = -1.0", "[aerodynamics] v_min: must be >= 0.0"),
        ("reference_length = 0.0", "[aerodynamics] reference_length: must be > 0.0"),
        ("refrence_area = 1.0", "[aerodynamics] refrence_area: unknown key"),
    ],
)
def test_bad_tables_name_the_key(extra, message):
    text = BOX + f"\n[[aerodynamics]]\nmodel = 'polynomial'\nreference_area = 0.25\n{extra}\n"
    with pytest.raises(asim.VehicleFileError) as info:
        asim.load_vehicle_text(text, source="bad.toml")
    assert str(info.value).startswith("bad.toml: ")
    assert message in str(info.value)


def test_missing_reference_area_and_damping_matrix():
    text = BOX + "\n[[aerodynamics]]\nmodel = 'polynomial'\n"
    with pytest.raises(asim.VehicleFileError, match=r"reference_area: required key"):
        asim.load_vehicle_text(text)
    spec = asim.load_vehicle_text(
        text + "reference_area = 1.0\ndamping = [[-1.0, 0.1, 0], [0.1, -2.0, 0], [0, 0, -3.0]]\n"
    )
    (aero,) = asim.build_model(spec).forces
    np.testing.assert_allclose(
        np.asarray(aero.damping), [[-1.0, 0.1, 0], [0.1, -2.0, 0], [0, 0, -3.0]]
    )
