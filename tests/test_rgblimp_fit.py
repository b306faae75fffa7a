"""RGBlimp: aerodynamic and damping parameters fitted on four flights predict the other seven
open loop at least as well as the authors' published parameters (cases/rgblimp_fit.py).

The flights are in ``data/reference/rgblimp``; the test fails (never skips) if they are
missing, as tests/test_rgblimp.py does."""

from __future__ import annotations

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.papers.cases.rgblimp_fit import HELD_OUT, PARAMETERS, fit_rgblimp, predict
from reference import RGBLIMP

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

REFERENCE_DIR = RGBLIMP


@pytest.fixture(scope="module")
def published():
    return predict(REFERENCE_DIR, asim.load_vehicle("rgblimp"))


@pytest.fixture(scope="module")
def fitted():
    return fit_rgblimp(REFERENCE_DIR)


def test_fitted_model_predicts_held_out_flights_as_well_as_the_published(published, fitted):
    """Position RMSE over the first 5 s of the seven held-out straight flights: the fit (on
    121, 125, 129 and the spiral 17) is no worse than the authors' parameters on average
    (measured 0.155 m against 0.174 m) and on every flight within 10 % (measured: better on
    all seven). Mean speed and final pitch are reported (docs/estimation.md), not asserted:
    the fit trades final pitch (0.03-0.06 rad off, against 0.001-0.016 for the authors') for
    position."""
    result, spec = fitted
    assert result.success, result.message
    assert set(result.names) == {p for p, _, _ in PARAMETERS}
    ours = predict(REFERENCE_DIR, spec)
    assert list(ours.index) == list(HELD_OUT)
    assert ours["rmse_position"].mean() <= published["rmse_position"].mean()
    assert np.all(ours["rmse_position"] <= 1.1 * published["rmse_position"])
