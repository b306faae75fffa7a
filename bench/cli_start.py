"""Start-up time of the ``airshipsim`` command, this checkout against another, in one run.

Each row runs a command ``--repeats`` times in fresh processes (interleaved between the two
source trees, so that both see the same machine load) and prints the median wall time of
each and their ratio. Rows: ``--help``, an argument error (``simulate --bogus``, exit 2),
and ``check spheroid`` (which imports JAX and builds a model). The target (docs/cli.md):
``--help`` and argument errors under 0.5 s.

Run::

    python bench/cli_start.py [--against OTHER_CHECKOUT/src] [--repeats 7]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROWS = {
    "--help": ["--help"],
    "argument error": ["simulate", "--bogus"],
    "check spheroid": ["check", "spheroid"],
}
CODE = "from airshipsim.apps.cli import main; main()"


def once(src: Path, args: list[str]) -> float:
    """Wall time [s] of one ``airshipsim ARGS`` run with ``src`` first on the path."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", CODE, *args], env=env, capture_output=True, check=False)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="the src/ folder of another checkout")
    parser.add_argument("--repeats", type=int, default=7)
    options = parser.parse_args()
    trees = {"this": ROOT / "src"}
    if options.against is not None:
        trees["other"] = options.against.resolve()
    print(f"median wall time of {options.repeats} runs [s]")
    header = f"{'command':<16}" + "".join(f"{k:>10}" for k in trees)
    print(header + ("   other/this" if len(trees) > 1 else ""))
    for label, args in ROWS.items():
        times: dict[str, list[float]] = {k: [] for k in trees}
        for _ in range(options.repeats):
            for key, src in trees.items():
                times[key].append(once(src, args))
        medians = {k: statistics.median(v) for k, v in times.items()}
        line = f"{label:<16}" + "".join(f"{medians[k]:>10.3f}" for k in trees)
        if len(trees) > 1:
            line += f"   {medians['other'] / medians['this']:>10.1f}x"
        print(line)


if __name__ == "__main__":
    main()
