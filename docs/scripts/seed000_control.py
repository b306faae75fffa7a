"""Seed 000's PD waypoint controller on the micro_sphere preset: the R0-5..R0-7 figures.

Prints the table of docs/control.md. Run from the repository root:

    python docs/scripts/seed000_control.py

Each case runs twice: with the preset (added mass 1/2 rho Vol = 0.2886 kg) and with the
paper's code value (8/3)(b/2)^3 = 0.29996 kg (docs/papers 000.4 item 3), which the Python port
behind docs/papers 000.3 used.
"""

from __future__ import annotations

import math

import equinox as eqx
import jax.numpy as jnp
import numpy as np

import airshipsim as asim
from airshipsim.control import WaypointPD
from airshipsim.forces.propulsion import Thruster

ENV = asim.Environment(
    gravity=asim.ConstantGravity(0.0), atmosphere=asim.ConstantDensityAtmosphere(1.225)
)


def paper_yaw_deg(traj):
    """Yaw in the paper's z-up frame, unwrapped [deg]: psi_p = -psi."""
    return -np.degrees(np.unwrap(traj["psi"]))


def distance(traj, waypoint):
    return np.hypot(traj["north"] - waypoint[0], traj["east"] - waypoint[1])


def without_lower_clip(model):
    """Thrusters reversible and unbounded below, as in ``Controller_Tuning.m``."""
    idx = [i for i, f in enumerate(model.forces) if isinstance(f, Thruster)]
    leaves = lambda m: (
        [m.forces[i].min_thrust for i in idx] + [m.forces[i].reverse_gain for i in idx]
    )
    return eqx.tree_at(leaves, model, [jnp.asarray(-jnp.inf)] * 2 + [jnp.asarray(1.0)] * 2)


def cases(model):
    out = {}
    far = 1e5 * np.array([math.cos(math.radians(-45.0)), math.sin(math.radians(-45.0))])
    for label, plant, t_min in (("", model, 0.0), (" no clip", without_lower_clip(model), -np.inf)):
        pd = WaypointPD(plant, far, k_p=0.0, t_min=t_min)
        traj = asim.simulate(plant, 20.0, 0.01, controller=pd, env=ENV)
        psi = paper_yaw_deg(traj)
        out[f"R0-5{label} overshoot [deg]"] = psi.max() - 45.0
        out[f"R0-5{label} psi(10 s) [deg]"] = psi[1000]
        out[f"R0-5{label} 98 % time [s]"] = traj.time[np.argmax(psi > 0.98 * 45.0)]
    traj = asim.simulate(model, 40.0, 0.01, controller=WaypointPD(model, [10.0, 0.0]), env=ENV)
    d = distance(traj, (10.0, 0.0))
    out["R0-6 time to 1 m [s]"] = traj.time[np.argmax(d < 1.0)]
    out["R0-6 time to 0.1 m [s]"] = traj.time[np.argmax(d < 0.1)]
    out["R0-6 u at 1 m [m/s]"] = traj["u"][np.argmax(d < 1.0)]
    traj = asim.simulate(model, 150.0, 0.01, controller=WaypointPD(model, [1e3, 0.0]), env=ENV)
    out["R0-6 steady speed [m/s]"] = traj["u"][-1]
    waypoint = (10.0, -10.0)
    traj = asim.simulate(model, 200.0, 0.01, controller=WaypointPD(model, waypoint), env=ENV)
    d = distance(traj, waypoint)
    k = int(np.argmin(d[:6000]))
    psi = paper_yaw_deg(traj)
    out["R0-7 minimum distance [m]"] = d[k]
    out["R0-7 at time [s]"] = traj.time[k]
    out["R0-7 psi(50 s), psi(60 s) [deg]"] = f"{psi[5000]:.0f}, {psi[6000]:.0f}"
    out["R0-7 turns 45..200 s"] = (psi[-1] - psi[4500]) / 360.0
    return out


def main():
    model = asim.build_model("micro_sphere")
    a_paper = 8 / 3 * (0.965447154 / 2) ** 3
    papers = model.replace(M_A=jnp.diag(jnp.array([a_paper] * 3 + [0.0] * 3)))
    preset, paper = cases(model), cases(papers)
    print(f"| quantity | preset (A = 0.2886 kg) | paper's A = {a_paper:.5f} kg |")
    print("|---|---|---|")
    for key in preset:
        cells = [v if isinstance(v, str) else f"{v:.4g}" for v in (preset[key], paper[key])]
        print(f"| {key} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    main()
