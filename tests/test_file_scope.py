"""Files a scenario, sweep, fleet or fit file names (its vehicle, records, outputs) resolve in
its own folder or in a folder the user allowed (``--allow DIR``, ``allow=``): a file handed over
cannot make the simulator read or overwrite files elsewhere (issue [P] item 1)."""

from __future__ import annotations

import os

import pytest
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.config.fleet import load_scenario as load_fleet
from airshipsim.config.run import ScenarioError, load_scenario
from airshipsim.config.sweep import load_sweep
from airshipsim.paths import FileScope, OutsideScopeError
from airshipsim.vehicle import VehicleFileError, dump_vehicle, load_vehicle

runner = CliRunner()


@pytest.fixture
def folders(tmp_path):
    """``home`` (the file that names others), ``other`` (a sibling) and a vehicle in each."""
    home, other = tmp_path / "home", tmp_path / "other"
    home.mkdir()
    other.mkdir()
    text = dump_vehicle(load_vehicle("micro_sphere"))
    (home / "ship.toml").write_text(text)
    (other / "ship.toml").write_text(text)
    return home, other


def test_names_resolve_inside_the_folder_or_an_allowed_one(tmp_path, folders):
    home, other = folders
    scope = FileScope.of(home)
    assert scope.resolve("ship.toml") == (home / "ship.toml").resolve()
    assert scope.resolve("sub/../ship.toml") == (home / "ship.toml").resolve()
    for name in ("../other/ship.toml", str(other / "ship.toml"), "/etc/passwd", ".."):
        with pytest.raises(OutsideScopeError, match="outside the folder"):
            scope.resolve(name)
    wider = FileScope.of(home, allow=[other])
    assert wider.resolve("../other/ship.toml") == (other / "ship.toml").resolve()
    assert wider.moved_to(other).allowed == wider.allowed
    for bad in ("", None, 3, ["a"]):
        with pytest.raises(OutsideScopeError, match="must be a file name"):
            scope.resolve(bad)


def test_a_link_out_of_the_folder_is_refused(folders):
    """The name is resolved with links followed: a link inside pointing outside is outside."""
    home, other = folders
    os.symlink(other, home / "door")
    with pytest.raises(OutsideScopeError, match="outside"):
        FileScope.of(home).resolve("door/ship.toml")


def _scenario(home, vehicle="ship.toml", output='path = "run.csv"'):
    path = home / "s.toml"
    path.write_text(
        f'vehicle = "{vehicle}"\nduration = 0.1\n[initial]\naltitude = 10.0\n[output]\n{output}\n'
    )
    return path


@pytest.mark.parametrize(
    "output", ['path = "../other/run.csv"', 'plot = "../../../tmp/x.png"', 'path = "/tmp/x.csv"']
)
def test_scenario_outputs_stay_in_its_folder_unless_allowed(folders, output):
    home, other = folders
    with pytest.raises(ScenarioError, match=r"\[output\] (path|plot): .*outside the folder"):
        load_scenario(_scenario(home, output=output))
    if "other" in output:
        scenario = load_scenario(_scenario(home, output=output), allow=[other])
        assert scenario.outputs["path"] == (other / "run.csv").resolve()


def test_scenario_vehicle_stays_in_its_folder_unless_allowed(folders):
    home, other = folders
    path = _scenario(home, vehicle="../other/ship.toml")
    with pytest.raises(VehicleFileError, match="outside the folder"):
        load_scenario(path)
    assert load_scenario(path, allow=[other]).model.name == "micro_sphere"
    assert load_scenario(_scenario(home, vehicle="micro_sphere")).model.name == "micro_sphere"
    assert load_scenario(_scenario(home)).model.name == "micro_sphere"


def test_the_cli_refuses_with_one_line_and_allow_opens_a_folder(folders):
    home, other = folders
    path = _scenario(home, output='path = "../other/run.csv"')
    result = runner.invoke(app, ["simulate", str(path), "--no-progress"])
    assert result.exit_code == 2
    assert "outside the folder" in result.output and "--allow" in result.output
    assert len(result.output.strip().splitlines()) == 1
    assert not (other / "run.csv").exists()
    result = runner.invoke(app, ["simulate", str(path), "--no-progress", "--allow", str(other)])
    assert result.exit_code == 0, result.output
    assert (other / "run.csv").is_file()


