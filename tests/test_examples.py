"""Every script in examples/ runs (smoke tests live here only: docs/architecture.md, Tests)."""

import runpy
import sys
from pathlib import Path

import pandas as pd
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.slow
def test_demo_writes_its_outputs(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["demo.py", str(tmp_path)])
    runpy.run_path(str(EXAMPLES / "demo.py"), run_name="__main__")
    text = capsys.readouterr().out
    assert "completed" in text and "pitch period" in text
    assert len(pd.read_parquet(tmp_path / "demo_trajectory.parquet")) == 12001
    assert (tmp_path / "demo.png").stat().st_size > 10_000
    assert (tmp_path / "demo_trajectory.csv").exists()


@pytest.mark.slow
def test_rgblimp_replay_prints_the_table_and_plots(tmp_path, monkeypatch, capsys):
    """The 11 flights in the table (values checked in tests/test_rgblimp.py) and the plot."""
    monkeypatch.setattr(sys, "argv", ["rgblimp_replay.py", str(tmp_path)])
    runpy.run_path(str(EXAMPLES / "rgblimp_replay.py"), run_name="__main__")
    lines = capsys.readouterr().out.splitlines()
    rows = {line.split()[0]: line.split() for line in lines[2:13]}
    assert sorted(rows) == sorted(str(n) for n in (*range(121, 131), 17))
    assert float(rows["121"][2]) < 0.10 and float(rows["17"][2]) < 0.25
    assert (tmp_path / "rgblimp_replay.png").stat().st_size > 10_000
