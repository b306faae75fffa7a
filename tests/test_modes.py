"""modes, mode_sweep and the root locus: published eigenvalues, analytic pendulum frequencies,
the PI velocity hold of seed 001, and the naming rules on the UETT and spheroid."""

import jax
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.analysis import LinearModel, linearize, mode_sweep, modes, modes_table
from airshipsim.analysis.plots import plot_root_locus
from airshipsim.papers.cases.seed001 import (
    FIG7_READINGS,
    PAPER_A,
    PAPER_B,
    PAPER_B_U_ONLY,
    paper_linear_model,
    pi_velocity_hold,
)
from steady_states import UETT_ENV, neutral_air, uett_steady

STILL_AIR = neutral_air(asim.build_model("spheroid"))

# Seed 001 (Frye et al. 2007), docs/papers 001.3 R1-1: the printed longitudinal A (states u,
# w, q, theta) and B (thrust), from airshipsim.papers.cases.seed001 (the report shows the same).
SEED_A = PAPER_A


def _seed_model(B=PAPER_B):
    return paper_linear_model(B)


def test_seed001_eigenvalues_and_names():
    """R1-1: -0.0409, -33.1484, -3.2608 +- 1.0651i to the printed 4 decimals (5e-5), and
    R1-2's reading of the eigenvectors: lambda1 pure u, lambda2 q-dominant with w,
    lambda3,4 the u-q-theta pendulum."""
    found = {m.name: m for m in modes(_seed_model())}
    assert set(found) == {"surge", "pitch subsidence", "pitch pendulum"}
    surge, pitch, pendulum = found["surge"], found["pitch subsidence"], found["pitch pendulum"]
    assert surge.eigenvalue == pytest.approx(-0.0409, abs=5e-5)
    assert pitch.eigenvalue == pytest.approx(-33.1484, abs=5e-5)
    assert pendulum.eigenvalue == pytest.approx(-3.2608 + 1.0651j, abs=5e-5)
    # lambda1 is pure surge: the u column of A has only its diagonal entry (exact zeros)
    assert surge.participation == {"u": 1.0, "w": 0.0, "q": 0.0, "theta": 0.0}
    assert pitch.dominant == "q" and pitch.participation["w"] > 0.2
    assert pendulum.dominant == "q"
    assert min(pendulum.participation[s] for s in ("u", "theta")) > 0.25
    # mode quantities from their definitions (1e-12: rounding)
    lam = pendulum.eigenvalue
    assert pendulum.natural_frequency == pytest.approx(abs(lam), rel=1e-12)
    assert pendulum.damping_ratio == pytest.approx(-lam.real / abs(lam), rel=1e-12)
    assert pendulum.period == pytest.approx(2 * np.pi / lam.imag, rel=1e-12)
    assert np.isnan(pendulum.time_constant) and np.isnan(surge.period)
    assert surge.time_constant == pytest.approx(1 / 0.0409, rel=1e-12)
    assert surge.damping_ratio == 1.0 and surge.stable
    for m in found.values():  # eigenvector and normalization (1e-12 relative to |A| ~ 1e2)
        v = m.eigenvector
        np.testing.assert_allclose(np.asarray(SEED_A) @ v, m.eigenvalue * v, atol=1e-12 * 130)
        assert max(m.participation.values()) == 1.0
    table = modes_table(list(found.values()))
    assert list(table.columns[:8]) == [
        "name",
        "real",
        "imag",
        "damping_ratio",
        "natural_frequency",
        "time_constant",
        "period",
        "dominant",
    ]


def test_seed001_pi_velocity_hold():
    """R1-3: with thrust entering only the u equation, V_ref = 3 gives u(5) = 1.76,
    u(10) = 2.64, u(15) = 3.03, u(30) = 3.16: docs/papers 001.3 computes them from the u-only
    model to 2 decimals (half a unit, 0.005, here with a margin of 1e-4), and Fig. 7 agrees.
    With the full B the loop is unstable, pole +0.275 (printed to 3 decimals: 5e-4),
    because the steady-state gain from thrust to u is negative (docs/linear.md)."""
    t, u, poles, gain = pi_velocity_hold(PAPER_B_U_ONLY)
    for time, value in FIG7_READINGS.items():
        assert np.interp(time, t, u) == pytest.approx(value, abs=0.0051)
    assert np.all(poles.real < 0)
    assert gain == pytest.approx(0.016 / 0.0409)

    _, _, poles, gain = pi_velocity_hold(PAPER_B)
    unstable = poles[poles.real > 0]
    assert unstable.size == 1 and unstable[0] == pytest.approx(0.275, abs=5e-4)
    # DC gain: thrust pitches the nose up until -g theta in the u equation outweighs it
    assert gain == pytest.approx(-0.7715, abs=5e-5)


