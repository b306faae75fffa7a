"""Seed 001 (Frye, Gammon & Qian 2007, Tri-Turbofan): the printed linear model, the PI velocity
hold of its Fig. 6-7, and the ``tri_turbofan`` preset's own longitudinal modes.

The paper prints the longitudinal ``A`` (states u, w, q, theta) and ``B`` (thrust) of its
linearization (docs/papers 001.3 R1-1, row 3 restored). ``paper_linear_model`` is that
model; ``modes`` names its eigenvalues. The PI hold ``delta_T = 10 e + 0.75 int e``,
``e = V_ref - u`` (Fig. 6), converges only when thrust enters the u equation alone (R1-3,
docs/linear.md). The preset has no aerodynamics (the paper does not print its coefficients),
so its hover pendulum is undamped: ``preset_longitudinal_modes`` shows how far the physical
model is from the printed ``A``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import numpy.typing as npt

    from airshipsim.analysis import LinearModel, Mode, TrimResult

__all__ = [
    "PAPER_A",
    "PAPER_B",
    "PAPER_B_U_ONLY",
    "PAPER_EIGENVALUES",
    "FIG7_READINGS",
    "paper_linear_model",
    "pi_velocity_hold",
    "preset_longitudinal_modes",
]

# docs/papers 001.3 R1-1: A (u, w, q, theta) and B (thrust) as printed.
PAPER_A = (
    (-0.0409, 0.0, 0.0, -9.8693),
    (0.0, -36.8383, -0.8930, 0.0),
    (0.0, 126.5885, -2.8317, -10.5885),
    (0.0, 0.0, 1.0, 0.0),
)
PAPER_B = (0.016, 0.0099, 0.017, 0.0)
PAPER_B_U_ONLY = (0.016, 0.0, 0.0, 0.0)
# The eigenvalues the paper prints (R1-1), by the names the eigenvectors give them (R1-2).
PAPER_EIGENVALUES = {
    "surge": complex(-0.0409, 0.0),
    "pitch subsidence": complex(-33.1484, 0.0),
    "pitch pendulum": complex(-3.2608, 1.0651),
}
# Fig. 7 read at 5, 10, 15, 30 s [in/s] (docs/papers 001.3, R1-3: "about 3 within 15 s").
FIG7_READINGS = {5.0: 1.76, 10.0: 2.64, 15.0: 3.03, 30.0: 3.16}
PI_GAINS = (10.0, 0.75)  # proportional, integral (Fig. 6)
V_REF = 3.0  # [in/s]
ATMOSPHERE_RHO = 1.2254  # [kg/m^3], 0.0765 lb/ft^3 (Table I)


def paper_linear_model(B: npt.ArrayLike = PAPER_B) -> LinearModel:
    """The printed longitudinal model as a ``LinearModel`` (output u)."""
    from airshipsim.analysis import LinearModel

    return LinearModel(  # A, B, C are typed ndarray; LinearModel takes any array-like
        PAPER_A,  # type: ignore[arg-type]
        B,  # type: ignore[arg-type]
        C=[[1.0, 0.0, 0.0, 0.0]],  # type: ignore[arg-type]
        state_names=["u", "w", "q", "theta"],
        input_names=["thrust"],
        output_names=["u"],
    )


def pi_velocity_hold(
    B: npt.ArrayLike = PAPER_B_U_ONLY, duration: float = 30.0, n: int = 3001
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Fig. 6's closed loop from rest to ``V_REF``: ``(t [s], u, closed-loop poles, DC gain of
    the plant)`` (python-control)."""
    import control

    plant = paper_linear_model(B).to_control()
    closed = control.feedback(control.tf([PI_GAINS[0], PI_GAINS[1]], [1.0, 0.0]) * plant, 1)
    t = np.linspace(0.0, duration, n)
    u = control.forced_response(closed, t, np.full_like(t, V_REF)).outputs
    return t, np.asarray(u), np.asarray(closed.poles()), float(control.dcgain(plant))


def preset_longitudinal_modes() -> tuple[TrimResult, list[Mode]]:
    """``(trim result, modes)`` of ``tri_turbofan`` hovering at sea level in the paper's air,
    linearized and restricted to (u, w, q, theta) like the printed ``A``."""
    from airshipsim.analysis import linearize, modes, trim
    from airshipsim.build.model import build_model
    from airshipsim.environment import ConstantDensityAtmosphere, Environment

    model = build_model("tri_turbofan")
    env = Environment(atmosphere=ConstantDensityAtmosphere(ATMOSPHERE_RHO))
    op = trim(model, "hover", altitude=0.0, env=env)
    lin = linearize(model, op, env=env).subsystem(["u", "w", "q", "theta"])
    return op, modes(lin)
