"""JSBSimAero against JSBSim: the time to get ZLT-NT's aerodynamic wrench at one state.

What is measured, in one run (medians of ``--repeats`` repeats):

* JSBSim 1.3.3: setting a state (``ic/...``) and ``run_ic()``, per state. The Python binding
  has no call that runs FGAerodynamics alone, so this runs every model once (FCS,
  propulsion, gas cells, aerodynamics ...); it is how ``tests/test_jsbsim_aero.py`` reads
  JSBSim's aerodynamics and an upper bound of their cost.
* ``JSBSimAero`` (the same ``datcom_aero.xml``): one state under ``jit``, and ``vmap`` over
  ``--states`` states under ``jit``, per state, after compilation (``block_until_ready``).

Usage: ``python bench/jsbsim_aero.py [--states 1000] [--repeats 7]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import jsbsim
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from airshipsim.environment.environment import Environment  # noqa: E402
from airshipsim.forces.aerodynamics.jsbsim_aero import FT, PSF  # noqa: E402
from test_jsbsim_aero import ROOT, SURFACE_LIMIT, _flight_state, _states, _zlt_model  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    states = _states(args.states)

    fdm = jsbsim.FGFDMExec(str(ROOT))
    fdm.set_debug_level(0)
    fdm.load_model("ZLT-NT")
    jsb = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        for u, v, w, p, q, r, h, de, dr in states[:200]:
            fdm["ic/h-sl-ft"], fdm["ic/u-fps"], fdm["ic/v-fps"] = h / FT, u / FT, v / FT
            fdm["ic/w-fps"], fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"] = w / FT, p, q
            fdm["ic/r-rad_sec"], fdm["fcs/pitch-trim-cmd-norm"] = r, de
            fdm["fcs/yaw-trim-cmd-norm"] = dr
            fdm.run_ic()
            fdm["forces/fbx-aero-lbs"]
        jsb.append((time.perf_counter() - start) / 200)
    metrics = {k: fdm[k] for k in ("metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft")}
    model = _zlt_model(metrics)
    air = Environment().atmosphere(jnp.asarray(states[:, 6]))
    inputs = jnp.column_stack(
        [
            SURFACE_LIMIT * states[:, 7],
            SURFACE_LIMIT * states[:, 8],
            jnp.full(len(states), 2130.0 * PSF),
        ]
    )

    def one(nu, h, air, u):
        return model(_flight_state(nu, h, air, u))

    single = jax.jit(one)
    batch = jax.jit(jax.vmap(one))
    nu, h = jnp.asarray(states[:, :6]), jnp.asarray(states[:, 6])
    air0 = jax.tree_util.tree_map(lambda a: a[0], air)
    single(nu[0], h[0], air0, inputs[0]).block_until_ready()
    batch(nu, h, air, inputs).block_until_ready()
    one_state, batched = [], []
    for _ in range(args.repeats):
        start = time.perf_counter()
        for k in range(200):
            single(nu[k], h[k], air0, inputs[k]).block_until_ready()
        one_state.append((time.perf_counter() - start) / 200)
        start = time.perf_counter()
        batch(nu, h, air, inputs).block_until_ready()
        batched.append((time.perf_counter() - start) / len(states))
    j, s, b = (statistics.median(x) for x in (jsb, one_state, batched))
    print(f"JSBSim run_ic per state:            {j * 1e6:9.2f} us")
    print(f"JSBSimAero jit, one state per call: {s * 1e6:9.2f} us  ({j / s:6.2f}x JSBSim)")
    print(f"JSBSimAero jit+vmap, per state:     {b * 1e6:9.2f} us  ({j / b:6.2f}x JSBSim)")
    print(
        f"({len(states)} states in the batch, medians of {args.repeats}; {np.__name__} "
        f"{np.__version__}, jax {jax.__version__}, CPU: {jax.devices()[0].platform})"
    )


if __name__ == "__main__":
    main()
