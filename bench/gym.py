"""Gymnasium environments: one vectorized step of N airships against N single steps.

``AirshipVectorEnv(N).step`` (one ``jit(vmap)`` call) against N calls of
``AirshipEnv.step`` (one jitted call each, the interactive path), station keeping in light
turbulence (``--turbulence none``: calm), UETT, float64 (``--precision float32``: the task in
float32, both environments), 2 RK4 steps per control step (``--substeps``: the task's
``substeps``; accuracy of each choice: ``bench/gym_substeps.py``). Prints the time per
environment-step of each and their ratio (the issue asks for >= 100x at N = 1000): medians
over ``--repeats`` rounds, each timing 1000 single steps and then 5 vector steps back to back
(their median), and the median of the rounds' ratios; the machine is shared.

Run::

    python bench/gym.py [--envs 1000] [--repeats 15] [--turbulence none] [--precision float32]
                        [--substeps 1]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from single import timed  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=15, help="interleaved rounds")
    parser.add_argument(
        "--turbulence", default="light", help="Dryden severity, or 'none' for calm air"
    )
    parser.add_argument("--precision", default="float64", choices=["float64", "float32"])
    parser.add_argument(
        "--substeps", type=int, default=None, help="RK4 steps per control step (Task default: 2)"
    )
    args = parser.parse_args(argv)
    from airshipsim.apps.gym import AirshipEnv, AirshipVectorEnv, Task

    turbulence = None if args.turbulence == "none" else args.turbulence
    options = {} if args.substeps is None else {"substeps": args.substeps}
    task = Task(turbulence=turbulence, precision=args.precision, **options)

    n = args.envs
    actions = np.random.default_rng(0).uniform(-0.2, 0.2, (n, 6)).astype(np.float32)
    single = AirshipEnv(task)
    single.reset(seed=0)
    single.step(actions[0])  # compile

    def singles():
        for a in actions:
            single.step(a)

    vector = AirshipVectorEnv(n, task)
    vector.reset(seed=0)
    vector.step(actions)  # compile

    rounds = []  # interleaved: the machine's speed drifts between and within runs
    for _ in range(args.repeats):
        (t_single,) = timed(singles, 1)
        # a training loop steps the vector env back to back: the median of 5 such steps,
        # not the first one after the singles (which meets their cold caches)
        t_vector = statistics.median(timed(lambda: vector.step(actions), 5))
        rounds.append((t_single / n, t_vector / n, t_single / t_vector))
    t_single, t_vector, ratio = (statistics.median(r) for r in zip(*rounds, strict=True))
    print(f"single AirshipEnv.step      {t_single * 1e6:10.1f} us per env-step")
    print(f"AirshipVectorEnv({n}).step  {t_vector * 1e6:10.2f} us per env-step")
    print(f"ratio                       {ratio:10.0f}x  (median of rounds; target >= 100x)")
    print(
        time.strftime("%Y-%m-%d %H:%M:%S"),
        f"turbulence {args.turbulence}, {args.precision}, control_dt {task.control_dt} s, "
        f"{task.substeps} RK4 substeps",
    )


if __name__ == "__main__":
    main()
