"""Seed 001's ``tri_turbofan`` preset beside the printed linear model (the report's seed001-linear
section): without aerodynamics its longitudinal hover modes are conservative."""

from __future__ import annotations

import numpy as np
import pytest

from airshipsim.papers.cases.seed001 import preset_longitudinal_modes


@pytest.mark.slow
def test_preset_hover_pendulum_is_undamped():
    """No aerodynamic force acts (the paper's coefficients are not printed) and nothing else
    dissipates at rest: the linearization of a conservative system has eigenvalues in +-
    pairs, so the pitch pendulum lies on the imaginary axis (1e-9 |lambda|: the Jacobian's
    rounding) and the other two are neutral (u and w have no restoring force in hover)."""
    op, found = preset_longitudinal_modes()
    assert op.success
    names = sorted(m.name for m in found)
    assert names == ["neutral (u)", "neutral (w)", "pitch pendulum"]
    pendulum = next(m for m in found if m.name == "pitch pendulum")
    lam = pendulum.eigenvalue
    assert abs(lam.real) < 1e-9 * abs(lam) and abs(lam.imag) > 1.0
    assert np.isclose(pendulum.damping_ratio, 0.0, atol=1e-9)
