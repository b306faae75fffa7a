"""Many estimations at once: one Levenberg-Marquardt per record, vmapped in JAX.

``fit_batch(spec, records, parameters)`` estimates the same parameters separately from each
of many records of one shape (same sample times and channels; a Monte Carlo study, a coverage
test, a fleet of identical flights). It takes the parameters that enter the model's leaves
affinely (aerodynamic coefficients, thrust limits, contact k and c: ``build_model`` is linear
in them), so that the model at ``theta`` is ``leaves(theta_0) + sum_i (theta_i - theta_0i)
t_i`` with ``t_i`` the built leaves' derivative, checked at a second point; a parameter that
is not affine (a mass, a length) is refused with a message (use ``estimation.fit``).

Each record's fit: Levenberg-Marquardt on ``r(theta) = (y_sim - y_meas) / sigma`` with
``J = jacfwd(r)`` (forward mode through the simulation), damping ``lambda diag(J^T J)``
halved after a successful step and multiplied by 10 otherwise, bounds by clipping; then the
covariance ``s^2 (J^T J)^-1`` as ``estimation.summarize`` (same formula, same intervals).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.analysis.estimation import FitResult, output_error_problem
from airshipsim.constants import SCALE_FLOOR

if TYPE_CHECKING:
    from collections.abc import Iterable, Sequence

    from airshipsim.analysis.estimation import Parameter
    from airshipsim.io.records import FlightRecord
    from airshipsim.sim.inputs import InputSchedule
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["fit_batch"]


def _affine_model(problem, theta0, lo, hi):
    """``theta -> model`` (JAX) and a check that the built leaves are affine in theta."""
    base = problem.models(theta0)[0]
    arrays, static = eqx.partition(base, eqx.is_inexact_array)
    leaves0, treedef = jax.tree_util.tree_flatten(arrays)
    tangents = []
    for i, par in enumerate(problem.parameters):
        h = 1e-6 * max(abs(theta0[i]), 1e-3)
        span = 0.25 * (hi[i] - lo[i]) if np.isfinite(hi[i] - lo[i]) else 0.5 * abs(theta0[i])
        far = max(span, 10 * h)
        leaves = []
        for step in (h, far):
            moved = np.array(theta0, dtype=float)
            moved[i] += step
            leaves.append(
                jax.tree_util.tree_leaves(
                    eqx.filter(problem.models(moved)[0], eqx.is_inexact_array)
                )
            )
        t_i = [(b - a) / h for a, b in zip(leaves0, leaves[0], strict=True)]
        for a, b, t in zip(leaves0, leaves[1], t_i, strict=True):
            if a.size == 0:
                continue
            scale = float(jnp.max(jnp.abs(b - a))) + SCALE_FLOOR
            if float(jnp.max(jnp.abs(b - (a + far * t)))) > 1e-5 * scale:
                raise ValueError(
                    f"fit_batch: {par.path} does not enter the model affinely; use fit()"
                )
        tangents.append(t_i)

    def model(theta):
        leaves = [
            a + sum((theta[i] - theta0[i]) * tangents[i][k] for i in range(len(tangents)))
            for k, a in enumerate(leaves0)
        ]
        return eqx.combine(jax.tree_util.tree_unflatten(treedef, leaves), static)

    return model


def fit_batch(
    spec: VehicleSpec,
    records: Iterable[FlightRecord],
    parameters: Sequence[Parameter],
    *,
    iterations: int = 30,
    **options: Any,
) -> list[FitResult]:
    """Estimate ``parameters`` from each record separately, all at once (module docstring).

    Parameters
    ----------
    spec : VehicleSpec
    records : list of FlightRecord with the same sample times (and the same input names)
    parameters : sequence of ``estimation.Parameter`` (affine in the model)
    iterations : Levenberg-Marquardt iterations (fixed: the batch runs in lockstep)
    **options : env, channels, sigma, substeps, dt, scenario, forces, method (as ``fit``)

    Returns
    -------
    list of FitResult, one per record (``problem`` None; ``success`` when the Gauss-Newton
    step left at the end is below 1e-3 standard errors)
    """
    records = list(records)
    problem = output_error_problem(spec, records[:1], parameters, dict(options))
    lo = np.array([p.lower for p in parameters], dtype=float)
    hi = np.array([p.upper for p in parameters], dtype=float)
    theta0 = np.array(
        [p.start if p.start is not None else problem.value(p.path) for p in parameters]
    )
    model_at = _affine_model(problem, theta0, lo, hi)
    base = model_at(jnp.asarray(theta0))
    run, _, _ = problem.simulation(base, records[0])
    for r in records[1:]:
        if r.time.shape != records[0].time.shape or np.any(r.time != records[0].time):
            raise ValueError(f"fit_batch: {r.name} has other sample times than {records[0].name}")
    x0s: list[jax.Array] | jax.Array  # per record, then stacked
    scheds: list[InputSchedule | None] | InputSchedule | None
    x0s, scheds = [], []
    for r in records:
        _, x0, sched = problem.simulation(base, r)
        x0s.append(x0)
        scheds.append(sched)
    x0s = jnp.stack(x0s)
    scheds = None if scheds[0] is None else jax.tree_util.tree_map(lambda *a: jnp.stack(a), *scheds)
    meas = jnp.asarray(np.stack([
        np.column_stack([np.unwrap(r[c]) if c == "psi" else r[c] for c in problem.channels])
        for r in records
    ]))  # fmt: skip
    sigma = jnp.asarray(problem.sigma)
    wrap = jnp.asarray([c == "phi" for c in problem.channels])
    lo_j, hi_j = jnp.asarray(lo), jnp.asarray(hi)

    def one(x0, sched, y_meas):
        def residual(theta):
            e = run(model_at(theta), x0, sched) - y_meas
            e = jnp.where(wrap, (e + jnp.pi) % (2 * jnp.pi) - jnp.pi, e)
            return (e / sigma).ravel()

        def with_jacobian(theta):  # one forward pass for both
            return jax.jacfwd(lambda th: (residual(th), residual(th)), has_aux=True)(theta)

        def step(carry, _):
            theta, lam, cost = carry
            J, r = with_jacobian(theta)
            A = J.T @ J
            trial = jnp.clip(
                theta - jnp.linalg.solve(A + lam * jnp.diag(jnp.diag(A)), J.T @ r), lo_j, hi_j
            )
            new = jnp.sum(residual(trial) ** 2)
            better = new < cost
            return (
                jnp.where(better, trial, theta),
                jnp.where(better, 0.5 * lam, 10.0 * lam),
                jnp.where(better, new, cost),
            ), None

        theta = jnp.asarray(theta0)
        start = (theta, jnp.asarray(1e-3), jnp.sum(residual(theta) ** 2))
        (theta, _, cost), _ = jax.lax.scan(step, start, None, length=iterations)
        J, r = with_jacobian(theta)
        return theta, cost, r, J

    thetas, costs, rs, Js = jax.jit(jax.vmap(one))(x0s, scheds, meas)
    names = tuple(p.path for p in parameters)
    out = []
    for theta, cost, r, J in zip(*map(np.asarray, (thetas, costs, rs, Js)), strict=True):
        n, p = J.shape
        cov = float(cost) / max(n - p, 1) * np.linalg.inv(J.T @ J)
        std = np.sqrt(np.abs(np.diag(cov)))
        corr = cov / np.outer(std, std)
        newton = np.linalg.solve(J.T @ J, J.T @ r)  # the step still left: converged if tiny
        at_bound = (theta <= lo) | (theta >= hi)
        ok = bool(np.all((np.abs(newton) < 1e-3 * std) | at_bound))
        out.append(
            FitResult(
                names,
                theta,
                std,
                corr,
                float(cost),
                n,
                ok,
                "batched Levenberg-Marquardt",
                method="gradient",
            )  # fmt: skip
        )
    return out
