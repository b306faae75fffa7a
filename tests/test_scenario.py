"""Scenario files: what they build (environment, initial state, schedule, controller) and the
messages that name file, table and key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.config.run import ScenarioError, load_scenario, run_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def write(tmp_path, text):
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


@pytest.mark.slow
def test_state_schedule_and_environment(tmp_path):
    path = write(
        tmp_path,
        """
vehicle = "micro_sphere"
duration = 2.0
dt = 0.01
[environment]
density = 1.225
gravity = 0.0
[initial]
position_n = [1.0, 2.0, -3.0]
euler_deg = [0.0, 0.0, 90.0]
velocity_b = [0.5, 0.0, 0.0]
[inputs]
times = [0.0, 1.0]
thrust_left = [0.0, 0.01]
""",
    )
    s = load_scenario(path)
    assert float(s.env.atmosphere.density) == 1.225
    assert float(s.env.gravity.g) == 0.0
    np.testing.assert_allclose(s.initial.to_state(s.model)[0:3], [1.0, 2.0, -3.0])
    left = s.model.input_names.index("thrust_left")
    np.testing.assert_allclose(np.asarray(s.inputs(0.5))[left], 0.0)
    np.testing.assert_allclose(np.asarray(s.inputs(1.5))[left], 0.01)
    traj = run_scenario(s)
    assert traj.status.ok and len(traj) == 201
    # gravity off, heading 90 deg: the sphere coasts east from (1, 2); the left thruster turns
    # it a little (measured 6e-5 m north over 2 s)
    assert traj["east"][-1] > 2.5 and traj["north"][-1] == pytest.approx(1.0, abs=1e-3)


@pytest.mark.slow
def test_holds_reach_their_reference(tmp_path):
    """A velocity hold on the micro_sphere's thruster pair brings u to 0.3 m/s (PI: no
    steady error; 1 % after 60 s, the loop's time constant is about 5 s)."""
    path = write(
        tmp_path,
        """
vehicle = "micro_sphere"
duration = 60.0
dt = 0.01
[environment]
density = 1.225
gravity = 0.0
[[controller]]
type = "velocity_hold"
inputs = ["thrust_left", "thrust_right"]
reference = 0.3
pid = { kp = 0.2, ki = 0.05, output_min = 0.0, output_max = 0.09 }
""",
    )
    traj = run_scenario(load_scenario(path))
    assert traj["u"][-1] == pytest.approx(0.3, rel=0.01)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('vehicle = "spheroid"\n', "missing key 'duration'"),
        ('vehicle = "spheroid"\nduration = -1.0\n', "s.toml.duration: must be > 0"),
        ('vehicle = "spheroid"\nduration = 1.0\nspeed = 3\n', "unknown keys ['speed']"),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[initial]\neuler_deg = [1.0]\n',
            "[initial].euler_deg: expected 3 numbers",
        ),
        (
            'vehicle = "micro_sphere"\nduration = 1.0\n[inputs]\ntimes = [0.0]\nrudder = [1.0]\n',
            "[inputs]: unknown inputs ['rudder']",
        ),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[[controller]]\ntype = "lqr"\n',
            "[[controller]] 1.type: must be one of",
        ),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[[controller]]\ntype = "velocity_hold"\n'
            "refrence = 1.0\n",
            "[[controller]] 1: unknown keys ['refrence']",
        ),
        ('vehicle = "spheroid"\nduration = 1.0\ncontroller = [1]\n', "1: must be a table"),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[[controller]]\ntype = "velocity_hold"\n'
            "pid = 3\n",
            "[[controller]] 1.pid: must be a table",
        ),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[environment]\n'
            "turbulence = { seed = 3.7, length = 100.0, altitude = 9.0 }\n",
            "turbulence.seed: must be an integer, got 3.7",
        ),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[environment]\n'
            'turbulence = { seed = 3, length = 100.0, altitude = 9.0, offset = "120" }\n',
            "turbulence.offset: must be a finite number",
        ),
        ('vehicle = "spheroid"\nduration = 1.0\n[environment]\nturbulence = 3\n', "must be"),
        (
            'vehicle = "micro_sphere"\nduration = 1.0\n[[controller]]\ntype = "velocity_hold"\n'
            'inputs = ["thrust_left"]\n',
            "[[controller]] 1: missing key 'reference'",
        ),
        (
            'vehicle = "spheroid"\nduration = 1.0\n[output]\nmovie = "a.mp4"\n',
            "[output]: unknown keys ['movie']",
        ),
        ("duration = 1.0\n", "'vehicle' must name a preset"),
        (
            'vehicle = "spheroid"\nduration = 1.0\n'
            '[initial]\ntrim = { kind = "hover", speed = 1 }\n',
            "[initial].trim: trim() got an unexpected keyword argument 'speed'",
        ),
    ],
)
def test_messages_name_the_table_and_key(tmp_path, text, message):
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, text))
    assert message in str(info.value)


def test_unknown_preset_is_the_vehicle_error(tmp_path):
    with pytest.raises(asim.VehicleFileError):
        load_scenario(write(tmp_path, 'vehicle = "no_such"\nduration = 1.0\n'))


def test_bundled_example_builds():
    """examples/uett_elevator.toml: trimmed start, turbulence, the pulse in the schedule."""
    s = load_scenario(EXAMPLES / "uett_elevator.toml")
    starboard = s.model.input_names.index("surface_starboard")
    assert float(s.inputs(2.0)[starboard]) == pytest.approx(0.178)
    assert float(s.initial.velocity_b[0]) == pytest.approx(8.3, rel=1e-3)


@pytest.mark.parametrize(
    "initial",
    [
        "altitude = 5.0\nposition_n = [0.0, 0.0, -5.0]",
        'euler_deg = [0.0, 0.0, 0.0]\ntrim = { kind = "level" }',
    ],
)
def test_ambiguous_initial_tables_are_refused(tmp_path, initial):
    """A state given twice (altitude and position_n) or a trim beside state keys is an error,
    in scenario files as in sweeps (one reader, ``scenario._initial``)."""
    with pytest.raises(ScenarioError, match="not both"):
        load_scenario(
            write(tmp_path, f'vehicle = "spheroid"\nduration = 1.0\n[initial]\n{initial}\n')
        )
