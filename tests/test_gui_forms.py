"""The GUI's form parsing and error handling, without a browser (fast).

Each form field goes to a public-API object; the tests check the objects against values
known independently of the GUI (the preset files' numbers, the MIL-F-8785C gust plateau,
degrees to radians) and that every bad value gives a message naming its field.
"""

from __future__ import annotations

import base64
import logging
import math
import socket

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.apps.gui import forms
from airshipsim.apps.gui.layout import ENV_FIELDS, RGBLIMP_COLUMNS
from airshipsim.apps.gui.messages import guarded

ENV = {k: (d if not isinstance(d, bool) else []) for k, (_, d) in ENV_FIELDS.items()}


@pytest.mark.parametrize(
    ("value", "kwargs", "message"),
    [
        ("abc", {}, "dt: 'abc' is not a number"),
        ("", {}, "dt: a number is required"),
        ("nan", {}, "dt: 'nan' is not a finite number"),
        ("0", {"low": 0.0, "low_open": True}, "dt: 0 is outside (0, inf]"),
        ("7", {"high": 5.0}, "dt: 7 is outside [-inf, 5]"),
    ],
)
def test_number_names_the_field_and_the_range(value, kwargs, message):
    with pytest.raises(forms.FormError) as err:
        forms.number(value, "dt", **kwargs)
    assert str(err.value) == message


def test_key_parameters_are_the_preset_file_values():
    # micro_sphere.toml: T_max = 0.045 N each, C_D = 0.125, C_nr = 0.023 (its [source]).
    rows = {
        r["parameter"]: r["value"] for r in forms.key_parameters(asim.load_vehicle("micro_sphere"))
    }
    assert rows["thrusters[0].max_thrust"] == 0.045
    assert rows["thrusters[1].max_thrust"] == 0.045
    assert rows["aerodynamics[0].parameters.drag_coefficient"] == 0.125
    assert rows["aerodynamics[0].parameters.yaw_damping_coefficient"] == 0.023


def test_edited_spec_applies_a_valid_edit_and_rejects_a_bad_one():
    from airshipsim.analysis.estimation import get_path

    text = forms.vehicle_text("micro_sphere", None, None)
    spec = forms.edited_spec(text, [{"parameter": "thrusters[0].max_thrust", "value": "0.05"}])
    assert get_path(spec, "thrusters[0].max_thrust") == 0.05
    assert get_path(spec, "thrusters[1].max_thrust") == 0.045
    with pytest.raises(forms.FormError, match="thrusters\\[0\\].max_thrust: 'x' is not a number"):
        forms.edited_spec(text, [{"parameter": "thrusters[0].max_thrust", "value": "x"}])
    sphere = forms.vehicle_text("spheroid", None, None)
    with pytest.raises(forms.FormError, match="volume"):
        forms.edited_spec(sphere, [{"parameter": "envelope.volume", "value": -5.0}])


def test_vehicle_text_needs_a_choice_and_rejects_a_bad_upload():
    with pytest.raises(forms.FormError, match="choose a preset or upload"):
        forms.vehicle_text(None, None, None)
    bad = _upload(b"name = [")
    text = forms.vehicle_text(None, bad, "broken.toml")
    with pytest.raises(forms.FormError, match="broken.toml"):
        forms.load_spec(text, source="broken.toml")