def test_a_vehicle_table_file_may_lie_in_an_allowed_folder(folders):
    home, other = folders
    (other / "aero.csv").write_text("alpha_deg,CD\n0,0.1\n10,0.2\n")
    text = (home / "ship.toml").read_text() + (
        '\n[[aerodynamics]]\nmodel = "table"\nparameters = {file = "../other/aero.csv", '
        "reference_area = 1.0, reference_length = 1.0}\n"
    )
    (home / "ship.toml").write_text(text)
    with pytest.raises(VehicleFileError, match="outside the folder"):
        load_vehicle(home / "ship.toml")
    result = runner.invoke(app, ["check", str(home / "ship.toml")])
    assert result.exit_code == 2 and "outside the folder" in result.output
    result = runner.invoke(app, ["check", str(home / "ship.toml"), "--allow", str(other)])
    assert "outside" not in result.output


def test_a_sweep_names_its_scenario_file_inside_its_folder(folders):
    home, other = folders
    _scenario(other)
    sweep = home / "sweep.toml"
    sweep.write_text('[sweep]\nscenario = "../other/s.toml"\nruns = 1\n')
    with pytest.raises(ScenarioError, match=r"\[sweep\] scenario: .*outside the folder"):
        load_sweep(sweep)
    result = runner.invoke(app, ["sweep", str(sweep), "--no-progress"])
    assert result.exit_code == 2 and "outside the folder" in result.output


def test_a_fleet_names_its_vehicles_inside_its_folder(folders):
    home, other = folders
    path = home / "fleet.toml"
    path.write_text(
        '[run]\ndt = 0.1\nduration = 1.0\n[[fleet]]\nvehicle = "../other/ship.toml"\n'
        "positions = [[0.0, 0.0]]\nwaypoints = [[1.0, 0.0]]\n"
    )
    with pytest.raises(ScenarioError, match="outside the folder"):
        load_fleet(path)
    assert load_fleet(path, allow=[other]).vehicles == (str((other / "ship.toml").resolve()),)


def test_a_fit_names_its_records_and_outputs_inside_its_folder(folders):
    home, other = folders
    (other / "r.csv").write_text("t,x\n0,0\n0.1,0.1\n0.2,0.2\n")
    config = home / "fit.toml"
    body = (
        'vehicle = "micro_sphere"\n[[records]]\nfile = "{file}"\ntime = "t"\n'
        'columns = {{north = "x"}}\nconstants = {{east = 0, down = 0, phi = 0, theta = 0, '
        'psi = 0}}\n[[parameters]]\npath = "aerodynamics[0].parameters.drag_coefficient"\n'
        'lower = 0.1\nupper = 1.0\n[outputs]\njson = "{json}"\n'
    )
    for file, json, key in [("../other/r.csv", "fit.json", "file"), ("r.csv", "../x.json", "json")]:
        (home / "r.csv").write_text((other / "r.csv").read_text())
        config.write_text(body.format(file=file, json=json))
        result = runner.invoke(app, ["fit", str(config)])
        assert result.exit_code == 2, result.output
        assert f"{key}: " in result.output and "outside the folder" in result.output


def test_odd_names_and_preset_names_do_not_escape(folders):
    """A NUL byte is refused like any other bad name; a preset's name that, as a file, would
    leave the folder (a link) is the preset, never a file in the working directory."""
    home, other = folders
    with pytest.raises(OutsideScopeError, match="not a usable file name"):
        FileScope.of(home).resolve("a\0b")
    os.symlink(other / "ship.toml", home / "spheroid")
    assert load_vehicle("spheroid", base=home).name == "spheroid"


def test_a_jsbsim_aerodynamics_file_includes_only_files_beside_it(tmp_path):
    """``<aerodynamics file=...>`` in a vehicle's JSBSim file is confined like the file."""
    from airshipsim.vehicle.jsbsim_aero_xml import parse_aerodynamics
    from airshipsim.vehicle.jsbsim_xml import JSBSimFileError

    (tmp_path / "secret.xml").write_text("<aerodynamics/>")
    home = tmp_path / "home"
    home.mkdir()
    (home / "aero.xml").write_text('<aerodynamics file="../secret"/>')
    with pytest.raises(JSBSimFileError, match="outside the folder"):
        parse_aerodynamics(home / "aero.xml")
