"""Fleets (``simulate_fleet``) and the planar 3-DOF restriction (``ModelOptions(planar=True)``).

Sources: seed 000 (docs/papers 000.1 eqs. 4-8 and the fleet loop of ``BLIMPAGE.m``:
synchronous RK4 at dt = 0.01 s); the micro_sphere preset (docs/presets.md). Each test states
its tolerance and why.
"""

import math
import warnings

import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from airshipsim.control import WaypointPD
from airshipsim.core.dynamics import planar_accelerations, solve_3x3

# Seed 000's planar flights: weight and buoyancy both off (test_control_seed000.py).
ENV_000 = asim.Environment(
    gravity=asim.ConstantGravity(0.0), atmosphere=asim.ConstantDensityAtmosphere(1.225)
)
ENV_G = asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(1.225))  # gravity on


@pytest.fixture(scope="module")
def sphere(micro_sphere_model):
    return micro_sphere_model


@pytest.fixture(scope="module")
def planar(sphere):
    return sphere.with_options(planar=True)


INITS = [
    asim.InitialState(position_n=[0.0, 0.0, 0.0], velocity_b=[0.3, 0.0, 0.0]),
    asim.InitialState(position_n=[1.0, 2.0, -1.0], euler=[0.0, 0.0, 1.0], rates_b=[0, 0, 0.2]),
    asim.InitialState(position_n=[-2.0, 1.0, 0.0], velocity_b=[0.1, -0.2, 0.05]),
]


@pytest.mark.slow
def test_identical_vehicles_equal_single_runs(sphere):
    # No interaction: the fleet is N independent simulate runs in one vmapped scan; the same
    # operations in another order of batching, so equal to rounding (atol 1e-12). Gravity on:
    # the sphere's free lift makes it rise, a full 6-DOF motion.
    u = np.array([0.03, 0.01])
    fleet = asim.simulate_fleet(sphere, 5.0, 0.01, INITS, env=ENV_G, inputs=u)
    assert fleet.status.ok and fleet.states.shape == (501, 3, sphere.n_states)
    for i, init in enumerate(INITS):
        single = asim.simulate(sphere, 5.0, 0.01, initial=init, inputs=u, env=ENV_G)
        np.testing.assert_allclose(fleet.states[:, i], single.states, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fleet.inputs[:, i], single.inputs, rtol=0, atol=0)
    assert fleet["altitude"][-1, 0] > 1.0  # it rose (free lift)
    np.testing.assert_allclose(fleet["altitude"][:, 2], fleet.vehicle(2)["altitude"], atol=1e-12)


@pytest.mark.slow
def test_different_specs_in_one_fleet(sphere):
    # Three masses and added masses of one structure (stack_models): each vehicle equals its
    # own single run (atol 1e-12, as above), and the heavier one accelerates less.
    models = [sphere.replace(mass=sphere.mass * s, M_A=sphere.M_A * s) for s in (1.0, 1.5, 2.0)]
    u = np.array([0.02, 0.02])
    fleet = asim.simulate_fleet(models, 4.0, 0.01, [asim.InitialState()] * 3, env=ENV_000, inputs=u)
    for i, model in enumerate(models):
        single = asim.simulate(model, 4.0, 0.01, inputs=u, env=ENV_000)
        np.testing.assert_allclose(fleet.states[:, i], single.states, rtol=0, atol=1e-12)
        assert float(fleet.model_of(i).mass) == pytest.approx(float(model.mass), rel=1e-15)
    north = fleet["north"][-1]
    assert north[0] > north[1] > north[2] > 0


