"""RGBlimp motion-capture flights: read a flight, build the vehicle for it, replay it open loop.

The files are those of the repository ``zhu-yj/ABNODE`` (folder ``data/``), described in
``data/reference/rgblimp/README.md`` in the repository: one header row, one row per sample
at 60 Hz and no time column (``t = row / 60``); ``p_1..3`` the position in the motion-capture
frame with z down (taken as NED), ``e_1..3`` roll, pitch, yaw (ZYX, radians), ``vb_1..3``
the body velocity, ``wb_1..3`` the body rates, ``rb_series_1..3`` the gondola position in body axes
and ``Fl_series``, ``Fr_series`` the propeller thrusts [N], constant within a flight. Other
columns (the authors' accelerations and model outputs) are kept in ``RGBlimpFlight.raw``.

The replay uses the bundled ``rgblimp`` preset with the gondola moved to the flight's ``rb``,
starts from the first row, holds the thrusts and runs in the authors' environment (density
1.2187 kg/m^3, g = 9.8 m/s^2, calm air). docs/rgblimp.md gives the conventions and results.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple, cast

import numpy as np
import pandas as pd

from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment
from airshipsim.frames import quat_to_euler
from airshipsim.sim.inputs import InitialState
from airshipsim.sim.simulate import simulate
from airshipsim.vehicle.io import load_vehicle

if TYPE_CHECKING:
    import jax

    from airshipsim.sim.trajectory import Trajectory
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = [
    "SAMPLE_RATE",
    "DENSITY",
    "GRAVITY",
    "COLUMNS",
    "RGBlimpFlight",
    "ReplayMetrics",
    "read_rgblimp_csv",
    "rgblimp_environment",
    "rgblimp_vehicle",
    "replay",
    "replay_metrics",
]

SAMPLE_RATE = 60.0  # [Hz], README: "Sample time is 1/60 s"
DENSITY = 1.2187  # [kg/m^3], the authors' Rho (utils/parameters.py)
GRAVITY = 9.8  # [m/s^2], the authors' g

# File column -> trajectory channel name (airshipsim names, SI, radians).
COLUMNS = {
    "p_1": "north",
    "p_2": "east",
    "p_3": "down",
    "e_1": "phi",
    "e_2": "theta",
    "e_3": "psi",
    "vb_1": "u",
    "vb_2": "v",
    "vb_3": "w",
    "wb_1": "p",
    "wb_2": "q",
    "wb_3": "r",
}
_CONSTANT = ("rb_series_1", "rb_series_2", "rb_series_3", "Fl_series", "Fr_series")


@dataclass(frozen=True)
class RGBlimpFlight:
    """One RGBlimp flight.

    Attributes
    ----------
    name : str
        File stem, e.g. ``"data_121"``.
    data : pandas.DataFrame
        ``time`` [s] and the measured channels ``north, east, down`` [m], ``phi, theta, psi``
        [rad], ``u, v, w`` [m/s], ``p, q, r`` [rad/s].
    rb : tuple of 3 float
        Gondola position in body axes relative to the centre of buoyancy [m].
    thrust_left, thrust_right : float
        Propeller thrusts Fl, Fr [N].
    raw : pandas.DataFrame
        The file as read.
    """

    name: str
    data: pd.DataFrame
    rb: tuple
    thrust_left: float
    thrust_right: float
    raw: pd.DataFrame

    @property
    def time(self) -> np.ndarray:
        """Sample times [s], ``row / 60``."""
        return self.data["time"].to_numpy()

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return float(self.time[-1])

    def initial_state(self) -> InitialState:
        """The first row as an initial state of the body origin (centre of buoyancy)."""
        row = self.data.iloc[0]
        return InitialState(
            position_n=tuple(row[["north", "east", "down"]]),
            euler=tuple(row[["phi", "theta", "psi"]]),
            velocity_b=tuple(row[["u", "v", "w"]]),
            rates_b=tuple(row[["p", "q", "r"]]),
        )


def read_rgblimp_csv(path: str | os.PathLike[str]) -> RGBlimpFlight:
    """Read one RGBlimp CSV file.

    Raises
    ------
    ValueError
        A column is missing or not finite, or the gondola position or a thrust changes
        within the flight (the message names the file and the column).
    """
    path = Path(path)
    raw = pd.read_csv(path)
    needed = [*COLUMNS, *_CONSTANT]
    missing = [c for c in needed if c not in raw.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing}")
    values = raw[needed].to_numpy(dtype=float)
    if len(raw) < 2 or not np.all(np.isfinite(values)):
        raise ValueError(f"{path}: need at least two rows of finite numbers in {needed}")
    for column in _CONSTANT:
        if np.ptp(raw[column].to_numpy(dtype=float)) > 0.0:
            raise ValueError(f"{path}: column {column} changes within the flight")
    data = raw[list(COLUMNS)].rename(columns=COLUMNS).astype(float)
    data.insert(0, "time", np.arange(len(raw)) / SAMPLE_RATE)
    first = raw.iloc[0]
    return RGBlimpFlight(
        name=path.stem,
        data=data,
        rb=tuple(float(first[c]) for c in _CONSTANT[:3]),
        thrust_left=float(first["Fl_series"]),
        thrust_right=float(first["Fr_series"]),
        raw=raw,
    )


def rgblimp_environment() -> Environment:
    """The authors' environment: density 1.2187 kg/m^3, g = 9.8 m/s^2, calm air."""
    return Environment(
        atmosphere=ConstantDensityAtmosphere(density=DENSITY), gravity=ConstantGravity(GRAVITY)
    )


