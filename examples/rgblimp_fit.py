"""Fit the RGBlimp's aerodynamic and damping parameters on four flights, predict seven others.

Prints, per held-out flight, the position RMSE over the first 5 s [m], the mean-speed error
[m/s] and the final-pitch error [rad] for the authors' published parameters, the fitted ones
and the fitted ones with Lamb's added mass of the envelope (docs/estimation.md).

Run: ``python examples/rgblimp_fit.py [--data DIR]``; the data default to
the repository's ``data/reference/rgblimp``.
"""

import argparse
from pathlib import Path

import pandas as pd

import airshipsim as asim
from airshipsim.papers.cases.rgblimp_fit import fit_rgblimp, predict

COLUMNS = ["rmse_position", "speed_error", "pitch_error"]


def main():
    default = Path(__file__).resolve().parents[1] / "data" / "reference" / "rgblimp"
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", type=Path, default=default)
    folder = parser.parse_args().data
    tables = {"published": predict(folder, asim.load_vehicle("rgblimp"))[COLUMNS]}
    for added_mass in ("none", "lamb"):
        result, spec = fit_rgblimp(folder, added_mass=added_mass)
        print(f"fit, added mass {added_mass}: cost {result.cost:.4g}, {result.message}")
        for name, value, (lo, hi) in zip(result.names, result.estimate, result.interval,
                                          strict=True):  # fmt: skip
            print(f"  {name} = {value:.5g}  (95 %: {lo:.5g} .. {hi:.5g})")
        tables[f"fitted, added mass {added_mass}"] = predict(folder, spec)[COLUMNS]
    table = pd.concat(tables, axis=1).astype(float)
    with pd.option_context("display.width", 200, "display.precision", 4):
        print(table)
        print(table.xs("rmse_position", axis=1, level=1).mean().rename("mean RMSE [m]"))


if __name__ == "__main__":
    main()
