"""Invariants of the right-hand side (docs/verification.md).

Every test checks a number (docs/architecture.md, Tests).

Each test names its independent answer: an algebraic identity (skew-symmetry), an analytic
solution (Munk moment, static equilibrium) or a symmetry of the physics.
"""

import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import airshipsim as asim
from airshipsim import frames
from airshipsim.core.model import rigid_body_mass_matrix
from vehicles import random_added_mass, vehicle

finite = st.floats(-20.0, 20.0, allow_nan=False)
nus = arrays(np.float64, 6, elements=finite)
seeds = st.integers(0, 2**31 - 1)


@pytest.mark.slow
@given(nu=nus, seed=seeds)
def test_coriolis_does_no_work(nu, seed):
    # Skew-symmetry of the Kirchhoff form (Fossen 2021, Thm 3.2): exact up to round-off,
    # so the tolerance is 1e-12 of the energy scale |M| |nu|^2. Skew-symmetry alone holds
    # for -C too, so the forces are also checked against closed forms that fix the sign:
    # the Newton-Euler equations of a rigid body about a point off its CG (Fossen 2021,
    # eqs. 3.47-3.48) and Kirchhoff's C_A nu = [w x p1, v x p1 + w x p2], p = M_A nu
    # (Fossen 2021, eq. 6.43).
    rng = np.random.default_rng(seed)
    model = asim.build_model(vehicle(M_A=random_added_mass(rng)))
    for M in (model.M_RB, model.M_A):
        C = asim.coriolis_matrix(M, jnp.asarray(nu))
        scale = 1e-12 * float(np.abs(M).max()) * (1.0 + nu @ nu)
        assert abs(float(nu @ C @ nu)) <= scale
        np.testing.assert_allclose(
            C, -C.T, atol=1e-12 * float(np.abs(M).max()) * (1 + np.abs(nu).max())
        )
        np.testing.assert_allclose(asim.coriolis_force(M, jnp.asarray(nu)), C @ nu, atol=scale)
    v, w = nu[:3], nu[3:]
    m, r_g = float(model.mass), np.asarray(model.r_g)
    I_o = np.asarray(model.M_RB)[3:, 3:]  # inertia about the origin
    newton_euler = np.concatenate(
        [
            m * (np.cross(w, v) + np.cross(w, np.cross(w, r_g))),
            np.cross(w, I_o @ w) + m * np.cross(r_g, np.cross(w, v)),
        ]
    )
    scale = 1e-12 * float(np.abs(model.M_RB).max()) * (1.0 + nu @ nu)
    np.testing.assert_allclose(
        asim.coriolis_force(model.M_RB, jnp.asarray(nu)), newton_euler, atol=scale
    )
    p = np.asarray(model.M_A) @ nu
    kirchhoff = np.concatenate([np.cross(w, p[:3]), np.cross(v, p[:3]) + np.cross(w, p[3:])])
    scale = 1e-12 * float(np.abs(model.M_A).max()) * (1.0 + nu @ nu)
    np.testing.assert_allclose(
        asim.coriolis_force(model.M_A, jnp.asarray(nu)), kirchhoff, atol=scale
    )


@given(seed=seeds)
def test_mass_matrices_symmetric_and_total_positive_definite(seed):
    rng = np.random.default_rng(seed)
    cg = rng.normal(scale=0.5, size=3)
    model = asim.build_model(vehicle(cg=tuple(cg), M_A=random_added_mass(rng), origin="nose"))
    np.testing.assert_allclose(model.M_RB, model.M_RB.T, atol=1e-12)
    np.testing.assert_allclose(model.M_A, model.M_A.T, atol=1e-12)
    assert np.linalg.eigvalsh(model.mass_matrix)[0] > 0.0
    np.testing.assert_allclose(model.M_inv @ model.mass_matrix, np.eye(6), atol=1e-10)


def test_rigid_body_mass_matrix_matches_seed_003_generalized_mass():
    # Seed 003 eq. (16), M_d about the nose with NG = (x_g, 0, z_g) (docs/papers 003.1).
    m, x_g, z_g = 7.0, -1.3, 0.4
    I_G = np.array([[3.0, 0.0, -0.1], [0.0, 5.0, 0.0], [-0.1, 0.0, 4.0]])
    M = np.asarray(rigid_body_mass_matrix(m, jnp.array([x_g, 0.0, z_g]), I_G))
    NG = np.array([x_g, 0.0, z_g])
    I_N = I_G + m * (NG @ NG * np.eye(3) - np.outer(NG, NG))
    expected = np.array(
        [
            [m, 0, 0, 0, m * z_g, 0],
            [0, m, 0, -m * z_g, 0, m * x_g],
            [0, 0, m, 0, -m * x_g, 0],
            [0, -m * z_g, 0, I_N[0, 0], 0, I_N[0, 2]],
            [m * z_g, 0, -m * x_g, 0, I_N[1, 1], 0],
            [0, m * x_g, 0, I_N[2, 0], 0, I_N[2, 2]],
        ]
    )
    np.testing.assert_allclose(M, expected, atol=1e-12)


