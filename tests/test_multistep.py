"""Adams-Bashforth 2 (``method="ab2"``): its steps, its order, the command line (its
divergence status: ``test_simulate.py``)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import airshipsim as asim
from airshipsim.core.dynamics import derivatives
from airshipsim.core.integrators import normalize_quaternion

INIT = asim.InitialState(
    position_n=[0, 0, -100.0], euler=[0.05, 0.15, 0.3], velocity_b=[3.0, 0.2, 0]
)


def _push(t, x, u):
    """A wrench driven by the inputs: u[0] a body-x force [N], u[1] a yaw moment [N m]."""
    return jnp.array([u[0], 0.0, 0.0, 0.0, 0.0, u[1]])


@pytest.fixture(scope="module")
def pushed():
    return asim.build_model(
        "spheroid",
        extra_forces=[asim.ExternalWrench(_push, name="push")],
        input_names=("thrust", "yaw_moment"),
    )


def test_steps_are_euler_then_adams_bashforth_2(pushed):
    """The first step is forward Euler, every later one ``x + dt (3/2 f_n - 1/2 f_{n-1})``
    with ``f_{n-1}`` taken with the previous step's input (an input change included),
    the quaternion renormalized after each: a Python loop over ``derivatives`` gives the
    same states (another compilation of the same arithmetic: 1e-12 relative)."""
    schedule = asim.InputSchedule([0.0, 0.05, 0.13], [[0.0, 0.0], [50.0, 0.0], [0.0, 10.0]])
    dt, n = 0.01, 23
    traj = asim.simulate(pushed, n * dt, dt, initial=INIT, inputs=schedule, method="ab2")
    f = jax.jit(lambda t, x, u: derivatives(t, x, u, pushed, asim.Environment()))
    x = INIT.to_state(pushed)
    f_prev = None
    for k in range(n):
        f_k = f(dt * k, x, schedule(dt * k))
        step = f_k if f_prev is None else 1.5 * f_k - 0.5 * f_prev
        x = normalize_quaternion(x + dt * step, pushed)
        f_prev = f_k
        np.testing.assert_allclose(traj.states[k + 1], x, rtol=1e-12, atol=1e-14)


def test_second_order_against_rk4(pushed):
    """Global error of a second-order method: halving the step quarters it (Hairer, Norsett
    & Wanner, Solving ODEs I, III.4). Over 4 s of a turning flight (16 m) under constant
    thrust and yaw moment, against RK4 at 1 ms (4e-13 m from RK4 at 0.5 ms), the ratio of
    the largest position errors per halving of 0.04 s is 4 within 3 % (measured 4.02 and
    4.01; the rest is the error's O(dt^3) term)."""
    u = np.array([40.0, 8.0])
    reference = asim.simulate(pushed, 4.0, 0.001, initial=INIT, inputs=u)
    errors = []
    for dt in (0.04, 0.02, 0.01):
        traj = asim.simulate(pushed, 4.0, dt, initial=INIT, inputs=u, method="ab2")
        every = round(dt / 0.001)
        errors.append(np.max(np.abs(traj.states[:, :3] - reference.states[::every, :3])))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert errors[-1] < 1e-3, errors  # measured 6.0e-4 m at 0.01 s
    np.testing.assert_allclose(ratios, 4.0, rtol=0.03)


def test_cli_simulates_with_ab2(tmp_path):
    """``--method ab2`` from the command line gives the states of ``simulate(method="ab2")``
    (the CSV's printed digits: 1e-9 relative; RK4's pitch differs from it by 6e-6 rad)."""
    import pandas as pd
    from typer.testing import CliRunner

    from airshipsim.apps.cli import app

    out = tmp_path / "run.csv"
    args = ["simulate", "spheroid", "--duration", "1", "--dt", "0.01", "--method", "ab2"]
    result = CliRunner().invoke(app, [*args, "--pitch-deg", "10", "--out", str(out)])
    assert result.exit_code == 0, result.output
    df = pd.read_csv(out)
    initial = asim.InitialState(position_n=[0.0, 0.0, -100.0], euler=[0.0, np.deg2rad(10.0), 0.0])
    traj = asim.simulate("spheroid", 1.0, 0.01, initial=initial, method="ab2")
    np.testing.assert_allclose(df["theta [rad]"], traj["theta"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(df["altitude [m]"], traj["altitude"], rtol=1e-9)
