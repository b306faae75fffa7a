"""A JSBSim external force (``<external_reactions>`` ``<force>``, FGExternalForce.cpp).

``F = magnitude x d``, with ``d`` the unit direction in body axes (``"body"``), in local NED
(``"local"``: ``R_nb^T d``) or in wind axes (``"wind"``: FGAuxiliary's wind-to-body matrix of
the air data at the CG, x along the air-relative velocity), acting at a point, so its
moment about the body origin is ``r x F``. The magnitude is a JSBSim function of properties
[lbf] (the weather balloon's parachute: ``qbar x area x 1.4``), or, where JSBSim leaves it to
a property that another system or the user sets (``external_reactions/NAME/magnitude``), an
input [N].
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.forces.aerodynamics.common import as_vector3, check_positive
from airshipsim.forces.aerodynamics.function_tree import Node, property_names
from airshipsim.forces.aerodynamics.jsbsim_aero import (
    LBF,
    PROPERTIES,
    body_components,
    input_factor,
    jsbsim_properties,
)
from airshipsim.forces.context import FlightState
from airshipsim.frames import matvec, transport_wrench

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = ["JSBSimForce", "FORCE_FRAMES"]

FORCE_FRAMES = ("body", "local", "wind")


class JSBSimForce(eqx.Module):
    """A JSBSim external force as a force model (module docstring).

    Parameters
    ----------
    direction : (3,) direction in ``frame``; normalized here, as JSBSim does
    frame : ``"body"``, ``"local"`` or ``"wind"`` (static)
    r : (3,) point of application relative to the body origin, body axes [m]
    magnitude : function tree of JSBSim properties [lbf], or None for an input [N]
    input_index : index of the magnitude input in ``u`` (without ``magnitude``)
    r_cg : (3,) the CG relative to the origin [m], where the air data are taken
    metrics : reference area [m^2], span and chord [m] for the ``metrics/*`` properties
    controls : ``{property: input index}`` read by the function (SI inputs)
    constants : ``{property: value}`` in the property's JSBSim unit
    name : label of the contribution in the outputs
    """

    direction: jax.Array
    r: jax.Array
    r_cg: jax.Array
    metrics: tuple[jax.Array, jax.Array, jax.Array]
    magnitude: Node | None
    constant_values: jax.Array
    frame: str = eqx.field(static=True)
    input_index: int | None = eqx.field(static=True)
    controls: tuple[tuple[str, int, float], ...] = eqx.field(static=True)
    constant_names: tuple[str, ...] = eqx.field(static=True)
    name: str = eqx.field(static=True)

    def __init__(
        self,
        direction: npt.ArrayLike,
        frame: str,
        r: npt.ArrayLike,
        magnitude: Node | None = None,
        input_index: int | None = None,
        r_cg: npt.ArrayLike = (0.0, 0.0, 0.0),
        metrics: Sequence[ArrayLike] = (1.0, 1.0, 1.0),
        controls: Mapping[str, int] | None = None,
        constants: Mapping[str, float] | None = None,
        name: str = "external",
    ):
        if frame not in FORCE_FRAMES:
            raise ValueError(f"JSBSimForce: frame must be one of {FORCE_FRAMES}, got {frame!r}")
        if (magnitude is None) == (input_index is None):
            raise ValueError("JSBSimForce: give exactly one of a magnitude function or an input")
        d = as_vector3("JSBSimForce", "direction", direction)
        norm = jnp.linalg.norm(d)
        if not float(norm) > 0.0:
            raise ValueError("JSBSimForce: the direction is the zero vector")
        controls = dict(controls or {})
        constants = dict(constants or {})
        if magnitude is not None:
            missing = sorted(property_names(magnitude) - set(PROPERTIES) - set(controls)
                             - set(constants))  # fmt: skip
            if missing:
                raise ValueError(f"JSBSimForce {name}: the magnitude reads {missing}, which "
                                 "nothing computes (give them as constants)")  # fmt: skip
        self.direction = d / norm
        self.frame = frame
        self.r = as_vector3("JSBSimForce", "r", r)
        self.r_cg = as_vector3("JSBSimForce", "r_cg", r_cg)
        area, span, chord = metrics
        self.metrics = (
            check_positive("JSBSimForce", "reference_area", area),
            check_positive("JSBSimForce", "span", span),
            check_positive("JSBSimForce", "chord", chord),
        )
        self.magnitude = magnitude
        self.input_index = input_index
        self.controls = tuple((p, int(i), input_factor(p)) for p, i in controls.items())
        self.constant_names = tuple(constants)
        self.constant_values = jnp.asarray([float(v) for v in constants.values()], dtype=float)
        self.name = name

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Body wrench about the origin [N, N m]."""
        p = None
        if self.magnitude is not None or self.frame == "wind":
            constants = dict(zip(self.constant_names, self.constant_values, strict=True))
            p = jsbsim_properties(s, self.r_cg, self.metrics, self.controls, constants)
        if self.magnitude is not None and p is not None:
            magnitude = self.magnitude(p) * LBF
        else:
            magnitude = jnp.asarray(s.u)[self.input_index]
        if self.frame == "local":
            d_b = matvec(s.R_nb.T, self.direction)
        elif self.frame == "wind" and p is not None:
            d_b = body_components("wind", self.direction, p["aero/alpha-rad"], p["aero/beta-rad"])
        else:
            d_b = self.direction
        return transport_wrench(jnp.concatenate([magnitude * d_b, jnp.zeros(3)]), self.r)
