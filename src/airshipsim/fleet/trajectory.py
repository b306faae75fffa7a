"""``FleetTrajectory``: the results of ``simulate_fleet``, with per-vehicle named channels.

The channels are ``trajectory.output_channels`` of every vehicle (``vmap`` over vehicles and
samples), so they come from the same ``dynamics`` the integrator used; with an interaction
hook each vehicle also has ``interaction_X, _Y, _Z`` [N] and ``interaction_L, _M, _N`` [N m],
the wrench the hook applied at the sample (body axes, about the origin).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.atomic import atomic_path
from airshipsim.sim.trajectory import (
    WRENCH_AXES,
    ChannelAccess,
    SimulationStatus,
    Trajectory,
    ordered_channels,
    output_channels,
)

if TYPE_CHECKING:
    from collections.abc import Callable
    from pathlib import Path

    import numpy.typing as npt
    import pandas as pd

    from airshipsim.core.model import Model
    from airshipsim.environment.environment import Environment

__all__ = ["FleetTrajectory"]


@eqx.filter_jit
def _fleet_channels(ts, Xs, Us, model, env, interaction, batched):
    params, static = eqx.partition(model, eqx.is_array)
    taus = None
    if interaction is not None:
        taus = jax.vmap(lambda t, X: jnp.asarray(interaction(t, X), dtype=float))(ts, Xs)

    def per_vehicle(xs, us, p, tau):
        m = eqx.combine(p, static)
        if tau is None:
            return jax.vmap(output_channels, in_axes=(0, 0, 0, None, None))(ts, xs, us, m, env)
        return jax.vmap(_with_interaction, in_axes=(0, 0, 0, None, None, 0))(
            ts, xs, us, m, env, tau
        )

    axes = (1, 1, 0 if batched else None, None if taus is None else 1)
    return jax.vmap(per_vehicle, in_axes=axes, out_axes=1)(Xs, Us, params, taus)


def _with_interaction(t, x, u, model, env, tau):
    """``output_channels`` plus the interaction wrench ``tau`` (6,) as ``interaction_*``."""
    out = output_channels(t, x, u, model, env)
    for axis, value in zip(WRENCH_AXES, tau, strict=True):
        out[f"interaction_{axis}"] = value
    return out


class FleetTrajectory(ChannelAccess):
    """A fleet's time history: ``fleet["north"]`` is ``(T, N)``, ``fleet.vehicle(i)`` one.

    Attributes
    ----------
    time : numpy.ndarray, shape (T,)
        Sample times [s].
    states : numpy.ndarray, shape (T, N, n_x)
        States of every vehicle (``model.layout``).
    inputs : numpy.ndarray, shape (T, N, n_u)
        Inputs applied from each sample time.
    status : SimulationStatus
        How the run ended; after a divergence the record stops at the last good sample
        of all vehicles and the message names the vehicle.
    model : Model
        The model (a ``stack_models`` stack when the vehicles differ).
    """

    def __init__(
        self,
        time: npt.ArrayLike,
        states: npt.ArrayLike,
        inputs: npt.ArrayLike,
        model: Model,
        env: Environment,
        status: SimulationStatus | None,
        batched_model: bool,
        interaction: Callable[..., npt.ArrayLike] | None,
    ):
        self.time = np.asarray(time, dtype=float)
        self.states = np.asarray(states, dtype=float)
        self.inputs = np.asarray(inputs, dtype=float)
        self.model = model
        self.env = env
        self.status = status or SimulationStatus(ok=True)
        self.interaction = interaction
        self._batched = batched_model
        self._channels: dict[str, np.ndarray] | None = None

    @property
    def n_vehicles(self) -> int:
        """Number of vehicles N."""
        return self.states.shape[1]

    def __len__(self) -> int:
        return len(self.time)

    def __repr__(self) -> str:
        return (
            f"FleetTrajectory({self.n_vehicles} vehicles, {len(self)} samples, "
            f"{self.status.message})"
        )

    def model_of(self, i: int) -> Model:
        """Vehicle ``i``'s ``Model``."""
        if self._batched:
            return jax.tree_util.tree_map(lambda leaf: leaf[i], self.model)
        return self.model

    def vehicle(self, i: int) -> Trajectory:
        """Vehicle ``i`` as a ``Trajectory`` (its own channels, without the interaction)."""
        if not -self.n_vehicles <= i < self.n_vehicles:
            raise IndexError(f"vehicle {i} out of range for {self.n_vehicles} vehicles")
        return Trajectory(
            self.time, self.states[:, i], self.inputs[:, i], self.model_of(i), self.env, self.status
        )

    def _all(self) -> dict[str, np.ndarray]:
        if self._channels is None:
            values = _fleet_channels(
                jnp.asarray(self.time),
                jnp.asarray(self.states),
                jnp.asarray(self.inputs),
                self.model,
                self.env,
                self.interaction,
                self._batched,
            )
            self._channels = {"time": self.time}
            for name in ordered_channels(values, self.model_of(0)):
                self._channels[name] = np.asarray(values[name])
        return self._channels

    def to_dataframe(self, vehicle: int | None = None) -> pd.DataFrame:
        """Channels as a pandas DataFrame: of one vehicle, or of all stacked with a
        ``vehicle`` column (long format, vehicle-major)."""
        import pandas as pd

        channels = self._all()
        rows = range(self.n_vehicles) if vehicle is None else [vehicle]
        frames = []
        for i in rows:
            data = {"time": self.time}
            if vehicle is None:
                data["vehicle"] = np.full(len(self.time), i)
            data.update({k: v[:, i] for k, v in channels.items() if k != "time"})
            frames.append(pd.DataFrame(data))
        return pd.concat(frames, ignore_index=True)

    def to_parquet(self, path: str | Path, vehicle: int | None = None) -> Path:
        """Write ``to_dataframe(vehicle)`` to Parquet atomically; returns the path."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pandas(self.to_dataframe(vehicle), preserve_index=False)
        meta = dict(table.schema.metadata or {})
        meta.update(
            {
                b"airshipsim.vehicles": str(self.n_vehicles).encode(),
                b"airshipsim.status": self.status.message.encode(),
            }
        )
        table = table.replace_schema_metadata(meta)
        return atomic_path(path, lambda p: pq.write_table(table, p))
