"""``check_vehicle``: load, build and check a vehicle the way ``airshipsim check`` does.

A vehicle passes when its file parses, every table obeys its rules, the model builds, and
every number the right-hand side starts from is finite: mass, CG, inertia, volume, ``M_RB``,
``M_A`` and the inverse of their sum, the initial extra states, and the state derivative
``derivatives(0, x, 0, model, env)`` at rest and at 1 m/s forward, level at sea level in the
US 1976 atmosphere.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.build.model import build_model
from airshipsim.core.diagnosis import non_finite_model_quantity
from airshipsim.core.dynamics import derivatives
from airshipsim.environment import Environment
from airshipsim.vehicle.io import load_vehicle
from airshipsim.vehicle.validation import SpecError, VehicleFileError

if TYPE_CHECKING:
    from airshipsim.core.model import Model
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["check_vehicle", "check_model_finite"]

_PROBE_SPEEDS = (0.0, 1.0)  # [m/s] forward, level, at sea level


def check_model_finite(model: Model) -> None:
    """Raise ``SpecError`` naming the first non-finite quantity of a built model, or the
    first non-finite state derivative at rest or at 1 m/s forward (see the module note)."""
    label = non_finite_model_quantity(model)
    if label is not None:
        raise SpecError("vehicle", "", f"the {label} is not finite")
    names = model.layout.names
    for speed in _PROBE_SPEEDS:
        x_dot = np.asarray(_probe(model, speed))
        bad = np.flatnonzero(~np.isfinite(x_dot))
        if bad.size:
            state = names[int(bad[0])]
            raise SpecError(
                "vehicle",
                "",
                f"the state derivative d{state}/dt is not finite at {speed:g} m/s forward, "
                "level at sea level: a force or a mass makes the model unusable",
            )


@jax.jit
def _probe_jit(model: Model, x: jax.Array) -> jax.Array:
    u = jnp.zeros(model.n_inputs)
    return derivatives(0.0, x, u, model, Environment())


def _probe(model: Model, speed: float) -> jax.Array:
    rigid = jnp.asarray([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0, 0.0, 0.0])
    x = jnp.concatenate([rigid, jnp.asarray(model.initial_extra, dtype=float)])
    return _probe_jit(model, x)


def check_vehicle(
    vehicle: str | os.PathLike[str] | VehicleSpec,
    base: str | os.PathLike[str] | None = None,
    source: str | None = None,
) -> Model:
    """Load (a preset name, a TOML path, or a ``VehicleSpec``), build and check a vehicle.

    Returns the built model. Raises ``VehicleFileError`` whose one-line message names the
    file, then the table and key (or the quantity) at fault; ``base`` as in ``load_vehicle``.
    """
    from airshipsim.vehicle.spec import VehicleSpec

    if isinstance(vehicle, VehicleSpec):
        spec, where = vehicle, source or f"vehicle '{vehicle.name}'"
    else:
        spec = load_vehicle(vehicle, base=base)
        where = source or str(vehicle)
    try:
        with np.errstate(all="ignore"):  # overflow is reported below, as a non-finite number
            model = build_model(spec)
            check_model_finite(model)
    except SpecError as exc:
        raise VehicleFileError(where, exc) from None
    return model
