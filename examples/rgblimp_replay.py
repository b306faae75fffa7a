"""Replay the RGBlimp motion-capture flights with the authors' published model.

Each flight is simulated open loop from its first sample with its thrusts held, the gondola at
that flight's position, in the authors' environment (rho = 1.2187 kg/m^3, g = 9.8 m/s^2), RK4
at the 60 Hz sample step. The table gives the position RMSE over the first 5 s, the mean speed
and the final pitch, simulated against measured (docs/rgblimp.md).

Run: ``python examples/rgblimp_replay.py [OUT_DIR] [--data DIR]``. With OUT_DIR, an overlay
plot ``rgblimp_replay.png`` (data solid, simulation dashed) is written there. The data default
to the repository's ``data/reference/rgblimp``.
"""

import argparse
from pathlib import Path

import numpy as np

from airshipsim.atomic import atomic_path
from airshipsim.frames import quat_to_euler
from airshipsim.io.rgblimp import read_rgblimp_csv, replay, replay_metrics

DATA = Path(__file__).resolve().parents[1] / "data" / "reference" / "rgblimp"
FLIGHTS = (*range(121, 131), 17)
HORIZON = 12.0  # [s] one simulation length for all flights: one compilation


def plot(results, path):
    """Top view, depth and pitch of every flight: data solid, simulation dashed."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, (top, depth, pitch) = plt.subplots(1, 3, figsize=(15, 4.5))
    for k, (flight, traj) in enumerate(results):
        color = f"C{k}" if k < 10 else "black"
        d, s = flight.data, traj.states
        top.plot(d["east"], d["north"], color=color, label=flight.name)
        top.plot(s[:, 1], s[:, 0], "--", color=color)
        depth.plot(d["time"], d["down"], color=color)
        depth.plot(traj.time, s[:, 2], "--", color=color)
        pitch.plot(d["time"], np.degrees(d["theta"]), color=color)
        theta = np.asarray(quat_to_euler(s[:, 3:7].T)[1])  # from the states: no recompiling
        pitch.plot(traj.time, np.degrees(theta), "--", color=color)
    top.set(xlabel="east [m]", ylabel="north [m]", title="top view", aspect="equal")
    depth.set(xlabel="time [s]", ylabel="down [m]", title="depth (z down)")
    depth.invert_yaxis()
    pitch.set(xlabel="time [s]", ylabel="pitch [deg]", title="pitch")
    top.legend(fontsize="x-small", ncol=2)
    for ax in (top, depth, pitch):
        ax.grid(True, alpha=0.3)
    fig.suptitle("RGBlimp replay: motion capture (solid) and the published model (dashed)")
    fig.tight_layout()
    atomic_path(path, lambda p: fig.savefig(p, dpi=110, format="png"))
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", nargs="?", help="folder for the overlay plot")
    parser.add_argument("--data", default=str(DATA), help="folder with data_<n>.csv")
    args = parser.parse_args(argv)
    header = (
        f"{'file':>8} {'rb_x':>7} {'RMSE 5 s':>9} {'speed sim':>10} {'speed data':>10} "
        f"{'pitch sim':>10} {'pitch data':>10}"
    )
    print(header)
    print(f"{'':>8} {'[m]':>7} {'[m]':>9} {'[m/s]':>10} {'[m/s]':>10} {'[rad]':>10} {'[rad]':>10}")
    results = []
    for number in FLIGHTS:
        flight = read_rgblimp_csv(Path(args.data) / f"data_{number}.csv")
        traj = replay(flight, horizon=HORIZON)
        m = replay_metrics(flight, traj)
        results.append((flight, traj))
        print(
            f"{number:>8} {flight.rb[0]:>7.4f} {m.rmse_position:>9.4f} {m.mean_speed_sim:>10.4f} "
            f"{m.mean_speed_data:>10.4f} {m.final_pitch_sim:>10.4f} {m.final_pitch_data:>10.4f}"
        )
    if args.out_dir:
        out = Path(args.out_dir)
        out.mkdir(parents=True, exist_ok=True)
        plot(results, out / "rgblimp_replay.png")
        print(f"wrote {out / 'rgblimp_replay.png'}")


if __name__ == "__main__":
    main()
