"""Where a right-hand-side evaluation of the imported ZLT-NT spends its time.

``derivatives`` of JSBSim's ZLT-NT imported (as in ``bench/jsbsim_same_vehicle.py``), timed
as the median per evaluation over a compiled ``lax.scan`` of forward-Euler steps, for the
whole model and with one part taken out at a time: the JSBSim aerodynamics, the thrusters,
the flight control and actuator lags, and the varying mass (tanks, ballonets and gas as
states). One process; the differences are the parts' costs.

How to run::

    python bench/jsbsim_rhs_parts.py
"""

from __future__ import annotations

import dataclasses
import os
import statistics
import sys
import time

import jax
import jax.numpy as jnp

sys.path.insert(0, os.path.dirname(__file__))
from jsbsim_same_vehicle import imported_model  # noqa: E402  (beside this file)

import airshipsim as asim  # noqa: E402
from airshipsim.core.dynamics import derivatives  # noqa: E402
from airshipsim.state import RIGID_BODY_LAYOUT  # noqa: E402

STEPS = 20000
REPEATS = 9


def compiled_loop(model):
    """A compiled scan of ``STEPS`` Euler steps of ``derivatives`` and its start state."""
    env = asim.Environment()
    u = jnp.zeros(model.n_inputs)
    x0 = asim.InitialState(position_n=(0.0, 0.0, -300.0), velocity_b=(5.0, 0.0, 0.0)).to_state(
        model
    )

    @jax.jit
    def loop(x):
        def body(x, _):
            return x + 1e-4 * derivatives(0.0, x, u, model, env), None

        return jax.lax.scan(body, x, None, length=STEPS)[0]

    loop(x0).block_until_ready()
    return loop, x0


def main() -> None:
    model = imported_model()
    rigid = dataclasses.replace(
        model,
        variable_mass=None,
        actuators=None,
        flight_control=None,
        input_names=model.position_names,
        layout=RIGID_BODY_LAYOUT,
        initial_extra=jnp.zeros(0),
    )
    cases = {
        "whole model": model,
        "without the JSBSim aerodynamics": model.replace(
            forces=tuple(f for f in model.forces if type(f).__name__ != "JSBSimAero")
        ),
        "without the thrusters": model.replace(
            forces=tuple(f for f in model.forces if type(f).__name__ != "Thruster")
        ),
        "rigid body: no varying mass, lags, flight control": rigid,
        "rigid body without any force model": rigid.replace(forces=()),
    }
    loops = {label: compiled_loop(m) for label, m in cases.items()}
    times: dict[str, list[float]] = {label: [] for label in cases}
    for _ in range(REPEATS):  # round robin, so a slow spell of the machine hits every case
        for label, (loop, x0) in loops.items():
            t0 = time.perf_counter()
            loop(x0).block_until_ready()
            times[label].append((time.perf_counter() - t0) / STEPS)
    whole = statistics.median(times["whole model"])
    print(f"{'ZLT-NT imported: derivatives per evaluation':52s} {'[us]':>8s} {'of whole':>9s}")
    for label, ts in times.items():
        t = statistics.median(ts)
        print(f"{label:52s} {t * 1e6:8.2f} {t / whole:9.2f}")
    print(f"medians of {REPEATS} runs of {STEPS} evaluations each")


if __name__ == "__main__":
    main()
