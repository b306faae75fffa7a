"""``[[thrusters]]`` and ``[[rotors]]`` of a vehicle file turned into propulsion force models."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.forces.propulsion import Rotor, Thruster

if TYPE_CHECKING:
    import equinox as eqx

    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["propulsion_modules"]


def propulsion_modules(
    spec: VehicleSpec, origin: np.ndarray, first_input: int = 0
) -> tuple[list[eqx.Module], tuple[str, ...]]:
    """Force models and input names of the vehicle's thrusters and rotors.

    Inputs, in file order: ``thrust_<name>`` [N] (and ``vector_<name>`` [rad] for a vectored
    thruster) per thruster with ``max_thrust``; ``speed_<name>`` [rad/s] per rotor.

    Parameters
    ----------
    spec : VehicleSpec
    origin : (3,) datum position of the body origin [m]
    first_input : index in ``u`` of the first propulsion input
    """
    modules: list[eqx.Module]
    names: list[str]
    modules, names = [], []
    for t in spec.thrusters:
        if t.max_thrust is None:
            continue
        thrust_index = first_input + len(names)
        names.append(f"thrust_{t.name}")
        vector_index = None
        if t.vector_axis is not None:
            vector_index = first_input + len(names)
            names.append(f"vector_{t.name}")
        modules.append(
            Thruster(
                position=np.asarray(t.position) - origin,
                direction=t.direction,
                input_index=thrust_index,
                max_thrust=t.max_thrust,
                min_thrust=(
                    -t.reverse_gain * t.max_thrust
                    if t.thrust_curve is None
                    else min(0.0, min(row[1] for row in t.thrust_curve))
                ),
                curve=t.thrust_curve,
                reverse_gain=t.reverse_gain,
                vector_axis=t.vector_axis,
                vector_index=vector_index,
                vector_limits=tuple(math.radians(v) for v in t.vector_limits_deg),
                torque_ratio=t.torque_ratio,
                spin=float(t.spin),
                name=f"thruster_{t.name}",
            )
        )
    for r in spec.rotors:
        names.append(f"speed_{r.name}")
        modules.append(
            Rotor(
                position=np.asarray(r.position) - origin,
                axis=r.axis,
                speed_index=first_input + len(names) - 1,
                k_f=r.k_f,
                k_q=r.k_q,
                spin=float(r.spin),
                max_speed=r.max_speed,
                name=f"rotor_{r.name}",
            )
        )
    return modules, tuple(names)
