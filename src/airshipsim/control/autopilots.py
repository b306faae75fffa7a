"""Single-loop holds built on ``PID`` and the ``Autopilot`` that combines them.

Each hold measures one quantity from the state, runs a ``PID`` on its error and maps the PID
output onto named vehicle inputs with fixed gains (resolved from ``model.input_names`` at
construction, static). A hold is a ``Controller`` by itself, giving a full input vector that
is zero outside its own inputs; ``Autopilot`` runs several controllers at one rate and sums
their input vectors on top of constant trim inputs ``u_trim``.

Conventions (docs/conventions.md): NED, FRD body axes, ``psi`` nose-right positive, altitude
``h = -down`` of the body origin. Errors are ``reference - measurement`` (heading wrapped to
[-pi, pi]), so a positive PID output asks for more speed, a right turn or a climb; the input
gains carry the sign of each actuator's effect.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import abc
import dataclasses
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.control.common import AirVelocity, input_gains, rigid_body_parts, wrap_angle
from airshipsim.control.pid import PID, PIDState
from airshipsim.core.controller import Controller
from airshipsim.environment.environment import Environment

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = ["Hold", "VelocityHold", "HeadingHold", "AltitudeHold", "Autopilot"]


class Hold(Controller):
    """A PID loop on one measured quantity, mapped onto named inputs (abstract).

    Subclasses implement ``measure(t, x) -> (error, measurement)``.

    Attributes
    ----------
    pid : PID
    reference : jax.Array
        Set point [unit of the measurement].
    gains : jax.Array, shape (k,)
        Input per unit PID output, for each input of ``indices``.
    indices : tuple of int
        Indices of the driven inputs in ``u`` (static).
    n_inputs : int
        Length of the vehicle's input vector (static).
    """

    pid: PID
    reference: jax.Array
    gains: jax.Array
    indices: tuple = eqx.field(static=True)
    n_inputs: int = eqx.field(static=True)

    def __init__(
        self,
        model: Model,
        pid: PID,
        inputs: str | Sequence[str] | Mapping[str, float],
        reference: ArrayLike,
        *,
        dt: float = 0.01,
    ):
        self.pid = pid
        self.reference = jnp.asarray(reference, dtype=float)
        self.indices, self.gains = input_gains(model, inputs)
        self.n_inputs = model.n_inputs
        self.dt = float(dt)

    @abc.abstractmethod
    def measure(self, t: jax.Array, x: Float[Array, " n_x"]) -> tuple[jax.Array, jax.Array]:
        """``(error, measurement)`` at time ``t`` [s] and state ``x``."""

    def init(self, x0: Float[Array, " n_x"]) -> PIDState:
        """PID state with the initial measurement seeding the derivative."""
        error, measurement = self.measure(jnp.zeros(()), x0)
        return self.pid.init(error, measurement)

    def contribution(self, output: ArrayLike) -> Float[Array, " n_u"]:
        """Input vector (n_u,) of a PID output: ``gains * output`` at ``indices``, else 0."""
        idx = jnp.asarray(self.indices)
        return jnp.zeros(self.n_inputs).at[idx].set(self.gains * output)

    def step(
        self, state: PIDState, t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[PIDState, Float[Array, " n_u"]]:
        """One sample: ``(PID state, input vector)``."""
        error, measurement = self.measure(t, x)
        state, output = self.pid.update(state, error, measurement, self.dt)
        return state, self.contribution(output)


class VelocityHold(Hold):
    """Speed along the body x axis -> thrust input(s).

    The measurement is the surge speed of the body origin: relative to the air (the ``u``
    component of ``dynamics.flight_state``'s ``nu_r``, wind sampled at the centre of volume)
    when ``env`` is given, else relative to the ground (``x``'s ``u``; the same in calm air).

    Parameters
    ----------
    model : Model
    pid : PID
        Output in the unit the gains expect, e.g. the total thrust [N].
    inputs : str, sequence of str or mapping of str to float
        Driven inputs (``input_gains``): ``("thrust_left", "thrust_right")`` splits the
        output equally between a pair.
    reference : float
        Commanded speed [m/s].
    env : Environment, optional
        Environment whose wind gives the airspeed; None holds ground speed.
    dt : float
        Sample period [s].
    """

    air: AirVelocity | None

    def __init__(
        self,
        model: Model,
        pid: PID,
        inputs: str | Sequence[str] | Mapping[str, float],
        reference: ArrayLike,
        *,
        env: Environment | None = None,
        dt: float = 0.01,
    ):
        super().__init__(model, pid, inputs, reference, dt=dt)
        self.air = None if env is None else AirVelocity(model, env)

    def measure(self, t: jax.Array, x: Float[Array, " n_x"]) -> tuple[jax.Array, jax.Array]:
        """``(u_ref - u, u)`` [m/s]."""
        speed = rigid_body_parts(x)[2][0] if self.air is None else self.air(t, x)[0]
        return self.reference - speed, speed


class HeadingHold(Hold):
    """Yaw angle -> rudder or differential thrust.

    Error ``wrap(psi_ref - psi)`` in [-pi, pi] (350 deg to 10 deg is +20 deg); the PID's
    derivative is taken on a wrapped change (``PID.angle`` is set here). A positive output
    asks for a nose-right (FRD ``N > 0``) moment: for a twin-thruster pair at arm ``d``
    (port at ``y = -d``) use ``{"thrust_left": 1 / (2 d), "thrust_right": -1 / (2 d)}`` with
    the PID output in N m; for a rudder give the deflection per unit output with the sign
    of its yaw effect.

    Parameters
    ----------
    model, pid, inputs, dt : as in ``VelocityHold``
    reference : float
        Commanded yaw ``psi`` [rad], NED (clockwise from north seen from above).
    """

    def __init__(
        self,
        model: Model,
        pid: PID,
        inputs: str | Sequence[str] | Mapping[str, float],
        reference: ArrayLike,
        *,
        dt: float = 0.01,
    ):
        pid = pid if pid.angle else dataclasses.replace(pid, angle=True)
        super().__init__(model, pid, inputs, reference, dt=dt)

    def measure(self, t: jax.Array, x: Float[Array, " n_x"]) -> tuple[jax.Array, jax.Array]:
        """``(wrap(psi_ref - psi), psi)`` [rad]."""
        psi = rigid_body_parts(x)[1][2]
        return wrap_angle(self.reference - psi), psi


class AltitudeHold(Hold):
    """Altitude ``h = -down`` of the body origin -> elevator, thrust vector or vertical thrust.

    A positive output asks for a climb. For a fan pointing up give a positive gain; for an
    elevator or a thrust-vector angle, the gain's sign is that of the climb it produces in
    the vehicle's conventions (a single loop: for an elevator-only airship a pitch loop
    inside it is usually needed).

    Parameters
    ----------
    model, pid, inputs, dt : as in ``VelocityHold``
    reference : float
        Commanded altitude [m].
    """

    def measure(self, t: jax.Array, x: Float[Array, " n_x"]) -> tuple[jax.Array, jax.Array]:
        """``(h_ref - h, h)`` [m]."""
        altitude = -rigid_body_parts(x)[0][2]
        return self.reference - altitude, altitude


class Autopilot(Controller):
    """Several controllers run at one rate; their input vectors summed on trim inputs.

    ``u = clip(u_trim + sum_i u_i, input_min, input_max)``. Holds driving disjoint inputs are
    thereby assigned to them; holds sharing an input add up (speed and heading both on a
    thruster pair). Any ``Controller`` giving a full input vector can be a member.

    Parameters
    ----------
    controllers : sequence of Controller
        Members; each must have the autopilot's ``dt``.
    u_trim : array_like, shape (n_u,)
        Constant base inputs (trim) [input units].
    input_limits : (array_like, array_like), optional
        ``(input_min, input_max)``, each (n_u,), applied to the sum; default none (the
        vehicle's actuators saturate anyway).
    dt : float, optional
        Sample period [s]; default the members' common ``dt``.

    Raises
    ------
    ValueError
        The members' ``dt`` differ, or a member's ``n_inputs`` does not match ``u_trim``.
    """

    controllers: tuple
    u_trim: jax.Array
    input_limits: jax.Array | None

    def __init__(
        self,
        controllers: Sequence[Controller],
        u_trim: npt.ArrayLike,
        input_limits: npt.ArrayLike | None = None,
        *,
        dt: float | None = None,
    ):
        self.controllers = tuple(controllers)
        if not self.controllers:
            raise ValueError("Autopilot needs at least one controller")
        rates = {float(c.dt) for c in self.controllers}
        if len(rates) != 1 or (dt is not None and float(dt) not in rates):
            raise ValueError(f"Autopilot: the members' dt must all equal dt, got {sorted(rates)}")
        self.dt = rates.pop()
        self.u_trim = jnp.asarray(u_trim, dtype=float).reshape(-1)
        for c in self.controllers:
            n = getattr(c, "n_inputs", self.u_trim.shape[0])
            if n != self.u_trim.shape[0]:
                raise ValueError(
                    f"Autopilot: {type(c).__name__} drives {n} inputs, u_trim has "
                    f"{self.u_trim.shape[0]}"
                )
        if input_limits is not None:
            input_limits = jnp.broadcast_to(
                jnp.asarray(input_limits, dtype=float), (2, self.u_trim.shape[0])
            )
        self.input_limits = input_limits

    def init(self, x0: Float[Array, " n_x"]) -> tuple[Any, ...]:
        """Tuple of the members' states."""
        return tuple(c.init(x0) for c in self.controllers)

    def step(
        self, state: tuple[Any, ...], t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[tuple[Any, ...], Float[Array, " n_u"]]:
        """``(member states, clipped sum of trim and member inputs)``."""
        u = self.u_trim
        new = []
        for c, s in zip(self.controllers, state, strict=True):
            s, u_c = c.step(s, t, x)
            new.append(s)
            u = u + jnp.asarray(u_c, dtype=float).reshape(self.u_trim.shape)
        if self.input_limits is not None:
            u = jnp.clip(u, self.input_limits[0], self.input_limits[1])
        return tuple(new), u
