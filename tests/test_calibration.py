"""Seed 000's calibrations by name (push, spin, wall), the fit CLI and the estimation report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.papers.cases.seed000_calibration import (
    WALL_GRID,
    calibrate,
    fit_push,
    quadratic_initial_speed,
    wall_problem,
)

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


def contact_m(k, c, record, dt=0.01):
    """Contact.m transcribed independently (NumPy): forward Euler at 0.01 s, drag C_D 0.125 on
    Vol^(2/3), its apparent mass (8/3)(b/2)^3, damping only while compressing; x at the video
    samples."""
    b = 0.965447154
    vol = np.pi * b**3 / 6
    m, a = 0.18 * vol + 0.1, 8 / 3 * (b / 2) ** 3
    x_wall = (50 / 12) / 3.28
    t = record.time
    n = int(round(t[-1] / dt))
    x, v, xs = 0.0, record["u"][0], [0.0]
    for _ in range(n):
        d = x + b / 2 - x_wall
        f = -0.5 * 1.225 * abs(v) * vol ** (2 / 3) * 0.125 * v
        if d > 0:
            f += -k * d - c * max(v, 0.0)
        x, v = x + dt * v, v + dt * f / (m + a)
        xs.append(x)
    return np.asarray(xs)[np.rint(t / dt).astype(int)]


@pytest.fixture(scope="module")
def wall_grid():
    return calibrate("seed000-wall", "grid")


def test_wall_grid_search_returns_the_papers_k_and_c_exactly(wall_grid):
    """docs/papers 000.3 R0-4: getKC.m's grid [5, 7]^2 step 0.05 with the Contact.m model
    (Euler 0.01 s, its apparent mass, calibration law) gives k = 5.95, c = 5.90 exactly. The
    library's cost (WallContact in the 6-DOF model, contact.k / contact.c as scenario
    parameters) equals the NumPy transcription at grid points to 1e-12 m^2 (rounding)."""
    result, grid = wall_grid
    assert grid.cost.shape == (41, 41)
    np.testing.assert_array_equal(result.estimate, [5.95, 5.90])
    _, record, _, _ = wall_problem()
    for i, j in ((19, 18), (0, 40), (33, 7)):
        k, c = WALL_GRID[i], WALL_GRID[j]
        ref = np.sum((contact_m(k, c, record) - record["north"]) ** 2)
        assert grid.cost[i, j] == pytest.approx(ref, abs=1e-12)


def test_wall_gradient_method_finds_the_same_optimum(wall_grid):
    """Least squares with JAX Jacobians from (6, 6): the continuous optimum lies in the grid
    cell of (5.95, 5.90) (nearest grid point, within half a step 0.025), with a cost no larger
    than the grid's best; the 95 % intervals contain it. Timings: bench/fit_wall.py."""
    result, _ = calibrate("seed000-wall", "gradient")
    grid_best, _ = wall_grid
    assert result.success
    nearest = WALL_GRID[np.abs(WALL_GRID[:, None] - result.estimate).argmin(axis=0)]
    np.testing.assert_array_equal(nearest, [5.95, 5.90])
    assert result.cost <= grid_best.cost
    lo, hi = result.interval.T
    assert np.all((lo < [5.95, 5.90]) & ([5.95, 5.90] < hi))


def test_push_drag_depends_on_the_initial_speed():
    """Drag.m starts from the quadratic's slope, 0.7741 m/s +- 0.028 (1 sigma, from the fit's
    residuals): C_D = 0.136 there, but C_D moves by about 2.6 per m/s of initial speed, so at
    0.770 m/s (the issue's "about 0.77", 0.15 sigma away) it is 0.125 +- 0.01. The interval
    conditional on the start (0.105-0.167) leaves this uncertainty out."""
    v0, se = quadratic_initial_speed("push-se")
    assert v0 == pytest.approx(0.7741, abs=1e-4) and 0.02 < se < 0.035
    at_077 = fit_push(initial_speed=0.770)
    assert abs(at_077.estimate[0] - 0.125) < 0.01
    slope = (fit_push().estimate[0] - at_077.estimate[0]) / (v0 - 0.770)
    assert 2.0 < slope < 3.2