@pytest.mark.slow
def test_per_vehicle_waypoint_controllers_match_single_runs(sphere):
    # Seed 000's WaypointPD (eq. 12) with its own waypoints per airship, stacked and vmapped;
    # each airship equals its single-airship run (atol 1e-12) when nothing couples them.
    waypoints = [[[5.0, 1.0], [0.0, 3.0]], [[-3.0, -2.0], [4.0, 4.0]], [[2.0, 6.0], [1.0, 0.0]]]
    controllers = [WaypointPD(sphere, w) for w in waypoints]
    inits = [asim.InitialState(position_n=[0.0, 2.0 * i, 0.0]) for i in range(3)]
    fleet = asim.simulate_fleet(sphere, 30.0, 0.01, inits, controllers, ENV_000)
    for i in range(3):
        single = asim.simulate(
            sphere, 30.0, 0.01, initial=inits[i], controller=controllers[i], env=ENV_000
        )
        np.testing.assert_allclose(fleet.states[:, i], single.states, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fleet.inputs[:, i], single.inputs, rtol=0, atol=1e-12)
    # one controller broadcast: every airship flies to the same waypoint
    shared = asim.simulate_fleet(sphere, 5.0, 0.01, inits, controllers[0], ENV_000)
    single = asim.simulate(
        sphere, 5.0, 0.01, initial=inits[2], controller=controllers[0], env=ENV_000
    )
    np.testing.assert_allclose(shared.states[:, 2], single.states, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="controllers 0 and 1"):
        asim.simulate_fleet(
            sphere, 1.0, 0.01, inits[:2], [controllers[0], WaypointPD(sphere, [1.0, 1.0])]
        )


def spring(k=0.5, rest=2.0):
    """A linear spring between the origins of vehicles 0 and 1: equal and opposite NED forces
    ``-+k (|d| - rest) d/|d|`` along ``d = p_0 - p_1``, turned into each body's axes."""

    def interaction(t, X):
        d = X[0, :3] - X[1, :3]
        dist = jnp.linalg.norm(d)
        f_n = -k * (dist - rest) * d / dist
        out = []
        for i, f in ((0, f_n), (1, -f_n)):
            R = asim.frames.quat_to_dcm(X[i, 3:7])
            out.append(jnp.concatenate([R.T @ f, jnp.zeros(3)]))
        return jnp.stack(out)

    return interaction


def free_sphere(sphere):
    """The sphere in free space: no aerodynamic or thrust forces (ideal fluid, no gravity)."""
    return sphere.replace(forces=())


def ned_momentum(model, states):
    """Total NED Kirchhoff impulse ``sum R_nb (M v_b)`` of the fleet [kg m/s], (T, 3)."""
    M = np.asarray(model.mass_matrix)[:3, :3]
    q = states[..., 3:7]
    R = np.asarray(jax.vmap(asim.frames.quat_to_dcm)(jnp.asarray(q.reshape(-1, 4))))
    R = R.reshape(*q.shape[:-1], 3, 3)
    v_b = states[..., 7:10]
    return np.einsum("tnij,jk,tnk->ti", R, M, v_b)


