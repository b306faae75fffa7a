"""Fleet scenario files, mission 2, the fleet plots and ``airshipsim fleet`` (issue [F])."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from PIL import Image
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.config.fleet import load_scenario, scenario_names
from airshipsim.config.tables import ScenarioError
from airshipsim.fleet.summary import contact_events, wall_depths
from airshipsim.papers.cases.seed000 import MISSION1_START, MISSION1_WAYPOINT, mission2

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

runner = CliRunner()

SMALL = """
[run]
duration = 6.0
dt = 0.01
[contact]
broad_phase = "neighbour_list"
[[walls]]
type = "segment"
a = [3.0, -5.0]
b = [3.0, 5.0]
[[walls]]
type = "box"
lo = [-1.0, 3.0, -1.0]
hi = [1.0, 4.0, 1.0]
[[fleet]]
vehicle = "micro_sphere"
positions = [[0.0, -1.0], [0.0, 1.0]]
waypoints_each = [[[5.0, -1.0]], [[0.5, 1.0]]]
"""


def test_bundled_scenarios_hold_the_papers_numbers():
    """seed000-mission1 is docs/papers 000.2 (start positions, waypoint (11, 2.5), hallway
    walls at y = 0 and 5, k, c) in NED (north = x, east = -y); mission 2's waypoints are
    linear in x from -1 to 21 m; room-1000 has 1,000 airships inside the room, none in an
    obstacle, all 2 m apart."""
    assert {"seed000-mission1", "seed000-mission2", "room-1000"} <= set(scenario_names())
    m1 = load_scenario("seed000-mission1")
    np.testing.assert_array_equal(m1.positions, [(x, -y) for x, y in MISSION1_START])
    for w in m1.waypoints:
        np.testing.assert_array_equal(w, [[MISSION1_WAYPOINT[0], -MISSION1_WAYPOINT[1]]])
    assert (m1.contact["k"], m1.contact["c"], m1.contact["law"]) == (5.95, 5.90, "seed000")
    m2 = load_scenario("seed000-mission2")
    np.testing.assert_allclose([w[0, 0] for w in m2.waypoints], np.linspace(-1.0, 21.0, 5))
    assert m2.waypoints[0][0, 1] == pytest.approx(-(5.0 - 0.4827))  # the code's comment
    room = load_scenario("room-1000")
    assert len(room.positions) == 1000 and room.contact["broad_phase"] == "neighbour_list"
    gaps = np.linalg.norm(room.positions[:, None] - room.positions[None], axis=2)
    assert gaps[np.triu_indices(1000, 1)].min() == pytest.approx(2.0)
    assert np.all((room.positions > 1.0) & (room.positions < [99.0, 67.0]))
    assert np.all(room.positions[:, 0] < 74.0 - 0.5)  # south of the pillars and the wall


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("duration = 6.0", "duration = -1.0", "[run] duration: must be > 0"),
        ('broad_phase = "neighbour_list"', "law = 'hertz'", "[contact] law: must be one of"),
        ("b = [3.0, 5.0]\n", "", "[walls[0]] b: missing"),
        ("lo = [-1.0, 3.0, -1.0]", "lo = [0, 0]", "[walls[1]] lo: must have shape"),
        ("waypoints_each", "waypoint_each", "[fleet[0]] waypoint_each: unknown key"),
        ('"micro_sphere"', '"nope"', "[fleet[0]] vehicle: no preset and no file"),
        ("[[0.5, 1.0]]]", "]", "[fleet[0]] waypoints_each: must be a list of 2"),
        ("[run]", "[wind]\nspeed = 3\n[run]", "[wind]: unknown table"),
        ("[run]", "[run", "not valid TOML"),
    ],
)
def test_bad_scenario_files_name_file_table_and_key(tmp_path, old, new, where):
    """Every error names the file, then the table and the key; the CLI exits 2 with it."""
    path = tmp_path / "bad.toml"
    assert old in SMALL
    path.write_text(SMALL.replace(old, new, 1))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value).startswith(f"{path}: ") and where in str(info.value)
    result = runner.invoke(app, ["fleet", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2 and where in " ".join(result.output.split())


def test_cli_runs_a_scenario_file_with_plots(tmp_path):
    """A two-airship file with a floor-plan wall and a box: Parquet per airship, summary.json
    (B2's waypoint is 1 m away: it arrives; B1's is behind the wall: it never does, null),
    and the plots (PNG) and the animation (a GIF of many frames)."""
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    out = tmp_path / "out"
    result = runner.invoke(app, ["fleet", str(path), "--out", str(out), "--plots"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["arrival_times"][0] is None and summary["arrival_times"][1] is not None
    assert set(summary) >= {"first_contact_time", "first_contact_x", "min_wall_clearance",
                            "contacts", "wall_contacts"}  # fmt: skip
    assert len(pd.read_parquet(out / "airship_2.parquet")) == 601
    for name in ("top_down.png", "speeds.png"):
        assert Image.open(out / name).format == "PNG"
    gif = Image.open(out / "fleet.gif")
    assert gif.format == "GIF" and gif.n_frames > 50


@pytest.fixture(scope="module")
def mission2_run():
    return mission2()


def test_mission2_b1_hits_the_top_wall_first(mission2_run):
    """R0-9: B1 (top lane, waypoint at the top wall less the radius) is the first airship to
    touch a wall, and the wall it touches is the top one (y = 5, east = -5)."""
    fleet, contacts = mission2_run
    assert fleet.status.ok
    touched = wall_depths(fleet, contacts.shapes, contacts.walls) > 0.0
    first = [int(np.argmax(col)) if col.any() else len(fleet.time) for col in touched.T]
    assert int(np.argmin(first)) == 0 and first[0] < len(fleet.time)
    assert -fleet["east"][first[0], 0] > 2.5  # in the top half: the top wall


def test_mission2_b4_and_b5_hardly_collide(mission2_run):
    """R0-9: B4 and B5 hardly collide: each is in airship contact for under 1 s of the 100 s
    (B2 and B3 for longer), never more than 1 cm deep (measured: B4 0.86 s, B5 0.56 s, 0.2 cm)."""
    fleet, contacts = mission2_run
    events = contact_events(fleet, contacts.shapes)
    dt = fleet.time[1] - fleet.time[0]
    time_in_contact = [dt * sum(any(i in p for p in e) for e in events) for i in range(5)]
    assert time_in_contact[3] < 1.0 and time_in_contact[4] < 1.0
    assert min(time_in_contact[1], time_in_contact[2]) > max(time_in_contact[3:])
    x, y = fleet["north"], -fleet["east"]
    r = float(contacts.shapes.radii[0, 0])
    for i in (3, 4):
        gaps = [np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j]) - 2 * r for j in range(5) if j != i]
        assert min(g.min() for g in gaps) > -0.01
