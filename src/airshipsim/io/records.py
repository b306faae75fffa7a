"""Flight records from CSV: a declared column map, units and frames, to ``Trajectory`` names.

A ``ColumnMap`` says which file column holds which channel (``north``, ``east``, ``down``,
``phi``, ``theta``, ``psi``, ``u`` ... ``r``, ``q0`` ... ``q3``, ``input_<name>``), the unit of
each, the frame of the positions and attitudes, the Euler order, and the time column or the
sample rate. ``read_record`` returns a ``FlightRecord`` in airshipsim's conventions (NED, FRD
body axes, SI, radians). Missing velocities and rates can be derived from the positions and
attitudes by a Savitzky-Golay differentiator (``derive_rates``).

Frames: ``"ned"`` (north, east, down; body FRD), ``"enu"`` (east, north, up; body FLU, as
ROS) and ``"nwu"`` (north, west, up; body FLU, as many motion-capture systems). A z-up record
is turned into NED by ``p_ned = T p`` and ``R_nb = T R T_b`` with the fixed axis swaps ``T``
(world) and ``T_b`` (body, FLU to FRD).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import dataclasses
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

if TYPE_CHECKING:
    from jaxtyping import Float

    from airshipsim.core.model import Model
    from airshipsim.sim.inputs import InitialState
    from airshipsim.sim.trajectory import Trajectory

__all__ = [
    "ColumnMap",
    "FlightRecord",
    "read_record",
    "derive_rates",
    "resample",
    "synthetic_record",
    "UNITS",
    "FRAMES",
    "split_unit",
]

UNITS = {
    "m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254, "ft": 0.3048,
    "m/s": 1.0, "cm/s": 0.01, "mm/s": 0.001, "in/s": 0.0254, "ft/s": 0.3048,
    "rad": 1.0, "deg": np.pi / 180.0, "rad/s": 1.0, "deg/s": np.pi / 180.0,
    "N": 1.0, "lbf": 4.4482216152605, "s": 1.0, "ms": 0.001, "1": 1.0, "-": 1.0,
}  # fmt: skip
# World axis swaps to NED, and body axis swaps to FRD.
FRAMES = {
    "ned": (np.eye(3), np.eye(3)),
    "enu": (np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]]), np.diag([1.0, -1, -1])),
    "nwu": (np.diag([1.0, -1, -1]), np.diag([1.0, -1, -1])),
}
POSITION = ("north", "east", "down")
EULER = ("phi", "theta", "psi")
QUATERNION = ("q0", "q1", "q2", "q3")
VELOCITY = ("u", "v", "w")
RATES = ("p", "q", "r")
_DEFAULT_UNIT = {**dict.fromkeys(POSITION, "m"), **dict.fromkeys(EULER, "rad")}
_DEFAULT_UNIT.update({**dict.fromkeys(VELOCITY, "m/s"), **dict.fromkeys(RATES, "rad/s")})


def split_unit(header: str) -> tuple[str, str | None]:
    """``"north [m]"`` -> ``("north", "m")``; a header without ``[unit]`` -> ``(header, None)``
    (the headers ``Trajectory.to_csv`` writes)."""
    name, bracket, rest = header.rpartition(" [")
    if bracket and rest.endswith("]") and name:
        return name, rest[:-1]
    return header, None


@dataclass(frozen=True)
class ColumnMap:
    """How a CSV file holds a flight.

    Attributes
    ----------
    columns : ``{channel: file column}``; channels as in ``Trajectory`` (``north`` ...,
        ``phi``/``theta``/``psi`` or ``q0``..``q3``, ``u`` ..., ``p`` ..., ``input_<name>``)
    units : ``{channel: unit}`` (keys of ``UNITS``); default m, rad, m/s, rad/s, and 1 for
        inputs
    frame : ``"ned"``, ``"enu"`` or ``"nwu"`` of positions, velocities and attitudes
    euler_order : axes of the Euler angles in the file, scipy's convention: ``"ZYX"``
        (intrinsic yaw, pitch, roll: airshipsim's) or any other intrinsic/extrinsic order
    time : file column of the time, or None with ``sample_rate``
    time_unit : ``"s"`` or ``"ms"``
    sample_rate : [Hz] when there is no time column (``t = row / rate``)
    constants : ``{channel: value}`` (in ``units``) of channels the file does not hold, held
        at that value: the zero side position and attitude of a planar test, say
    """

    columns: dict
    units: dict = field(default_factory=dict)
    frame: str = "ned"
    euler_order: str = "ZYX"
    time: str | None = "time"
    time_unit: str = "s"
    sample_rate: float | None = None
    constants: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.frame not in FRAMES:
            raise ValueError(f"ColumnMap.frame must be one of {sorted(FRAMES)}, got {self.frame!r}")
        for channel, unit in self.units.items():
            if unit not in UNITS:
                raise ValueError(
                    f"ColumnMap.units[{channel!r}]: unknown unit {unit!r} ({sorted(UNITS)})"
                )
        if (self.time is None) == (self.sample_rate is None):
            raise ValueError("ColumnMap: give a time column or a sample_rate, not both")
        both = sorted(set(self.columns) & set(self.constants))
        if both:
            raise ValueError(f"ColumnMap: channels {both} are both columns and constants")
        has = set(self.columns) | set(self.constants)
        if not set(POSITION) <= has:
            raise ValueError(f"ColumnMap.columns needs the position {POSITION}")
        if not (set(EULER) <= has or set(QUATERNION) <= has):
            raise ValueError(f"ColumnMap.columns needs the attitude {EULER} or {QUATERNION}")


@dataclass(frozen=True)
class FlightRecord:
    """A measured flight in airshipsim's conventions.

    Attributes
    ----------
    name : str
    data : DataFrame with ``time`` [s], ``north, east, down`` [m], ``phi, theta, psi`` [rad],
        and, when given or derived, ``u, v, w`` [m/s], ``p, q, r`` [rad/s], ``input_<name>``
    source : file it came from
    """

    name: str
    data: pd.DataFrame
    source: str = ""

    @property
    def time(self) -> np.ndarray:
        """Sample times [s]."""
        return self.data["time"].to_numpy()

    def __getitem__(self, channel: str) -> np.ndarray:
        return self.data[channel].to_numpy()

    def initial_state(self) -> InitialState:
        """The first sample as an ``InitialState`` (needs velocities and rates)."""
        from airshipsim.sim.inputs import InitialState

        missing = [c for c in (*VELOCITY, *RATES) if c not in self.data]
        if missing:
            raise ValueError(f"{self.name}: no {missing}; use derive_rates(record) first")
        row = self.data.iloc[0]
        return InitialState(
            position_n=tuple(row[list(POSITION)]),
            euler=tuple(row[list(EULER)]),
            velocity_b=tuple(row[list(VELOCITY)]),
            rates_b=tuple(row[list(RATES)]),
        )

    def inputs(self, model: Model) -> Float[np.ndarray, "T n_u"]:
        """``(T, n_u)`` inputs in ``model.input_names`` order (0 where the record has none)."""
        out = np.zeros((len(self.data), model.n_inputs))
        for i, name in enumerate(model.input_names):
            if f"input_{name}" in self.data:
                out[:, i] = self.data[f"input_{name}"].to_numpy()
        return out


def _dcm_from_file(frame_data: pd.DataFrame, cmap: ColumnMap) -> Float[np.ndarray, "n 3 3"]:
    if set(QUATERNION) <= set(cmap.columns):
        q = frame_data[list(QUATERNION)].to_numpy()
        return Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()
    angles = frame_data[list(EULER)].to_numpy()
    order = cmap.euler_order
    # scipy wants the angles in the order of the axes: ZYX -> (psi, theta, phi)
    by_axis = {"X": angles[:, 0], "Y": angles[:, 1], "Z": angles[:, 2]}
    return Rotation.from_euler(
        order, np.column_stack([by_axis[a.upper()] for a in order])
    ).as_matrix()


def read_record(
    path: str | os.PathLike[str], column_map: ColumnMap, name: str | None = None
) -> FlightRecord:
    """Read a flight from a CSV file.

    Raises
    ------
    ValueError
        A declared column is missing (all are named), the time is not strictly increasing
        (the first offending row is named) or too short. Rows with NaN in a declared column
        are dropped with a warning that says how many and in which columns.
    """
    path = Path(path)
    cmap = column_map
    raw = pd.read_csv(path)
    wanted = dict(cmap.columns)
    if cmap.time is not None:
        wanted["time"] = cmap.time
    missing = sorted(c for c in wanted.values() if c not in raw.columns)
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (the file has {list(raw.columns)})")
    table = raw[list(wanted.values())].apply(pd.to_numeric, errors="coerce")
    table.columns = list(wanted)
    for channel, value in cmap.constants.items():
        table[channel] = float(value)
    bad = table.isna().any(axis=1)
    if bad.any():
        where = sorted(c for c in table.columns if table[c].isna().any())
        warnings.warn(
            f"{path}: dropped {int(bad.sum())} of {len(table)} rows with missing or non-numeric "
            f"values in {where}",
            stacklevel=2,
        )
        table = table[~bad].reset_index(drop=True)
    if len(table) < 2:
        raise ValueError(f"{path}: fewer than two usable rows")
    if cmap.time is not None:
        t = table["time"].to_numpy() * UNITS[cmap.time_unit]
    else:
        # no time column: a sample rate (ColumnMap checks)
        t = np.arange(len(table)) / cast(float, cmap.sample_rate)
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"{path}: time is not strictly increasing at row {row} ({t[row - 1]} -> {t[row]})"
        )
    for channel in table.columns:
        unit = cmap.units.get(
            channel, "1" if channel.startswith("input_") else _DEFAULT_UNIT.get(channel, "1")
        )
        table[channel] = table[channel] * UNITS[unit]
    T, T_b = FRAMES[cmap.frame]
    out = pd.DataFrame({"time": t})
    p = table[list(POSITION)].to_numpy() @ T.T
    out[list(POSITION)] = p
    R_nb = T @ _dcm_from_file(table, cmap) @ T_b
    euler_zyx = Rotation.from_matrix(R_nb).as_euler("ZYX")  # psi, theta, phi
    out["phi"], out["theta"], out["psi"] = euler_zyx[:, 2], euler_zyx[:, 1], euler_zyx[:, 0]
    for group in (VELOCITY, RATES):  # body axes: FLU to FRD
        if set(group) <= set(table.columns):
            out[list(group)] = table[list(group)].to_numpy() @ T_b.T
    for channel in table.columns:
        if channel.startswith("input_"):
            out[channel] = table[channel].to_numpy()
    return FlightRecord(name or path.stem, out, str(path))


def derive_rates(record: FlightRecord, window: float = 0.25, polyorder: int = 3) -> FlightRecord:
    """Body velocities and rates from positions and attitudes (Savitzky-Golay derivative).

    Savitzky-Golay fits a polynomial of ``polyorder`` over a sliding ``window`` [s] and
    differentiates it: on uniformly sampled, smooth motion-capture data it is the least-squares
    derivative with a flat passband, exact for polynomials up to ``polyorder`` (chosen over a
    smoothing spline because its noise gain and lag are fixed by the window, not by the data).
    ``u, v, w = R_nb^T p_dot``; ``p, q, r`` from the Euler-angle rates. Needs uniform time.
    """
    from scipy.signal import savgol_filter

    d = record.data
    t = record.time
    dt = float(np.median(np.diff(t)))
    if np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        raise ValueError(f"{record.name}: derive_rates needs uniformly sampled time")
    n = max(polyorder + 2, int(round(window / dt)) | 1)
    n += 1 - n % 2
    if n > len(t):
        raise ValueError(f"{record.name}: {len(t)} samples are fewer than the {n}-sample window")

    def deriv(x):
        return savgol_filter(x, n, polyorder, deriv=1, delta=dt, axis=0)

    p_dot = deriv(d[list(POSITION)].to_numpy())
    phi, theta = d["phi"].to_numpy(), d["theta"].to_numpy()
    psi = np.unwrap(d["psi"].to_numpy())
    R = Rotation.from_euler("ZYX", np.column_stack([psi, theta, phi])).as_matrix()
    v_b = np.einsum("kji,kj->ki", R, p_dot)
    phi_dot, theta_dot, psi_dot = deriv(phi), deriv(theta), deriv(psi)
    p = phi_dot - np.sin(theta) * psi_dot
    q = np.cos(phi) * theta_dot + np.sin(phi) * np.cos(theta) * psi_dot
    r = -np.sin(phi) * theta_dot + np.cos(phi) * np.cos(theta) * psi_dot
    out = d.copy()
    out[list(VELOCITY)] = v_b
    out["p"], out["q"], out["r"] = p, q, r
    return dataclasses.replace(record, data=out)


def resample(record: FlightRecord, dt: float, t0: float | None = None) -> FlightRecord:
    """The record on a uniform time grid of step ``dt`` [s] by linear interpolation.

    Angles are unwrapped before and wrapped after (``psi`` and ``phi`` in (-pi, pi]); inputs
    are held (zero-order), as the simulation applies them. The grid runs from ``t0`` (default
    the first sample) to the last sample.
    """
    if not dt > 0:
        raise ValueError(f"resample: dt must be > 0, got {dt}")
    t = record.time
    start = t[0] if t0 is None else float(t0)
    grid = start + dt * np.arange(int(np.floor((t[-1] - start) / dt + 1e-9)) + 1)
    out = pd.DataFrame({"time": grid})
    for c in record.data.columns:
        if c == "time":
            continue
        y = record.data[c].to_numpy(dtype=float)
        if c.startswith("input_"):
            k = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 1)
            out[c] = y[k]
        elif c in ("phi", "psi"):
            z = np.interp(grid, t, np.unwrap(y))
            out[c] = np.angle(np.exp(1j * z))
        else:
            out[c] = np.interp(grid, t, y)
    return dataclasses.replace(record, data=out)


def synthetic_record(
    traj: Trajectory, noise: dict, seed: int, name: str | None = None
) -> FlightRecord:
    """A ``FlightRecord`` of a simulated ``Trajectory`` with seeded white measurement noise.

    ``noise`` ``{channel: standard deviation}`` [SI] is added to those state channels from
    ``numpy.random.default_rng(seed)`` (channels in the order north ... r, one draw per sample),
    except at the first sample, which a replay takes as the known initial state. The inputs
    are the trajectory's (``input_<name>``).
    """
    rng = np.random.default_rng(seed)
    data = pd.DataFrame({"time": np.asarray(traj.time)})
    for c in (*POSITION, *EULER, *VELOCITY, *RATES):
        values = np.array(traj[c], dtype=float)
        if c in noise:
            values[1:] += rng.normal(0.0, noise[c], len(values) - 1)
        data[c] = values
    for i, input_name in enumerate(traj.model.input_names):
        data[f"input_{input_name}"] = np.asarray(traj.inputs)[: len(data), i]
    return FlightRecord(name or f"synthetic-{seed}", data, "simulation")