@pytest.mark.slow
def test_spring_interaction_conserves_momentum_and_oscillates(sphere):
    # Two free spheres joined by a spring, with velocities in all three axes and no rotation
    # (a force at the origin of an isotropic sphere makes no moment): the NED impulse is a
    # linear function of the state, so the synchronous RK4, whose every stage applies equal
    # and opposite forces, keeps it to rounding (atol 1e-10 against |P| ~ 0.1). The separation
    # follows the two-body oscillator L + (d0 - L) cos(w t), w = sqrt(2 k / (m + A)), for a
    # relative velocity along the line (rel 1e-7: RK4 with w dt = 0.014, error ~ (w dt)^4).
    model = free_sphere(sphere)
    k, rest = 0.5, 2.0
    inits = [
        asim.InitialState(position_n=[0.0, 0.0, 0.0], velocity_b=[0.1, 0.2, -0.05]),
        asim.InitialState(position_n=[2.5, 0.0, 0.0], velocity_b=[0.1, 0.2, -0.05]),
    ]
    fleet = asim.simulate_fleet(model, 20.0, 0.01, inits, env=ENV_000, interaction=spring(k, rest))
    P = ned_momentum(model, fleet.states)
    assert np.abs(P[0]).max() > 0.05
    np.testing.assert_allclose(P, np.broadcast_to(P[0], P.shape), rtol=0, atol=1e-10)
    d = np.linalg.norm(fleet.states[:, 0, :3] - fleet.states[:, 1, :3], axis=1)
    m_total = float(model.mass_matrix[0, 0])
    w = math.sqrt(2 * k / m_total)
    np.testing.assert_allclose(d, rest + 0.5 * np.cos(w * fleet.time), rtol=1e-7)
    # the interaction channels show the spring: vehicle 0 pulled forward (+X) at t = 0
    assert fleet["interaction_X"][0, 0] == pytest.approx(k * 0.5, rel=1e-12)
    assert fleet["interaction_X"][0, 1] == pytest.approx(-k * 0.5, rel=1e-12)
    # seed 000's update (others frozen at the step start) breaks the action-reaction
    # balance inside the step: first order in the coupling, so the impulse drifts.
    frozen = asim.simulate_fleet(
        model, 20.0, 0.01, inits, env=ENV_000, interaction=spring(k, rest), coupling="frozen"
    )
    drift = np.abs(ned_momentum(model, frozen.states) - P[0]).max()
    assert drift > 1e-6


@pytest.mark.slow
def test_planar_equals_6dof_for_the_symmetric_sphere_without_gravity(sphere, planar):
    # Gravity and buoyancy off, CG = CV, thrusters in the centre plane, isotropic drag: the
    # 6-DOF motion stays planar, so the restriction changes nothing (atol 1e-12; the planar
    # solve and the precomputed inverse differ by rounding).
    pd_ = WaypointPD(sphere, [[10.0, -10.0], [0.0, 5.0]])
    init = asim.InitialState(euler=[0.0, 0.0, 0.5], velocity_b=[0.2, 0.1, 0.0])
    six = asim.simulate(sphere, 60.0, 0.01, initial=init, controller=pd_, env=ENV_000)
    three = asim.simulate(planar, 60.0, 0.01, initial=init, controller=pd_, env=ENV_000)
    np.testing.assert_allclose(three.states, six.states, rtol=0, atol=1e-12)
    assert np.ptp(six["psi"]) > 1.0  # it did turn


@pytest.mark.slow
def test_planar_stays_level_with_gravity_while_6dof_rises(sphere, planar):
    # The sphere has 3.85 N of free lift (docs/presets.md): in 6-DOF it climbs; the planar
    # restriction takes the vertical balance by the constraint, exactly (down, w, p, q = 0).
    init = asim.InitialState(velocity_b=[0.3, 0.1, 0.0], rates_b=[0.0, 0.0, 0.3])
    u = np.array([0.03, 0.01])
    six = asim.simulate(sphere, 5.0, 0.01, initial=init, inputs=u, env=ENV_G)
    three = asim.simulate(planar, 5.0, 0.01, initial=init, inputs=u, env=ENV_G)
    assert six["altitude"][-1] > 1.0
    for name in ("down", "w", "p", "q", "phi", "theta", "q1", "q2"):
        assert np.all(three[name] == 0.0), name
    assert np.ptp(three["psi"]) > 0.5 and np.ptp(three["north"]) > 0.5
    with pytest.raises(ValueError, match="planar model needs a level attitude"):
        asim.simulate(planar, 1.0, 0.01, initial=asim.InitialState(euler=[0.1, 0.0, 0.0]))
    with pytest.raises(ValueError, match="vehicle 1"):
        asim.simulate_fleet(
            planar, 1.0, 0.01, np.stack([x0 := INITS[0].to_state(sphere), x0.at[9].set(0.1)])
        )


