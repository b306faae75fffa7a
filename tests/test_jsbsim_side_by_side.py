"""JSBSim's ZLT-NT and the imported one flying 60 s side by side (issue [K] item 3): the
difference explained term by term, and the agreement once each term is JSBSim's
(``docs/scripts/jsbsim_side_by_side.py``, docs/jsbsim.md "Side by side").

The comparison, step by step: as imported; with the effective gravity of JSBSim's rotating
WGS-84 Earth there; with JSBSim's gas-cell buoyancy given (its slack cell and warming gas);
with the options that reproduce JSBSim's added mass and air data; with the ZLT-NT's pitch
and yaw added mass reversed, as its old force pairs apply them in JSBSim. Tolerances, for the
last: measured 0.012 m, 0.002 m/s, 0.003 m/s, 0.21 deg over the 60 s (JSBSim's added mass
takes the previous frame's accelerations, which a right-hand side cannot); the bounds below
are about four times those, and the first case's differences must be large (the terms are
real: 10 m, 0.5 m/s, 4 deg measured).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

pytest.importorskip("jsbsim")  # the [jsbsim] extra; `make test` installs it
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "scripts"))
from jsbsim_side_by_side import compare  # noqa: E402  (the documented comparison)


def test_the_trajectories_agree_once_every_term_is_jsbsim_s():
    out = compare()
    altitude, u, w, theta = out["and pitch, yaw added mass reversed"][:4]
    assert altitude < 0.05 and u < 0.01 and w < 0.015 and theta < 1.0, out
    first = out["as imported"]
    assert first[0] > 5.0 and first[1] > 0.2 and first[3] > 2.0, out
    assert out["and the options"][0] < out["and JSBSim's gas given"][0] < first[0], out
