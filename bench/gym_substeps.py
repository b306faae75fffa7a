"""How accurate is a Gymnasium task's integration: RK4 substeps per control step.

A ``Task`` holds each action for ``control_dt`` (0.1 s) and integrates it in ``substeps``
RK4 steps. This flies the same episode (seeded reset, the same uniform random actions in
[-0.5, 0.5], ``--steps`` control steps, UETT station keeping) with each ``--substeps`` value
and with a reference of ``--reference`` substeps, and prints the largest deviation from the
reference over the episode: position [m], quaternion [-] and body velocities [m/s, rad/s].
The fastest mode of the trimmed UETT (``asim.linearize`` at 8.3 m/s, the largest
eigenvalue magnitude) is printed with ``|lambda| dt``: RK4 is stable to 2.78 and accurate far
below.

Run::

    python bench/gym_substeps.py [--turbulence none light severe] [--substeps 1 2 4]
                                 [--reference 16] [--steps 600]
"""

from __future__ import annotations

import argparse

import jax
import jax.numpy as jnp
import numpy as np


def episode(task, actions, seed=3):
    """``(steps, n_x)`` states after each control step of one seeded episode."""
    from airshipsim.apps.gym.task import task_dynamics

    dyn = task_dynamics(task)
    step = jax.jit(lambda *args: dyn.step(*args))
    x, origin, target = dyn.initial(jax.random.PRNGKey(seed))
    t, states = 0.0, []
    for a in actions:
        x, target, t, _, _, _ = step(x, target, t, jnp.asarray(a), origin)
        states.append(np.asarray(x))
    return np.array(states)


def fastest_mode(task):
    import airshipsim as asim

    model = asim.build_model(task.vehicle)
    op = asim.trim(model, "level", airspeed=task.airspeed, altitude=task.altitude)
    return float(np.max(np.abs(asim.linearize(model, op).eigenvalues())))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--turbulence", nargs="+", default=["none", "light", "severe"])
    parser.add_argument("--substeps", type=int, nargs="+", default=[1, 2, 4])
    parser.add_argument("--reference", type=int, default=16)
    parser.add_argument("--steps", type=int, default=600)
    args = parser.parse_args(argv)
    from airshipsim.apps.gym import Task

    actions = np.random.default_rng(1).uniform(-0.5, 0.5, (args.steps, 6))
    lam = fastest_mode(Task())
    dt = Task().control_dt
    print(f"fastest mode |lambda| = {lam:.3g} 1/s; |lambda| dt = {lam * dt:.3g} at dt = {dt} s")
    print(f"{'turbulence':>10} {'substeps':>8} {'position [m]':>13} {'quaternion':>11} "
          f"{'velocity':>10}  (max deviation from {args.reference} substeps, "
          f"{args.steps * dt:g} s)")  # fmt: skip
    for name in args.turbulence:
        turbulence = None if name == "none" else name
        ref = episode(Task(turbulence=turbulence, substeps=args.reference), actions)
        for sub in args.substeps:
            d = np.abs(episode(Task(turbulence=turbulence, substeps=sub), actions) - ref)
            print(
                f"{name:>10} {sub:>8} {d[:, 0:3].max():>13.3g} {d[:, 3:7].max():>11.3g} "
                f"{d[:, 7:13].max():>10.3g}"
            )


if __name__ == "__main__":
    main()
