"""``airshipsim sweep``: the bundled example by name, JSON output, resume, bad files exit 2
with a message naming the file, the table and the key."""

import json

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.scale import read_results

runner = CliRunner()

SMALL = """
[scenario]
vehicle = "spheroid"
duration = 1.0
dt = 0.1
[scenario.initial]
position_n = [0.0, 0.0, -100.0]
[sweep]
runs = 6
seed = 3
chunk_size = 4
metrics = ["final:altitude", "max:u"]
[[dispersion]]
path = "initial.velocity_b[0]"
distribution = "uniform"
low = 1.0
high = 2.0
"""


@pytest.mark.slow
def test_bundled_example_by_name_prints_json(tmp_path):
    out = tmp_path / "mc"
    args = ["sweep", "uett-dispersion", "--runs", "4", "--json", "--out", str(out)]
    result = runner.invoke(app, [*args, "--no-progress"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["out"] == str(out) and summary["runs"] == 4
    stats = summary["statistics"]["final_altitude"]
    assert stats["count"] == 4 and stats["q05"] <= stats["q50"] <= stats["q95"]
    table = pd.read_parquet(out / "chunk-00000.parquet")
    assert "vehicle.mass_properties.mass" in table and table["run"].tolist() == [0, 1, 2, 3]


@pytest.mark.slow
def test_sweep_file_resumes(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    out = tmp_path / "res"
    first = runner.invoke(app, ["sweep", str(path), "--out", str(out), "--json"])
    assert first.exit_code == 0, first.output
    (out / "chunk-00001.parquet").unlink()
    again = runner.invoke(app, ["sweep", str(path), "--out", str(out), "--json"])
    summary = json.loads(again.stdout)
    assert summary["chunks_resumed"] == 1 and summary["chunks_completed"] == 1
    assert summary["runs"] == 6


@pytest.mark.parametrize(
    "edit, where",
    [
        (("[sweep]", "[sweep]\nbogus = 1"), "[sweep] bogus: unknown key"),
        (('distribution = "uniform"', 'distribution = "cauchy"'), "[dispersion 0] distribution"),
        (("low = 1.0", "low = 3.0"), "[dispersion 0]: uniform: Uniform: high 2.0 must exceed"),
        (('path = "initial.velocity_b[0]"', 'path = "vehicle.nope"'), "no 'nope'"),
        (('metrics = ["final:altitude", "max:u"]', 'metrics = ["max"]'), "[sweep] metrics"),
        (("duration = 1.0", "duration = -1.0"), "[scenario]: duration must be"),
        (("[scenario.initial]", "[scenario.inital]"), "[scenario] inital: unknown key"),
        (
            (
                "[scenario.initial]",
                "[scenario.environment]\ngust = { amplitude = 1.0 }\n[scenario.initial]",
            ),
            "[scenario.environment] gust: a discrete gust is not available in sweeps",
        ),
        (
            ("[sweep]", "[scenario.inputs]\ntimes = [0.0, 1.0]\n[sweep]"),
            "[scenario.inputs] times: a sweep's inputs are constants",
        ),
        (("[sweep]", "[scenario.inputs]\nrudder = 1.0\n[sweep]"), "[scenario.inputs] rudder"),
        (
            ("[sweep]", "[scenario.environment.turbulence]\nseed = 1\naltitude = 9.0\n[sweep]"),
            "[scenario.environment.turbulence] length: missing",
        ),
        (
            ("[sweep]", "[scenario.environment]\nturbulence = {}\n[sweep]"),
            "[scenario.environment.turbulence] seed: missing",
        ),
        (
            (
                "[sweep]",
                "[scenario.environment.turbulence]\nseed = 3.7\nlength = 1.0\n"
                "altitude = 9.0\n[sweep]",
            ),
            "turbulence] seed: must be an int, got 3.7",
        ),
        (
            (
                "[sweep]",
                "[scenario.environment.turbulence]\nseed = 3\nlength = 100.0\n"
                "altitude = 9.0\noffset = nan\n[sweep]",
            ),
            "turbulence] offset: must be finite",
        ),
        (
            ("[sweep]", "[scenario.environment]\nturbulence = {w20 = 3.0}\n[sweep]"),
            "turbulence] w20: not available in sweeps",
        ),
        (("[sweep]", '[sweep]\nscenario = "run.toml"'), "[sweep] scenario: give a [scenario]"),
        (("[scenario.initial]", "[scenario.initial]\naltitude = 5.0"), "altitude or position_n"),
        (("[scenario.initial]", "[scenario.initial]\ntrim = {}"), "a trim or a state, not both"),
        (("position_n = [0.0, 0.0, -100.0]", "trim = 1"), "[initial].trim: must be a table"),
        (("[scenario]\n", 'name = "x"\n[scenario]\n'), "name: unknown top-level key"),
        (("[sweep]", "[extra]\na = 1\n[sweep]"), "[extra]: unknown table"),
        (
            (
                "[[dispersion]]",
                '[[grid]]\npath = "initial.nowhere"\nvalues = [1.0]\n[[dispersion]]',
            ),
            "[grid 0] path: ",
        ),
        (("initial.velocity_b[0]", "vehicle.nowhere"), "[dispersion 0] path: "),
    ],
)
def test_bad_sweep_files_exit_2_naming_table_and_key(tmp_path, edit, where):
    path = tmp_path / "bad.toml"
    path.write_text(SMALL.replace(*edit))
    result = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert str(path) in result.output and where in result.output, result.output


def test_a_dispersion_the_model_ignores_exits_2_with_a_hint(tmp_path):
    """The UETT's [mass_properties] holds the totals: its helium mass changes no model."""
    path = tmp_path / "helium.toml"
    text = SMALL.replace('"spheroid"', '"uett"').replace(
        "initial.velocity_b[0]", "vehicle.envelope.gas_mass"
    )
    path.write_text(text.replace("low = 1.0", "low = 3.8").replace("high = 2.0", "high = 3.9"))
    result = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert "'vehicle.envelope.gas_mass': the built model is the same" in result.output
    assert "disperse vehicle.mass_properties.mass" in result.output


TRIMMED = """
[scenario]
vehicle = "uett"
duration = 2.0
dt = 0.05
[scenario.initial]
trim = { kind = "level", airspeed = 8.3, altitude = 67.0, each_run = true }
[scenario.environment]
density = 1.225
gravity = 9.8
[sweep]
metrics = ["final:altitude", "mean:u"]
[[grid]]
path = "trim.airspeed"
values = [6.0, 8.3]
[[grid]]
path = "vehicle.mass_properties.mass"
values = [27.9, 28.1]
"""


@pytest.mark.slow
def test_each_run_trims_fly_level_from_a_file(tmp_path):
    """trim = {..., each_run = true}: every run starts from its own trim (Scenario.trim), so
    each speed and mass holds 67 m (an equilibrium of the same right-hand side)."""
    path = tmp_path / "trimmed.toml"
    path.write_text(TRIMMED)
    out = tmp_path / "o"
    result = runner.invoke(app, ["sweep", str(path), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    table = read_results(out)
    assert len(table) == 4 and table["ok"].all()
    np.testing.assert_allclose(table["final_altitude"], 67.0, atol=1e-6)


@pytest.mark.parametrize(
    "edit, where",
    [
        (("each_run = true", 'each_run = "yes"'), "each_run must be true or false"),
        (("each_run = true", "each_run = true, tol = 1e-6"), "trim.tol: not available"),
        (("[scenario.environment]", "[scenario.inputs]\nthrust_port = 5.0\n[scenario.environment]"),
         "the runs fly their own trims' inputs"),
        (("airspeed = 8.3,", "airspeed = 60.0,"), "[scenario.initial] trim: trim failed"),
        (('path = "trim.airspeed"', 'path = "inputs[4]"'), "the runs start from their trims"),
        (('kind = "level"', 'kind = "lvl"'), "[scenario.initial] trim: TrimSetup.kind must be"),
    ],
)  # fmt: skip
def test_bad_each_run_trims_exit_2(tmp_path, edit, where):
    path = tmp_path / "bad.toml"
    path.write_text(TRIMMED.replace(*edit))
    result = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert where in result.output, result.output


def test_unknown_sweep_name_exits_2(tmp_path):
    result = runner.invoke(app, ["sweep", "no-such-sweep"])
    assert result.exit_code == 2 and "uett-dispersion" in result.output
    assert "[]" not in result.output  # a file-level error has no empty table name


RUN = """
vehicle = "micro_sphere"
duration = 6.0
dt = 0.01
save_every = 10
[environment]
density = 1.225
gravity = 0.0
wind = [0.05, 0.0, 0.0]
[initial]
position_n = [1.0, 2.0, -3.0]
euler_deg = [0.0, 0.0, 90.0]
velocity_b = [0.5, 0.0, 0.0]
[output]
path = "run.parquet"
"""
SWEEP_OF_FILE = """
[sweep]
scenario = "run.toml"
runs = 2
metrics = ["final:north", "final:east", "final:u", "final:psi"]
"""


@pytest.mark.slow
@pytest.mark.parametrize(
    "extra",
    [
        "[inputs]\nthrust_left = 0.01\n",
        '[[controller]]\ntype = "velocity_hold"\ninputs = ["thrust_left", "thrust_right"]\n'
        "reference = 0.3\npid = { kp = 0.2, ki = 0.05, output_min = 0.0, output_max = 0.09 }\n",
        "[inputs]\nthrust_left = 0.01\n[environment.turbulence]\nseed = 3\nlength = 500.0\n"
        'altitude = 20.0\nseverity = "moderate"\nheading_deg = 30.0\noffset = 120.0\n',
    ],
    ids=["constant_inputs", "velocity_hold", "turbulence"],
)
def test_a_sweep_of_a_scenario_file_flies_what_simulate_flies(tmp_path, extra):
    """``[sweep] scenario = FILE`` takes the scenario-file format of ``airshipsim simulate``:
    every run of an undispersed sweep ends where ``run_scenario`` of the same file ends (the
    same RK4 steps, batched: 1e-9, rounding), with constant inputs, with a PID hold, and in
    turbulence placed by heading and offset (the same field both ways)."""
    from airshipsim.config.run import load_scenario, run_scenario
    from airshipsim.config.sweep import load_sweep
    from airshipsim.scale import run_sweep

    (tmp_path / "run.toml").write_text(RUN + extra)
    (tmp_path / "mc.toml").write_text(SWEEP_OF_FILE)
    result = run_sweep(load_sweep(tmp_path / "mc.toml"), tmp_path / "out")
    traj = run_scenario(load_scenario(tmp_path / "run.toml"))
    assert result.ok and len(result.table) == 2
    for channel in ("north", "east", "u", "psi"):
        np.testing.assert_allclose(result.table[f"final_{channel}"], traj[channel][-1], atol=1e-9)
    assert traj["east"][-1] > 3.0  # it flew: heading east from (1, 2)
    if "turbulence" in extra:  # the same field, placed the same way, and not calm
        swept = load_sweep(tmp_path / "mc.toml").scenario.environment.turbulence.build()
        simulated = load_scenario(tmp_path / "run.toml").env.wind.winds[1]
        np.testing.assert_allclose(swept.origin, simulated.origin, rtol=1e-15)
        np.testing.assert_allclose(swept.origin[:2], [-120 * 0.8660254037844387, -60.0])
        np.testing.assert_array_equal(swept.components, simulated.components)
        assert float(np.std(swept.components)) > 0.1


def test_a_referenced_scenario_file_keeps_its_own_folder_and_names(tmp_path):
    """A vehicle file named in a referenced scenario file is found beside that file (not
    beside the sweep), and errors in it name that file and its own tables."""
    from airshipsim.config.sweep import load_sweep
    from airshipsim.config.tables import ScenarioError

    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "ship.toml").write_text((asim_presets() / "micro_sphere.toml").read_text())
    (sub / "run.toml").write_text(RUN.replace('"micro_sphere"', '"ship.toml"'))
    (tmp_path / "mc.toml").write_text(SWEEP_OF_FILE.replace("run.toml", "sub/run.toml"))
    assert load_sweep(tmp_path / "mc.toml").scenario.vehicle.name == "micro_sphere"
    (sub / "run.toml").write_text(RUN.replace("gravity = 0.0", "gravity = 0.0\nwindd = 1"))
    with pytest.raises(ScenarioError) as info:
        load_sweep(tmp_path / "mc.toml")
    assert str(info.value).startswith(f"{sub / 'run.toml'}: [environment] windd: unknown key")


def test_sweep_refuses_what_would_mislead_a_velocity_hold(tmp_path):
    """A velocity hold measures airspeed in the environment it was built with: dispersing
    the wind under it is refused; a missing key is named once (no doubled prefix)."""
    from airshipsim.config.sweep import load_sweep
    from airshipsim.config.tables import ScenarioError

    hold = (
        '[[controller]]\ntype = "velocity_hold"\ninputs = ["thrust_left", "thrust_right"]\n'
        "reference = 0.3\n"
    )
    (tmp_path / "run.toml").write_text(RUN + hold)
    grid = '[[grid]]\npath = "environment.wind[0]"\nvalues = [0.0, 0.2]\n'
    (tmp_path / "mc.toml").write_text(SWEEP_OF_FILE + grid)
    with pytest.raises(ScenarioError, match="measures in the nominal environment"):
        load_sweep(tmp_path / "mc.toml")
    (tmp_path / "run.toml").write_text(RUN.replace("duration = 6.0\n", ""))
    (tmp_path / "mc.toml").write_text(SWEEP_OF_FILE)
    with pytest.raises(ScenarioError) as info:
        load_sweep(tmp_path / "mc.toml")
    assert str(info.value) == f"{tmp_path / 'run.toml'}: [top level] duration: missing"


def asim_presets():
    from importlib import resources

    return resources.files("airshipsim") / "presets"