def test_spin_grid_reproduces_the_fine_grid_optimum():
    """R0-2: the spin test's grid at 0.0025 steps gives T_max = 0.0425 N, C_nr = 0.020 with
    cost 0.58 (R0-2: 0.59) for the planar model integrated by Euler; the gradient fit lies
    off the grid at lower cost (0.50), 0.041 N and 0.019, and warns that the two are
    correlated (+0.95: a stronger thruster against stronger damping)."""
    with pytest.warns(UserWarning, match="correlated"):
        result, grid = calibrate("seed000-spin", "grid", as_coded=True)
    np.testing.assert_allclose(result.estimate, [0.0425, 0.020], atol=1e-12)
    assert result.cost == pytest.approx(0.59, abs=0.02)


DATA = Path(__file__).parents[1] / "src" / "airshipsim" / "data"  # the bundled records


def _cli(*args):
    return CliRunner().invoke(app, ["fit", *args], catch_exceptions=False)


def test_cli_bundled_push_as_json_and_report(tmp_path):
    """``airshipsim fit seed000-push --method grid --json --report DIR``: estimates, 95 %
    intervals and cost as JSON; the report's table, figures and numbers."""
    out = _cli("seed000-push", "--method", "grid", "--json", "--report", str(tmp_path))
    assert out.exit_code == 0, out.output
    doc = json.loads(out.output)
    name = "aerodynamics[0].parameters.drag_coefficient"
    assert doc["estimates"][name] == pytest.approx(0.135, abs=1e-12)  # grid step 0.0025
    lo, hi = doc["intervals_95"][name]
    assert lo < 0.135 < hi and doc["cost"] > 0
    for f in ("estimates.csv", "correlation.csv", "summary.json", "fit.png", "residuals.png",
              "cost.png"):  # fmt: skip
        assert (tmp_path / f).stat().st_size > 0


def test_cli_config_gives_the_bundled_fit(tmp_path):
    """examples/fit_seed000_push.toml (the bundled CSV through a column map with constants)
    gives the same C_D as ``fit_push`` to 1e-9."""
    from pathlib import Path

    src = Path(__file__).parents[1] / "examples" / "fit_seed000_push.toml"
    text = src.read_text().replace("../src/", str(src.parents[1] / "src") + "/")
    config = tmp_path / "push.toml"
    config.write_text(text.replace('json = "fit_seed000_push.json"', 'json = "out.json"'))
    out = _cli(str(config), "--json", "--allow", str(DATA))
    assert out.exit_code == 0, out.output
    doc = json.loads((tmp_path / "out.json").read_text())
    name = "aerodynamics[0].parameters.drag_coefficient"
    assert doc["estimates"][name] == pytest.approx(fit_push().estimate[0], abs=1e-9)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ('vehicle = "micro_sphere"\n', "[records]: at least one"),
        ('vehicle = "nope"\n[[records]]\nfile = "r.csv"\n', "vehicle"),
        ('vehicle = "micro_sphere"\nmethod = "newton"\n', "method: must be"),
        ('vehicle = "micro_sphere"\ncolour = 1\n', "colour: unknown key"),
        (
            'vehicle = "micro_sphere"\n[[records]]\nfile = "r.csv"\ncolumns = {north = "x"}\n'
            '[[parameters]]\npath = "mass"\n',
            "[records[0]] columns",
        ),
        (
            'vehicle = "micro_sphere"\n[[records]]\nfile = "r.csv"\ntime = "t"\n'
            'columns = {north = "x"}\nconstants = {east = 0, down = 0, phi = 0, theta = 0, '
            'psi = 0}\n[[parameters]]\npath = "aero.cd"\n',
            "parameters",
        ),
        (
            'vehicle = "micro_sphere"\n[[records]]\nfile = "r.csv"\ntime = "t"\n'
            'columns = {north = "x"}\nconstants = {east = 0, down = 0, phi = 0, theta = 0, '
            'psi = 0}\n[[parameters]]\npath = "aerodynamics[0].parameters.drag_coefficient"\n'
            "lower = 1.0\nupper = 0.5\n",
            "[parameters[0]] upper",
        ),
    ],
)
def test_cli_bad_configs_exit_2_naming_file_table_and_key(tmp_path, body, message):
    (tmp_path / "r.csv").write_text("t,x\n0,0\n0.1,0.1\n0.2,0.2\n")
    config = tmp_path / "bad.toml"
    config.write_text(body)
    out = CliRunner().invoke(app, ["fit", str(config)])
    assert out.exit_code == 2
    assert str(config) in out.output and message in out.output, out.output


