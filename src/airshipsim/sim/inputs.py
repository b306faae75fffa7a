"""Initial states and input schedules for ``simulate``."""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.core.dynamics import require_planar
from airshipsim.environment.earth import FlatEarth, RoundEarth, ned_to_ecef_dcm
from airshipsim.environment.environment import Environment
from airshipsim.frames import euler_to_quat, quat_normalize, quat_to_dcm
from airshipsim.state import RIGID_BODY_LAYOUT

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = ["InitialState", "InputSchedule"]


@dataclass(frozen=True)
class InitialState:
    """Initial condition of the body origin.

    Attributes
    ----------
    position_n : (3,) position of the body origin in NED [m] on the flat earth; altitude is
        ``-down``.
    euler : (3,) ZYX Euler angles roll, pitch, yaw relative to local NED [rad]; ignored if
        ``quaternion`` is given.
    velocity_b : (3,) body velocity of the origin relative to the earth [m/s].
    rates_b : (3,) body angular rates p, q, r [rad/s], relative to the Earth, or to inertial
        space with ``rates_relative_to="inertial"`` (the same on the flat earth).
    quaternion : (4,) optional attitude ``q_nb`` (scalar first), normalized on use.
    extra : dict, optional
        Values of states after the rigid-body ones by name (``model.layout.names``), e.g.
        ``{"mass_fuel": 12.0, "actuator_thrust_port": 1.5}``; the others take the model's
        defaults (``model.initial_extra``: actuators 0, masses as in the vehicle file).
    latitude_deg, longitude_deg : float, optional
        Geodetic latitude in [-90, 90] and longitude of the body origin [deg], for a round
        earth (``Environment(earth=asim.WGS84())``), which needs them.
    altitude : float, optional
        Height of the body origin above the ellipsoid [m] on a round earth; on the flat earth
        the same as ``position_n = (0, 0, -altitude)``.
    rates_relative_to : {"earth", "inertial"}
        The frame ``rates_b`` are relative to.
    """

    position_n: tuple = (0.0, 0.0, 0.0)
    euler: tuple = (0.0, 0.0, 0.0)
    velocity_b: tuple = (0.0, 0.0, 0.0)
    rates_b: tuple = (0.0, 0.0, 0.0)
    quaternion: tuple | None = None
    extra: dict | None = None
    latitude_deg: float | None = None
    longitude_deg: float | None = None
    altitude: float | None = None
    rates_relative_to: str = "earth"

    def __post_init__(self) -> None:
        for name in ("latitude_deg", "longitude_deg", "altitude"):
            value = getattr(self, name)
            if value is not None and not np.isfinite(float(value)):
                raise ValueError(f"InitialState.{name} must be a finite number, got {value}")
        if self.latitude_deg is not None and not -90.0 <= float(self.latitude_deg) <= 90.0:
            raise ValueError(
                f"InitialState.latitude_deg must be in [-90, 90] deg, got {self.latitude_deg}"
            )
        if self.rates_relative_to not in ("earth", "inertial"):
            raise ValueError(
                "InitialState.rates_relative_to must be 'earth' or 'inertial', got "
                f"{self.rates_relative_to!r}"
            )
        geodetic = self.latitude_deg is not None or self.longitude_deg is not None
        if geodetic and np.any(np.asarray(self.position_n, dtype=float) != 0):
            raise ValueError(
                "InitialState: give either position_n (flat earth) or latitude_deg, "
                "longitude_deg and altitude (round earth), not both"
            )
        if self.altitude is not None and float(np.asarray(self.position_n, dtype=float)[2]):
            raise ValueError("InitialState: give either position_n's down or altitude, not both")
        for name, n in (("position_n", 3), ("euler", 3), ("velocity_b", 3), ("rates_b", 3)):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n,) or not np.all(np.isfinite(value)):
                raise ValueError(f"InitialState.{name} must be {n} finite numbers, got {value}")
        if self.quaternion is not None:
            q = np.asarray(self.quaternion, dtype=float)
            if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) == 0:
                raise ValueError(f"InitialState.quaternion must be 4 finite numbers, not 0: {q}")

    def to_state(self, model: Model, env: Environment | None = None) -> Float[Array, " n_x"]:
        """State vector ``x0`` for ``model`` in ``env`` (default ``Environment()``: the flat
        earth); extra states take the model's initial values, gas and film temperatures the
        ambient air's at the body origin, unless ``extra`` gives them."""
        earth = None if env is None else env.earth
        rigid = self.rigid_state(earth)
        extra = self.extra_state(model)
        if model.thermal is not None:
            given = set(self.extra or {})
            names = model.layout.names[RIGID_BODY_LAYOUT.size :]
            height = float((earth or FlatEarth()).height(np.asarray(rigid[:3])))
            atmosphere = (env or Environment()).atmosphere
            ambient = float(atmosphere(height).temperature)  # type: ignore[operator]
            for name in ("gas_temperature", "film_temperature"):
                if name in names and name not in given:
                    extra[names.index(name)] = ambient
        x0 = jnp.concatenate([rigid, jnp.asarray(extra)])
        if model.options.planar:
            require_planar(x0, "InitialState")
        return x0

    def rigid_state(self, earth: FlatEarth | RoundEarth | None = None) -> Float[Array, " 13"]:
        """``[p, q_nb, nu]`` (13,): the rigid-body part of ``to_state``, for any model; ``p``
        is NED on the flat earth (default), ECEF on a round one [m]."""
        if self.quaternion is not None:
            q = quat_normalize(jnp.asarray(self.quaternion, dtype=float))
        else:
            q = _euler_to_quat(*np.asarray(self.euler, dtype=float))
        rates = jnp.asarray(self.rates_b, dtype=float)
        if isinstance(earth, RoundEarth):
            if self.latitude_deg is None or self.longitude_deg is None:
                raise ValueError(
                    "InitialState: a round earth needs latitude_deg and longitude_deg (and "
                    "altitude) instead of position_n"
                )
            latitude, longitude = np.deg2rad(self.latitude_deg), np.deg2rad(self.longitude_deg)
            position = earth.geodetic_to_ecef(latitude, longitude, float(self.altitude or 0.0))
            if self.rates_relative_to == "inertial":
                R_en = ned_to_ecef_dcm(latitude, longitude)
                R_nb = quat_to_dcm(q)
                rates = rates - R_nb.T @ (R_en.T @ earth.omega_ie_e())
        else:
            if self.latitude_deg is not None or self.longitude_deg is not None:
                raise ValueError(
                    "InitialState: latitude_deg and longitude_deg need a round earth "
                    "(Environment(earth=asim.WGS84())); on the flat earth give position_n"
                )
            position_n = np.array(self.position_n, dtype=float)
            if self.altitude is not None:
                position_n[2] = -float(self.altitude)
            position = jnp.asarray(position_n)
        return jnp.concatenate([position, q, jnp.asarray(self.velocity_b, dtype=float), rates])

    def extra_state(self, model: Model) -> np.ndarray:
        """The states after the rigid body (actuators, masses): the model's initial values,
        overridden by ``extra``."""
        n_rigid = RIGID_BODY_LAYOUT.size
        extra = np.zeros(model.n_states - n_rigid)
        defaults = np.asarray(model.initial_extra, dtype=float)
        extra[: defaults.shape[0]] = defaults
        names = model.layout.names[n_rigid:]
        for name, value in (self.extra or {}).items():
            if name not in names:
                raise ValueError(
                    f"InitialState.extra: no state {name!r}; the extra states are {list(names)}"
                )
            extra[names.index(name)] = float(value)
        return extra


