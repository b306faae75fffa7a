"""Every ``airshipsim`` command end to end in a subprocess on a preset, and a clean failure
(exit code != 0, one readable ``airshipsim: error:`` line, no traceback) on bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
UETT = ["--airspeed", "8.3", "--altitude", "67", "--density", "1.225", "--gravity", "9.8"]


def airshipsim(*args, cwd=None, timeout=600):
    """Run ``python -m airshipsim.apps.cli ARGS``; returns the CompletedProcess."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    code = "from airshipsim.apps.cli import main; main()"
    return subprocess.run(
        [sys.executable, "-c", code, *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=timeout,
    )


def clean_failure(result, message):
    """Exit != 0, the message on stderr as one error line, no traceback."""
    assert result.returncode != 0, result.stdout
    errors = [line for line in result.stderr.splitlines() if line.startswith("airshipsim: error:")]
    assert len(errors) == 1, result.stderr
    assert message in errors[0], errors[0]
    assert "Traceback" not in result.stderr


@pytest.mark.slow
def test_trim_linearize_and_modes(tmp_path):
    """The CLI gives what the library computes: the trim of cases.seed002 (8.3 m/s, seed
    002's air) to the solver tolerance, and the modes table with every mode of the paper
    named (tests/test_uett_modes.py); linearize on the sphere at rest."""
    from airshipsim.papers.cases.seed002 import uett_operating_point

    out = tmp_path / "trim.json"
    result = airshipsim("trim", "uett", *UETT, "--out", out, "--no-progress")
    assert result.returncode == 0, result.stderr
    _, _, op = uett_operating_point()
    data = json.loads(out.read_text())
    assert data["variables"]["theta"] == pytest.approx(op.variables["theta"], abs=1e-9)
    assert data["residual_norm"] < 1e-9
    lin = tmp_path / "lin.json"
    # seed 000's sphere at rest in its planar air: hover needs no input; the linearization at
    # rest has the analytic rows u_dot = w_dot = 0 (no force at zero speed; 1e-12 rounding)
    result = airshipsim(
        "linearize",
        "micro_sphere",
        "--kind",
        "hover",
        "--density",
        "1.225",
        "--gravity",
        "0",
        "--subsystem",
        "longitudinal",
        "--out",
        lin,
        "--no-progress",
    )
    assert result.returncode == 0, result.stderr
    lm = json.loads(lin.read_text())
    A = np.asarray(lm["A"])
    n = len(lm["state_names"])
    assert A.shape == (n, n) and "theta" in lm["state_names"]
    for state in ("u", "w"):
        np.testing.assert_allclose(A[lm["state_names"].index(state)], 0.0, atol=1e-12)
    csv, png = tmp_path / "modes.csv", tmp_path / "modes.png"
    result = airshipsim("modes", "uett", *UETT, "--out", csv, "--plot", png, "--no-progress")
    assert result.returncode == 0, result.stderr
    names = set(pd.read_csv(csv)["name"])
    assert {"surge", "heave", "pitch pendulum", "roll pendulum", "yaw subsidence"} <= names
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_impossible_trim_fails_with_the_trim_error():
    """50 m/s is beyond the UETT's two 15 N thrusters: the TrimError names the limit."""
    result = airshipsim("trim", "uett", "--airspeed", "50", "--density", "1.225", "--no-progress")
    clean_failure(result, "no trim for level flight at 50 m/s")
    assert result.returncode == 1


@pytest.mark.slow
def test_scenario_file_and_compare_round_trip(tmp_path):
    """A scenario (state, air, outputs) runs and writes what it declares; its CSV,
    replayed by ``compare`` with the same vehicle and air, agrees to the CSV's round trip
    (1e-9 m, rad: far below the 0.1 m / 5 deg thresholds), and in thinner air the sinking
    spheroid parts from it (18 % less buoyancy: metres in 3 s)."""
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        'vehicle = "spheroid"\nduration = 3.0\ndt = 0.01\n'
        "[environment]\ndensity = 1.225\nwind = [0.0, 0.0, 0.0]\n"
        "[initial]\naltitude = 50.0\neuler_deg = [3.0, 5.0, 0.0]\nvelocity_b = [1.0, 0.0, 0.0]\n"
        '[output]\npath = "run.csv"\nplot = "run.png"\nview = "view.png"\ngif = "run.gif"\n'
        'html = "run.html"\n'
    )
    result = airshipsim("simulate", scenario, "--no-progress")
    assert result.returncode == 0, result.stderr
    for name in ("run.csv", "run.png", "view.png", "run.gif", "run.html"):
        assert (tmp_path / name).stat().st_size > 0, name
    df = pd.read_csv(tmp_path / "run.csv")  # headers "name [unit]"
    assert len(df) == 301 and df["altitude [m]"].iloc[0] == pytest.approx(50.0)
    assert df["theta [rad]"].iloc[0] == pytest.approx(np.radians(5.0), rel=1e-12)
    assert (tmp_path / "run.gif").read_bytes()[:3] == b"GIF"
    same, thin = tmp_path / "same.json", tmp_path / "thin.json"
    result = airshipsim(
        "compare",
        tmp_path / "run.csv",
        "spheroid",
        "--density",
        "1.225",
        "--out",
        same,
        "--plot",
        tmp_path / "overlay.png",
        "--no-progress",
    )
    assert result.returncode == 0, result.stderr
    channels = json.loads(same.read_text())["channels"]
    assert max(channels[c]["max_error"] for c in ("north", "down", "theta", "phi")) < 1e-9
    assert (tmp_path / "overlay.png").stat().st_size > 0
    result = airshipsim(
        "compare",
        tmp_path / "run.csv",
        "spheroid",
        "--density",
        "1.0",
        "--out",
        thin,
        "--no-progress",
    )
    assert result.returncode == 0, result.stderr
    assert json.loads(thin.read_text())["channels"]["down"]["max_error"] > 1.0


