"""JSBSim's ZLT-NT and the imported one flying 60 s side by side (issue [K] item 3): the
difference explained term by term, and the agreement once each term is JSBSim's
(``docs/scripts/jsbsim_side_by_side.py``, docs/jsbsim.md "Side by side").

The comparison, step by step: as imported; with the effective gravity of JSBSim's rotating
WGS-84 Earth there; with JSBSim's gas-cell buoyancy given (its slack cell and warming gas);
with the options that reproduce JSBSim's added mass and air data; with the ZLT-NT's pitch
and yaw added mass reversed, as its old force pairs apply them in JSBSim. The thrust is
forced, the same in both (2 kN a side from 5 s, 0.8 kN from 25 s, none from 45 s), and the
pitch trim command steps at 10 s. Tolerances, for the last: measured 0.025 m, 0.023 m/s,
0.010 m/s, 0.26 deg over the 60 s (JSBSim's added mass takes the previous frame's
accelerations, which a right-hand side cannot); the bounds below are about three times
those, and the first case's differences must be large (the terms are real: 10.9 m, 0.69 m/s,
3.8 deg measured).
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
    assert altitude < 0.08 and u < 0.07 and w < 0.03 and theta < 0.8, out
    first = out["as imported"]
    assert first[0] > 5.0 and first[1] > 0.2 and first[3] > 2.0, out
    assert out["and the options"][0] < out["and JSBSim's gas given"][0] < first[0], out
