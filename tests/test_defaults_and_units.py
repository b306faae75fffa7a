"""Defaults a new user meets and the units of what is printed and written (issue [P] items
12-14): the cruise airspeed derived from the vehicle, distinct mode names, units in the modes
table and the trajectory CSV, one vocabulary for trim unknowns and scenario inputs, and the
GUI's checks at the click."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import airshipsim as asim
from airshipsim.analysis import cruise_airspeed, modes, modes_table
from airshipsim.analysis.linear_model import LinearModel
from airshipsim.analysis.trim_report import CRUISE_FRACTION, cruise_search
from airshipsim.analysis.trim_variables import input_groups
from airshipsim.apps.cli import app
from airshipsim.apps.gui import forms
from airshipsim.apps.gui.cb_run import check_run
from airshipsim.apps.gui.cb_trim import trim_settings
from airshipsim.apps.gui.layout import table_style
from airshipsim.apps.gui.messages import guarded
from airshipsim.config.run import ScenarioError, load_scenario
from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment
from airshipsim.io.records import split_unit
from airshipsim.sim.units import channel_unit

runner = CliRunner()
SEA = Environment(atmosphere=ConstantDensityAtmosphere(1.225), gravity=ConstantGravity(9.8))


def test_the_cruise_search_finds_half_the_largest_airspeed():
    """A stand-in vehicle that trims below 13.8 m/s: the search returns half of it to 0.1 m/s
    (bisection to 1 % of the bracket, then rounding), and names a vehicle without a limit
    or without any trim."""
    tried = []

    def trims_at(v):
        tried.append(v)
        return v <= 13.8

    assert cruise_search(trims_at, "stand-in") == pytest.approx(CRUISE_FRACTION * 13.8, abs=0.1)
    assert len(tried) < 20
    with pytest.raises(ValueError, match="every airspeed up to 128 m/s"):
        cruise_search(lambda v: True, "free")
    with pytest.raises(ValueError, match="free2: no level trim at any airspeed"):
        cruise_search(lambda v: False, "free2")


@pytest.mark.slow
def test_uett_cruise_is_half_the_airspeed_its_thrust_limit_allows():
    """Independent: trims at 0.98 of twice the cruise airspeed and fails at 1.04 of it (the
    search's 1 % bisection and 0.1 m/s rounding, with margin); ``trim`` without an airspeed
    flies the cruise."""
    model = asim.build_model("uett")
    cruise = cruise_airspeed(model, SEA)
    v_max = cruise / CRUISE_FRACTION
    assert asim.trim(model, airspeed=0.98 * v_max, env=SEA, raise_on_failure=False).success
    assert not asim.trim(model, airspeed=1.04 * v_max, env=SEA, raise_on_failure=False).success
    op = asim.trim(model, env=SEA)
    speed = np.linalg.norm(op.x[7:10])
    assert speed == pytest.approx(cruise, rel=1e-9)


@pytest.mark.slow
def test_modes_uett_alone_uses_the_cruise_airspeed():
    result = runner.invoke(app, ["modes", "uett", "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "cruise airspeed" in result.output and "m/s" in result.output
    header = result.output.splitlines()[1]
    for column in ("real [1/s]", "imag [rad/s]", "damping_ratio [-]", "period [s]"):
        assert column in header
    result = runner.invoke(app, ["modes", "spheroid", "--no-progress"])
    assert result.exit_code == 1 and "no cruise airspeed" in result.output


def test_modes_sharing_a_name_are_told_apart_by_speed():
    """Two real modes both in the surge group (A = [[-1, 1], [0, -2]] over u and x)."""
    lin = LinearModel(np.array([[-1.0, 1.0], [0.0, -2.0]]), np.zeros((2, 1)),
                      state_names=("u", "x"), input_names=("f",))  # fmt: skip
    assert [m.name for m in modes(lin)] == ["surge (slow)", "surge (fast)"]


@pytest.mark.slow
def test_every_mc500_hover_mode_has_its_own_name():
    """Issue [P] item 14: six rows named 'position integrator (east)' before."""
    lin = asim.linearize("mc500", asim.trim("mc500", "hover", altitude=1000.0))
    found = modes(lin)
    names = [m.name for m in found]
    assert len(names) == len(set(names)), names
    assert sum(2 if m.oscillatory else 1 for m in found) == len(lin.state_names)


def test_modes_table_units_in_the_headers():
    lin = LinearModel(-np.eye(1), np.zeros((1, 1)), state_names=("u",), input_names=("f",))
    table = modes_table(modes(lin), participation=False, units=True)
    assert "time_constant [s]" in table.columns and "natural_frequency [rad/s]" in table.columns


@pytest.mark.parametrize(
    ("name", "unit"),
    [("north", "m"), ("q2", "-"), ("p", "rad/s"), ("theta", "rad"), ("dynamic_pressure", "Pa"),
     ("input_thrust_port", "N"), ("input_surface_top", "rad"), ("input_speed_fore", "rad/s"),
     ("actuator_thrust_port", "N"), ("air_fore", "kg"), ("aero_hull_X", "N"),
     ("buoyancy_M", "N m"), ("superpressure", "Pa"), ("cg_z", "m")],
)  # fmt: skip
def test_channel_units(name, unit):
    assert channel_unit(name) == unit


def test_trajectory_csv_headers_carry_units_and_compare_reads_them(tmp_path):
    """The CSV is written with ``name [unit]`` headers; ``compare`` replays it with the same
    vehicle to rounding (1e-9 m: the CSV holds 17 digits)."""
    traj = asim.simulate("spheroid", 2.0, 0.05, initial=asim.InitialState(velocity_b=(0.5, 0, 0)))
    path = traj.to_csv(tmp_path / "run.csv")
    header = list(pd.read_csv(path, nrows=0).columns)
    assert header[:4] == ["time [s]", "north [m]", "east [m]", "down [m]"]
    assert all(split_unit(h)[1] for h in header)
    assert split_unit("north [m]") == ("north", "m") and split_unit("x") == ("x", None)
    result = runner.invoke(app, ["compare", str(path), "spheroid", "--out",
                                 str(tmp_path / "c.json"), "--no-progress"])  # fmt: skip
    assert result.exit_code == 0, result.output
    north = next(line for line in result.output.splitlines() if line.startswith("north"))
    assert north.split()[1] == "m" and float(north.split()[2]) < 1e-9


def _scenario(tmp_path, inputs):
    path = tmp_path / "s.toml"
    path.write_text(
        'vehicle = "uett"\nduration = 1.0\n[environment]\ndensity = 1.225\ngravity = 9.8\n'
        '[initial]\ntrim = { kind = "level", airspeed = 8.3, altitude = 67.0 }\n'
        f"[inputs]\ntimes = [0.0]\n{inputs}\n"
    )
    return path


@pytest.mark.slow
def test_scenario_inputs_take_the_names_trim_solves_for(tmp_path):
    """``elevator = e`` sets each surface to ``e * gain`` (the gains ``trim`` uses): the
    trim's own elevator reproduces the trim's surface commands to 1e-12 rad."""
    model = asim.build_model("uett")
    op = asim.trim(model, airspeed=8.3, altitude=67.0, env=SEA)
    elevator = op.variables["elevator"]
    scenario = load_scenario(_scenario(tmp_path, f"elevator = [{elevator!r}]"))
    u = np.asarray(scenario.inputs.values[0])
    group = input_groups(model)["elevator"].members
    for name, gain in group.items():
        assert u[model.input_names.index(name)] == pytest.approx(gain * elevator, abs=1e-12)
    np.testing.assert_allclose(u, op.u, atol=1e-9)
    with pytest.raises(ScenarioError, match="give the group elevator or its inputs"):
        load_scenario(_scenario(tmp_path, "elevator = [0.1]\nsurface_port = [0.0]"))
    with pytest.raises(ScenarioError, match="the groups"):
        load_scenario(_scenario(tmp_path, "rudderr = [0.1]"))


def test_gui_checks_at_the_click_name_the_field_and_the_row():
    env = {"wind_n": "0", "wind_e": "0", "wind_d": "0"}
    init = {"altitude": "100", "speed": "0", "roll_deg": "0", "pitch_deg": "0",
            "heading_deg": "0"}  # fmt: skip
    run = {"duration": "10", "dt": "0.05", "method": "rk4"}
    with pytest.raises(forms.FormError, match="time step"):
        check_run(env, init, [], {**run, "dt": "abc"})
    table = [{"time": "0", "thrust": "1"}, {"time": "", "thrust": ""},
             {"time": "2", "thrust": "abc"}]  # fmt: skip
    with pytest.raises(forms.FormError, match="row 3") as info:
        check_run(env, init, table, run)
    assert info.value.row == 2
    marked = table_style(info.value.row)
    assert marked[0]["if"] == {"row_index": 2} and table_style() == marked[1:]
    kind, altitude, conditions = trim_settings(
        {
            "kind": "level",
            "airspeed": "",
            "altitude": "100",
            "gamma_deg": "0",
            "turn_rate_deg": "0",
        }  # fmt: skip
    )
    assert (kind, altitude, conditions) == ("level", 100.0, {"airspeed": None})


def test_a_failed_job_empties_its_progress_bar():
    sent = []

    @guarded(2, 1, job=True)
    def job(set_progress):
        set_progress(("1", "3"))
        raise forms.FormError("bad")

    out = job(sent.append)
    assert sent == [("1", "3"), ("0", "1")] and "bad" in str(out[1])