_euler_to_quat = jax.jit(euler_to_quat)  # one dispatch instead of nine at each start

SHORT_SCHEDULE = 64  # rows up to which a schedule is searched by comparing with every time


class InputSchedule(eqx.Module):
    """Inputs as a time table held constant between rows (zero-order hold).

    ``u(t) = values[k]`` for ``times[k] <= t < times[k+1]``; before ``times[0]`` the first
    row, after the last time the last row.

    Parameters
    ----------
    times : (K,) strictly increasing [s]
    values : (K, n_u) input rows [units of each input]
    """

    times: jax.Array
    values: jax.Array

    def __init__(self, times: npt.ArrayLike, values: npt.ArrayLike):
        times = np.asarray(times, dtype=float).reshape(-1)
        values = np.asarray(values, dtype=float)
        if values.ndim == 1:
            values = values.reshape(len(times), -1)
        if values.shape[0] != times.shape[0] or times.size == 0:
            raise ValueError(
                f"InputSchedule: {times.size} times but {values.shape[0]} rows of values"
            )
        if np.any(np.diff(times) <= 0) or not np.all(np.isfinite(times)):
            raise ValueError("InputSchedule: times must be finite and strictly increasing")
        if not np.all(np.isfinite(values)):
            raise ValueError("InputSchedule: values must be finite")
        self.times = jnp.asarray(times)
        self.values = jnp.asarray(values)

    @property
    def n_inputs(self) -> int:
        """Number of inputs per row."""
        return self.values.shape[1]

    def __call__(self, t: ArrayLike) -> Float[Array, " n_u"]:
        n = self.times.shape[0]
        if n == 1:
            return self.values[0]
        # comparing with every time fuses into one kernel; a binary search is a loop, cheaper
        # only for long tables
        method = "compare_all" if n <= SHORT_SCHEDULE else "scan"
        k = jnp.clip(jnp.searchsorted(self.times, t, side="right", method=method) - 1, 0, n - 1)
        return self.values[k]