def _hover(model, env=STILL_AIR, form="euler"):
    x = asim.InitialState().to_state(model)
    np.testing.assert_array_equal(asim.derivatives(0.0, x, np.zeros(0), model, env), 0.0)
    return linearize(model, x, env=env, form=form)


@pytest.mark.slow
@pytest.mark.parametrize("form", ["euler", "quaternion"])
def test_hover_pendulum_frequencies(spheroid_model, form):
    """Spheroid at rest, exactly neutrally buoyant (``neutral_air``, rho = m / V = 1.225 kg/m^3),
    CG z_g below the CB at the origin. Linearized about rest, the surge-pitch plane reads

        M11 u_dot + M15 q_dot = 0,  M15 u_dot + M55 q_dot = -W z_g theta,  theta_dot = q,

    with ``M = M_RB + M_A`` about the CB: M11 = m + A11, M15 = m z_g + A15,
    M55 = I_yy,g + m z_g^2 + A55. Eliminating u_dot, omega^2 = W z_g / (M55 - M15^2 / M11);
    roll likewise with (M22, M24 = -m z_g + A24, M44). Agreement 1e-9 relative: both are
    exact, the eigenvalue solver's error is ~1e-15 relative."""
    model = spheroid_model
    m, z_g = float(model.mass), float(model.r_g[2])
    I_g, A = np.asarray(model.inertia_g), np.asarray(model.M_A)
    assert np.allclose(model.r_g[:2], 0.0) and np.allclose(model.r_b, 0.0)
    W = m * 9.80665
    pitch = W * z_g / (I_g[1, 1] + m * z_g**2 + A[4, 4] - (m * z_g + A[0, 4]) ** 2 / (m + A[0, 0]))
    roll = W * z_g / (I_g[0, 0] + m * z_g**2 + A[3, 3] - (-m * z_g + A[1, 3]) ** 2 / (m + A[1, 1]))
    found = {mode.name: mode for mode in modes(_hover(model, form=form)) if not mode.zero}
    assert set(found) == {"pitch pendulum", "roll pendulum"}
    assert found["pitch pendulum"].natural_frequency == pytest.approx(np.sqrt(pitch), rel=1e-9)
    assert found["roll pendulum"].natural_frequency == pytest.approx(np.sqrt(roll), rel=1e-9)
    for mode in found.values():  # undamped
        assert abs(mode.eigenvalue.real) < 1e-12


@pytest.mark.slow
def test_hover_zero_modes(spheroid_model):
    """At rest every translation and the heading are free: 8 zero modes, the Jordan chains
    u -> north, v -> east, w -> down, r -> psi. Each mode is named after its own state of the
    chains (issue [P] item 14: eigenvectors named six modes after one state), and the eight
    vectors span the zero eigenvalues' invariant subspace: A^8 b = 0 (to 1e-9 of |A|^8 |b|,
    rounding) and rank 8."""
    lin = _hover(spheroid_model)
    zeros = [m for m in modes(lin) if m.zero]
    # no decay: an infinite time constant, not -1/lambda of a rounding-level eigenvalue
    assert all(m.time_constant == np.inf for m in zeros)
    assert sorted(m.name for m in zeros) == sorted(
        [
            "position integrator (north)",
            "position integrator (east)",
            "position integrator (down)",
            "heading integrator (psi)",
            "neutral (u)",
            "neutral (v)",
            "neutral (w)",
            "neutral (r)",
        ]
    )
    B = np.column_stack([m.eigenvector.real for m in zeros])
    A8 = np.linalg.matrix_power(np.asarray(lin.A), 8)
    scale = np.linalg.norm(lin.A) ** 8 * np.linalg.norm(B, axis=0)
    assert np.all(np.linalg.norm(A8 @ B, axis=0) <= 1e-9 * scale)
    assert np.linalg.matrix_rank(B) == 8
    index = list(lin.state_names).index
    for m in zeros:  # each is non-zero on its own state, 0 (to rounding) on the other seven
        assert abs(m.eigenvector[index(m.dominant)]) > 1e-3
        for other in zeros:
            if other is not m:
                assert abs(m.eigenvector[index(other.dominant)]) < 1e-12


@pytest.mark.slow
def test_hover_altitude_oscillation_in_standard_air(spheroid_model):
    """In US 1976 air the buoyancy falls with altitude: heave and altitude oscillate at
    omega^2 = -g V drho/dh / (m + A33) (heave is decoupled from the other axes at rest).
    1e-9 relative: the linearization differentiates the same atmosphere exactly."""
    env = asim.Environment()
    model = spheroid_model
    x = asim.InitialState().to_state(model)
    lin = linearize(model, x, env=env)
    drho_dh = jax.grad(lambda h: asim.isa(h).density)(0.0)
    omega2 = -9.80665 * float(model.volume) * drho_dh / (float(model.mass) + model.M_A[2, 2])
    altitude = [m for m in modes(lin) if m.name == "altitude oscillation"]
    assert len(altitude) == 1
    assert altitude[0].natural_frequency == pytest.approx(np.sqrt(omega2), rel=1e-9)
    assert altitude[0].participation_factors["down"] == pytest.approx(0.5, abs=1e-9)