@pytest.mark.parametrize("flag", ["--as-coded", "--library"])
def test_cli_calibration_flags_beside_a_config_are_refused(flag):
    """--as-coded/--library choose the paper code's or the library's model for the bundled
    calibrations; beside a configuration they are refused, not dropped without a word."""
    out = CliRunner().invoke(
        app, ["fit", str(Path(__file__).parents[1] / "examples" / "fit_seed000_push.toml"), flag]
    )
    assert out.exit_code == 2 and f"{flag} applies to the bundled calibrations only" in out.output


def test_cli_unknown_target_exits_2():
    out = CliRunner().invoke(app, ["fit", "seed000-nothing"])
    assert out.exit_code == 2 and "seed000-push" in out.output


def test_report_of_a_fit_without_its_problem_is_refused(tmp_path):
    import dataclasses

    from airshipsim.analysis.estimation_report import write_report

    result = fit_push()
    with pytest.raises(ValueError, match="carries no problem"):
        write_report(dataclasses.replace(result, problem=None), tmp_path)


def test_cli_config_with_a_contact_table_fits_contact_k_and_c(tmp_path):
    """A configuration with ``[contact]`` (sphere, one plane wall, calibration law) on the
    bundled wall CSV makes ``contact.k``, ``contact.c`` parameters: the same estimate as the
    Python API's wall problem (library physics: RK4, the preset's added mass) to 1e-9."""
    from pathlib import Path

    from airshipsim.papers.cases.seed000_calibration import WALL_DISTANCE, wall_record

    csv = Path(__file__).parents[1] / "src" / "airshipsim" / "data" / "seed000" / "wall.csv"
    config = tmp_path / "wall.toml"
    config.write_text(
        f"""vehicle = "micro_sphere"
channels = ["north"]
dt = 0.01
[environment]
density = 1.225
gravity = 0.0
[[records]]
file = "{csv}"
time = "video_time_s"
columns = {{ north = "x_ft" }}
units = {{ north = "ft" }}
constants = {{ east = 0.0, down = 0.0, phi = 0.0, theta = 0.0, psi = 0.0 }}
initial = {{ u = {float(wall_record()["u"][0])!r} }}
[[parameters]]
path = "contact.k"
lower = 5.0
upper = 7.0
[[parameters]]
path = "contact.c"
lower = 5.0
upper = 7.0
[contact]
k = 6.0
c = 6.0
law = "seed000_calibration"
radius = {0.5 * 0.965447154!r}
walls = [{{ point = [{WALL_DISTANCE!r}, 0.0, 0.0], normal = [-1.0, 0.0, 0.0] }}]
"""
    )
    out = _cli(str(config), "--json", "--allow", str(DATA))
    assert out.exit_code == 0, out.output
    doc = json.loads(out.output)
    reference, _ = calibrate("seed000-wall", "gradient", as_coded=False)
    got = [doc["estimates"]["contact.k"], doc["estimates"]["contact.c"]]
    np.testing.assert_allclose(got, reference.estimate, rtol=1e-9)