@pytest.mark.slow
def test_planar_state_obeys_seed_000_equations(planar):
    # docs/papers 000.1 eqs. 4-8 by hand (A = B, R = 0, in NED/FRD: the paper's z-up signs
    # flipped as in waypoint.py): (m + A) u' = X + (m + A) r v, (m + A) v' = Y - (m + A) r u,
    # I r' = N, X = T_l + T_r - 1/2 rho V Vol^(2/3) C_D u, Y = -1/2 rho V Vol^(2/3) C_D v,
    # N = d (T_l - T_r) - 1/2 rho Vol^(5/3) C_nr |r| r. Gravity on: ignored by the plane.
    # rel 1e-12: the same arithmetic in another order.
    b, rho, c_d, c_nr, d = 0.965447154, 1.225, 0.125, 0.023, 0.127033
    vol = math.pi * b**3 / 6
    m = 0.18 * vol + 0.1
    a = 0.5 * float(asim.isa(0.0).density) * vol  # the preset's added mass (docs/presets.md)
    inertia = 0.4 * m * (b / 2) ** 2
    assert float(planar.mass_matrix[0, 0]) == pytest.approx(m + a, rel=1e-9)
    assert float(planar.mass_matrix[5, 5]) == pytest.approx(inertia, rel=1e-7)
    u, v, r, t_l, t_r = 0.3, -0.1, 0.2, 0.03, 0.01
    x = asim.InitialState(velocity_b=[u, v, 0.0], rates_b=[0.0, 0.0, r]).to_state(planar)
    x_dot = np.asarray(asim.derivatives(0.0, x, jnp.array([t_l, t_r]), planar, ENV_G))
    speed = math.hypot(u, v)
    X = t_l + t_r - 0.5 * rho * speed * vol ** (2 / 3) * c_d * u
    Y = -0.5 * rho * speed * vol ** (2 / 3) * c_d * v
    N = d * (t_l - t_r) - 0.5 * rho * vol ** (5 / 3) * c_nr * abs(r) * r
    M, I_z = float(planar.mass_matrix[0, 0]), float(planar.mass_matrix[5, 5])
    np.testing.assert_allclose(
        x_dot[7:13], [X / M + r * v, Y / M - r * u, 0, 0, 0, N / I_z], rtol=1e-12, atol=1e-15
    )
    np.testing.assert_allclose(x_dot[:3], [u, v, 0.0], rtol=0, atol=1e-16)  # psi = 0


def test_planar_restriction_is_the_constrained_solve(sphere):
    # With the CG below the centre, M_RB couples surge to pitch (M[0, 4] = m z_g): the plane's
    # accelerations are M_PP^-1 tau_P (d'Alembert: the constraint forces Z, L, M do no work),
    # not the 6-DOF solution with w, p, q zeroed (atol 1e-14 on the residual).
    low = sphere.replace(r_g=jnp.array([0.0, 0.0, 0.1])).with_options(planar=True)
    x = asim.InitialState(velocity_b=[0.3, 0.1, 0.0], rates_b=[0.0, 0.0, 0.2]).to_state(low)
    uu = jnp.array([0.03, 0.0])
    nu_dot = np.asarray(asim.derivatives(0.0, x, uu, low, ENV_G)[7:13])
    tau = sum(np.asarray(w) for w in asim.wrenches(0.0, x, uu, low, ENV_G).values())
    M = np.asarray(low.mass_matrix)
    P = [0, 1, 5]
    np.testing.assert_allclose(M[np.ix_(P, P)] @ nu_dot[P] - tau[P], 0.0, atol=1e-14)
    assert np.all(nu_dot[[2, 3, 4]] == 0.0)
    unconstrained = np.linalg.solve(M, tau)
    assert abs(unconstrained[0] - nu_dot[0]) > 1e-3
    np.testing.assert_allclose(planar_accelerations(jnp.asarray(M), jnp.asarray(tau)), nu_dot)


