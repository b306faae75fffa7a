"""A discrete PID controller on a scalar error: the building block of the holds.

Assumptions: the controller is sampled every ``dt`` and its output held in between (zero-order
hold, as ``simulate`` runs controllers). The parallel-form law at sample ``k`` is (Astrom &
Murray 2021, Sec. 11.5; Astrom & Hagglund 2006, Sec. 3.5 and 13.3)

    P_k = k_p e_k
    D_k = a D_{k-1} + k_d (s_k - s_{k-1}) / (T_f + dt),     a = T_f / (T_f + dt)
    v_k = P_k + I_k + D_k,      out_k = clip(v_k, out_min, out_max)
    I_{k+1} = I_k + k_i dt e_k + anti-windup term

with ``s = e`` (derivative on error) or ``s = -y`` (derivative on measurement, no kick on a
set-point step). ``D`` is the backward-difference discretization of ``k_d s / (1 + T_f s)``
(first-order derivative filter of time constant ``T_f``; ``T_f = 0`` is the plain backward
difference) and ``I`` the forward-Euler integral of ``k_i e``.

References
----------
Astrom, K. J., Murray, R. M. (2021). *Feedback Systems*, 2nd ed., Princeton. Sec. 11.5.
Astrom, K. J., Hagglund, T. (2006). *Advanced PID Control*. ISA. Sec. 3.5 (windup).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.control.common import wrap_angle

if TYPE_CHECKING:
    from jax.typing import ArrayLike

__all__ = ["PID", "PIDState", "ANTI_WINDUP"]

ANTI_WINDUP = ("back_calculation", "conditional", "none")


class PIDState(eqx.Module):
    """State of a ``PID``: the integral, the filtered derivative and the last signal.

    Attributes
    ----------
    integral : ``I_k``, the integral term [output unit]
    derivative : ``D_{k-1}``, the filtered derivative term [output unit]
    previous : ``s_{k-1}``, the signal the derivative acts on at the previous sample
    """

    integral: jax.Array
    derivative: jax.Array
    previous: jax.Array


class PID(eqx.Module):
    """Discrete PID with output limits, anti-windup and a filtered derivative.

    Parameters
    ----------
    kp : float
        Proportional gain [output / error].
    ki : float
        Integral gain [output / (error s)].
    kd : float
        Derivative gain [output s / error].
    derivative_time_constant : float
        ``T_f`` of the first-order derivative filter [s]; 0 is no filter.
    output_min, output_max : float
        Output limits [output unit] (default unlimited).
    anti_windup : {"back_calculation", "conditional", "none"}
        How the integral is kept from winding up while the output is limited.
        ``"back_calculation"`` (default) feeds the excess back,
        ``I += (dt / T_t) (out - v)`` with the step gain capped at 1. It was chosen over
        conditional integration because it also *unwinds* an integral that is already too
        large (after a limit change or a set-point jump into saturation); it has no switching
        logic, so it is smooth in the gains and gradients pass through it; and it reduces to
        the plain PID inside the limits. ``"conditional"`` (clamping) stops integrating
        while the output is limited and the error would push it further. ``"none"``
        integrates always (for comparison).
    tracking_time_constant : float, optional
        ``T_t`` of back-calculation [s]. Default: Astrom & Hagglund's ``sqrt(T_i T_d) =
        sqrt(k_d / k_i)`` for a PID, ``T_i = k_p / k_i`` for a PI, 0 (dead-beat: the integral
        is reset so the output sits at the limit) for a pure I controller.
    derivative_on_measurement : bool
        Differentiate ``-y`` instead of the error ``e``: no derivative kick when the set
        point jumps.
    angle : bool
        The differentiated signal is an angle [rad]: its sample-to-sample change is wrapped
        to [-pi, pi], so a heading crossing +-180 deg gives no spike.

    Notes
    -----
    ``update`` is pure and traceable; a controller keeps the ``PIDState`` in its own state.
    """

    kp: jax.Array
    ki: jax.Array
    kd: jax.Array
    derivative_time_constant: jax.Array
    output_min: jax.Array
    output_max: jax.Array
    tracking_time_constant: jax.Array
    anti_windup: str = eqx.field(static=True)
    derivative_on_measurement: bool = eqx.field(static=True)
    angle: bool = eqx.field(static=True)

    def __init__(
        self,
        kp: ArrayLike = 0.0,
        ki: ArrayLike = 0.0,
        kd: ArrayLike = 0.0,
        derivative_time_constant: ArrayLike = 0.0,
        output_min: ArrayLike = -jnp.inf,
        output_max: ArrayLike = jnp.inf,
        anti_windup: str = "back_calculation",
        tracking_time_constant: ArrayLike | None = None,
        derivative_on_measurement: bool = False,
        angle: bool = False,
    ):
        if anti_windup not in ANTI_WINDUP:
            raise ValueError(f"anti_windup must be one of {ANTI_WINDUP}, got {anti_windup!r}")
        self.kp, self.ki, self.kd = (jnp.asarray(g, dtype=float) for g in (kp, ki, kd))
        self.derivative_time_constant = jnp.asarray(derivative_time_constant, dtype=float)
        self.output_min = jnp.asarray(output_min, dtype=float)
        self.output_max = jnp.asarray(output_max, dtype=float)
        traced = any(isinstance(v, jax.core.Tracer) for v in (output_min, output_max))
        if not traced and np.any(np.asarray(output_min) > np.asarray(output_max)):
            raise ValueError(
                f"PID: output_min {output_min} is above output_max {output_max} (swapped limits?)"
            )
        if tracking_time_constant is None:
            safe_ki = jnp.where(self.ki != 0, self.ki, 1.0)
            t_i = jnp.abs(self.kp / safe_ki)
            t_pid = jnp.sqrt(jnp.abs(self.kd / safe_ki))
            tracking_time_constant = jnp.where(self.kd != 0, t_pid, t_i)
        self.tracking_time_constant = jnp.asarray(tracking_time_constant, dtype=float)
        self.anti_windup = anti_windup
        self.derivative_on_measurement = bool(derivative_on_measurement)
        self.angle = bool(angle)
        times = (self.derivative_time_constant, self.tracking_time_constant)
        if any(bool(jnp.any(g < 0)) for g in times):
            raise ValueError("PID: time constants must be >= 0")

    def init(
        self, error: ArrayLike = 0.0, measurement: ArrayLike = 0.0, integral: ArrayLike = 0.0
    ) -> PIDState:
        """State before the first sample; the current signal seeds the derivative (no kick).

        Parameters
        ----------
        error, measurement : float
            Values at the start [error unit, measurement unit].
        integral : float
            Initial integral term [output unit] (bumpless start from a known output).
        """
        zero = jnp.zeros(())
        return PIDState(
            integral=zero + jnp.asarray(integral, dtype=float),
            derivative=zero,
            previous=zero + self._signal(error, measurement),
        )

    def _signal(self, error: ArrayLike, measurement: ArrayLike) -> jax.Array:
        if self.derivative_on_measurement:
            return -jnp.asarray(measurement, dtype=float)
        return jnp.asarray(error, dtype=float)

    def update(
        self, state: PIDState, error: ArrayLike, measurement: ArrayLike, dt: float
    ) -> tuple[PIDState, jax.Array]:
        """One sample: ``(new state, output)``; see the module docstring for the law.

        Parameters
        ----------
        state : PIDState
        error : float
            ``e = reference - measurement`` (already wrapped for an angle) [error unit].
        measurement : float
            ``y`` [same unit]; used only with ``derivative_on_measurement``.
        dt : float
            Sample period [s].
        """
        e = jnp.asarray(error, dtype=float)
        s = self._signal(e, measurement)
        change = s - state.previous
        if self.angle:
            change = wrap_angle(change)
        t_f = self.derivative_time_constant
        derivative = (t_f * state.derivative + self.kd * change) / (t_f + dt)
        v = self.kp * e + state.integral + derivative
        out = jnp.clip(v, self.output_min, self.output_max)
        increment = self.ki * dt * e
        if self.anti_windup == "back_calculation":
            t_t = self.tracking_time_constant
            gain = jnp.where(t_t > dt, dt / jnp.maximum(t_t, dt), 1.0)
            increment = increment + gain * (out - v)
        elif self.anti_windup == "conditional":
            pushing = ((v > self.output_max) & (increment > 0)) | (
                (v < self.output_min) & (increment < 0)
            )
            increment = jnp.where(pushing, 0.0, increment)
        new = PIDState(integral=state.integral + increment, derivative=derivative, previous=s)
        return new, out
