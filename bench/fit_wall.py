"""Seed 000 wall calibration: grid search (getKC.m's 41 x 41 grid) against the gradient fit.

What is measured
----------------
Wall-clock time of ``calibrate("seed000-wall", "grid")`` (1681 simulations, vmapped in
chunks of 256) and of ``calibrate("seed000-wall", "gradient")`` (least squares with JAX
forward-mode Jacobians from (6, 6)), each the median of ``--repeats`` runs in one process
after a first run of both (reported separately: "cold"). Every run builds its problem anew,
so it traces again; with the persistent compilation cache (as the CLI) the later runs take
the compiled loops from disk ("warm"). Both include the covariance at the optimum. The
machine is noisy: compare the ratio, measured in one run.

Run: ``python bench/fit_wall.py --repeats 3``
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

from airshipsim.apps.cli.common import enable_compilation_cache
from airshipsim.papers.cases.seed000_calibration import calibrate


def timed(method):
    t0 = time.perf_counter()
    result, _ = calibrate("seed000-wall", method)
    return time.perf_counter() - t0, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    enable_compilation_cache()
    cold = {m: timed(m) for m in ("grid", "gradient")}
    for m, (t, r) in cold.items():
        print(f"{m:8s} cold {t:8.2f} s  estimate {r.estimate}  cost {r.cost:.6g}")
    warm = {m: statistics.median(timed(m)[0] for _ in range(args.repeats)) for m in cold}
    for m, t in warm.items():
        print(f"{m:8s} warm {t:8.2f} s (median of {args.repeats})")
    print(f"grid / gradient: cold {cold['grid'][0] / cold['gradient'][0]:.1f}x, "
          f"warm {warm['grid'] / warm['gradient']:.1f}x")  # fmt: skip


if __name__ == "__main__":
    main()
