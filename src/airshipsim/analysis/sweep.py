"""``mode_sweep``: the modes of a family of operating points, e.g. trims over airspeed."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from airshipsim.analysis.linear_model import LinearModel
from airshipsim.analysis.linearize import linearize, operating_point
from airshipsim.analysis.modes import ZERO_TOL, modes

if TYPE_CHECKING:
    from collections.abc import Iterable

    import numpy.typing as npt
    import pandas as pd

    from airshipsim.analysis.trim import TrimResult
    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["mode_sweep"]


def mode_sweep(
    operating_points: Iterable[LinearModel | TrimResult | tuple[npt.ArrayLike, npt.ArrayLike]],
    airspeeds: npt.ArrayLike,
    *,
    model: Model | VehicleSpec | str | None = None,
    env: Environment | None = None,
    form: str = "euler",
    subsystem: str | None = None,
    zero_tol: float = ZERO_TOL,
) -> pd.DataFrame:
    """Modes over a sequence of operating points (for a root locus over airspeed).

    Parameters
    ----------
    operating_points : sequence
        ``LinearModel`` objects, or (with ``model``) operating points: ``(x, u)`` pairs or
        objects with ``x`` and ``u`` attributes (trim results), linearized here.
    airspeeds : sequence of float
        Airspeed [m/s] of each operating point (the sweep variable).
    model : Model, VehicleSpec or str, optional
        The vehicle, needed when the operating points are states.
    env : Environment, optional
        Passed to ``linearize``.
    form : str
        State form for ``linearize``.
    subsystem : {None, "longitudinal", "lateral"}
        Analyse that sub-model instead of the whole model.
    zero_tol : float
        Passed to ``modes`` [1/s].

    Returns
    -------
    pandas.DataFrame
        One row per mode and operating point: ``airspeed`` [m/s], ``name``, ``real``,
        ``imag`` [1/s], ``damping_ratio`` [-], ``natural_frequency`` [rad/s], ``zero``.
    """
    import pandas as pd

    airspeeds = np.asarray(airspeeds, dtype=float).reshape(-1)
    operating_points = list(operating_points)
    if len(operating_points) != airspeeds.size:
        raise ValueError(
            f"mode_sweep: {len(operating_points)} operating points, {airspeeds.size} airspeeds"
        )
    if subsystem not in (None, "longitudinal", "lateral"):
        raise ValueError(f"subsystem must be None, 'longitudinal' or 'lateral', not {subsystem!r}")
    rows = []
    for point, speed in zip(operating_points, airspeeds, strict=True):
        if isinstance(point, LinearModel):
            lin = point
        elif model is None:
            raise TypeError("mode_sweep: pass model= to linearize operating points (x, u)")
        else:
            x, u = point if isinstance(point, tuple) else operating_point(point, None)
            lin = linearize(model, x, u, env=env, form=form)
        if subsystem is not None:
            lin = getattr(lin, subsystem)()
        for m in modes(lin, zero_tol=zero_tol):
            rows.append(
                {
                    "airspeed": float(speed),
                    "name": m.name,
                    "real": m.eigenvalue.real,
                    "imag": m.eigenvalue.imag,
                    "damping_ratio": m.damping_ratio,
                    "natural_frequency": m.natural_frequency,
                    "zero": m.zero,
                }
            )
    return pd.DataFrame(rows)