@pytest.fixture(scope="module")
def uett():
    return asim.build_model("uett")


@pytest.mark.slow
def test_uett_mode_names_in_steady_flight(uett):
    """UETT in steady flight at 8.3 m/s (the trim speed implied by the paper's surge mode,
    docs/papers 002.3): the rules give the paper's mode set, surge, heave, pendulum;
    sideslip subsidence, yaw subsidence, roll oscillation, and the yaw subsidence is the
    faster of the two (as in every airship of table 002.3). The full model's modes are the
    union of the two sub-models' (exact decoupling at zero sideslip: 1e-10)."""
    x, u = uett_steady(uett, 8.3)
    lin = linearize(uett, x, u, env=UETT_ENV)
    lon = {m.name: m for m in modes(lin.longitudinal())}
    lat = {m.name: m for m in modes(lin.lateral())}
    assert set(lon) == {"surge", "heave", "pitch pendulum", "position integrator (altitude)"}
    assert set(lat) == {
        "sideslip subsidence",
        "yaw subsidence",
        "roll pendulum",
        "heading integrator (psi)",
    }
    assert lat["yaw subsidence"].eigenvalue.real < lat["sideslip subsidence"].eigenvalue.real
    assert all(m.stable for m in (*lon.values(), *lat.values()) if not m.zero)
    whole = {m.name: m for m in modes(lin) if not m.zero}
    for name, mode in {**lon, **lat}.items():
        if not mode.zero:
            assert whole[name].eigenvalue == pytest.approx(mode.eigenvalue, abs=1e-10)
    # In US 1976 air the altitude feeds back through the buoyancy: a slow altitude mode
    isa = linearize(uett, x, u).longitudinal()
    assert "altitude subsidence" in {m.name for m in modes(isa)}


@pytest.mark.slow
def test_mode_sweep_and_root_locus(uett, tmp_path):
    """Over 4-8.3 m/s the UETT keeps its six named modes; the surge eigenvalue follows
    -2 T / (m_x V) (quadratic drag balanced by the total thrust T, m_x = m + A11) within
    1 % (its participation in heave and pitch is below 1 %)."""
    speeds = [4.0, 6.0, 8.3]
    points = [uett_steady(uett, v) for v in speeds]
    sweep = mode_sweep(points, speeds, model=uett, env=UETT_ENV)
    expected = {
        "surge",
        "heave",
        "pitch pendulum",
        "sideslip subsidence",
        "yaw subsidence",
        "roll pendulum",
    }
    m_x = float(uett.mass) + float(uett.M_A[0, 0])
    for speed, (_, u) in zip(speeds, points, strict=True):
        rows = sweep[(sweep.airspeed == speed) & ~sweep.zero]
        assert set(rows.name) == expected and len(rows) == 6
        surge = rows[rows.name == "surge"].real.item()
        assert surge == pytest.approx(-2 * float(np.sum(u)) / (m_x * speed), rel=0.01)
    # the sweep equals modes of the same linear models, also when given those
    lins = [linearize(uett, x, u, env=UETT_ENV).lateral() for x, u in points]
    lateral = mode_sweep(lins, speeds)
    direct = [m.eigenvalue.real for m in modes(lins[-1])]
    np.testing.assert_array_equal(lateral[lateral.airspeed == 8.3].real, direct)
    np.testing.assert_array_equal(
        mode_sweep(points, speeds, model=uett, env=UETT_ENV, subsystem="lateral").real,
        lateral.real,
    )
    # the plot is written atomically: the file, and no temporary file left beside it
    path = tmp_path / "locus.png"
    assert plot_root_locus(sweep, path).axes
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["locus.png"]
    with pytest.raises(ValueError, match="operating points"):
        mode_sweep(points, speeds[:2], model=uett)
    with pytest.raises(TypeError, match="model="):
        mode_sweep(points, speeds)


def test_states_outside_the_groups_name_their_modes():
    """Rule 3's fallback: unnamed states (x0, x1) and an actuator state name their modes."""
    lag = LinearModel([[-2.0, 0.0], [0.0, -0.5]], np.zeros((2, 0)))
    assert [m.name for m in modes(lag)] == ["x1 mode", "x0 mode"]
    mixed = LinearModel(
        [[-0.1, 0.5], [0.0, -10.0]], [[0.0], [10.0]], state_names=["u", "actuator_thrust"]
    )
    assert [m.name for m in modes(mixed)] == ["surge", "actuator_thrust mode"]


def test_public_api():
    assert asim.linearize is linearize and asim.modes is modes
    assert asim.LinearModel is LinearModel and asim.Mode is asim.analysis.Mode
    lin = _seed_model()
    assert [m.name for m in lin.modes()] == [m.name for m in modes(lin)]
