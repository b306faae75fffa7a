"""Frames: quaternion <-> DCM <-> Euler round trips, kinematics and transport of wrenches and
mass matrices. Tolerances are float64 round-off (1e-12) unless stated."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from airshipsim import frames

angle = st.floats(-np.pi, np.pi, allow_nan=False)
pitch = st.floats(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3, allow_nan=False)


@pytest.mark.slow
@given(phi=angle, theta=pitch, psi=angle)
def test_euler_quaternion_dcm_round_trip(phi, theta, psi):
    q = frames.euler_to_quat(phi, theta, psi)
    R = frames.quat_to_dcm(q)
    np.testing.assert_allclose(R, frames.euler_to_dcm(phi, theta, psi), atol=1e-12)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    q_back = frames.dcm_to_quat(R)
    # q and -q are the same rotation
    assert min(np.linalg.norm(q_back - q), np.linalg.norm(q_back + q)) < 1e-12
    e = frames.quat_to_euler(q)
    np.testing.assert_allclose(frames.euler_to_dcm(*e), R, atol=1e-11)
    np.testing.assert_allclose(e, [phi, theta, psi], atol=1e-9)


@given(phi=angle, theta=pitch, psi=angle)
def test_dcm_matches_scipy_zyx(phi, theta, psi):
    # Independent implementation: SciPy's intrinsic Z-Y-X sequence is the aerospace 3-2-1.
    R_ref = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    np.testing.assert_allclose(frames.euler_to_dcm(phi, theta, psi), R_ref, atol=1e-12)


@pytest.mark.slow
def test_pitch_of_exactly_90_degrees_has_no_singularity():
    q = frames.euler_to_quat(0.3, np.pi / 2, -0.4)
    e = frames.quat_to_euler(q)
    assert np.all(np.isfinite(e))
    assert e[1] == pytest.approx(np.pi / 2, abs=1e-7)
    # At gimbal lock only psi - phi is defined; the rotation itself must be reproduced.
    np.testing.assert_allclose(frames.euler_to_dcm(*e), frames.quat_to_dcm(q), atol=1e-7)
    # Quaternion kinematics through the vertical: constant pitch rate from 80 to 100 deg.
    q0 = frames.euler_to_quat(0.0, np.deg2rad(80.0), 0.0)
    omega = jnp.array([0.0, np.deg2rad(20.0), 0.0])
    dt, q = 1e-3, q0
    for _ in range(1000):
        k1 = frames.quat_rate(q, omega)
        k2 = frames.quat_rate(q + 0.5 * dt * k1, omega)
        k3 = frames.quat_rate(q + 0.5 * dt * k2, omega)
        k4 = frames.quat_rate(q + dt * k3, omega)
        q = q + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    expected = frames.euler_to_quat(np.pi, np.deg2rad(80.0), np.pi)  # pitch 100 deg, flipped
    R_expected = Rotation.from_rotvec([0.0, np.deg2rad(100.0), 0.0]).as_matrix()
    np.testing.assert_allclose(frames.quat_to_dcm(q), R_expected, atol=1e-10)
    np.testing.assert_allclose(frames.quat_to_dcm(expected), R_expected, atol=1e-12)


def test_quaternion_product_composes_rotations(rng):
    for _ in range(20):
        a, b = Rotation.random(2, random_state=rng.integers(1 << 31))
        qa = jnp.array(np.roll(a.as_quat(), 1))  # SciPy is scalar-last
        qb = jnp.array(np.roll(b.as_quat(), 1))
        R = frames.quat_to_dcm(frames.quat_multiply(qa, qb))
        np.testing.assert_allclose(R, (a * b).as_matrix(), atol=1e-12)
        np.testing.assert_allclose(
            frames.quat_to_dcm(frames.quat_conjugate(qa)), a.inv().as_matrix(), atol=1e-12
        )


def test_skew_and_matvec(rng):
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(frames.skew(a) @ b, np.cross(a, b), atol=1e-14)
    A = rng.normal(size=(6, 6))
    x = rng.normal(size=6)
    np.testing.assert_allclose(frames.matvec(A, x), A @ x, rtol=1e-14, atol=1e-14)


def test_quat_rate_is_body_rate():
    # d/dt R = R S(omega) (Fossen 2021 eq. 2.56), checked by autodiff through the DCM.
    q = frames.euler_to_quat(0.2, -0.3, 1.1)
    omega = jnp.array([0.3, -0.2, 0.5])
    q_dot = frames.quat_rate(q, omega)
    R_dot = jax.jvp(frames.quat_to_dcm, (q,), (q_dot,))[1]
    np.testing.assert_allclose(R_dot, frames.quat_to_dcm(q) @ frames.skew(omega), atol=1e-13)


def test_transport_wrench_and_mass_matrix(rng):
    r = rng.normal(size=3)
    F, M_P = rng.normal(size=3), rng.normal(size=3)
    tau_O = frames.transport_wrench(jnp.concatenate([F, M_P]), r)
    np.testing.assert_allclose(tau_O[3:], M_P + np.cross(r, F), atol=1e-14)
    # Power is invariant: tau_P . nu_P == tau_O . nu_O
    nu_O = rng.normal(size=6)
    nu_P = frames.transport_matrix(r) @ nu_O
    assert float(jnp.concatenate([F, M_P]) @ nu_P) == pytest.approx(float(tau_O @ nu_O), rel=1e-12)
    # Mass matrix of a point mass at r about O: m [[I, -S(r)], [S(r), -S(r)^2]]
    m = 2.5
    M_O = frames.transport_mass_matrix(jnp.diag(jnp.array([m, m, m, 0.0, 0.0, 0.0])), r)
    S = frames.skew(r)
    expected = m * np.block([[np.eye(3), -S], [S, -S @ S]])
    np.testing.assert_allclose(M_O, expected, atol=1e-13)
    # Transporting back and forth is the identity.
    np.testing.assert_allclose(
        frames.transport_mass_matrix(M_O, -r), m * np.diag([1, 1, 1, 0, 0, 0]), atol=1e-12
    )
    # NumPy in, NumPy out (build time), equal to the JAX path; traced inputs stay JAX
    M_P = rng.normal(size=(6, 6))
    M_np = frames.transport_mass_matrix(M_P, r)
    assert isinstance(M_np, np.ndarray) and isinstance(frames.skew(r), np.ndarray)
    M_jax = frames.transport_mass_matrix(jnp.asarray(M_P), jnp.asarray(r))
    assert isinstance(M_jax, jax.Array)
    np.testing.assert_allclose(M_np, M_jax, rtol=0, atol=1e-13 * np.abs(M_np).max())
    traced = jax.jit(lambda a: frames.transport_mass_matrix(M_P, a))(jnp.asarray(r))
    np.testing.assert_allclose(traced, M_np, rtol=0, atol=1e-13 * np.abs(M_np).max())
