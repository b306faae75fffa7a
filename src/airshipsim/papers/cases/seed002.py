"""Seed 002 (Wasim et al. 2025, UETT): trim, linear modes and the paper's eigenvalue table.

``uett_mode_comparison`` trims the ``uett`` preset in level flight, linearizes it, names its
modes and sets them beside the paper's linearised-model eigenvalues (docs/papers 002.3, signs
restored there), with the percentage differences and, per mode, the value of the parameter the
paper does not give that its eigenvalue implies (docs/linear.md, "UETT against the paper").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

    from airshipsim.analysis import TrimResult
    from airshipsim.core.model import Model
    from airshipsim.environment import Environment

__all__ = [
    "UETT_PAPER_EIGENVALUES",
    "uett_environment",
    "uett_operating_point",
    "uett_mode_comparison",
]

# docs/papers 002.3, "UETT linearised model" column (minus signs and +- restored by position).
UETT_PAPER_EIGENVALUES = {
    "surge": complex(-0.1012, 0.0),
    "heave": complex(-0.2106, 0.0),
    "pitch pendulum": complex(-0.5530, 3.1667),
    "sideslip subsidence": complex(-0.3956, 0.0),
    "yaw subsidence": complex(-2.4145, 0.0),
    "roll pendulum": complex(-0.7400, 4.7032),
}

UETT_ALTITUDE = 67.0  # [m], docs/papers 002.1 "Atmosphere"


def uett_environment() -> Environment:
    """rho = 1.225 kg/m^3, g = 9.8 m/s^2: the values with which the paper's mass table balances
    W = B (docs/papers 002.2)."""
    from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment

    return Environment(atmosphere=ConstantDensityAtmosphere(1.225), gravity=ConstantGravity(9.8))


def uett_operating_point(
    airspeed: float = 8.3, model: Model | None = None
) -> tuple[Model, Environment, TrimResult]:
    """``(model, env, trim result)`` of the UETT in level flight at 67 m.

    The paper does not state its trim speed; 8.3 m/s is the speed its surge eigenvalue implies
    with C_X1 = -0.265 m^2 (docs/papers 002.3).
    """
    from airshipsim.analysis import trim
    from airshipsim.build.model import build_model

    model = model or build_model("uett")
    env = uett_environment()
    op = trim(model, "level", airspeed=airspeed, altitude=UETT_ALTITUDE, env=env)
    return model, env, op


def _implied(name: str, paper: complex, model: Model, op: TrimResult) -> str:
    """What the paper's eigenvalue needs of the parameters it does not give (text)."""
    W = float(model.mass) * 9.8
    BG = float(model.r_g[2] - model.r_b[2])
    if name == "roll pendulum":
        J = W * BG / abs(paper) ** 2
        return (
            f"roll inertia W BG / w_n^2 = {J:.2f} kg m^2 with no added inertia and no "
            f"M_RB coupling (the paper's J_x = 11.65 is below the physical bound)"
        )
    if name == "pitch pendulum":
        J = float(model.inertia_g[1, 1]) + float(model.M_A[4, 4])
        K = abs(paper) ** 2 * J - W * BG
        return f"an aerodynamic pitch stiffness of {K / 1000:.2f} kN m/rad at the trim speed"
    if name == "surge":
        m_x = float(model.mass + model.M_A[0, 0])
        speed = float(np.linalg.norm(op.x[7:10]))
        ratio = paper.real / (-2.0 * op.variables["thrust"] * 2 / (m_x * speed))
        return f"a drag {ratio:.2f} times the hull_fin model's (surge = -2 D / (m_x V))"
    if name == "heave":
        m_z = float(model.mass + model.M_A[2, 2])
        return f"a heave damping Z_w = {-paper.real * m_z:.1f} N s/m"
    if name == "yaw subsidence":
        J_z = float(model.inertia_g[2, 2]) + float(model.M_A[5, 5])
        return (
            f"a yaw damping N_r = {-paper.real * J_z:.0f} N m s/rad (with J_z + N_r' = {J_z:.0f})"
        )
    m_y = float(model.mass + model.M_A[1, 1])
    return f"a sideslip damping Y_v = {-paper.real * m_y:.1f} N s/m (with m_y = {m_y:.1f} kg)"


def uett_mode_comparison(
    airspeed: float = 8.3, point: tuple[Model, Environment, TrimResult] | None = None
) -> pd.DataFrame:
    """A DataFrame: mode, paper eigenvalue, ours, differences [%], implied parameter.

    Differences are in the real part and, for oscillatory modes, in the natural frequency,
    ``100 (ours - paper) / |paper|``. ``point``: ``uett_operating_point(airspeed)`` if
    already computed.
    """
    import pandas as pd

    from airshipsim.analysis import linearize, modes

    model, env, op = point or uett_operating_point(airspeed)
    found = {}
    for mode in modes(linearize(model, op, env=env)):
        if mode.name in UETT_PAPER_EIGENVALUES and mode.name not in found:
            found[mode.name] = mode.eigenvalue
    rows = []
    for name, paper in UETT_PAPER_EIGENVALUES.items():
        ours = found.get(name)
        row = {"mode": name, "paper": paper, "ours": ours}
        if ours is not None:
            row["real_diff_pct"] = 100.0 * (ours.real - paper.real) / abs(paper.real)
            row["frequency_diff_pct"] = (
                100.0 * (abs(ours) - abs(paper)) / abs(paper) if paper.imag else math.nan
            )
        row["paper_implies"] = _implied(name, paper, model, op)
        rows.append(row)
    return pd.DataFrame(rows)
