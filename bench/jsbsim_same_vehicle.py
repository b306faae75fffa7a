"""airshipsim and JSBSim flying the same airship: JSBSim's ZLT-NT, imported (issue [K] item 4).

What is measured, in one process
--------------------------------
* JSBSim: ``FGFDMExec.run()`` steps/s of its own ZLT-NT (``bench/jsbsim_ref.py``: reset00,
  300 m, 5 m/s, weigh-off, engines running), at each step size.
* airshipsim: the same aircraft file imported with ``airshipsim.io.jsbsim.load_aircraft``
  (mass balance, gas cell and ballonets, engines as thrust inputs, the added mass, the DATCOM
  aerodynamics evaluated in JAX), flown with ``asim.simulate`` (RK4) from 300 m at 5 m/s with
  2 kN of thrust on each side engine; the whole call (the compiled loop, the history to
  NumPy, the ``Trajectory``), compiled first and not timed. At JSBSim's step it runs with
  RK4 (four evaluations of the right-hand side a step) and with Adams-Bashforth 2
  (``method="ab2"``, one evaluation a step, as JSBSim's integrators), saving every step, and
  with Adams-Bashforth 2 saving every twelfth step (10 Hz; JSBSim's loop saves nothing).

Both are timed as medians of ``--repeats`` runs of ``--seconds`` simulated seconds, at the
same step (default 1/120 s, JSBSim's default) and at each tool's own step: JSBSim's airship
scripts run at 1/480 s and its added mass needs a small step (it lags one frame); airshipsim
at 0.05 s, where RK4 agrees with 0.01 s (printed: the largest position difference). The
runs of a row alternate, so that a slow spell of the machine hits both tools.

The two vehicles are not the same model (docs/jsbsim.md, "Not imported yet": JSBSim's engines,
ground reactions and gas thermodynamics are not imported), so this compares the cost of
a step of comparable content, not trajectories.

How to run::

    python bench/jsbsim_same_vehicle.py            # a few minutes on 2 cores
    python bench/jsbsim_same_vehicle.py --quick
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from jsbsim_ref import _build_fdm, _quiet  # noqa: E402  (beside this file)

import airshipsim as asim  # noqa: E402
from airshipsim.io.jsbsim import JSBSimFileError, import_tables, load_aircraft  # noqa: E402

GIVEN = ("buoyant_forces/gas-cell/pressure-psf", "aero/constants/added-mass/tweak-factor")
THRUST = 2000.0  # [N] on each side engine


def imported_model():
    """ZLT-NT imported with what the importer cannot map left out, the gas-cell pressure and
    the added mass's tweak factor given as JSBSim holds them after its weigh-off."""
    try:
        import_tables("ZLT-NT")
    except JSBSimFileError as exc:
        skip = eval(str(exc).split("pass skip=")[1].split(" (CLI")[0])
    with _quiet():
        fdm = _build_fdm(1 / 120)
        given = {name: fdm[name] for name in GIVEN}
    spec = load_aircraft("ZLT-NT", skip=skip, given=given)
    return asim.build_model(spec)


def airshipsim_run(model, seconds: float, dt: float, method: str = "rk4", save_every: int = 1):
    """A call of ``simulate`` (compiled by its first call) and the run it returns."""
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("thrust_engine0")] = THRUST
    u[model.input_names.index("thrust_engine1")] = THRUST
    initial = asim.InitialState(position_n=(0.0, 0.0, -300.0), velocity_b=(5.0, 0.0, 0.0))

    def run():
        return asim.simulate(
            model, seconds, dt, initial=initial, inputs=u, method=method, save_every=save_every
        )

    return run, run()


def jsbsim_run(seconds: float, dt: float):
    """A run of JSBSim's ZLT-NT for ``seconds`` at step ``dt`` [s] (its set-up not timed)."""

    def run():
        with _quiet():
            fdm = _build_fdm(dt)
            t0 = time.perf_counter()
            for _ in range(round(seconds / dt)):
                fdm.run()
            return time.perf_counter() - t0

    return run


def rates(runs: dict, steps: dict, repeats: int) -> dict[str, float]:
    """Median steps/s of each run, the runs alternating ``repeats`` times."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            t0 = time.perf_counter()
            took = run()
            times[name].append(took if isinstance(took, float) else time.perf_counter() - t0)
    return {name: steps[name] / statistics.median(t) for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated time [s]")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="10 s, 3 repeats")
    args = parser.parse_args()
    seconds, repeats = (10.0, 3) if args.quick else (args.seconds, args.repeats)
    model = imported_model()
    same, own = 1 / 120, 1 / 480
    ours = {  # label: (dt, method, save_every)
        "RK4, every step saved": (same, "rk4", 1),
        "AB2, every step saved": (same, "ab2", 1),
        "AB2, saved at 10 Hz": (same, "ab2", 12),
        "RK4 at its own step": (0.05, "rk4", 1),
    }
    runs, steps, trajs = {}, {}, {}
    for label, (dt, method, every) in ours.items():
        runs[label], trajs[label] = airshipsim_run(model, seconds, dt, method, every)
        if not trajs[label].status.ok:
            raise SystemExit(f"airshipsim {label}: {trajs[label].status.message}")
        steps[label] = round(seconds / dt)
    for dt in (same, own):
        runs[f"JSBSim {dt:g}"], steps[f"JSBSim {dt:g}"] = (
            jsbsim_run(seconds, dt),
            round(seconds / dt),
        )
    rate = rates(runs, steps, repeats)
    _, fine = airshipsim_run(model, seconds, 0.01)
    coarse = trajs["RK4 at its own step"]
    p_fine = fine.states[::5, 0:3]
    gap = float(np.max(np.abs(coarse.states[:, 0:3] - p_fine[: len(coarse.states)])))
    ab2_gap = float(
        np.max(
            np.abs(
                trajs["AB2, every step saved"].states[:, :3]
                - trajs["RK4, every step saved"].states[:, :3]
            )
        )
    )
    import jsbsim

    print(f"ZLT-NT, {seconds:g} s simulated, medians of {repeats}; JSBSim {jsbsim.__version__}, "
          f"airshipsim {asim.__version__}")  # fmt: skip
    print(f"{'airshipsim run':24s} {'dt [s]':>9s} {'steps/s':>9s} {'real time x':>12s} "
          f"{'JSBSim dt [s]':>14s} {'steps/s':>9s} {'real time x':>12s} {'ratio':>6s}")  # fmt: skip
    for label, (dt, _, _) in ours.items():
        jsb_dt = own if label == "RK4 at its own step" else same
        theirs = rate[f"JSBSim {jsb_dt:g}"]
        mine = rate[label]
        ratio = mine * dt / (theirs * jsb_dt)
        print(f"{label:24s} {dt:9.5f} {mine:9.0f} {mine * dt:12.1f} "
              f"{jsb_dt:14.5f} {theirs:9.0f} {theirs * jsb_dt:12.1f} {ratio:6.2f}")  # fmt: skip
    print("ratio: real-time factor ours / JSBSim's (at the same step, the steps/s ratio)")
    print(f"RK4 at 0.05 s against 0.01 s: largest position difference {gap:.2e} m")
    print(f"AB2 against RK4 at {same:.5f} s: largest position difference {ab2_gap:.2e} m")


if __name__ == "__main__":
    main()
