"""Root locus of the UETT's modes over airspeed, from level trims at 2 to 12 m/s.

Between about 3.2 and 3.6 m/s the level trim needs more than the 25 deg of elevator (the
static pitch stiffness left after the lift balance crosses the pendulum's, docs/trim.md), so
those speeds are skipped.

    PYTHONPATH=src python docs/scripts/uett_root_locus.py docs/img/uett_root_locus.png
"""

import sys

import numpy as np

import airshipsim as asim
from airshipsim.papers.cases.seed002 import uett_operating_point


def main(path):
    model = asim.build_model("uett")
    speeds = np.r_[np.arange(2.0, 3.01, 0.25), 3.8, np.arange(4.0, 12.01, 0.25)]  # docs/trim.md
    points = [uett_operating_point(V, model)[2] for V in speeds]
    env = uett_operating_point(8.3, model)[1]
    sweep = asim.analysis.mode_sweep(points, speeds, model=model, env=env)
    asim.analysis.plot_root_locus(sweep, path)
    print(sweep.groupby("name").size().to_string())


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "uett_root_locus.png")
