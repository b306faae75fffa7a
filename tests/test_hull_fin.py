"""The hull_fin aerodynamic model: symmetry, stability, rate damping, surfaces, wind gradients,
the whole incidence range (issue [C])."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import integrate

import airshipsim as asim

HULL_FINS = """
name = "cruciform test airship"
[body]
origin = "centre_of_volume"
[envelope]
shape = "double_ellipsoid"
fore_length = 3.9
aft_length = 5.1
radius = 1.1
nose = [4.35, 0.0, 0.0]
fabric_areal_density = 0.1
[gas]
species = "helium"
[fins]
root_chord = 2.0
tip_chord = 1.0
span = 1.5
sweep_deg = 25.0
root_le_station = 6.8
areal_density = 0.3
control_surface_fraction = 0.3
[[masses]]
name = "payload"
mass = 14.0
position = [0.0, 0.0, 1.0]
[added_mass]
method = "strip_theory"
[[aerodynamics]]
model = "hull_fin"
hull_efficiency = 1.19
[control_surfaces]
mode = "mixed"
max_deflection_deg = 25.0
"""


@pytest.fixture(scope="module")
def airship():
    return asim.build_model(asim.load_vehicle_text(HULL_FINS))


@pytest.fixture(scope="module")
def bare_hull():
    text = HULL_FINS.replace(
        HULL_FINS[HULL_FINS.index("[fins]") : HULL_FINS.index("[[masses]]")], ""
    )
    text = text[: text.index("[control_surfaces]")]
    return asim.build_model(asim.load_vehicle_text(text))


ENV = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(1.225))


def _state(model, velocity_b, rates_b=(0.0, 0.0, 0.0), euler=(0.0, 0.0, 0.0)):
    return asim.InitialState(
        position_n=[0, 0, -100.0], euler=euler, velocity_b=velocity_b, rates_b=rates_b
    ).to_state(model)


def _aero(model, x, u=None, env=ENV, names=("aero_hull", "aero_fins", "aero_surfaces")):
    u = jnp.zeros(model.n_inputs) if u is None else jnp.asarray(u)
    tau = asim.wrenches(0.0, x, u, model, env)
    return sum(np.asarray(tau[n]) for n in names if n in tau)


def _total(model, x, u=None):
    """Aerodynamic plus added-mass (Munk) wrench: what the hull 'feels' in steady flight."""
    return _aero(
        model, x, u, names=("aero_hull", "aero_fins", "aero_surfaces", "coriolis_added_mass")
    )


@pytest.mark.slow
@pytest.mark.parametrize("angle_deg", [2.0, 10.0, 35.0, 80.0])
def test_cruciform_symmetry(airship, angle_deg):
    # Rotating the flow by 90 deg about x maps (w, M) to (v, -N): Y(beta) = Z(alpha), N = -M.
    a = np.deg2rad(angle_deg)
    V = 8.0
    pitch = _total(airship, _state(airship, [V * np.cos(a), 0.0, V * np.sin(a)]))
    yaw = _total(airship, _state(airship, [V * np.cos(a), V * np.sin(a), 0.0]))
    scale = np.abs(pitch).max()
    assert yaw[1] == pytest.approx(pitch[2], abs=1e-9 * scale)
    assert yaw[5] == pytest.approx(-pitch[4], abs=1e-9 * scale)
    assert yaw[0] == pytest.approx(pitch[0], abs=1e-9 * scale)
    # No lateral force or moment without sideslip, rates or surface deflection.
    np.testing.assert_allclose(pitch[[1, 3, 5]], 0.0, atol=1e-9 * scale)


def test_weathercock_stability_comes_from_the_fins(airship, bare_hull):
    # dN/dbeta > 0 with fins (weathercock), < 0 for the bare hull (Munk moment).
    def n_beta(model):
        V, b = 8.0, np.deg2rad(1.0)
        plus = _total(model, _state(model, [V * np.cos(b), V * np.sin(b), 0.0]))[5]
        minus = _total(model, _state(model, [V * np.cos(b), -V * np.sin(b), 0.0]))[5]
        return (plus - minus) / (2 * b)

    assert n_beta(airship) > 0.0
    assert n_beta(bare_hull) < 0.0


def test_pitch_rate_damping_matches_the_fin_local_incidence_formula(airship):
    # Horizontal fins at body x_f: local w = -q x_f, so for small q the pair gives
    # M = -rho A a eta u x_f^2 q (two panels; crossflow drag is O(q^2)). Hand formula
    # against the model at q = 1e-4 rad/s, 1e-3 relative (the O(q^2) remainder).
    fins = next(f for f in airship.forces if f.name == "aero_fins")
    u, q = 8.0, 1e-4
    x = _state(airship, [u, 0.0, 0.0], rates_b=[0.0, q, 0.0])
    M = _aero(airship, x, names=("aero_fins",))[4]
    horizontal = np.abs(np.asarray(fins.normal)[:, 2]) > 0.5
    x_f = np.asarray(fins.r_ac)[horizontal, 0]
    expected = -0.5 * 1.225 * float(fins.area) * float(fins.lift_slope_eta) * u * q * np.sum(x_f**2)
    # The vertical fins' skin friction changes with the q z_f they see at their height z_f:
    # M = -rho C_Df0 A u q sum z_f^2 (also linear in q).
    z_f = np.asarray(fins.r_ac)[~horizontal, 2]
    expected -= 1.225 * float(fins.cd_skin) * float(fins.area) * u * q * np.sum(z_f**2)
    assert M == pytest.approx(expected, rel=1e-3)
    assert M < 0.0
    # Yaw rate likewise opposes r (all fins are equal).
    x = _state(airship, [u, 0.0, 0.0], rates_b=[0.0, 0.0, q])
    assert _aero(airship, x, names=("aero_fins",))[5] == pytest.approx(expected, rel=1e-3)


def test_control_surfaces_signs_and_limits(airship):
    assert airship.input_names == ("elevator", "rudder", "aileron")
    x = _state(airship, [8.0, 0.0, 0.0])
    d = np.deg2rad(10.0)
    elevator = _aero(airship, x, [d, 0.0, 0.0], names=("aero_surfaces",))
    rudder = _aero(airship, x, [0.0, d, 0.0], names=("aero_surfaces",))
    aileron = _aero(airship, x, [0.0, 0.0, d], names=("aero_surfaces",))
    assert elevator[4] < 0.0 and elevator[2] < 0.0  # trailing edge down: tail up, nose down
    assert rudder[5] < 0.0 and rudder[1] > 0.0  # trailing edge left: tail right, nose left
    assert aileron[3] != 0.0 and abs(aileron[4]) < 1e-9 and abs(aileron[5]) < 1e-9
    np.testing.assert_allclose(elevator[[1, 3, 5]], 0.0, atol=1e-9)
    # Mixed elevator = mean of the two surfaces, clipped at 25 deg.
    surfaces = next(f for f in airship.forces if f.name == "aero_surfaces")
    delta = np.asarray(surfaces.deflections(jnp.array([np.deg2rad(40.0), 0.0, 0.0])))
    assert np.max(np.abs(delta)) == pytest.approx(np.deg2rad(25.0))
    # No airspeed, no surface force.
    hover = _aero(airship, _state(airship, [0.0, 0.0, 0.0]), [d, d, d], names=("aero_surfaces",))
    np.testing.assert_allclose(hover, 0.0, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize(
    "velocity",
    [[0.0, 0.0, 0.0], [-6.0, 0.0, 0.5], [0.0, 7.0, 0.0], [0.0, 0.0, -3.0], [1e-9, 1e-9, 0.0]],
)
def test_whole_incidence_range_is_finite_with_finite_gradients(airship, velocity):
    x = _state(airship, velocity, rates_b=[0.02, -0.01, 0.03])
    u = jnp.array([0.1, -0.1, 0.05])
    tau = _aero(airship, x, u)
    assert np.all(np.isfinite(tau))
    grad = jax.jacfwd(lambda xx: asim.derivatives(0.0, xx, u, airship, ENV))(x)
    assert np.all(np.isfinite(np.asarray(grad)))


def test_wind_gradient_along_the_hull_gives_the_hand_computed_yaw_moment(airship):
    # East wind growing northwards, v_e = G (north - north_cv): zero at the centre of volume,
    # so the hull sees no sideslip there. Heading north, the crossflow at body x is
    # v_y = -G x, and the viscous crossflow (Allen & Perkins) gives
    # N = int_{x0}^{L} x(s) [-1/2 rho C_Dch 2 r(s) |v_y| v_y] ds, computed here with quad.
    G = 0.4  # [1/s]
    wind = asim.FunctionWind(lambda t, p: jnp.array([0.0, G * p[0], 0.0]))
    env = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(1.225), wind=wind)
    x = _state(airship, [0.0, 0.0, 0.0])
    N = _aero(airship, x, env=env, names=("aero_hull",))[5]
    spec = asim.load_vehicle_text(HULL_FINS)
    shape = spec.envelope.hull
    from airshipsim.build.hull_fin import default_x0

    s0 = default_x0(shape, spec.fins.fin_set().fin)
    x_nose = 4.35

    def integrand(s):
        xb = x_nose - s  # body x of station s; the CV is at the datum origin
        vy = -G * xb
        return xb * (-0.5 * 1.225 * 0.5 * 2.0 * float(shape.radius(s)) * abs(vy) * vy)

    expected, _ = integrate.quad(integrand, s0, shape.length, limit=200)
    # 12 Gauss strips on a radius with a square-root tail: 5e-4 (measured 2.1e-4).
    assert N == pytest.approx(expected, rel=5e-4)
    assert N != 0.0
