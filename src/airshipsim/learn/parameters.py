"""Vehicle-description parameters as a JAX map ``theta -> stacked models``.

A fitted parameter is a path in the vehicle description (``aerodynamics[0].damping[2]``, an
added-mass entry, a thruster's position). Building a model is plain Python, not JAX; but the
parameters fitted here enter the model's arrays affinely (aerodynamic coefficients, damping,
added mass, thruster positions: ``build_model`` is linear in them), so that the models of all
segments at ``theta`` are ``leaves(theta_0) + sum_i (theta_i - theta_0i) t_i`` with ``t_i`` the
built leaves' derivative (a difference quotient over a quarter of the bounds' span: exact for
an affine map, and large enough that round-off stays at 1e-16). ``ParameterMap`` checks that
at a second point of each parameter and
on a second flight of another configuration (where the flights' vehicles differ); the one leaf
that is not affine in the added mass, the inverse mass matrix ``M_inv``, is recomputed as
``(M_RB + M_A)^-1``. A parameter that is not affine (a mass, a length) is refused.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.analysis.output_error import get_path, set_parameter
from airshipsim.build.model import build_model
from airshipsim.constants import SCALE_FLOOR

if TYPE_CHECKING:
    from airshipsim.analysis.estimation import Parameter
    from airshipsim.core.model import Model
    from airshipsim.learn.flights import Flight
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["ParameterMap"]


def _leaves(model: Model) -> list[jax.Array]:
    return jax.tree_util.tree_leaves(eqx.filter(model, eqx.is_inexact_array))


def _is_inverse(model: Model) -> list[bool]:
    marked = eqx.tree_at(lambda m: m.M_inv, model, replace_fn=lambda a: jnp.full_like(a, np.nan))
    return [bool(jnp.all(jnp.isnan(a))) and a.size > 0 for a in _leaves(marked)]


class ParameterMap:
    """``theta -> stacked Model`` for ``parameters`` of ``spec`` (module docstring).

    Parameters
    ----------
    spec : the common vehicle description (values at ``theta0``)
    flights : the flights whose models are stacked (each with its ``adapt``)
    parameters : ``analysis.estimation.Parameter`` paths with bounds
    """

    def __init__(
        self, spec: VehicleSpec, flights: Sequence[Flight], parameters: Sequence[Parameter]
    ):
        self.parameters = tuple(parameters)
        self.theta0 = np.array(
            [p.start if p.start is not None else float(get_path(spec, p.path)) for p in parameters]
        )
        self.lower = np.array([p.lower for p in parameters], dtype=float)
        self.upper = np.array([p.upper for p in parameters], dtype=float)
        for p, value in zip(parameters, self.theta0, strict=True):
            spec = set_parameter(spec, p, float(value))
        self.spec = spec
        first = flights[0]
        others = [f for f in flights if f.configuration != first.configuration][:1]
        self.tangents = self._tangents(first)
        for other in others:
            again = self._tangents(other)
            for i, (a, b) in enumerate(zip(self.tangents, again, strict=True)):
                for ta, tb in zip(a, b, strict=True):
                    scale = float(jnp.max(jnp.abs(ta))) + SCALE_FLOOR if ta.size else 1.0
                    if ta.size and float(jnp.max(jnp.abs(ta - tb))) > 1e-6 * scale:
                        raise ValueError(
                            f"{self.parameters[i].path} acts differently on {first.name} and "
                            f"{other.name}; it cannot be fitted across these flights"
                        )

    def _tangents(self, flight: Flight) -> list[list[jax.Array]]:
        base = build_model(flight.adapt(self.spec))
        leaves0 = _leaves(base)
        inverse = _is_inverse(base)
        out = []
        for i, par in enumerate(self.parameters):
            span = self.upper[i] - self.lower[i]
            scale_i = max(abs(self.theta0[i]), 1e-3)
            far = 0.25 * span if np.isfinite(span) and span > 0 else 0.5 * scale_i
            moved = []
            for step in (far, -0.5 * far):
                s = set_parameter(self.spec, par, float(self.theta0[i] + step))
                moved.append(_leaves(build_model(flight.adapt(s))))
            t_i = []
            for k, (a, b, c) in enumerate(zip(leaves0, moved[0], moved[1], strict=True)):
                t = (b - a) / far
                if a.size and not inverse[k]:
                    scale = float(jnp.max(jnp.abs(b - a))) + SCALE_FLOOR
                    if float(jnp.max(jnp.abs(c - (a - 0.5 * far * t)))) > 1e-6 * scale:
                        raise ValueError(
                            f"{par.path} does not enter the model affinely; it cannot be "
                            "fitted by this batch fit"
                        )
                t_i.append(jnp.zeros_like(a) if inverse[k] else t)
            out.append(t_i)
        return out

    def models(self, theta: jax.Array, stacked: Model) -> Model:
        """The stacked models (built at ``theta0``) moved to ``theta``; ``M_inv`` refreshed."""
        arrays, static = eqx.partition(stacked, eqx.is_inexact_array)
        leaves, treedef = jax.tree_util.tree_flatten(arrays)
        d = jnp.asarray(theta) - jnp.asarray(self.theta0)
        moved = [
            a + sum(d[i] * self.tangents[i][k] for i in range(len(self.tangents)))
            for k, a in enumerate(leaves)
        ]
        model = eqx.combine(jax.tree_util.tree_unflatten(treedef, moved), static)
        inverse = jnp.linalg.inv(model.M_RB + model.M_A)
        return eqx.tree_at(lambda m: m.M_inv, model, inverse)

    def clip(self, theta: jax.Array) -> jax.Array:
        """``theta`` within the bounds."""
        return jnp.clip(theta, self.lower, self.upper)

    def spec_at(self, theta: np.ndarray) -> VehicleSpec:
        """The vehicle description with the parameters at ``theta``."""
        spec = self.spec
        for p, value in zip(self.parameters, np.asarray(theta), strict=True):
            spec = set_parameter(spec, p, float(value))
        return spec
