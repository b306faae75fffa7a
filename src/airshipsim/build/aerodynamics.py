"""Aerodynamic force models from the ``[[aerodynamics]]`` tables of a vehicle description.

Several tables are summed (e.g. ``hull_fin`` plus a table correction).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import jax.numpy as jnp
import numpy as np

from airshipsim.build.hull_fin import hull_fin_modules
from airshipsim.forces.aerodynamics.coefficients import CoefficientAero
from airshipsim.forces.aerodynamics.derivatives import DerivativeAero
from airshipsim.forces.aerodynamics.polynomial import PolynomialAero
from airshipsim.forces.aerodynamics.sphere import SphereAero, sphere_drag_curve
from airshipsim.forces.aerodynamics.tables import TableAero
from airshipsim.forces.drag import QuadraticDrag
from airshipsim.vehicle.validation import SpecError

if TYPE_CHECKING:
    import equinox as eqx
    import numpy.typing as npt

    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["aerodynamic_modules"]

_CONTROLS = ("elevator", "rudder", "aileron")


def _simple_module(spec, table, r_ref, names):
    """One of the simple models; returns (module, input names after it)."""
    params = dict(table.parameters)
    if table.controls and table.model in ("coefficients", "derivatives"):
        names = names + tuple(c for c in _CONTROLS if c not in names)
        params.update({f"{c}_index": names.index(c) for c in _CONTROLS})
    if table.model == "sphere":
        volume = spec.envelope.displaced_volume if spec.envelope is not None else None
        if params.get("drag_curve") == "morrison":
            params["drag_curve"] = sphere_drag_curve()
        return SphereAero(volume=volume, r_point=r_ref, **params), names
    if table.model == "coefficients":
        return CoefficientAero.from_dict(params, r_ref=r_ref), names
    if table.model == "derivatives":
        return DerivativeAero(r_ref=r_ref, **params), names
    path = params.pop("file", None)
    if path is None:
        raise SpecError("aerodynamics", "parameters", "a 'table' model needs parameters.file")
    return TableAero.from_csv(path, r_ref=r_ref, **params), names


def _polynomial_module(table, r_ref, name):
    """The force model of one ``model = "polynomial"`` table."""
    return PolynomialAero(
        terms=table.coefficients,
        reference_area=table.reference_area,
        reference_length=table.reference_length,
        axes=table.axes,
        damping=table.damping_matrix(),
        damping_axes=table.damping_axes,
        v_min=table.v_min,
        r_ref=r_ref,
        name=name,
    )


def _polynomial_names(tables):
    """Output labels of the polynomial tables: ``aero_<name>``, or numbered defaults."""
    names, count = [], 0
    for table in tables:
        if table.model != "polynomial":
            continue
        if table.name is not None:
            names.append(f"aero_{table.name}")
        else:
            count += 1
            names.append("aero_polynomial" if count == 1 else f"aero_polynomial_{count}")
    return iter(names)


def aerodynamic_modules(
    spec: VehicleSpec, origin: np.ndarray, centre: np.ndarray, M_A: npt.ArrayLike
) -> tuple[list[eqx.Module], tuple[str, ...]]:
    """Force modules and input names of every ``[[aerodynamics]]`` table of ``spec``.

    Parameters
    ----------
    spec : VehicleSpec
    origin : (3,) datum position of the body origin [m]
    centre : (3,) datum position of the centre of volume (CG without envelope) [m]
    M_A : (6, 6) added mass about the origin

    Returns
    -------
    modules : list of force models
    input_names : tuple of the inputs they read (control surfaces)
    """
    modules: list[eqx.Module]
    names: tuple[str, ...]
    modules, names = [], ()
    polynomial_names = _polynomial_names(spec.aerodynamics)
    for table in spec.aerodynamics:
        if table.model == "constant_drag":
            point = np.asarray(table.point) if table.point is not None else centre
            modules.append(
                QuadraticDrag(
                    reference_area=jnp.asarray(table.reference_area),
                    drag_coefficient=jnp.asarray(table.drag_coefficient),
                    r_point=jnp.asarray(point - origin),
                )
            )
        elif table.model == "polynomial":
            point = np.asarray(table.point) if table.point is not None else centre
            modules.append(
                _polynomial_module(table, jnp.asarray(point - origin), next(polynomial_names))
            )
        elif table.model == "hull_fin":
            parts, surface_names = hull_fin_modules(spec, table, origin, M_A, len(names))
            modules.extend(parts)
            names = names + surface_names
        else:
            point = np.asarray(table.point) if table.point is not None else centre
            try:
                module, names = _simple_module(spec, table, jnp.asarray(point - origin), names)
            except (TypeError, ValueError) as exc:
                if isinstance(exc, SpecError):
                    raise
                raise SpecError("aerodynamics", "parameters", f"{table.model}: {exc}") from None
            modules.append(module)
    return modules, names
