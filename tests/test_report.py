"""The paper-reproduction report: every registered case study present in one self-contained
HTML file; the comparison rows compute their differences correctly."""

from __future__ import annotations

import base64
import re

import pytest

from airshipsim.papers.report import SECTIONS, Row, build_report
from airshipsim.papers.report.registry import SectionResult, section

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

SEEDS = {"000", "001", "002", "003"}
# The case studies the issue asks for (issue 9 item 3), by section key.
REQUIRED = {
    "seed000-push",
    "seed000-spin",
    "seed000-mission1",
    "seed000-mission2",
    "seed000-wall",
    "seed001-linear",
    "seed001-velocity-hold",
    "seed002-trim",
    "seed002-modes",
    "seed002-responses",
    "seed003-hover",
    "seed003-manoeuvre",
}


def test_row_difference_by_hand():
    assert Row("a", 2.0, 2.5).difference() == "+0.5 (25 %)"
    assert Row("b", complex(-1.0, 1.0), complex(-1.0, 2.0)).difference() == "|Δ| = 1 (71 %)"
    assert Row("c", None, 1.0).difference() == ""
    assert Row("d", "θ returns", 0.01).difference() == ""
    cells = Row("e", complex(-0.5, 3.0), None, "1/s").cells()
    assert cells[:3] == ("e [1/s]", "-0.5 ± 3i", "not given")


def test_registering_a_key_twice_is_refused():
    with pytest.raises(ValueError, match="registered twice"):
        section("seed000-push", "000", "again", "none")(lambda fast, shared: SectionResult())


def test_fast_report_has_every_case_study(tmp_path):
    """Builds the whole report (fast: shorter mission and manoeuvre) and checks each section
    ran, has its rows and figures, and that the file needs nothing from the network."""
    assert REQUIRED <= set(SECTIONS)
    assert {s.seed for s in SECTIONS.values()} == SEEDS
    path = tmp_path / "report.html"
    done = build_report(path, fast=True)
    assert [d["section"].key for d in done] == list(SECTIONS)
    assert [d["error"] for d in done] == [None] * len(done)
    text = path.read_text(encoding="utf-8")
    for d in done:
        key = d["section"].key
        assert f'id="{key}"' in text
        assert d["result"].rows or d["result"].figures, key
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', text)
    assert len(images) == sum(len(d["result"].figures) for d in done)
    assert all(base64.b64decode(i)[:8] == b"\x89PNG\r\n\x1a\n" for i in images)
    assert not re.search(r'(src|href)="(https?:)?//', text)  # self-contained
    assert "failed" not in text
