"""Seed 000's calibration data (video time tables, EQUATIONS.md 000.1) as flight records.

The push test: the sphere is pushed and coasts along a line of floor markers 0.25 ft apart;
the video gives the time at each marker (``Drag.m``). The paper starts its simulation from the
slope of a quadratic fitted to x(t) and tunes C_D; its "2.5" initial velocity is ft/s (0.774
m/s, EQUATIONS.md 000.3 R0-3).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["PUSH_TIMES", "PLANAR", "push_record", "fit_push"]

FT = 0.3048  # [m]
PUSH_TIMES = (
    4.37,
    4.43,
    4.53,
    4.63,
    4.73,
    4.83,
    4.93,
    5.03,
    5.13,
    5.23,
    5.37,
    5.47,
    5.57,
    5.73,
    5.87,
    6.00,
    6.10,
    6.17,
    6.23,
    6.37,
    6.53,
)  # fmt: skip  [s], one per marker x = 0, 0.25, ..., 5 ft (Drag.m)


def PLANAR():
    """Seed 000's air (rho 1.225) with gravity off: its model is planar (EQUATIONS.md 000.4)."""
    import airshipsim as asim

    return asim.Environment(
        atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
    )


def push_record():
    """The push test as a ``FlightRecord``: x [m] at the video times, starting at 0 s.

    The initial speed is the slope at the first sample of the least-squares quadratic through
    x(t), as ``Drag.m`` does (0.774 m/s); the other states start at rest and level.
    """
    from ..io.records import FlightRecord

    t = np.asarray(PUSH_TIMES) - PUSH_TIMES[0]
    x = np.arange(len(t)) * 0.25 * FT
    c2, c1, _ = np.polyfit(t, x, 2)
    data = pd.DataFrame({"time": t, "north": x})
    for c in ("east", "down", "phi", "theta", "psi", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data["u"] = 0.0
    data.loc[0, "u"] = c1  # slope of the quadratic at t = 0
    return FlightRecord("seed000-push", data, "EQUATIONS.md 000.1, Drag.m")


def fit_push(spec=None, start=0.3):
    """C_D of ``micro_sphere`` from the push test (Gauss-Newton on the marker positions)."""
    import airshipsim as asim

    from ..analysis.estimation import Parameter, fit

    spec = spec or asim.load_vehicle("micro_sphere")
    par = Parameter("aerodynamics[0].parameters.drag_coefficient", 0.01, 2.0, start=start)
    return fit(spec, push_record(), [par], env=PLANAR(), channels=("north",), dt=0.01)
