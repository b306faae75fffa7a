"""Aerostatics: weight at the CG, gross buoyancy and the fluid-acceleration force at the CB.

Conventions (docs/conventions.md): gross buoyancy ``B = rho(h) g V`` acts at the centre of buoyancy,
the lifting-gas mass is part of the vehicle mass. With ``e_d_b = R_nb.T @ [0, 0, 1]`` the
earth-down unit vector in body axes, weight is ``m g e_d_b`` at ``r_g`` and buoyancy
``-rho V g e_d_b`` at ``r_b``; their moments are ``r x F`` (Gomes 1998; docs/papers 001.1,
written with the correct, non-transposed DCM).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import jax.numpy as jnp

from airshipsim.frames import force_wrench

if TYPE_CHECKING:
    import jax
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.environment.environment import Environment

__all__ = ["gravity_wrench", "buoyancy_wrench", "fluid_acceleration_wrench", "heaviness"]


def gravity_wrench(
    mass: jax.Array | float,
    r_g: Float[Array, " 3"],
    g: jax.Array | float,
    R_nb: Float[Array, "3 3"],
) -> Float[Array, " 6"]:
    """Weight wrench about the origin [N, N m].

    Parameters
    ----------
    mass : total mass including lifting gas [kg]
    r_g : (3,) CG relative to the origin, body axes [m]
    g : gravitational acceleration [m/s^2]
    R_nb : (3, 3) rotation body to NED
    """
    return force_wrench(mass * g * R_nb[2, :], r_g)  # R_nb.T @ [0, 0, 1]


def buoyancy_wrench(
    density: jax.Array | float,
    volume: jax.Array | float,
    r_b: Float[Array, " 3"],
    g: jax.Array | float,
    R_nb: Float[Array, "3 3"],
) -> Float[Array, " 6"]:
    """Gross buoyancy wrench about the origin [N, N m]: ``-rho V g e_d_b`` at ``r_b``.

    Parameters
    ----------
    density : air density at the vehicle [kg/m^3]
    volume : displaced volume [m^3]
    r_b : (3,) centre of buoyancy relative to the origin, body axes [m]
    g : gravitational acceleration [m/s^2]
    R_nb : (3, 3) rotation body to NED
    """
    return force_wrench(-density * volume * g * R_nb[2, :], r_b)


def fluid_acceleration_wrench(
    density: jax.Array | float,
    volume: jax.Array | float,
    r_b: Float[Array, " 3"],
    a_wind_b: Float[Array, " 3"],
) -> Float[Array, " 6"]:
    """Froude-Krylov wrench of an accelerating air mass: ``rho V a_wind`` at the CB.

    The pressure gradient that accelerates the air, ``grad p = rho (g - a)``, acts on the
    displaced volume; its ``rho V g`` part is buoyancy, this is the rest. The matching
    added-mass reaction ``M_A nu_c_dot`` is added in ``dynamics``.

    Parameters
    ----------
    density : air density [kg/m^3]
    volume : displaced volume [m^3]
    r_b : (3,) centre of buoyancy relative to the origin, body axes [m]
    a_wind_b : (3,) acceleration of the air, body axes [m/s^2]
    """
    return force_wrench(density * volume * a_wind_b, r_b)


class _MassAndVolume(Protocol):
    """What ``heaviness`` reads of a ``Model`` (a layer above this one, so not imported)."""

    @property
    def mass(self) -> jax.Array: ...

    @property
    def volume(self) -> jax.Array: ...


def heaviness(
    model: _MassAndVolume, altitude: ArrayLike, env: Environment | None = None
) -> jax.Array:
    """Heaviness ``W - B`` [N] at a geometric altitude (positive: the vehicle sinks).

    Parameters
    ----------
    model : Model
        The vehicle; its mass includes the lifting gas.
    altitude : float or array
        Geometric altitude of the centre of volume [m].
    env : Environment, optional
        Atmosphere and gravity; default US 1976 and 9.80665 m/s^2.

    Returns
    -------
    jax.Array
        ``(m - rho(h) V) g(h)`` [N]; its negative is the net (static) lift.
    """
    from airshipsim.environment.environment import Environment

    env = env if env is not None else Environment()
    h = jnp.asarray(altitude, dtype=float)
    g = env.gravity(h)  # type: ignore[operator]  # Environment.gravity: eqx.Module
    return (model.mass - env.atmosphere(h).density * model.volume) * g  # type: ignore[operator]
