"""Seed 000's PD waypoint controller for a differential thruster pair (docs/papers 000.1 eq. 12).

The paper (and its code ``blimpage/BLIMPAGE.m``, function ``Control``) is planar and z-up:
``x`` east-like, ``y`` to the left, yaw ``psi_p`` counter-clockwise, body ``y`` to the left,
left thruster T1 at ``y_b = +d``, right thruster T2 at ``y_b = -d``, ``N_T = d (T2 - T1)``.
Its law is

    psi_c = atan2(y_wp - y, x_wp - x)
    dpsi  = atan2(sin psi cos psi_c - cos psi sin psi_c, cos psi cos psi_c + sin psi sin psi_c)
    T_N   = k_pN dpsi + k_dN (r - r_c),      r_c = 0
    T_base = ((pi - |dpsi|) / pi) k_p (u_c - u)
    T1 = T_base - T_N / d,   T2 = T_base + T_N / d,   T_k = clip(T_k, 0, T_max)

so the speed loop is a P term on the body surge ``u``, the heading loop a PD on the wrapped
error ``dpsi = wrap(psi - psi_c)`` whose D term is the measured yaw *rate* ``r`` (not a
difference of errors), and the forward thrust fades linearly to zero as the vehicle faces
away from the waypoint. The yaw moment is ``d (T2 - T1) = 2 T_N`` and the surge force
``T1 + T2 = 2 T_base`` before the clip.

NED conversion (used here). Map the paper's plane to NED by ``north = x``, ``east = -y``
(z up becomes down). Then ``psi = -psi_p`` (nose-right positive), ``r = -r_p``, body ``v =
-v_p``, ``u`` unchanged; a waypoint ``(x_wp, y_wp)`` is ``(north, east) = (x_wp, -y_wp)``;
``psi_c = atan2(east_wp - east, north_wp - north) = -psi_c,p`` and ``dpsi = -dpsi_p``. The
law keeps its gains and signs in NED with ``T_N = k_pN dpsi + k_dN r`` (this ``T_N`` is
``-T_N,p``):

    T_left = T_base + T_N / d,     T_right = T_base - T_N / d

with ``T_base`` unchanged, and the FRD yaw moment ``N = d (T_left - T_right) = 2 T_N``. With
the paper's negative ``k_pN``, ``k_dN`` a heading right of the command (``dpsi > 0``) gives
``N < 0``, a turn to the left: the loop is stable, as in the paper (000.4 item 8).

Waypoints: when the distance to the current one is below ``radius``, the next one becomes
current, cycling back to the first (one waypoint: the vehicle keeps circling it). The switch
is tested at each sample before the command is computed.

Sampling: the seed code evaluates the law inside the derivative function (continuous); here
it is sampled every ``dt`` and held, like every ``Controller`` (0.01 s against a yaw loop of
about 1 rad/s).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.control.common import body_x_heading, input_indices, rigid_body_parts
from airshipsim.core.controller import Controller
from airshipsim.forces.propulsion import Thruster
from airshipsim.frames import dot
from airshipsim.state import RIGID_BODY_LAYOUT

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model

__all__ = ["WaypointPD", "SEED_000_GAINS"]

# docs/papers 000.2: k_p [N/(m/s)], k_pN [N m/rad], k_dN [N m s/rad], u_c [m/s], radius [m].
SEED_000_GAINS = {"k_p": 0.008, "k_pN": -0.009, "k_dN": -0.014, "u_c": 1.0, "radius": 1.0}


def _heading_error(
    position_ne: Float[Array, " 2"], heading_ne: Float[Array, " 2"], waypoint: Float[Array, " 2"]
) -> jax.Array:
    """``wrap(psi - psi_c)`` [rad] in the paper's form, ``atan2(sin psi cos psi_c - cos psi
    sin psi_c, cos psi cos psi_c + sin psi sin psi_c)``, from any positive multiples of
    ``(cos psi, sin psi)`` (``heading_ne``) and of the bearing ``(cos psi_c, sin psi_c)``
    (the offset to the waypoint): one ``atan2`` and no angle in between. On the waypoint
    itself (zero offset) the error is 0: full thrust, no turn (the angle form gave the
    heading itself there); the switching radius keeps a vehicle off it unless its only
    waypoint is where it stands."""
    d_n, d_e = waypoint[0] - position_ne[0], waypoint[1] - position_ne[1]
    h_n, h_e = heading_ne[0], heading_ne[1]
    return jnp.arctan2(h_e * d_n - h_n * d_e, h_n * d_n + h_e * d_e)


def _gain(value: ArrayLike) -> np.ndarray | jax.Array:
    """A gain as a NumPy scalar, or as it is when traced (a controller built inside
    ``jit`` or ``grad``, for tuning)."""
    if isinstance(value, jax.core.Tracer):
        return jnp.asarray(value, dtype=float)
    return np.asarray(value, dtype=float)


def _thruster_of(model: Model, index: int) -> Thruster | None:
    for force in model.forces:
        if isinstance(force, Thruster) and force.input_index == index:
            return force
    return None


class WaypointPD(Controller):
    """PD heading + P speed waypoint law of seed 000 on a differential thruster pair.

    Parameters
    ----------
    model : Model
        The vehicle; ``micro_sphere`` has the pair ``thrust_left`` / ``thrust_right``.
    waypoints : array_like, shape (K, 2) or (2,)
        Waypoints ``(north, east)`` [m] (paper ``(x, y)`` is ``(x, -y)``).
    k_p, k_pN, k_dN, u_c, radius : float
        Speed gain [N/(m/s)], heading gains [N m/rad], [N m s/rad], commanded speed [m/s]
        and switching radius [m]; defaults are the paper's (``SEED_000_GAINS``).
    arm : float, optional
        Lateral arm ``d`` of each thruster [m]; default from the model's thrusters, which
        must be forward thrusters at ``y = -d`` (left) and ``y = +d`` (right).
    t_max, t_min : float, optional
        Thrust limits per thruster [N]; ``t_max`` defaults to the thrusters' ``max_thrust``,
        ``t_min`` to 0 (``BLIMPAGE.m``; ``Controller_Tuning.m`` had no lower bound, which a
        thruster with ``min_thrust = 0`` enforces anyway).
    left, right : str
        Input names of the left (port) and right (starboard) thrusters.
    dt : float
        Sample period [s].
    """

    waypoints: jax.Array
    k_p: np.ndarray | jax.Array
    k_pN: np.ndarray | jax.Array
    k_dN: np.ndarray | jax.Array
    u_c: np.ndarray | jax.Array
    radius: np.ndarray | jax.Array
    arm: np.ndarray | jax.Array
    t_min: np.ndarray | jax.Array
    t_max: np.ndarray | jax.Array
    indices: tuple = eqx.field(static=True)
    n_inputs: int = eqx.field(static=True)

    def __init__(
        self,
        model: Model,
        waypoints: npt.ArrayLike,
        *,
        k_p: ArrayLike = SEED_000_GAINS["k_p"],
        k_pN: ArrayLike = SEED_000_GAINS["k_pN"],
        k_dN: ArrayLike = SEED_000_GAINS["k_dN"],
        u_c: ArrayLike = SEED_000_GAINS["u_c"],
        radius: ArrayLike = SEED_000_GAINS["radius"],
        arm: ArrayLike | None = None,
        t_max: ArrayLike | None = None,
        t_min: ArrayLike = 0.0,
        left: str = "thrust_left",
        right: str = "thrust_right",
        dt: float = 0.01,
    ):
        waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        if waypoints.shape[0] == 0 or not np.all(np.isfinite(waypoints)):
            raise ValueError(
                f"WaypointPD: waypoints must be finite (north, east) pairs: {waypoints}"
            )
        self.indices = input_indices(model, (left, right))
        self.n_inputs = model.n_inputs
        pair = [_thruster_of(model, i) for i in self.indices]
        if arm is None or t_max is None:
            if None in pair:
                raise ValueError(
                    f"WaypointPD: inputs {left!r}, {right!r} do not drive thrusters of "
                    f"{model.name!r}; give arm and t_max"
                )
            # one host copy per array (a fleet builds thousands of these controllers);
            # mypy cannot narrow the list by `None in pair` (the ignores below)
            y = [float(np.asarray(th.position)[1]) for th in pair]  # type: ignore[union-attr]
            forward = all(float(np.asarray(th.direction)[0]) > 1 - 1e-9 for th in pair)  # type: ignore[union-attr]
            if not forward or not y[0] < 0 < y[1] or abs(y[0] + y[1]) > 1e-9 * abs(y[1]):
                raise ValueError(
                    f"WaypointPD: need forward thrusters at y = -d ({left}) and +d ({right}), "
                    f"got y = {y}"
                )
            arm = y[1] if arm is None else arm
            t_max = min(float(np.asarray(th.max_thrust)) for th in pair) if t_max is None else t_max  # type: ignore[union-attr]
        # The waypoints are read at a traced index (``step``): a JAX array. Concrete gains
        # are NumPy scalars (``_gain``), leaves like JAX arrays (traced under ``jit``,
        # stacked by ``simulate_fleet``) that cost no device transfer each (2,000 controllers
        # build in 0.66 s, against 11.9 s with ``jnp.asarray`` gains).
        self.waypoints = jnp.asarray(waypoints)
        self.k_p, self.k_pN, self.k_dN = (_gain(g) for g in (k_p, k_pN, k_dN))
        self.u_c, self.radius, self.arm = _gain(u_c), _gain(radius), _gain(arm)
        self.t_min, self.t_max = _gain(t_min), _gain(t_max)
        self.dt = float(dt)

    def init(self, x0: Float[Array, " n_x"]) -> jax.Array:
        """Index of the current waypoint (the first)."""
        return jnp.asarray(0, dtype=jnp.int32)

    def heading_error(
        self, position_ne: Float[Array, " 2"], psi: ArrayLike, waypoint: Float[Array, " 2"]
    ) -> jax.Array:
        """``dpsi = wrap(psi - psi_c)`` [rad] with ``psi_c`` the bearing of the waypoint."""
        return _heading_error(position_ne, jnp.stack([jnp.cos(psi), jnp.sin(psi)]), waypoint)

    def thrusts(
        self,
        position_ne: Float[Array, " 2"],
        psi: ArrayLike,
        u: ArrayLike,
        r: ArrayLike,
        waypoint: Float[Array, " 2"],
    ) -> tuple[jax.Array, jax.Array]:
        """``(T_left, T_right)`` [N] of eq. 12 in NED (module docstring), clipped.

        Parameters
        ----------
        position_ne : (north, east) [m]
        psi : yaw [rad];  u : surge [m/s];  r : yaw rate [rad/s]
        waypoint : (north, east) [m]
        """
        return self._thrusts(position_ne, jnp.stack([jnp.cos(psi), jnp.sin(psi)]), u, r, waypoint)

    def _thrusts(
        self,
        position_ne: Float[Array, " 2"],
        heading_ne: Float[Array, " 2"],
        u: ArrayLike,
        r: ArrayLike,
        waypoint: Float[Array, " 2"],
    ) -> tuple[jax.Array, jax.Array]:
        dpsi = _heading_error(position_ne, heading_ne, waypoint)
        t_n = self.k_pN * dpsi + self.k_dN * r
        t_base = (jnp.pi - jnp.abs(dpsi)) / jnp.pi * self.k_p * (self.u_c - u)
        left = jnp.clip(t_base + t_n / self.arm, self.t_min, self.t_max)
        right = jnp.clip(t_base - t_n / self.arm, self.t_min, self.t_max)
        return left, right

    def step(
        self, state: jax.Array, t: jax.Array, x: Float[Array, " n_x"]
    ) -> tuple[jax.Array, Float[Array, " n_u"]]:
        """Switch waypoints inside ``radius``, then the thrusts of the current one."""
        p_n, _, nu = rigid_body_parts(x)  # the Euler angles are unused (compiled away)
        position = p_n[:2]
        offset = self.waypoints[state] - position
        count = self.waypoints.shape[0]
        state = jnp.where(dot(offset, offset) < self.radius**2, (state + 1) % count, state)
        heading = body_x_heading(x[RIGID_BODY_LAYOUT.slice("q_nb")])
        left, right = self._thrusts(position, heading, nu[0], nu[5], self.waypoints[state])
        given = {self.indices[0]: left, self.indices[1]: right}
        zero = jnp.zeros(())
        return state, jnp.stack([given.get(i, zero) for i in range(self.n_inputs)])