def test_environment_steady_wind_and_gust_plateau():
    env = forms.parse_environment({**ENV, "wind_n": "1", "wind_e": "-2"}, altitude=50, duration=5)
    v, a = env.wind(0.0, np.zeros(3))
    np.testing.assert_allclose(v, [1.0, -2.0, 0.0], atol=0)
    np.testing.assert_allclose(a, 0.0, atol=0)
    gusty = {
        **ENV,
        "gust": ["on"],
        "gust_amplitude": "3",
        "gust_length": "20",
        "gust_start_n": "10",
    }
    env = forms.parse_environment(gusty, altitude=50, duration=5)
    # MIL-F-8785C ramp: 0 before the front, V_m beyond the build-up length (north > 30 m).
    np.testing.assert_allclose(env.wind(0.0, np.array([5.0, 0, 0]))[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(env.wind(0.0, np.array([40.0, 0, 0]))[0], [0, 0, -3.0], atol=1e-12)
    with pytest.raises(forms.FormError, match="gust build-up length"):
        forms.parse_environment({**gusty, "gust_length": "0"}, altitude=50, duration=5)


def test_dryden_seed_gives_the_same_field_and_must_be_whole():
    f = {**ENV, "dryden": ["on"], "dryden_seed": "7"}
    one = forms.parse_environment(f, altitude=50, duration=5).wind
    two = forms.parse_environment(f, altitude=50, duration=5).wind
    p = np.array([3.0, 1.0, -50.0])
    np.testing.assert_array_equal(one(1.0, p)[0], two(1.0, p)[0])
    with pytest.raises(forms.FormError, match="turbulence seed: 1.5 is not a whole number"):
        forms.parse_environment({**f, "dryden_seed": "1.5"}, altitude=50, duration=5)


@pytest.mark.slow
def test_dryden_field_runs_along_the_initial_heading():
    """The MIL field is one-dimensional: sampled along north, a run heading east met a
    steady wind. It now varies along the heading given (the GUI passes the initial one)."""
    f = {**ENV, "dryden": ["on"], "dryden_seed": "7", "dryden_speed": "10"}
    east = forms.parse_environment(f, altitude=50, duration=30, heading_deg=90.0).wind
    along = np.array([east(0.0, np.array([0.0, e, -50.0]))[0] for e in np.linspace(0, 300, 61)])
    across = np.array([east(0.0, np.array([n, 0.0, -50.0]))[0] for n in np.linspace(0, 300, 61)])
    assert np.all(np.std(along, axis=0) > 0.1) and np.all(np.std(across, axis=0) < 1e-12)


def test_initial_state_converts_degrees_at_the_boundary():
    init = forms.parse_initial(
        {"altitude": "67", "speed": "8", "roll_deg": "0", "pitch_deg": "-3", "heading_deg": "90"}
    )
    assert init.position_n == (0.0, 0.0, -67.0)
    np.testing.assert_allclose(init.euler, [0.0, -math.pi / 60, math.pi / 2], rtol=1e-15)
    assert init.velocity_b == (8.0, 0.0, 0.0)
    with pytest.raises(forms.FormError, match=r"pitch \[deg\]: 95 is outside \[-90, 90\]"):
        forms.parse_initial(
            {"altitude": "1", "speed": "0", "roll_deg": "0", "pitch_deg": "95", "heading_deg": "0"}
        )


def test_input_table_is_held_between_rows():
    names = ("thrust_left", "thrust_right")
    rows = [
        {"time": "0", "thrust_left": "0.01", "thrust_right": "0.02"},
        {"time": "2", "thrust_left": "0.03", "thrust_right": ""},
    ]
    schedule = forms.parse_schedule(rows, names)
    np.testing.assert_allclose(schedule(1.9), [0.01, 0.02])
    np.testing.assert_allclose(schedule(2.0), [0.03, 0.0])
    assert forms.parse_schedule(rows, ()) is None
    with pytest.raises(forms.FormError, match="strictly increasing"):
        forms.parse_schedule([rows[1], rows[0]], names)
    with pytest.raises(forms.FormError, match="row 2: thrust_left: 'x' is not a number"):
        forms.parse_schedule([rows[0], {**rows[1], "thrust_left": "x"}], names)


def test_autopilot_gains_and_holds():
    model = asim.build_model("micro_sphere")
    names = model.input_names
    assert forms.parse_gains("thrust_left: 0.5, thrust_right", names, "f") == {
        "thrust_left": 0.5,
        "thrust_right": 1.0,
    }
    with pytest.raises(forms.FormError, match="no input 'rudder'"):
        forms.parse_gains("rudder: 1", names, "f")
    off = {"velocity": [], "heading": [], "altitude": []}
    assert forms.parse_autopilot(off, model, asim.Environment(), 0.05) is None
    on = {
        **off,
        "velocity": ["on"],
        "velocity_reference": "0.5",
        "velocity_kp": "0.1",
        "velocity_ki": "0",
        "velocity_kd": "0",
        "velocity_inputs": "thrust_left: 0.5, thrust_right: 0.5",
    }
    pilot = forms.parse_autopilot(on, model, asim.Environment(), 0.05)
    assert isinstance(pilot, asim.Autopilot) and len(pilot.controllers) == 1
    assert pilot.dt == 0.05
    # At rest the error is 0.5 m/s: kp 0.1 gives 0.05 N split 0.5/0.5 on the two thrusters.
    x0 = asim.InitialState().to_state(model)
    _, u = pilot.step(pilot.init(x0), 0.0, x0)
    np.testing.assert_allclose(u, [0.025, 0.025], rtol=1e-12)


def test_column_map_and_markers():
    cmap = forms.parse_column_map(RGBLIMP_COLUMNS, "", "ned", "", "60")
    assert cmap.columns["north"] == "p_1" and cmap.columns["input_thrust_right"] == "Fr_series"
    assert cmap.sample_rate == 60.0 and cmap.time is None
    with pytest.raises(forms.FormError, match="column map line 1"):
        forms.parse_column_map("north p_1", "", "ned", "", "60")
    with pytest.raises(forms.FormError, match="needs the position"):
        forms.parse_column_map("north = a", "", "ned", "", "60")
    markers = forms.parse_markers("a 0 0 0\nb 1 0 0\nc 0 1 0")
    assert markers.labels == ("a", "b", "c")
    with pytest.raises(forms.FormError, match="collinear"):
        forms.parse_markers("a 0 0 0\nb 1 0 0\nc 2 0 0")


def test_guarded_turns_errors_into_messages(caplog):
    @guarded(3, 1)
    def bad_value():
        raise forms.FormError("dt: 'abc' is not a number")

    @guarded(2, 0)
    def bug():
        raise KeyError("oops")

    out = bad_value()
    assert out[0] is out[2]  # both no_update
    assert out[1].children == "dt: 'abc' is not a number" and out[1].className == "error"
    with caplog.at_level(logging.ERROR, logger="airshipsim.apps.gui"):
        out = bug()
    assert out[0].children.startswith("internal error (KeyError")
    assert "unexpected error in bug" in caplog.text


def _upload(data: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def test_uploaded_vehicle_file_round_trips():
    text = asim.dump_vehicle(asim.load_vehicle("micro_sphere"))
    uploaded = forms.vehicle_text("spheroid", _upload(text.encode()), "mine.toml")
    assert uploaded == text  # the upload wins over the preset
    assert forms.load_spec(uploaded, source="mine.toml") == asim.load_vehicle("micro_sphere")


def test_uploaded_c3d_gives_the_poses_and_their_rates(tmp_path):
    """A marker constellation translating at 0.5 m/s north and turning at 0.2 rad/s: the
    record read from the upload has those poses (to 1e-6 m: C3D stores float32 millimetres,
    2.4e-7 m at 2 m) and the derived yaw rate (to 1e-4 rad/s: that rounding differentiated
    by the Savitzky-Golay filter)."""
    from airshipsim.apps.gui.cb_record import read_upload
    from airshipsim.io.c3d import write_c3d_markers

    body = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 0.6, 0], [0, -0.6, 0.2]])
    t = np.arange(301) / 100.0
    psi = 0.2 * t
    c, s = np.cos(psi), np.sin(psi)
    R = np.zeros((len(t), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    p = np.column_stack([0.5 * t, np.zeros_like(t), np.full_like(t, -2.0)])
    markers = p[:, None, :] + np.einsum("fij,kj->fki", R, body)
    write_c3d_markers(tmp_path / "turn.c3d", "abcd", markers, rate=100.0, frame="nwu")
    form = {"markers": "a 1 0 0\nb -1 0 0\nc 0 0.6 0\nd 0 -0.6 0.2", "frame": "nwu"}
    record = read_upload(_upload((tmp_path / "turn.c3d").read_bytes()), "turn.c3d", form)
    np.testing.assert_allclose(record["north"], p[:, 0], atol=1e-6)
    np.testing.assert_allclose(record["r"], 0.2, atol=1e-4)
    with pytest.raises(forms.FormError, match="must end in .csv or .c3d"):
        read_upload(_upload(b"x"), "flight.txt", form)


def test_gui_command_refuses_a_bad_or_busy_port():
    from typer.testing import CliRunner

    from airshipsim.apps.cli import app

    runner = CliRunner()
    result = runner.invoke(app, ["gui", "--port", "70000"])
    assert result.exit_code == 2
    assert "--port 70000: must be in 1..65535" in result.output
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        result = runner.invoke(app, ["gui", "--port", str(port)])
    assert result.exit_code == 2
    assert f"cannot serve on 127.0.0.1:{port}: Address already in use" in result.output
