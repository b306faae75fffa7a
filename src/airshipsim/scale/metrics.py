"""What a sweep keeps of every run: statistics of channels and user functions, in JAX.

Metrics are computed inside the compiled, vmapped run from the saved samples, so a chunk
returns a few numbers per run instead of its trajectories. Channels: the states
(``analysis.output_error.STATE_CHANNELS``: north, east, down [m], phi, theta, psi [rad],
u, v, w [m/s], p, q, r [rad/s]), ``altitude`` [m] and the inputs by name.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import jax.numpy as jnp

from airshipsim.analysis.output_error import STATE_CHANNELS, saved_channels

if TYPE_CHECKING:
    from collections.abc import Mapping

    import jax
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = ["Metric", "STATISTICS", "channel_table", "parse_metric"]

STATISTICS = {
    "final": lambda y: y[-1],
    "initial": lambda y: y[0],
    "max": jnp.max,
    "min": jnp.min,
    "mean": jnp.mean,
    "max_abs": lambda y: jnp.max(jnp.abs(y)),
    "rms": lambda y: jnp.sqrt(jnp.mean(y**2)),
}


@dataclass(frozen=True)
class Metric:
    """One number per run.

    Either ``statistic`` of ``channel`` (``STATISTICS``: final, initial, max, min, mean,
    max_abs, rms over the saved samples), or ``function(time, channels) -> scalar``, a
    JAX-traceable function of the sample times (N,) [s] and a dict of channels (N,) each.
    Functions must be importable (module level) for a process pool; Dask pickles closures too.
    """

    name: str
    channel: str | None = None
    statistic: str = "final"
    function: Callable | None = None

    def __post_init__(self) -> None:
        if self.function is None:
            if self.statistic not in STATISTICS:
                raise ValueError(
                    f"metric {self.name!r}: statistic {self.statistic!r} not in {tuple(STATISTICS)}"
                )
            if self.channel is None:
                raise ValueError(f"metric {self.name!r}: give a channel or a function")

    def evaluate(
        self, time: Float[Array, " N"], channels: Mapping[str, Float[Array, " N"]]
    ) -> Float[Array, ""]:
        if self.function is not None:
            return jnp.asarray(self.function(time, channels), dtype=float).reshape(())
        if self.channel not in channels:
            raise ValueError(
                f"metric {self.name!r}: no channel {self.channel!r}; have {sorted(channels)}"
            )
        # a metric without a function has a channel (__post_init__)
        return STATISTICS[self.statistic](channels[cast("str", self.channel)])

    def fingerprint(self) -> str:
        """Identifies the metric across processes (a function by its name and code)."""
        f = self.function
        code = "" if f is None else f"{f.__module__}.{f.__qualname__}:{_code_hash(f)}"
        return f"{self.name}|{self.channel}|{self.statistic}|{code}"


def _code_hash(f: Callable) -> str:
    code = getattr(f, "__code__", None)
    data = repr(f) if code is None else code.co_code + repr(code.co_consts).encode()
    data = data if isinstance(data, bytes) else data.encode()
    return hashlib.sha256(data).hexdigest()[:16]


def parse_metric(text: str) -> Metric:
    """``"max:altitude"`` -> ``Metric("max_altitude", "altitude", "max")``."""
    statistic, _, channel = text.partition(":")
    if not channel:
        raise ValueError(f"metric {text!r}: write STATISTIC:CHANNEL, e.g. 'max:altitude'")
    return Metric(f"{statistic}_{channel}", channel, statistic)


def channel_names(model: Model) -> list[str]:
    """Names of the channels that ``channel_table`` gives for ``model`` (metrics read them)."""
    return [*STATE_CHANNELS, "altitude", *model.input_names]


def channel_table(
    xs: Float[Array, "N n_x"], us: Float[Array, "N n_u"], model: Model
) -> dict[str, jax.Array]:
    """``{channel: (N,) array}`` of saved states ``xs`` (N, n_x) and inputs ``us`` (N, n_u)."""
    columns = saved_channels(xs, model.layout, STATE_CHANNELS)
    table = {name: columns[:, k] for k, name in enumerate(STATE_CHANNELS)}
    table["altitude"] = -table["down"]
    for k, name in enumerate(model.input_names):
        table[name] = us[:, k]
    return table
