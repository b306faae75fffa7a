"""linearize and LinearModel: exact Jacobians, state forms, sub-models, python-control, responses.

Independent answers: central finite differences of independently written state-form vector
fields (classical Euler-angle kinematics, the rotation-vector kinematics series), the
nonlinear simulation for small perturbations, and exact matrix bookkeeping.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.analysis import LinearModel, linearize
from airshipsim.frames import (
    euler_to_quat,
    quat_multiply,
    quat_normalize,
    quat_to_rotation_vector,
    rotation_vector_to_quat,
    skew,
)
from airshipsim.sim.trajectory import output_channels
from steady_states import UETT_ENV, neutral_air, uett_steady

# Central differences: truncation h^2 |f'''| / 6 against rounding eps |f| / h is balanced at
# h = eps^(1/3) (times the variable's magnitude, at least 1), where both are ~ eps^(2/3) =
# 4e-11 relative: a relative tolerance of 1e-6 has a margin of 1e4. Entries much smaller
# than their row carry the rounding floor eps |f| / h ~ 4e-11 of the row's largest entry,
# hence the absolute floor 1e-9 of the row maximum.
FD_STEP = np.finfo(float).eps ** (1 / 3)
FD_RTOL = 1e-6
FD_ROW_FLOOR = 1e-9

# One output list for all tests, so that its Jacobian compiles once.
OUTPUTS = ("airspeed", "alpha", "beta", "altitude", "theta", "input_thrust_port")
WIND = asim.Environment(wind=asim.SteadyWind([1.0, -2.0, 0.3]))  # US 1976 air, steady wind
STILL_AIR = neutral_air(asim.build_model("spheroid"))


def _uett_state():
    """A non-trivial forward-flight state (not a trim point) with all surfaces deflected."""
    model = asim.build_model("uett")
    x = asim.InitialState(
        position_n=(10.0, -5.0, -67.0),
        euler=(0.05, 0.08, 0.7),
        velocity_b=(8.0, 0.3, 0.4),
        rates_b=(0.02, -0.03, 0.05),
    ).to_state(model)
    return model, x, np.array([0.05, -0.03, 0.02, 0.04, 6.0, 5.0])


def _spheroid_state():
    """A tumbling, drifting state of the spheroid (it has no inputs)."""
    model = asim.build_model("spheroid")
    x = asim.InitialState(
        position_n=(3.0, 2.0, -100.0),
        euler=(-0.1, 0.2, -2.5),
        velocity_b=(1.0, -0.3, 0.2),
        rates_b=(0.05, 0.1, -0.04),
    ).to_state(model)
    return model, x, np.zeros(0)


def _reference_field(form, model, env, q0):
    """The vector field of a state form, written independently of ``linearize``'s charts.

    Euler: ``phi_dot = p + tan(theta) (sin(phi) q + cos(phi) r)`` ... (Fossen 2021 eq.
    2.41). Quaternion: ``delta_dot = (I + S(delta)/2 + S(delta)^2/12) omega``, the series of
    the inverse right Jacobian of SO(3) (Sola et al. 2018 eq. 144), exact to
    ``O(|delta|^4)``, far below the differences' resolution at ``|delta| = h``.
    """

    def field(z, u):
        if form == "full":
            return asim.derivatives(0.0, z, u, model, env)
        a, w = z[3:6], z[9:12]
        if form == "euler":
            q = euler_to_quat(a[0], a[1], a[2])
        else:
            q = quat_multiply(q0, rotation_vector_to_quat(a))
        x_dot = asim.derivatives(0.0, jnp.concatenate([z[:3], q, z[6:]]), u, model, env)
        if form == "euler":
            phi, theta = a[0], a[1]
            turn = jnp.sin(phi) * w[1] + jnp.cos(phi) * w[2]
            rates = jnp.array(
                [
                    w[0] + jnp.tan(theta) * turn,
                    jnp.cos(phi) * w[1] - jnp.sin(phi) * w[2],
                    turn / jnp.cos(theta),
                ]
            )
        else:
            S = skew(a)
            rates = (jnp.eye(3) + 0.5 * S + S @ S / 12.0) @ w
        return jnp.concatenate([x_dot[:3], rates, x_dot[7:]])

    return jax.jit(field)


def _central_jacobian(fun, v):
    columns = []
    for j in range(v.size):
        h = FD_STEP * max(1.0, abs(v[j]))
        e = np.zeros(v.size)
        e[j] = h
        columns.append((np.asarray(fun(v + e)) - np.asarray(fun(v - e))) / (2 * h))
    n_out = np.asarray(fun(v)).size
    return np.stack(columns, axis=1) if columns else np.zeros((n_out, 0))


def _assert_jacobian_close(M, M_fd):
    floor = FD_ROW_FLOOR * np.abs(M_fd).max(axis=1, keepdims=True, initial=0.0)
    np.testing.assert_array_less(np.abs(M - M_fd), FD_RTOL * np.abs(M_fd) + floor + 1e-300)


@pytest.mark.slow
@pytest.mark.parametrize("vehicle", ["uett", "spheroid"])
@pytest.mark.parametrize("form", ["euler", "quaternion", "full"])
def test_jacobians_equal_central_differences(vehicle, form):
    model, x, u = _uett_state() if vehicle == "uett" else _spheroid_state()
    lin = linearize(model, x, u, env=WIND, form=form)
    field = _reference_field(form, model, WIND, quat_normalize(x[3:7]))
    z0 = np.asarray(x) if form == "full" else lin.z0
    A_fd = _central_jacobian(lambda z: field(z, u), z0)
    B_fd = _central_jacobian(lambda v: field(z0, v), u)
    _assert_jacobian_close(lin.A, A_fd)
    _assert_jacobian_close(lin.B, B_fd)
    # the operating point's derivative in the form is the reference field itself (1e-12:
    # both are the same floating-point expressions up to reassociation)
    np.testing.assert_allclose(lin.z_dot0, field(z0, u), rtol=1e-12, atol=1e-12)
    assert lin.A.shape == (model.n_states - (form != "full"),) * 2
    assert lin.input_names == model.input_names


@pytest.mark.slow
def test_output_jacobians_equal_central_differences():
    model, x, u = _uett_state()
    outputs = OUTPUTS
    lin = linearize(model, x, u, env=WIND, outputs=outputs)

    def y(z, v):
        q = euler_to_quat(z[3], z[4], z[5])
        xz = jnp.concatenate([z[:3], q, z[6:]])
        channels = output_channels(0.0, xz, v, model, WIND)
        return jnp.stack([channels[n] for n in outputs])

    y = jax.jit(y)
    _assert_jacobian_close(lin.C, _central_jacobian(lambda z: y(z, u), lin.z0))
    _assert_jacobian_close(lin.D, _central_jacobian(lambda v: y(lin.z0, v), u))
    assert lin.output_names == outputs
    # exact bookkeeping: altitude = -down, theta is a state, the input passes through D
    down, theta = lin.state_names.index("down"), lin.state_names.index("theta")
    assert lin.C[3, down] == -1.0 and np.count_nonzero(lin.C[3]) == 1
    assert lin.C[4, theta] == 1.0 and np.count_nonzero(lin.C[4]) == 1
    assert lin.D[5, model.input_names.index("thrust_port")] == 1.0
    np.testing.assert_allclose(lin.y0[3], 67.0, rtol=1e-15)
    # the air data match the definitions: V = |v_r|, alpha = atan2(w_r, u_r)
    R = asim.frames.quat_to_dcm(x[3:7])
    v_r = np.asarray(x[7:10]) - np.asarray(R.T @ jnp.array([1.0, -2.0, 0.3]))
    np.testing.assert_allclose(lin.y0[0], np.linalg.norm(v_r), rtol=1e-14)
    np.testing.assert_allclose(lin.y0[1], np.arctan2(v_r[2], v_r[0]), rtol=1e-13)


@pytest.mark.slow
def test_forms_agree_at_an_equilibrium():
    """At an equilibrium the forms are similar matrices: the same eigenvalues (1e-9 rad/s,
    the conditioning of the defective zero eigenvalues being sqrt(eps) ~ 1e-8 relative); the
    full form has one more, zero: the quaternion norm."""
    model = asim.build_model("spheroid")
    x = asim.InitialState(euler=(0.0, 0.0, 0.4)).to_state(model)

    def ordered(lam):  # by imaginary part, ties by real part rounded to 1e-8
        return lam[np.lexsort((lam.imag, np.round(lam.real, 8)))]

    lams = {
        form: ordered(linearize(model, x, env=STILL_AIR, form=form).eigenvalues())
        for form in ("euler", "quaternion", "full")
    }
    np.testing.assert_allclose(lams["euler"], lams["quaternion"], atol=1e-9)
    nonzero = [lam[np.abs(lam) > 1e-6] for lam in lams.values()]
    np.testing.assert_allclose(nonzero[0], nonzero[2], atol=1e-12)
    assert (np.abs(lams["full"]) <= 1e-6).sum() == (np.abs(lams["euler"]) <= 1e-6).sum() + 1


@pytest.mark.slow
def test_rotation_vector_maps_are_inverse_and_smooth():
    """exp and log of SO(3) round-trip (1e-15: rounding), match the closed form (the series
    branch to 1e-16 at 1e-4 rad) and have the identity as Jacobian at zero (exactly)."""
    rng = np.random.default_rng(7)
    for delta in [*rng.normal(size=(5, 3)), np.array([1e-4, -2e-4, 5e-5]), np.zeros(3)]:
        q = rotation_vector_to_quat(jnp.asarray(delta))
        np.testing.assert_allclose(quat_to_rotation_vector(q), delta, atol=1e-15)
        angle = np.linalg.norm(delta)
        axis = delta / angle if angle else np.zeros(3)
        closed = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
        np.testing.assert_allclose(q, closed, atol=1e-16)
    J = jax.jacfwd(lambda d: quat_to_rotation_vector(rotation_vector_to_quat(d)))(jnp.zeros(3))
    np.testing.assert_array_equal(J, np.eye(3))


STATE_CLASSES = {
    "position": ("north", "east", "down"),
    "angle": ("phi", "theta", "psi"),
    "velocity": ("u", "v", "w"),
    "rate": ("p", "q", "r"),
}


def _linear_vs_nonlinear(model, x, u, env, perturbation):
    """Largest |nonlinear - linear| deviation per state class, relative to the class's
    largest linear response amplitude, over 20 s."""
    lin = linearize(model, x, u, env=env)
    dz0 = np.zeros(lin.n_states)
    for name, value in perturbation.items():
        dz0[lin.state_names.index(name)] = value
    t = np.arange(2001) * 0.01
    z_lin, _ = lin.simulate(t, dz0)
    z = lin.z0 + dz0
    initial = asim.InitialState(position_n=z[:3], euler=z[3:6], velocity_b=z[6:9], rates_b=z[9:12])
    traj = asim.simulate(model, duration=20.0, dt=0.01, initial=initial, inputs=u, env=env)
    assert traj.status.ok
    worst = {}
    for kind, names in STATE_CLASSES.items():
        idx = [lin.state_names.index(n) for n in names]
        amplitude = np.abs(z_lin[:, idx]).max()
        # the nominal motion is z0 + z_dot0 t (only the position moves in steady flight)
        errors = [
            np.abs(traj[n] - (lin.z0[i] + lin.z_dot0[i] * t) - z_lin[:, i]).max()
            for n, i in zip(names, idx, strict=True)
        ]
        worst[kind] = max(errors) / amplitude
    return worst


@pytest.mark.slow
@pytest.mark.parametrize(
    "perturbation",
    [{"theta": 0.01}, {"phi": 0.005, "v": 0.005}],
    ids=["pitch", "roll-sway"],
)
def test_linear_matches_nonlinear_at_hover(perturbation):
    """Spheroid at rest, exactly neutrally buoyant (rho = m / V = 1.225 kg/m^3): linear and
    nonlinear responses agree within 1 % of the response amplitude of each class of states
    over 20 s.
    The differences are second order: for roll-sway the product of sway and roll rate
    (a Coriolis term) drives heave, 0.6 % of the sway amplitude at 0.005 (1.2 % at 0.01);
    RK4 at 0.01 s adds < 1e-7."""
    model = asim.build_model("spheroid")
    x = asim.InitialState().to_state(model)
    worst = _linear_vs_nonlinear(model, x, None, STILL_AIR, perturbation)
    assert max(worst.values()) < 0.01, worst


@pytest.mark.slow
def test_linear_matches_nonlinear_in_steady_flight():
    """UETT in hand-built steady flight at 8.3 m/s (tests/steady_states.py): 0.002 rad pitch
    and 0.002 m/s sway agree within 1 % per class over 20 s. The error is second order
    (the Coriolis product m_z w q in surge): 0.24 % of the velocity response here, 1.2 % at
    0.01 rad (it scales with the amplitude)."""
    model = asim.build_model("uett")
    x, u = uett_steady(model, 8.3)
    worst = _linear_vs_nonlinear(model, x, np.asarray(u), UETT_ENV, {"theta": 0.002, "v": 0.002})
    assert max(worst.values()) < 0.01, worst


def test_submodels_pick_rows_and_columns():
    model, x, u = _uett_state()
    lin = linearize(model, x, u, env=WIND)
    idx = {name: i for i, name in enumerate(lin.state_names)}
    lon = lin.longitudinal(inputs=["surface_starboard", "thrust_port"])
    assert lon.state_names == ("u", "w", "q", "theta", "altitude")
    assert lon.input_names == ("surface_starboard", "thrust_port")
    sign = {"altitude": -1.0}
    source = {"altitude": "down"}
    for i, a in enumerate(lon.state_names):
        si, ia = sign.get(a, 1.0), idx[source.get(a, a)]
        assert lon.z0[i] == si * lin.z0[ia]
        for j, b in enumerate(lon.state_names):
            assert lon.A[i, j] == si * sign.get(b, 1.0) * lin.A[ia, idx[source.get(b, b)]]
        for k, inp in enumerate(lon.input_names):
            assert lon.B[i, k] == si * lin.B[ia, model.input_names.index(inp)]
    np.testing.assert_array_equal(lon.C, np.eye(5))
    lat = lin.lateral()
    assert lat.state_names == ("v", "p", "r", "phi", "psi")
    assert lat.input_names == model.input_names
    rows = [idx[s] for s in lat.state_names]
    np.testing.assert_array_equal(lat.A, lin.A[np.ix_(rows, rows)])
    np.testing.assert_array_equal(lat.B, lin.B[rows])
    with pytest.raises(KeyError, match="no inputs"):
        lin.lateral(inputs=["rudder"])
    # a model with outputs keeps them, restricted to the chosen columns
    with_outputs = linearize(model, x, u, env=WIND, outputs=OUTPUTS)
    lat_y = with_outputs.lateral()
    assert lat_y.output_names == OUTPUTS
    np.testing.assert_array_equal(lat_y.C, with_outputs.C[:, rows])


def test_control_round_trip():
    model, x, u = _uett_state()
    lin = linearize(model, x, u, env=WIND, outputs=OUTPUTS).longitudinal()
    ss = lin.to_control()
    assert tuple(ss.state_labels) == lin.state_names
    assert tuple(ss.input_labels) == lin.input_names
    assert tuple(ss.output_labels) == lin.output_names
    back = LinearModel.from_control(ss)
    for key in "ABCD":
        np.testing.assert_array_equal(getattr(back, key), getattr(lin, key))
    assert (back.state_names, back.input_names, back.output_names) == (
        lin.state_names,
        lin.input_names,
        lin.output_names,
    )
    renamed = LinearModel.from_control(ss, state_names=["a", "b", "c", "d", "e"])
    assert renamed.state_names == ("a", "b", "c", "d", "e")
    np.testing.assert_allclose(np.sort_complex(ss.poles()), np.sort_complex(lin.eigenvalues()))


def test_simulate_matches_matrix_exponential():
    """Free response z(t) = expm(A t) z0 (1e-12) and the step response of a first-order
    lag, 1 - exp(-t/tau) (1e-12: lsim is exact for inputs linear between samples)."""
    from scipy.linalg import expm

    A = np.array([[-0.3, 1.0], [-2.0, -0.1]])
    lin = LinearModel(A, [[0.0], [1.0]], state_names=["x", "y"], input_names=["f"])
    t = np.linspace(0.0, 5.0, 501)
    z, y = lin.simulate(t, [0.2, -0.1])
    np.testing.assert_allclose(z[-1], expm(A * 5.0) @ [0.2, -0.1], atol=1e-12)
    np.testing.assert_array_equal(y, z)
    lag = LinearModel([[-0.5]], [[0.5]], state_names=["x"], input_names=["f"])
    z, _ = lag.simulate(t, u=lambda ti: [1.0])
    np.testing.assert_allclose(z[:, 0], 1 - np.exp(-0.5 * t), atol=1e-12)
    free = LinearModel([[0.0, 1.0], [0.0, 0.0]], np.zeros((2, 0)))
    z, _ = free.simulate(t, [0.0, 1.0])
    np.testing.assert_allclose(z[:, 0], t, atol=1e-12)


def test_operating_point_object_and_spec():
    class OperatingPoint:
        def __init__(self, x, u):
            self.x, self.u = x, u

    model, x, u = _uett_state()
    a = linearize(model, OperatingPoint(x, u), env=WIND)
    b = linearize("uett", x, u, env=WIND)
    np.testing.assert_array_equal(a.A, b.A)
    np.testing.assert_array_equal(a.u0, u)


@pytest.mark.slow
def test_bad_input_is_reported():
    model, x, u = _uett_state()
    with pytest.raises(ValueError, match="form must be one of"):
        linearize(model, x, u, form="polar")
    with pytest.raises(ValueError, match="u has shape"):
        linearize(model, x, u[:2])
    with pytest.raises(ValueError, match="x has shape"):
        linearize(model, x[:12], u)
    with pytest.raises(ValueError, match="unknown outputs"):
        linearize(model, x, u, outputs=["airspeed", "speed_of_light"])
    vertical = asim.InitialState(euler=(0.0, np.pi / 2, 0.0)).to_state(model)
    with pytest.raises(ValueError, match="singular at"):
        linearize(model, vertical, u)
    linearize(model, vertical, u, form="quaternion")  # regular there
    sphere = asim.build_model("spheroid")
    rest = asim.InitialState().to_state(sphere)
    with pytest.raises(ValueError, match=r"C\['alpha'"):
        linearize(sphere, rest, outputs=["alpha"])
    with pytest.raises(ValueError, match="A must be square"):
        LinearModel(np.zeros((2, 3)), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="state names"):
        LinearModel(np.zeros((2, 2)), np.zeros((2, 1)), state_names=["a"])


@pytest.mark.slow
def test_actuator_states_follow_the_rigid_body_ones():
    """Lagged inputs (tests/test_actuators.py): the extra states keep their names after the
    12 Euler-form states, ``a_dot = (c - a) / tau`` gives ``-1/tau`` and ``1/tau`` exactly
    (rate limits inactive at rest), the command reaches the body only through the lag, and
    the sub-models carry the extra states along."""
    from test_actuators import LAGGED

    model = asim.build_model(asim.load_vehicle_text(LAGGED))
    x = asim.InitialState(position_n=(0.0, 0.0, -50.0)).to_state(model)
    lin = linearize(model, x)
    assert lin.state_names[12:] == ("actuator_elevator", "actuator_thrust_port")
    for state, command, tau in (
        ("actuator_elevator", "elevator", 0.1),
        ("actuator_thrust_port", "thrust_port", 0.5),
    ):
        i, k = lin.state_names.index(state), model.input_names.index(command)
        assert lin.A[i, i] == pytest.approx(-1.0 / tau, rel=1e-15)
        assert lin.B[i, k] == pytest.approx(1.0 / tau, rel=1e-15)
        assert np.count_nonzero(lin.B[:, k]) == 1
    thrust = lin.state_names.index("actuator_thrust_port")
    assert lin.A[lin.state_names.index("u"), thrust] > 0  # the lagged thrust pushes forward
    assert lin.longitudinal().state_names[5:] == lin.state_names[12:]
    assert lin.lateral(extra=False).state_names == ("v", "p", "r", "phi", "psi")


@pytest.mark.slow
def test_a_trim_result_is_linearized_in_the_air_it_was_trimmed_in():
    """docs/architecture.md: ``op = trim(..., env=env)``, then ``linearize(model, op)``: the wind of
    the trim, not calm air (which would leave a residual acceleration and false modes)."""
    import airshipsim as asim

    env = asim.Environment(wind=asim.SteadyWind([0.0, 3.0, 0.0]))
    model = asim.build_model("uett")
    op = asim.trim(model, airspeed=8.0, altitude=67.0, env=env)
    implied = asim.linearize(model, op)
    explicit = asim.linearize(model, op, env=env)
    np.testing.assert_array_equal(np.asarray(implied.A), np.asarray(explicit.A))
    assert np.max(np.abs(np.asarray(implied.z_dot0)[6:])) < 1e-9  # accelerations (not p_dot)
    calm = asim.linearize(model, op, env=asim.Environment())
    assert np.max(np.abs(np.asarray(calm.z_dot0)[6:])) > 1.0  # what the old default gave
