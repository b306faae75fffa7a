"""RGBlimp: aerodynamic and damping parameters fitted on some flights, the others predicted.

The ``rgblimp`` preset carries the authors' published parameters (README of
``data/reference/rgblimp`` in the repository). ``fit_rgblimp`` estimates a subset of them
(``PARAMETERS``:
the zero-incidence drag and lift, the lift slope, the pitch moment and its slope, the pitch
and yaw rate dampings) by output error on the positions and the attitude of the training
flights over their first ``window`` seconds, each flight with its own gondola position
(``rgblimp_vehicle``); ``predict`` replays held-out flights open loop with a spec and reports
``replay_metrics`` (position RMSE over 5 s, mean speed, final pitch).

``added_mass="lamb"`` gives the envelope the added mass of Lamb's sphere of its volume,
``M_A = rho V / 2`` in surge, sway and heave (the preset has none: the authors' model folds
it into its identified parameters), a named assumption: the envelope's shape is not published.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from airshipsim.analysis.estimation import FitResult
    from airshipsim.io.records import FlightRecord
    from airshipsim.io.rgblimp import RGBlimpFlight
    from airshipsim.vehicle import VehicleSpec

__all__ = ["PARAMETERS", "TRAIN", "HELD_OUT", "flight_record", "fit_rgblimp", "predict"]

_AERO = "aerodynamics[0]."
PARAMETERS = (
    (_AERO + "coefficients.D[0][0]", 0.0, 2.0),
    (_AERO + "coefficients.L[0][0]", -1.0, 1.0),
    (_AERO + "coefficients.L[1][0]", -20.0, 20.0),
    (_AERO + "coefficients.M2[0][0]", -1.0, 1.0),
    (_AERO + "coefficients.M2[1][0]", -5.0, 5.0),
    (_AERO + "damping[1]", -0.2, 0.0),
    (_AERO + "damping[2]", -0.2, 0.0),
)
# One straight flight per gondola position and the spiral (the only flight that turns: the
# yaw damping is seen nowhere else); the roll damping is left at the authors' value, as the
# flights hardly roll (a first fit on the straight flights alone drove it to its bound).
TRAIN = ("data_121", "data_125", "data_129", "data_17")
HELD_OUT = ("data_122", "data_123", "data_124", "data_126", "data_127", "data_128", "data_130")
CHANNELS = ("north", "east", "down", "phi", "theta", "psi")
SIGMA = {"north": 0.01, "east": 0.01, "down": 0.01, "phi": 0.01, "theta": 0.01, "psi": 0.01}


def flight_record(flight: RGBlimpFlight, window: float | None = None) -> FlightRecord:
    """An ``RGBlimpFlight`` as a ``FlightRecord`` (thrusts as inputs), cut to ``window`` [s]."""
    from airshipsim.io.records import FlightRecord

    data = flight.data if window is None else flight.data[flight.time <= window + 1e-9]
    data = data.copy()
    data["input_thrust_left"] = flight.thrust_left
    data["input_thrust_right"] = flight.thrust_right
    return FlightRecord(flight.name, data.reset_index(drop=True), flight.name)


def lamb_added_mass(spec: VehicleSpec) -> VehicleSpec:
    """``spec`` with Lamb's sphere added mass of its envelope volume (module docstring)."""
    from airshipsim.io.rgblimp import DENSITY
    from airshipsim.vehicle.added_mass_spec import AddedMass

    # the envelope and its volume are typed Optional; AddedMass.matrix is typed tuple | None
    # but takes any (6, 6) array
    a = 0.5 * DENSITY * spec.envelope.volume  # type: ignore[union-attr, operator]
    matrix = np.diag([a, a, a, 0.0, 0.0, 0.0])
    return dataclasses.replace(spec, added_mass=AddedMass(method="explicit", matrix=matrix))  # type: ignore[arg-type]


def _flights(names: Iterable[str], folder: Path | str) -> list[RGBlimpFlight]:
    from pathlib import Path

    from airshipsim.io.rgblimp import read_rgblimp_csv

    return [read_rgblimp_csv(Path(folder) / f"{n}.csv") for n in names]


def fit_rgblimp(
    folder: Path | str,
    train: Iterable[str] = TRAIN,
    added_mass: str = "none",
    window: float | None = 5.0,
    parameters: Iterable[tuple[str, float, float]] = PARAMETERS,
) -> tuple[FitResult, VehicleSpec]:
    """Fit ``parameters`` of the ``rgblimp`` preset on the ``train`` flights in ``folder``.

    Returns ``(FitResult, fitted spec)``.
    """
    from airshipsim.analysis.estimation import Parameter, fit, set_parameter
    from airshipsim.io.rgblimp import rgblimp_environment, rgblimp_vehicle
    from airshipsim.vehicle import load_vehicle

    spec = load_vehicle("rgblimp")
    if added_mass == "lamb":
        spec = lamb_added_mass(spec)
    elif added_mass != "none":
        raise ValueError(f"added_mass must be 'none' or 'lamb', got {added_mass!r}")
    flights = _flights(train, folder)
    rb = {f.name: f.rb for f in flights}
    records = [flight_record(f, window) for f in flights]
    pars = [Parameter(path, lo, hi) for path, lo, hi in parameters]
    result = fit(
        spec, records, pars, env=rgblimp_environment(), channels=CHANNELS, sigma=SIGMA,
        vehicle=lambda s, r: rgblimp_vehicle(rb[r.name], s),
    )  # fmt: skip
    for par, value in zip(pars, result.estimate, strict=True):
        spec = set_parameter(spec, par, float(value))
    return result, spec


def predict(folder: Path | str, spec: VehicleSpec, names: Iterable[str] = HELD_OUT) -> pd.DataFrame:
    """Open-loop replays of ``names`` with ``spec``: a DataFrame of ``replay_metrics`` per
    flight (position RMSE over 5 s [m], mean speeds [m/s], final pitch [rad]) and the pitch
    error."""
    from airshipsim.io.rgblimp import replay, replay_metrics

    rows = {}
    for flight in _flights(names, folder):
        m = replay_metrics(flight, replay(flight, spec))
        rows[flight.name] = {
            **m._asdict(),
            "speed_error": m.mean_speed_sim - m.mean_speed_data,
            "pitch_error": m.final_pitch_sim - m.final_pitch_data,
        }
    return pd.DataFrame(rows).T