def test_neutrally_buoyant_bottom_heavy_body_at_rest_is_in_equilibrium():
    # Static equilibrium: W = B with the CG straight below the CB, at rest in calm air.
    h = 250.0
    rho = float(asim.isa(h).density)
    spec = vehicle(
        mass=rho * 30.0, volume=30.0, cg=(0.0, 0.0, 0.4), M_A=np.diag([1, 20, 20, 0, 50, 50.0])
    )
    model = asim.build_model(spec)
    x = asim.InitialState(position_n=[10.0, -5.0, -h], euler=[0.0, 0.0, 1.2]).to_state(model)
    x_dot = asim.derivatives(0.0, x, jnp.zeros(0), model, asim.Environment())
    # Exact cancellation up to round-off of W = rho V g (about 3.6e2 N): 1e-12 absolute.
    np.testing.assert_allclose(x_dot, 0.0, atol=1e-12)


def test_munk_moment_is_the_ideal_fluid_value_and_destabilizing(spheroid_model):
    # Steady translation at incidence in still air: pitching moment (m33 - m11) u w
    # (Lamb 1932 §124; Munk 1924). Positive (nose-up) for u, w > 0: destabilizing.
    model = spheroid_model
    u, w = 8.0, 1.5
    x = asim.InitialState(position_n=[0, 0, -100.0], velocity_b=[u, 0.0, w]).to_state(model)
    tau = asim.wrenches(0.0, x, jnp.zeros(0), model, asim.Environment())["coriolis_added_mass"]
    m11, m33 = float(model.M_A[0, 0]), float(model.M_A[2, 2])
    assert float(tau[4]) == pytest.approx((m33 - m11) * u * w, rel=1e-12)
    assert float(tau[4]) > 0.0
    np.testing.assert_allclose(np.asarray(tau)[[0, 1, 2, 3, 5]], 0.0, atol=1e-10)
    # The named simplification removes exactly that moment and nothing else.
    plain = asim.build_model("spheroid", options=asim.ModelOptions(munk_moment=False))
    tau_off = asim.wrenches(0.0, x, jnp.zeros(0), plain, asim.Environment())["coriolis_added_mass"]
    np.testing.assert_allclose(tau_off, 0.0, atol=1e-10)


def _mirror(x):
    # Reflection through the body x-z plane: east, v, p, r, phi, psi change sign; in the
    # quaternion (w, x, y, z) -> (w, -x, y, -z).
    return x * np.array([1, -1, 1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1.0])


@pytest.mark.slow
@given(state=arrays(np.float64, 13, elements=st.floats(-3, 3, allow_nan=False)))
def test_mirror_symmetry(state, spheroid_model):
    # A vehicle symmetric about its x-z plane: mirrored state gives mirrored derivatives.
    x = jnp.asarray(state).at[2].add(-100.0)
    x = x.at[3:7].set(frames.quat_normalize(x[3:7] + jnp.array([2.0, 0, 0, 0])))
    env = asim.Environment()
    f = asim.derivatives(0.0, x, jnp.zeros(0), spheroid_model, env)
    f_m = asim.derivatives(0.0, _mirror(x), jnp.zeros(0), spheroid_model, env)
    np.testing.assert_allclose(f_m, _mirror(f), atol=1e-9 * (1 + float(jnp.abs(f).max())))


def test_no_lateral_wrench_without_sideslip_roll_or_yaw(spheroid_model):
    x = asim.InitialState(
        position_n=[0, 0, -80.0],
        euler=[0.0, 0.2, 0.7],
        velocity_b=[5.0, 0.0, 0.8],
        rates_b=[0.0, 0.1, 0.0],
    ).to_state(spheroid_model)
    for name, tau in asim.wrenches(
        0.0, x, jnp.zeros(0), spheroid_model, asim.Environment()
    ).items():
        np.testing.assert_allclose(np.asarray(tau)[[1, 3, 5]], 0.0, atol=1e-10, err_msg=name)


@pytest.mark.slow
@given(psi=st.floats(-np.pi, np.pi), north=finite, east=finite)
def test_heading_and_horizontal_position_invariance(psi, north, east, spheroid_model):
    # Flat earth, calm air: body accelerations do not depend on heading or position.
    env = asim.Environment()
    base = dict(euler=[0.1, -0.2, 0.0], velocity_b=[3.0, 0.4, -0.2], rates_b=[0.05, -0.1, 0.2])
    x0 = asim.InitialState(position_n=[0, 0, -100.0], **base).to_state(spheroid_model)
    moved = dict(base, euler=[0.1, -0.2, psi])
    x1 = asim.InitialState(position_n=[north, east, -100.0], **moved).to_state(spheroid_model)
    a0 = asim.derivatives(0.0, x0, jnp.zeros(0), spheroid_model, env)[7:]
    a1 = asim.derivatives(0.0, x1, jnp.zeros(0), spheroid_model, env)[7:]
    np.testing.assert_allclose(a1, a0, atol=1e-12)
