"""Actuator lags and rate limits as extra states (issue [D])."""

import numpy as np
import pytest

import airshipsim as asim
from test_propulsion_files import PROPELLED

LAGGED = (
    PROPELLED
    + """
[actuators]
time_constants = { thrust_port = 0.5, elevator = 0.1 }
rate_limits = { elevator = 0.2 }
"""
)


@pytest.fixture(scope="module")
def model():
    return asim.build_model(asim.load_vehicle_text(LAGGED))


def test_actuator_states_join_the_layout(model):
    assert model.layout.names[-2:] == ("actuator_elevator", "actuator_thrust_port")
    assert model.n_states == 15


@pytest.mark.slow
def test_first_order_step_response(model):
    # a(t) = c (1 - exp(-t/tau)) for a step command c. RK4 with z = dt/tau = 0.02 errs by
    # z^5/120 per step (2.7e-11): 1e-8 relative bounds the accumulated error.
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("thrust_port")] = 20.0
    traj = asim.simulate(
        model, 3.0, 0.01, initial=asim.InitialState(position_n=[0, 0, -50.0]), inputs=u
    )
    a = traj["actuator_thrust_port"]
    np.testing.assert_allclose(a, 20.0 * (1.0 - np.exp(-traj.time / 0.5)), rtol=1e-8, atol=1e-12)
    # the thruster makes the lagged thrust, not the command
    np.testing.assert_allclose(
        np.hypot(traj["thruster_port_X"], traj["thruster_port_Z"]), a, rtol=1e-12, atol=1e-12
    )


@pytest.mark.slow
def test_rate_limit_is_respected(model):
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("elevator")] = 0.3
    traj = asim.simulate(
        model, 3.0, 0.01, initial=asim.InitialState(position_n=[0, 0, -50.0]), inputs=u
    )
    a = traj["actuator_elevator"]
    slope = np.diff(a) / np.diff(traj.time)
    assert np.max(slope) <= 0.2 + 1e-9
    # limited ramp 0.2 rad/s while (c - a)/tau > 0.2, i.e. until a = 0.3 - 0.02 = 0.28 (1.4 s)
    np.testing.assert_allclose(a[traj.time <= 1.3], 0.2 * traj.time[traj.time <= 1.3], atol=1e-9)
    assert a[-1] == pytest.approx(0.3, abs=1e-4)


def test_unknown_actuator_input_is_an_error():
    bad = LAGGED.replace("thrust_port = 0.5", "thrust_bow = 0.5")
    with pytest.raises(
        asim.SpecError, match=r"\[actuators\] time_constants.thrust_bow: no such input"
    ):
        asim.build_model(asim.load_vehicle_text(bad))