@pytest.mark.slow
def test_vehicle_form_of_simulate_still_works(tmp_path):
    out = tmp_path / "run.parquet"
    result = airshipsim("simulate", "spheroid", "--duration", "1", "--out", out, "--no-progress")
    assert result.returncode == 0, result.stderr
    assert len(pd.read_parquet(out)) == 101


@pytest.mark.slow
def test_bench_prints_steps_per_second(tmp_path):
    out = tmp_path / "bench.json"
    result = airshipsim("bench", "spheroid", "--duration", "1", "--repeats", "2", "--out", out)
    assert result.returncode == 0, result.stderr
    data = json.loads(out.read_text())
    assert data["steps"] == 100 and data["steps_per_s"] > 0
    assert "steps/s" in result.stdout
    assert result.stdout.startswith("spheroid:")  # the progress bar is on stderr
    # 5 steps (not a multiple of the 10 between samples) run too
    assert airshipsim("bench", "--duration", "0.05", "--repeats", "1").returncode == 0


@pytest.mark.slow
def test_report_single_section_and_list(tmp_path):
    out = tmp_path / "r" / "report.html"
    result = airshipsim("report", "--only", "seed001-velocity-hold", "--out", out)
    assert result.returncode == 0, result.stderr
    assert 'id="seed001-velocity-hold"' in out.read_text()
    listing = airshipsim("report", "--list")
    assert "seed003-manoeuvre" in listing.stdout


@pytest.mark.slow
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["trim", "no_such_preset"], "no_such_preset"),
        (["modes", "uett", "--kind", "sideways", "--airspeed", "8"], "--kind sideways"),
        (["simulate", "missing.toml"], "missing.toml: cannot read: No such file"),
        (["simulate", "bad.toml"], "bad.toml: not valid TOML"),
        (["simulate", "unknown.toml"], "[environment]: unknown keys ['windd']"),
        (["compare", "missing.csv", "spheroid"], "missing.csv: no such file"),
        (["report", "--only", "seed999"], "--only seed999: no such section"),
        (["bench", "spheroid", "--repeats", "0"], "--repeats 0: must be at least 1"),
        (["linearize", "uett", "--airspeed", "8", "--subsystem", "x"], "--subsystem x"),
    ],
)
def test_bad_input_fails_cleanly(args, message, tmp_path):
    (tmp_path / "bad.toml").write_text('vehicle = "uett"\nduration = [\n')
    (tmp_path / "unknown.toml").write_text(
        'vehicle = "spheroid"\nduration = 1.0\n[environment]\nwindd = [1.0, 0.0, 0.0]\n'
    )
    quiet = ["--no-progress"] if args[0] in ("trim", "modes", "linearize", "simulate") else []
    clean_failure(airshipsim(*args, *quiet, cwd=tmp_path), message)


@pytest.mark.slow
def test_run_options_beside_a_scenario_file_are_refused(tmp_path):
    """A scenario file sets its own duration, step, state and air: --duration or --wind next
    to it is named and nothing runs, rather than dropped without a word."""
    scenario = tmp_path / "s.toml"
    scenario.write_text('vehicle = "spheroid"\nduration = 1.0\n[output]\npath = "run.csv"\n')
    result = airshipsim("simulate", scenario, "--duration", "0.5", "--wind", "3", "0", "0")
    assert result.returncode == 2
    assert "--duration, --wind:" in result.stderr and "is a scenario file" in result.stderr
    assert not (tmp_path / "run.csv").exists()


BAD_SCENARIO = 'vehicle = "spheroid"\nduration = 1.0\n'


