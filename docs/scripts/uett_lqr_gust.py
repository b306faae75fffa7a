"""Plot the UETT's response to a 2 m/s 1 - cos gust with and without the LQR autopilot.

PYTHONPATH=src python docs/scripts/uett_lqr_gust.py docs/img/uett_lqr_gust.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from airshipsim.papers.cases.uett_lqr import fly_uett_gust  # noqa: E402
from airshipsim.viz.plots import save_figure  # noqa: E402


def main(path):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for controlled, style in ((False, "--"), (True, "-")):
        traj, op = fly_uett_gust(controlled)
        label = "LQR (scheduled on airspeed)" if controlled else "trim inputs held"
        V0 = np.linalg.norm(op.x[7:10])
        t = traj.time
        axes[0].plot(t, traj["airspeed"] - V0, style, label=label)
        axes[1].plot(t, np.degrees(np.unwrap(traj["psi"])), style, label=label)
        axes[2].plot(t, np.degrees(traj["phi"]), style, label=label)
        axes[3].plot(
            t, traj["input_thrust_port"] + traj["input_thrust_starboard"], style, label=label
        )
    axes[0].set_ylabel("airspeed - trim [m/s]")
    axes[1].set_ylabel("heading [deg]")
    axes[2].set_ylabel("roll [deg]")
    axes[3].set_ylabel("total thrust [N]")
    axes[3].set_xlabel("time [s]")
    axes[0].set_title("UETT at 8.3 m/s through a 2 m/s 1 - cos gust from the north-west")
    axes[0].legend()
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "uett_lqr_gust.png")
