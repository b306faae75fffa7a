"""What made a run non-finite: the first non-finite quantity on the way to ``x_dot``.

Looked at in the order the right-hand side computes them, at the last good state: the
inputs, the wind and the air at the vehicle, the model's masses, each wrench of the
momentum equation (``wrenches``), then the state derivative itself.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import jax.numpy as jnp
import numpy as np

from airshipsim.core.dynamics import derivatives, wrenches

if TYPE_CHECKING:
    import numpy.typing as npt

    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment

__all__ = ["explain_non_finite", "non_finite_model_quantity", "MODEL_QUANTITIES"]

MODEL_QUANTITIES = (
    ("mass", "mass [kg]"),
    ("r_g", "CG [m]"),
    ("inertia_g", "inertia about the CG [kg m^2]"),
    ("volume", "volume [m^3]"),
    ("r_b", "centre of buoyancy [m]"),
    ("M_RB", "rigid-body mass matrix M_RB"),
    ("M_A", "added-mass matrix M_A"),
    ("M_inv", "inverse of M_RB + M_A"),
    ("initial_extra", "initial extra states"),
)
"""The model's fixed quantities the right-hand side starts from: (attribute, label)."""


def non_finite_model_quantity(model: Model) -> str | None:
    """Label of the first non-finite quantity of :data:`MODEL_QUANTITIES`, or None."""
    for attribute, label in MODEL_QUANTITIES:
        if _bad(getattr(model, attribute)):
            return label
    return None


def _bad(value: object) -> bool:
    return not bool(np.all(np.isfinite(np.asarray(value, dtype=float))))


def explain_non_finite(
    t: float, x: npt.ArrayLike, u: npt.ArrayLike, model: Model, env: Environment
) -> str | None:
    """Name the first non-finite quantity at time ``t`` [s], state ``x`` and input ``u``
    (one line, saying where it came from), or None when all of them are finite (the state
    then ran away inside the step)."""
    x = jnp.asarray(x, dtype=float)
    u = jnp.asarray(u, dtype=float)
    for name, value in zip(model.input_names, np.asarray(u), strict=False):
        if not np.isfinite(value):
            return f"the input '{name}' is {value} at t = {t:.6g} s"
    position_n = np.asarray(x[:3])
    altitude = -float(position_n[2])
    v_wind_n, a_wind_n = env.wind(t, position_n)
    if _bad(v_wind_n) or _bad(a_wind_n):
        return (
            f"the wind model ({type(env.wind).__name__}) gave a non-finite wind at "
            f"t = {t:.6g} s, position {position_n.round(3).tolist()} m"
        )
    air = env.atmosphere(altitude)  # type: ignore[operator]
    for field in ("density", "pressure", "temperature"):
        if _bad(getattr(air, field)):
            return (
                f"the atmosphere ({type(env.atmosphere).__name__}) gave a non-finite {field} "
                f"at altitude {altitude:.6g} m"
            )
    if _bad(env.gravity(altitude)):  # type: ignore[operator]
        return f"the gravity model gave a non-finite g at altitude {altitude:.6g} m"
    label = non_finite_model_quantity(model)
    if label is not None:
        return f"the model's {label} is not finite (check the vehicle's masses and sizes)"
    for name, tau in wrenches(t, x, u, model, env).items():
        if _bad(tau):
            return f"the wrench '{name}' is non-finite at t = {t:.6g} s"
    x_dot = np.asarray(derivatives(t, x, u, model, env))
    bad = np.flatnonzero(~np.isfinite(x_dot))
    if bad.size:
        return f"the derivative of '{model.layout.names[int(bad[0])]}' is non-finite"
    return None
