"""airshipsim and JSBSim flying the same airship: JSBSim's ZLT-NT, imported (issue [K] item 4).

What is measured, in one process
--------------------------------
* JSBSim: ``FGFDMExec.run()`` steps/s of its own ZLT-NT (``bench/jsbsim_ref.py``: reset00,
  300 m, 5 m/s, weigh-off, engines running), at each step size.
* airshipsim: the same aircraft file imported with ``airshipsim.io.jsbsim.load_aircraft``
  (mass balance, gas cell and ballonets, engines as thrust inputs, the added mass, the DATCOM
  aerodynamics evaluated in JAX), flown with ``asim.simulate`` (RK4) from 300 m at 5 m/s with
  2 kN of thrust on each side engine; the whole call (the compiled loop, the history to
  NumPy, the ``Trajectory``), compiled first and not timed.

Both are timed as medians of ``--repeats`` runs of ``--seconds`` simulated seconds, at the
same step (default 1/120 s, JSBSim's default) and at each tool's own step: JSBSim's airship
scripts run at 1/480 s and its added mass needs a small step (it lags one frame); airshipsim
at 0.05 s, where RK4 agrees with 0.01 s (printed: the largest position difference).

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


def airshipsim_rate(model, seconds: float, dt: float, repeats: int) -> tuple[float, object]:
    u = np.zeros(model.n_inputs)
    u[model.input_names.index("thrust_engine0")] = THRUST
    u[model.input_names.index("thrust_engine1")] = THRUST
    initial = asim.InitialState(position_n=(0.0, 0.0, -300.0), velocity_b=(5.0, 0.0, 0.0))

    def run():
        return asim.simulate(model, seconds, dt, initial=initial, inputs=u)

    traj = run()  # compile
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        traj = run()
        times.append(time.perf_counter() - t0)
    return round(seconds / dt) / statistics.median(times), traj


def jsbsim_rate(seconds: float, dt: float, repeats: int) -> float:
    rates = []
    with _quiet():
        for _ in range(repeats):
            fdm = _build_fdm(dt)
            n = round(seconds / dt)
            t0 = time.perf_counter()
            for _ in range(n):
                fdm.run()
            rates.append(n / (time.perf_counter() - t0))
    return statistics.median(rates)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated time [s]")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="10 s, 3 repeats")
    args = parser.parse_args()
    seconds, repeats = (10.0, 3) if args.quick else (args.seconds, args.repeats)
    model = imported_model()
    rows = []
    for label, dt_jsb, dt_ours in (("same step", 1 / 120, 1 / 120), ("own step", 1 / 480, 0.05)):
        ours, traj = airshipsim_rate(model, seconds, dt_ours, repeats)
        if not traj.status.ok:
            raise SystemExit(f"airshipsim at dt {dt_ours:g} s: {traj.status.message}")
        theirs = jsbsim_rate(seconds, dt_jsb, repeats)
        rows.append((label, dt_jsb, theirs, dt_ours, ours))
    _, fine = airshipsim_rate(model, seconds, 0.01, 1)
    _, coarse = airshipsim_rate(model, seconds, 0.05, 1)
    p_fine = fine.states[::5, 0:3]
    gap = float(np.max(np.abs(coarse.states[:, 0:3] - p_fine[: len(coarse.states)])))
    import jsbsim

    print(f"ZLT-NT, {seconds:g} s simulated, medians of {repeats}; JSBSim {jsbsim.__version__}, "
          f"airshipsim {asim.__version__}")  # fmt: skip
    print(f"{'':10s} {'JSBSim dt [s]':>14s} {'steps/s':>10s} {'real time x':>12s} "
          f"{'ours dt [s]':>12s} {'steps/s':>10s} {'real time x':>12s} {'ratio':>7s}")  # fmt: skip
    for label, dt_jsb, theirs, dt_ours, ours in rows:
        ratio = ours * dt_ours / (theirs * dt_jsb) if label == "own step" else ours / theirs
        print(f"{label:10s} {dt_jsb:14.5f} {theirs:10.0f} {theirs * dt_jsb:12.1f} "
              f"{dt_ours:12.5f} {ours:10.0f} {ours * dt_ours:12.1f} {ratio:7.2f}")  # fmt: skip
    print("ratio: steps/s ours / JSBSim's at the same step; real-time factors at own steps")
    print(f"RK4 at 0.05 s against 0.01 s: largest position difference {gap:.2e} m")


if __name__ == "__main__":
    main()
