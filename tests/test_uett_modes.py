"""Seed 002: the UETT's named modes beside the paper's eigenvalue table (docs/papers 002.3)."""

from __future__ import annotations

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.papers.cases.seed002 import (
    UETT_PAPER_EIGENVALUES,
    uett_mode_comparison,
    uett_operating_point,
)

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast


@pytest.fixture(scope="module")
def table():
    return uett_mode_comparison(8.3)


def test_every_mode_of_the_paper_is_found_and_named(table):
    assert list(table["mode"]) == list(UETT_PAPER_EIGENVALUES)
    assert table["ours"].notna().all()
    assert all(complex(z).real < 0 for z in table["ours"])  # the trimmed UETT is stable
    oscillatory = {r.mode for r in table.itertuples() if abs(complex(r.ours).imag) > 0}
    assert oscillatory == {"pitch pendulum", "roll pendulum"}


def test_table_is_the_linearization_of_the_trim(table):
    model, env, op = uett_operating_point(8.3)
    eigen = np.linalg.eigvals(asim.linearize(model, op, env=env).A)
    for ours in table["ours"]:
        assert np.min(np.abs(eigen - complex(ours))) < 1e-10
    row = table.set_index("mode").loc["surge"]
    paper = UETT_PAPER_EIGENVALUES["surge"]
    expected = 100 * (complex(row["ours"]).real - paper.real) / abs(paper.real)
    np.testing.assert_allclose(row["real_diff_pct"], expected, rtol=1e-12)


def test_the_paper_roll_frequency_is_its_impossible_roll_inertia(table):
    """W BG / |lambda|^2 of the paper's roll mode recovers its printed J_x = 11.65 kg m^2 (to
    1.5 %, the printed digits of a_z and W), i.e. the paper left out the added roll inertia and
    the M_RB coupling (docs/papers 002.3 consistency check, 002.4)."""
    text = table.set_index("mode").loc["roll pendulum", "paper_implies"]
    implied = float(text.split("=")[1].split()[0])
    np.testing.assert_allclose(implied, 11.65, rtol=0.015)


def test_zero_modes_name_each_integrator_once():
    """In forward flight heading and cross-track position form a Jordan chain; the four zero
    modes are still named north, east, down and heading, once each."""
    model, env, op = uett_operating_point(8.3)
    zero = [m.name for m in asim.modes(asim.linearize(model, op, env=env)) if m.zero]
    assert sorted(zero) == sorted(
        [
            "position integrator (north)",
            "position integrator (east)",
            "position integrator (down)",
            "heading integrator (psi)",
        ]
    )