@pytest.mark.slow
@pytest.mark.parametrize(
    "args, files, code, message",
    [
        (["simulate", "spheroid", "--duration", "1", "--out", "{tmp}/dir.csv"], {"dir.csv/x": ""},
         2, "dir.csv: is a folder"),
        (["simulate", "spheroid", "--duration", "1", "--altitude", "nan"], {}, 2,
         "--altitude nan: must be a finite number"),
        (["simulate", "spheroid", "--duration", "2", "--speed", "1e6", "--out", "{tmp}/d.csv"],
         {}, 1, "airshipsim: error: spheroid: diverged"),
        (["trim", "uett", "--airspeed", "8.3", "--altitude", "nan"], {}, 2,
         "--altitude nan: must be a finite number"),
        (["trim", "uett", "--airspeed", "8.3", "--gravity", "-9.8"], {}, 2,
         "--gravity -9.8: must be a number >= 0"),
        (["simulate", "{tmp}/s.toml"], {"s.toml": BAD_SCENARIO + "save_every = 2.7\n"}, 2,
         "save_every: expected an integer >= 1, got 2.7"),
        (["simulate", "{tmp}/s.toml"],
         {"s.toml": 'vehicle = "uett"\nduration = 1.0\n[initial]\n'
                    'trim = { kind = "level", airspeed = 50.0 }\n'}, 1,
         "s.toml: [initial] trim: no trim for level flight at 50 m/s"),
        (["check", "{tmp}/bin.toml"], {"bin.toml": b"\xff\xfe name"}, 2, "not UTF-8 text"),
        (["simulate", "{tmp}/s.toml"],
         {"s.toml": 'vehicle = "uett"\nduration = 1.0\n[inputs]\nthrust_port = ["a"]\n'}, 2,
         "[inputs].thrust_port: must be a number or a list of numbers, got ['a']"),
        (["simulate", "spheroid", "--duration", "1", "--out", "/proc/x.parquet"], {}, 2,
         "/proc/x.parquet: cannot write"),
        (["modes", "uett", "--airspeed", "8.3", "--out", "{tmp}/m.csv", "--plot", "{tmp}/m.xyz"],
         {}, 2, "--plot"),
        (["simulate", "{tmp}/s.toml"], {"s.toml": BAD_SCENARIO + '[output]\nplot = "a.xyz"\n'},
         2, "[output] plot"),
        (["compare", "{tmp}/r.csv", "spheroid", "--substeps", "0"], {}, 2,
         "--substeps 0: must be an integer >= 1"),
        (["compare", "{tmp}/t.csv", "spheroid"], {"t.csv": "time,u,psi\n0,1,0\n1,1,0\n"}, 2,
         "t.csv: lacks the columns north, east, down, phi, theta, psi (or q0, q1, q2, q3)"),
        (["simulate", "spheroid", "--duration", "1", "--save-every", "3"], {}, 2,
         "--save-every 3: must be a positive integer dividing the 100 steps"),
        (["linearize", "uett", "--airspeed", "8", "--form", "polar"], {}, 2,
         "--form polar: choose euler, quaternion or full"),
        (["sweep", "uett-dispersion", "--runs", "2", "--out", "{tmp}/f.txt"], {"f.txt": ""}, 2,
         "--out {tmp}/f.txt: is a file, not a folder"),
        (["fleet", "seed000-mission1", "--out", "/proc/fleet"], {}, 2,
         "--out /proc/fleet: cannot create the folder"),
        (["simulate", "spheroid", "--bogus"], {}, 2,
         "No such option: --bogus (Possible options: --out) (see 'airshipsim simulate --help')"),
        (["trim", "uett", "--airspeed", "fast"], {}, 2,
         "Invalid value for '--airspeed'"),
        (["nocommand"], {}, 2, "No such command 'nocommand'. (see 'airshipsim --help')"),
    ],
)  # fmt: skip
def test_bad_runs_end_in_one_error_line_with_the_right_code(tmp_path, args, files, code, message):
    """Each of these used to end in a traceback, a silent truncation or a location-less
    message (found by an independent review of the command line)."""
    for name, content in files.items():
        target = tmp_path / name
        target.parent.mkdir(exist_ok=True)
        target.write_bytes(content) if isinstance(content, bytes) else target.write_text(content)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    if argv[0] in ("simulate", "trim"):
        argv.append("--no-progress")
    result = airshipsim(*argv, cwd=tmp_path)
    assert result.returncode == code, result.stderr
    message = message.replace("{tmp}", str(tmp_path))
    assert message in result.stderr and "Traceback" not in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr  # one line
    if "--plot" in message:  # checked before the run: nothing else written either
        assert not (tmp_path / "m.csv").exists()


@pytest.mark.slow
def test_a_warning_is_one_line_without_python_source(tmp_path):
    """compare drops a row with a non-numeric cell and says so: one ``airshipsim: warning:``
    line on stderr, not Python's file, line number and source line."""
    rows = ["time,north,east,down,phi,theta,psi"]
    rows += [f"{0.1 * k:.1f},{0.2 * k:.2f},0,-10,0,0,0" for k in range(20)]
    rows[5] = "0.4,abc,0,-10,0,0,0"
    (tmp_path / "r.csv").write_text("\n".join(rows) + "\n")
    result = airshipsim("compare", tmp_path / "r.csv", "spheroid", "--out", tmp_path / "c.json")
    warned = [line for line in result.stderr.splitlines() if "dropped 1 of 20 rows" in line]
    assert warned and warned[0].startswith("airshipsim: warning: "), result.stderr
    assert "UserWarning" not in result.stderr and "compare.py" not in result.stderr