@pytest.mark.slow
def test_divergence_names_the_vehicle_and_truncates(sphere):
    # An interaction that turns non-finite at t = 0.5 s on vehicle 1 only.
    def bad(t, X):
        return jnp.zeros((2, 6)).at[1, 0].set(jnp.where(t >= 0.5, jnp.nan, 0.0))

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fleet = asim.simulate_fleet(sphere, 2.0, 0.01, INITS[:2], env=ENV_000, interaction=bad)
    assert not fleet.status.ok and fleet.status.message.startswith("vehicle 1:")
    # the step from 0.49 s evaluates its last RK4 stage at 0.5 s: the record ends at 0.49 s
    assert fleet.status.failed_time == pytest.approx(0.49, abs=1e-12)
    assert len(fleet) == 50 and np.all(np.isfinite(fleet.states))
    assert any(issubclass(w.category, asim.SimulationDivergedWarning) for w in caught)


@pytest.mark.slow
def test_dataframe_and_parquet_export(sphere, tmp_path):
    fleet = asim.simulate_fleet(sphere, 1.0, 0.01, INITS[:2], env=ENV_000, save_every=10)
    frame = fleet.to_dataframe()
    assert len(frame) == 2 * 11 and set(frame["vehicle"]) == {0, 1}
    one = fleet.vehicle(1).to_dataframe()
    mine = fleet.to_dataframe(1)
    pd.testing.assert_frame_equal(mine[one.columns], one, rtol=0, atol=1e-12)
    path = fleet.to_parquet(tmp_path / "fleet.parquet")
    back = pd.read_parquet(path)
    pd.testing.assert_frame_equal(back, frame)
    assert not list(tmp_path.glob(".*.tmp"))  # atomic: no temporary file left


@pytest.mark.slow
def test_each_vehicle_meets_the_wind_at_its_own_position(planar):
    # A horizontal shear (east wind growing 0.05 1/s with north): the shared environment is
    # sampled by each vehicle at its own centre, so the fleet equals single runs in the same
    # environment (atol 1e-12), and vehicles 10 m apart drift at different speeds.
    gradient = np.zeros((3, 3))
    gradient[1, 0] = 0.05
    env = asim.Environment(
        gravity=asim.ConstantGravity(0.0),
        atmosphere=asim.ConstantDensityAtmosphere(1.225),
        wind=asim.LinearShear([0.0, 0.2, 0.0], gradient),
    )
    inits = [asim.InitialState(position_n=[n, 0.0, 0.0]) for n in (0.0, 10.0)]
    fleet = asim.simulate_fleet(planar, 20.0, 0.01, inits, env=env)
    for i, init in enumerate(inits):
        single = asim.simulate(planar, 20.0, 0.01, initial=init, env=env)
        np.testing.assert_allclose(fleet.states[:, i], single.states, rtol=0, atol=1e-12)
    east = fleet["east"][-1]
    assert east[1] > 2.0 * east[0] > 0.0


def test_cramer_solve_equals_lapack_on_full_matrices(rng):
    """``solve_3x3`` (Cramer's rule, used by the planar model under vmap) against numpy's
    LU solve on random full, non-symmetric, well-conditioned systems, batched: relative
    1e-12 (condition numbers below 1e3 and double rounding)."""
    A = rng.normal(size=(200, 3, 3)) + 3.0 * np.eye(3)
    b = rng.normal(size=(200, 3))
    assert np.max(np.linalg.cond(A)) < 1e3
    got = np.asarray(jax.vmap(solve_3x3)(jnp.asarray(A), jnp.asarray(b)))
    want = np.linalg.solve(A, b[..., None])[..., 0]
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    # A column permutation must permute the solution: catches a wrong column in a determinant.
    swapped = np.asarray(solve_3x3(jnp.asarray(A[0][:, [1, 0, 2]]), jnp.asarray(b[0])))
    np.testing.assert_allclose(swapped, want[0][[1, 0, 2]], rtol=1e-12, atol=1e-12)
