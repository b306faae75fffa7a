"""Propulsion force models (thrusters, vectored pairs, rotors) and their build-time mixers,
checked against the seed equations (docs/papers 000.1 eq. 5, 001.1/001.2,
002.1 "Propulsion F_p", 003.1 eq. 26) and against hand computations."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.forces.context import FlightState
from airshipsim.forces.mixers import (
    differential_pair_mixing,
    quad_rotor_allocation,
    quad_rotor_speeds,
    quad_rotors,
)
from airshipsim.forces.propulsion import PropulsionSet, Rotor, Thruster

G = 9.80665
RHO = 1.225


def state(u):
    """A FlightState at rest: propulsion reads only ``u``."""
    z3 = jnp.zeros(3)
    return FlightState(
        t=jnp.zeros(()),
        x=jnp.zeros(13),
        u=jnp.asarray(u, dtype=float),
        R_nb=jnp.eye(3),
        nu=jnp.zeros(6),
        nu_r=jnp.zeros(6),
        air=None,
        g=jnp.asarray(G),
        altitude=jnp.zeros(()),
        p_n=z3,
        env=None,
    )


# Seed 001 geometry (docs/papers 001.2: d_z = 0.3270 m, d_y = 0.1397 m); d_x is not given.
DX, DY, DZ = 0.25, 0.1397, 0.3270


def gomes_pair(limits=(-np.pi, np.pi)):
    """Gomes' pair (docs/papers 002.1): u = [T_s, T_p, mu]. Gomes' d_x is the distance aft of
    the CV, so both thrusters sit at x = -d_x; starboard at y = +d_y, port at y = -d_y."""
    common = dict(direction=(1, 0, 0), vector_axis=(0, 1, 0), vector_index=2)
    return PropulsionSet(
        (
            Thruster((-DX, DY, DZ), input_index=0, vector_limits=limits, name="stbd", **common),
            Thruster((-DX, -DY, DZ), input_index=1, vector_limits=limits, name="port", **common),
        )
    )


def gomes_formula(Ts, Tp, mu):
    c, s = np.cos(mu), np.sin(mu)
    return np.array(
        [
            (Ts + Tp) * c,
            0.0,
            -(Ts + Tp) * s,
            (Tp - Ts) * s * DY,
            (Ts + Tp) * (DZ * c - DX * s),
            (Tp - Ts) * c * DY,
        ]
    )


@pytest.mark.parametrize(
    "Ts, Tp, mu",
    [(1.0, 1.0, 0.0), (2.0, 0.5, 0.3), (0.2, 3.0, -0.7), (1.5, 0.0, np.pi / 2), (4.0, 2.5, 2.0)],
)
def test_vectored_pair_matches_gomes_propulsion(Ts, Tp, mu):
    # docs/papers 002.1 "Propulsion F_p" (Gomes 1998), all six components, to 1e-12.
    tau = gomes_pair()(state([Ts, Tp, mu]))
    np.testing.assert_allclose(tau, gomes_formula(Ts, Tp, mu), rtol=0, atol=1e-12)


def test_vectored_pair_under_jit_and_vmap():
    # The same formulas for a batch of inputs through jit(vmap(...)), to 1e-12.
    pair = gomes_pair()
    rng = np.random.default_rng(0)
    u = np.column_stack([rng.uniform(0, 5, 50), rng.uniform(0, 5, 50), rng.uniform(-3, 3, 50)])
    tau = jax.jit(jax.vmap(lambda ui: pair(state(ui))))(jnp.asarray(u))
    expected = np.array([gomes_formula(*row) for row in u])
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-12)


def test_seed_001_fan_forward_reverse_levels_and_saturation():
    # docs/papers 001.2 Table V: T_s, T_p forward +0.03559 N, reverse -0.02135 N.
    fwd, rev = 0.03559, -0.02135
    fan = Thruster(
        (0, DY, DZ), (1, 0, 0), 0, max_thrust=fwd, min_thrust=rev, reverse_gain=-rev / fwd
    )
    T = jax.jit(lambda c: fan.thrust(jnp.array([c])))
    assert float(T(0.01)) == 0.01  # proportional below the limit
    assert float(T(1.0)) == fwd  # forward saturation
    assert float(T(-0.01)) == pytest.approx(-0.01 * 0.02135 / 0.03559, rel=1e-15)
    assert float(T(-1.0)) == rev  # reverse saturation
    # bang-bang: a full reverse command -T_fwd gives the reverse level
    assert float(T(-fwd)) == pytest.approx(rev, rel=1e-15)
    # The wrench of the clipped thrust: X = T, M = T d_z, N = -T d_y (right-side fan).
    np.testing.assert_allclose(
        fan(state([1.0])), [fwd, 0, 0, 0, fwd * DZ, -fwd * DY], rtol=0, atol=1e-16
    )


def test_seed_000_thruster_has_no_reverse():
    # docs/papers 000.1 eq. (5): 0 <= T <= T_max (default min_thrust = 0).
    t = Thruster((0, 0, 0), (1, 0, 0), 0, max_thrust=0.5)
    assert [float(t.thrust(jnp.array([c]))) for c in (-1.0, 0.2, 9.0)] == [0.0, 0.2, 0.5]


def test_vectoring_angle_is_clipped_to_its_limits():
    pair = gomes_pair(limits=(-0.2, 1.2))
    for mu_cmd, mu_eff in ((2.5, 1.2), (-1.0, -0.2), (0.5, 0.5)):
        tau = pair(state([1.0, 2.0, mu_cmd]))
        np.testing.assert_allclose(tau, gomes_formula(1.0, 2.0, mu_eff), rtol=0, atol=1e-12)
    t = pair.models[0]
    d = t.thrust_direction(jnp.array([0.0, 0.0, 0.7]))
    assert float(jnp.linalg.norm(d)) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(d, [np.cos(0.7), 0.0, -np.sin(0.7)], atol=1e-15)


def test_thruster_reaction_torque_and_input_index():
    # Hand value: T = 3 N up (d = (0,0,-1)) at r = (1, -2, 0), k_q = 0.05 m, spin +1, read
    # from u[2]. F = (0,0,-3); r x F = (6, 3, 0); reaction -spin k_q T d = (0, 0, +0.15).
    t = Thruster((1.0, -2.0, 0.0), (0, 0, -2.0), 2, torque_ratio=0.05, spin=1.0)
    np.testing.assert_allclose(
        t(state([9.0, 9.0, 3.0])), [0, 0, -3.0, 6.0, 3.0, 0.15], rtol=0, atol=1e-15
    )


def test_rotor_thrust_and_reaction_torque_hand_values():
    # k_f = 2e-4 N/(rad/s)^2, w = 300 rad/s: f = 18 N along a = (0,0,-1), at r = (1, 2, -0.5):
    # r x F = (2*(-18), -(1*(-18)), 0) = (-36, 18, 0); reaction -spin k_q w^2 a with
    # k_q = 5e-6, spin +1: (0, 0, +0.45) (counter-clockwise from above -> nose right).
    r = Rotor((1.0, 2.0, -0.5), (0, 0, -1), 0, k_f=2e-4, k_q=5e-6, spin=1, max_speed=400.0)
    np.testing.assert_allclose(
        r(state([300.0])), [0, 0, -18.0, -36.0, 18.0, 0.45], rtol=0, atol=1e-12
    )
    flipped = Rotor((1.0, 2.0, -0.5), (0, 0, -1), 0, k_f=2e-4, k_q=5e-6, spin=-1)
    assert float(flipped(state([300.0]))[5]) == pytest.approx(-0.45, rel=1e-14)
    # speed saturates at max_speed and at 0
    assert float(r.thrust(jnp.array([500.0]))) == pytest.approx(2e-4 * 400.0**2, rel=1e-15)
    assert float(r.thrust(jnp.array([-50.0]))) == 0.0


def test_quad_allocation_is_equation_26_in_frd():
    # docs/papers 003.1 eq. (26) with rotor 1 front, 2 left, 3 back, 4 right, thrust up.
    k_f, k_q, l = 3e-5, 6e-7, 0.8
    f = np.array([1.0, 2.0, 3.5, 0.5])
    U, L, M, N = quad_rotor_allocation(l, k_f, k_q) @ f
    k = k_q / k_f
    assert (U, L, M, N) == pytest.approx(
        (f.sum(), l * (f[1] - f[3]), l * (f[0] - f[2]), k * (f[0] - f[1] + f[2] - f[3])),
        rel=1e-15,
    )
    # and the Rotor models in that layout give the same wrench (Z = -U)
    rotors = PropulsionSet(quad_rotors(l, k_f, k_q))
    tau = rotors(state(np.sqrt(f / k_f)))
    np.testing.assert_allclose(tau, [0, 0, -U, L, M, N], rtol=1e-13, atol=1e-13)


def test_quad_rotor_speeds_give_the_requested_thrust_and_moments():
    k_f, k_q, l = 3e-5, 6e-7, 0.8
    U, moments = 60.0, np.array([1.5, -2.0, 0.3])
    w = quad_rotor_speeds(U, moments, k_f, k_q, l)
    tau = PropulsionSet(quad_rotors(l, k_f, k_q))(state(w))
    np.testing.assert_allclose(tau, [0, 0, -U, *moments], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="negative rotor thrust"):
        quad_rotor_speeds(1.0, [0.0, 5.0, 0.0], k_f, k_q, l)
    with pytest.raises(ValueError, match="layout"):
        quad_rotor_speeds(U, moments, k_f, k_q, l, layout="x")


HEAVY = """
name = "heavy quad airship"
[body]
origin = "centre_of_volume"
[envelope]
volume = 100.0
centre = [0.0, 0.0, 0.0]
gas = "helium"
gas_density = 0.1692
gas_inertia = [[40.0, 0.0, 0.0], [0.0, 120.0, 0.0], [0.0, 0.0, 120.0]]
nose = [6.0, 0.0, 0.0]
[[masses]]
name = "structure"
mass = STRUCTURE
position = [0.0, 0.0, 0.0]
inertia = [[60.0, 0.0, 0.0], [0.0, 200.0, 0.0], [0.0, 0.0, 200.0]]
[[masses]]
name = "gondola"
mass = 20.0
position = [0.0, 0.0, 2.5]
"""


def test_heavy_airship_hovers_on_four_rotors_at_the_analytic_speed():
    # W - B = 50 N at rho = 1.225 kg/m^3: m = rho V + 50/g. Four rotors thrusting up around
    # the CG's vertical share it: w = sqrt(50 / (4 k_f)), and the body acceleration is zero.
    k_f, k_q, l = 2.5e-4, 4e-6, 1.5
    structure = RHO * 100.0 + 50.0 / G - 0.1692 * 100.0 - 20.0
    spec = asim.load_vehicle_text(HEAVY.replace("STRUCTURE", repr(structure)))
    env = asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(RHO), gravity=asim.ConstantGravity(G)
    )
    rotors = quad_rotors(l, k_f, k_q, speed_indices=(0, 1, 2, 3))
    model = asim.build_model(spec, extra_forces=rotors, input_names=("w1", "w2", "w3", "w4"))
    assert model.input_names == ("w1", "w2", "w3", "w4")
    np.testing.assert_allclose(model.r_g[:2], 0.0, atol=1e-15)  # CG below the layout centre
    assert float(asim.heaviness(model, 100.0, env)) == pytest.approx(50.0, abs=1e-10)

    w_hover = np.sqrt(50.0 / (4 * k_f))
    w = quad_rotor_speeds(50.0, [0, 0, 0], k_f, k_q, l)
    np.testing.assert_allclose(w, w_hover, rtol=1e-14)
    x = asim.InitialState(position_n=[0.0, 0.0, -100.0]).to_state(model)
    x_dot = asim.derivatives(0.0, x, jnp.asarray(w), model, env)
    np.testing.assert_allclose(x_dot[7:], 0.0, atol=1e-12)
    # 1 % more speed climbs without rotating: w_dot = -(1.01^2 - 1) 50 N / m (no added mass)
    x_dot = asim.derivatives(0.0, x, jnp.asarray(1.01 * w), model, env)
    assert float(x_dot[9]) == pytest.approx(-(1.01**2 - 1) * 50.0 / float(model.mass), rel=1e-12)
    np.testing.assert_allclose(x_dot[10:], 0.0, atol=1e-12)


def test_gradients_of_thrust_are_finite_and_exact():
    fan = Thruster((0, 0, 0), (1, 0, 0), 0, max_thrust=2.0, min_thrust=-1.0, reverse_gain=0.5)
    dT = jax.grad(lambda c: fan.thrust(jnp.array([c])))
    assert [float(dT(c)) for c in (0.5, -0.5, 3.0, -5.0)] == [1.0, 0.5, 0.0, 0.0]
    # d X / d mu of the Gomes pair = -(Ts + Tp) sin mu (docs/papers 002.1)
    pair = gomes_pair()
    g = jax.grad(lambda u: pair(state(u))[0])(jnp.array([1.0, 2.0, 0.4]))
    assert np.all(np.isfinite(g))
    np.testing.assert_allclose(g, [np.cos(0.4), np.cos(0.4), -3.0 * np.sin(0.4)], atol=1e-15)
    # rotor: d f / d w = 2 k_f w, finite (0) at w = 0
    r = Rotor((0, 0, 0), (0, 0, -1), 0, k_f=2e-4)
    df = jax.grad(lambda w: r.thrust(jnp.array([w])))
    assert float(df(300.0)) == pytest.approx(2 * 2e-4 * 300.0, rel=1e-15)
    assert float(df(0.0)) == 0.0


def test_differential_pair_mixing_inverts_equation_5():
    # docs/papers 000.1 eq. (5), d = 0.12703 m: T1 left at y = -d, T2 right at y = +d. In FRD
    # N = d (T1 - T2); seed 000's counter-clockwise N_T = d (T2 - T1) is its negative.
    d, X, N = 0.12703, 0.05, 0.002
    t1, t2 = differential_pair_mixing(X, N, d, max_thrust=0.1)
    pair = PropulsionSet(
        (
            Thruster((0, -d, 0), (1, 0, 0), 0, max_thrust=0.1, name="left"),
            Thruster((0, d, 0), (1, 0, 0), 1, max_thrust=0.1, name="right"),
        )
    )
    tau = pair(state([t1, t2]))
    np.testing.assert_allclose(tau, [X, 0, 0, 0, 0, N], rtol=0, atol=1e-15)
    assert d * (t2 - t1) == pytest.approx(-N, rel=1e-14)
    # saturation to 0 <= T <= T_max
    t1, t2 = differential_pair_mixing(0.0, 0.05, d, max_thrust=0.1)
    assert (float(t1), float(t2)) == (0.1, 0.0)


def test_constructor_checks():
    with pytest.raises(ValueError, match="vector_axis and vector_index"):
        Thruster((0, 0, 0), (1, 0, 0), 0, vector_axis=(0, 1, 0))
    with pytest.raises(ValueError, match="shape"):
        Rotor((0, 0), (0, 0, -1), 0, k_f=1.0)