def rgblimp_vehicle(rb: Iterable[float], spec: VehicleSpec | None = None) -> VehicleSpec:
    """The RGBlimp with its gondola (the ``[[masses]]`` entry ``"gondola"``) at ``rb``.

    The thrusters move with it to ``x = rb_x``, ``z = rb_z`` (their ``y`` stays): the
    authors' thrust pitch moment is ``(Fl + Fr) rb_z``.

    Parameters
    ----------
    rb : (3,) gondola position relative to the centre of buoyancy, body axes [m]
    spec : VehicleSpec, optional
        Default the bundled ``rgblimp`` preset.
    """
    spec = load_vehicle("rgblimp") if spec is None else spec
    rb = tuple(float(c) for c in rb)
    if not any(m.name == "gondola" for m in spec.masses):
        raise ValueError(f"vehicle '{spec.name}' has no [[masses]] entry named 'gondola'")
    masses = tuple(
        dataclasses.replace(m, position=rb) if m.name == "gondola" else m for m in spec.masses
    )
    thrusters = tuple(
        dataclasses.replace(t, position=(rb[0], t.position[1], rb[2])) for t in spec.thrusters
    )
    return dataclasses.replace(spec, masses=masses, thrusters=thrusters)


def replay(
    flight: RGBlimpFlight,
    spec: VehicleSpec | None = None,
    *,
    substeps: int = 1,
    env: Environment | None = None,
    method: str = "rk4",
    horizon: float | None = None,
) -> Trajectory:
    """Simulate a flight open loop from its first row with its thrusts held.

    Parameters
    ----------
    flight : RGBlimpFlight
    spec : VehicleSpec, optional
        Default the ``rgblimp`` preset; its gondola is moved to ``flight.rb``.
    substeps : int
        Integration steps per sample: ``dt = 1 / (60 substeps)`` [s]; output at the samples.
    env : Environment, optional
        Default ``rgblimp_environment()``.
    method : str
        Integrator (``simulate``).
    horizon : float, optional
        Simulate this long [s] (at least the flight) and keep the flight's samples: flights
        replayed with one horizon share one compiled loop.

    Returns
    -------
    Trajectory
        At the flight's sample times.
    """
    from airshipsim.build.model import build_model
    from airshipsim.sim.trajectory import Trajectory

    model = build_model(rgblimp_vehicle(flight.rb, spec))
    thrust = {"thrust_left": flight.thrust_left, "thrust_right": flight.thrust_right}
    u = np.array([thrust.get(name, 0.0) for name in model.input_names])
    samples = len(flight.data)
    steps = max(samples - 1, round((horizon or 0.0) * SAMPLE_RATE))
    traj = simulate(
        model,
        duration=steps / SAMPLE_RATE,
        dt=1.0 / (SAMPLE_RATE * substeps),
        initial=flight.initial_state(),
        inputs=u,
        env=env if env is not None else rgblimp_environment(),
        method=method,
        save_every=substeps,
    )
    if steps == samples - 1:
        return traj
    keep = slice(0, min(samples, len(traj.time)))
    return Trajectory(
        traj.time[keep], traj.states[keep], traj.inputs[keep], model, traj.env, traj.status
    )


class ReplayMetrics(NamedTuple):
    """Simulation against data (calm air: speed = airspeed).

    Attributes
    ----------
    rmse_position : RMS over the samples with ``t <= window`` of the 3-D position error [m]
    mean_speed_sim, mean_speed_data : mean of ``|v_b|`` over the whole flight [m/s]
    final_pitch_sim, final_pitch_data : pitch angle at the last sample [rad]
    """

    rmse_position: float
    mean_speed_sim: float
    mean_speed_data: float
    final_pitch_sim: float
    final_pitch_data: float


def replay_metrics(flight: RGBlimpFlight, traj: Trajectory, window: float = 5.0) -> ReplayMetrics:
    """Position RMSE over the first ``window`` seconds [s], mean speed and final pitch.

    Computed from ``traj.states`` (no channel evaluation, so no compilation per length).
    """
    if len(traj.time) != len(flight.data) or not traj.status.ok:
        raise ValueError(f"{flight.name}: the trajectory does not cover the flight's samples")
    d = flight.data
    lay = traj.model.layout
    sim_p = traj.states[:, lay.slice("p_n")]
    sim_v = traj.states[:, lay.slice("nu")][:, :3]
    q_end = traj.states[-1, lay.slice("q_nb")]
    keep = flight.time <= window + 1e-9
    error = np.linalg.norm(sim_p - d[["north", "east", "down"]].to_numpy(), axis=1)[keep]
    speed_data = np.linalg.norm(d[["u", "v", "w"]].to_numpy(), axis=1)
    return ReplayMetrics(
        rmse_position=float(np.sqrt(np.mean(error**2))),
        mean_speed_sim=float(np.mean(np.linalg.norm(sim_v, axis=1))),
        mean_speed_data=float(np.mean(speed_data)),
        # a NumPy quaternion: quat_to_euler (jax.numpy) takes it as it takes a jax.Array
        final_pitch_sim=float(quat_to_euler(cast("jax.Array", q_end))[1]),
        final_pitch_data=float(d["theta"].iloc[-1]),
    )
