"""Mass that changes in flight: tanks, payloads, ballonets, lifting gas, moving masses.

The vehicle is the material inside its outer surface (a control volume moving with the body).
Its generalized momentum about the origin is ``h = M_RB(x) nu + h_rel`` with ``h_rel`` that of
the internal masses moving relative to the body. Kirchhoff's equations for it give
(Thomson 1986 §7; Bestaoui & Kuhlmann 2010, eqs. 14-15, completed)::

    (M_RB(x) + M_A) nu_dot = tau - C_RB(nu; M_RB(x)) nu - C_A(nu_r) nu_r
                             - M_RB_dot nu                       ("mass_rate", the paper's m')
                             + sum_k mdot_in_k [v_a; r_k x v_a]
                             - sum_k mdot_out_k (U_k nu + [v_e; r_k x v_e])   ("momentum_flux")
                             - sum_j m_j [a_j; r_j x a_j]         ("moving_masses")

``U_k`` is the mass matrix per kilogram of element ``k`` (tank, ballonet, gas with its
inertia) about the origin, so ``M_RB_dot nu = sum_k mdot_k U_k nu``: mass leaving carries the
momentum it had in the element (for fuel, vented air and leaking gas), plus a tank's jet
``v_e`` (``exit_velocity``); air a blower draws in arrives with the ambient air's velocity
``v_a`` (a ram drag). Without the flux term the paper's
``m' V`` terms would mean that the mass leaving stops dead in the earth frame; with it, mass
leaving with the local body velocity exerts no force at all, and the whole system's momentum
balance holds (tested). ``a_j = 2 omega x r_j' + r_j''`` is the Coriolis plus relative
acceleration of a moving point mass ``m_j`` (the dNG/dt terms the paper omitted: the mass
matrix ``M_RB(x)`` follows ``r_j`` and its rate is in this term).

Assumptions: the envelope is taut, its volume fixed (or a zero-pressure envelope slack until
its gas fills it, its centre of buoyancy staying put); gas and ballonet air are at the ambient
temperature at the centre of volume, or at the gas temperature of a ``[thermal]`` model
(``core/thermal.py``); flows are the capacities times the inputs,
independent of the pressure difference; a ballonet's air sits at a fixed point.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.core.pressure import PressureSystem
from airshipsim.environment.atmosphere import G0
from airshipsim.frames import dot, force_wrench, matvec, transport_mass_matrix

if TYPE_CHECKING:
    from typing import Protocol

    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.environment.atmosphere import Air

    class _RigidBody(Protocol):
        """What ``VariableMass.evaluate`` reads of the ``Model`` (not imported: a cycle)."""

        @property
        def mass(self) -> jax.Array: ...
        @property
        def r_g(self) -> jax.Array: ...
        @property
        def M_RB(self) -> jax.Array: ...
        @property
        def volume(self) -> jax.Array: ...


__all__ = ["VariableMass", "Tanks", "MovingMasses", "MassState"]


def _point_mass_matrix(mass: ArrayLike, r: Float[Array, " 3"]) -> Float[Array, "6 6"]:
    """6x6 mass matrix about the origin of a point mass at ``r`` [m]."""
    M_P = jnp.diag(jnp.concatenate([jnp.full(3, 1.0), jnp.zeros(3)])) * mass
    return transport_mass_matrix(M_P, r)


def _flux_wrench(
    mdot: Float[Array, " n"], r: Float[Array, "n 3"], v: Float[Array, "n 3"]
) -> Float[Array, " 6"]:
    """``mdot [v, r x v]`` for each of ``n`` flows: mdot (n,), r (n, 3), v (n, 3)."""
    return jnp.sum(jax.vmap(lambda m, p, w: force_wrench(m * w, p))(mdot, r, v), axis=0)


class MassState(NamedTuple):
    """The mass distribution and its rates at one instant (body axes, about the origin)."""

    mass: jax.Array  # [kg]
    r_g: jax.Array  # (3,) CG [m]
    M_RB: jax.Array  # (6, 6)
    tau: dict  # "mass_rate", "momentum_flux", "moving_masses" wrenches [N, N m]
    x_dot: jax.Array  # rates of the "mass" state block
    superpressure: jax.Array  # [Pa] (0 without a pressure system)
    volume: jax.Array  # displaced volume [m^3]: the envelope's, or a slack one's gas volume


def weighted_sum(w: Float[Array, " k"], U: Float[Array, "k 6 6"]) -> Float[Array, "6 6"]:
    """``sum_k w_k U_k``, written out elementwise (XLA fuses it; an ``einsum`` is a ``dot``
    kernel of its own on CPU)."""
    return sum((w[k] * U[k] for k in range(U.shape[0])), jnp.zeros(U.shape[1:]))


class Tanks(eqx.Module):
    """Tanks drained at ``burn_rate + sfc * sum |T|`` of the thrusters they feed [kg/s]."""

    burn_rate: jax.Array  # (n,)
    sfc: jax.Array  # (n,)
    exit_velocity: jax.Array  # (n, 3)
    feeds: tuple  # per tank, a tuple of forces.propulsion.Thruster

    def rates(self, m: Float[Array, " n"], u: Float[Array, " n_u"]) -> Float[Array, " n"]:
        """``mdot`` (n,) [kg/s], zero once a tank is dry."""
        draw = [
            self.burn_rate[i] + self.sfc[i] * sum((jnp.abs(t.thrust(u)) for t in fed), 0.0)
            for i, fed in enumerate(self.feeds)
        ]
        return jnp.where(m > 0.0, -jnp.stack(draw), 0.0)

    def starve(self, u: Float[Array, " n_u"], m: Float[Array, " n"]) -> Float[Array, " n_u"]:
        """Inputs with the thrust commands of dry tanks' thrusters set to zero."""
        feeds = np.zeros((u.shape[0], len(self.feeds)), dtype=bool)  # input k fed by tank i
        for i, fed in enumerate(self.feeds):
            for t in fed:
                feeds[t.input_index, i] = True
        starved = jnp.any(jnp.asarray(feeds) & (m <= 0.0)[None, :], axis=1)
        return jnp.where(starved, 0.0, u)


class MovingMasses(eqx.Module):
    """Point masses moving relative to the body (positions body axes, about the origin).

    Servo drive: states ``d`` (displacement from the nominal position) and ``d'``;
    ``d'' = w^2 (clip(d_cmd) - d) - 2 zeta w d'``. Input drive: ``d, d', d''`` are inputs.
    """

    mass: jax.Array  # (n,) [kg]
    r0: jax.Array  # (n, 3) nominal positions [m]
    omega: jax.Array  # (n,) [rad/s]
    zeta: jax.Array  # (n,)
    lo: jax.Array  # (n, 3) command limits of d [m]
    hi: jax.Array  # (n, 3)
    servo: tuple = eqx.field(static=True)  # per mass: True for a servo, False for inputs
    input_index: tuple = eqx.field(static=True)  # per mass: first input index

    @property
    def n_states(self) -> int:
        """Servo masses have 6 states each."""
        return 6 * sum(self.servo)

    def kinematics(
        self, x_m: Float[Array, " n_x_m"], u: Float[Array, " n_u"]
    ) -> tuple[Float[Array, "n 3"], Float[Array, "n 3"], Float[Array, "n 3"], jax.Array]:
        """``(d, d', d'')`` each (n, 3), and the servo states' rates (6 per servo mass)."""
        d, v, a, rates = [], [], [], []
        k = 0
        for j, servo in enumerate(self.servo):
            i = self.input_index[j]
            if servo:
                dj, vj = x_m[k : k + 3], x_m[k + 3 : k + 6]
                k += 6
                cmd = jnp.clip(u[i : i + 3], self.lo[j], self.hi[j])
                aj = self.omega[j] ** 2 * (cmd - dj) - 2.0 * self.zeta[j] * self.omega[j] * vj
                rates.extend([vj, aj])
            else:
                dj, vj, aj = u[i : i + 3], u[i + 3 : i + 6], u[i + 6 : i + 9]
            d.append(dj)
            v.append(vj)
            a.append(aj)
        rate = jnp.concatenate(rates) if rates else jnp.zeros(0)
        return jnp.stack(d), jnp.stack(v), jnp.stack(a), rate

    def wrench(
        self,
        r: Float[Array, "n 3"],
        v_rel: Float[Array, "n 3"],
        a_rel: Float[Array, "n 3"],
        omega: Float[Array, " 3"],
    ) -> Float[Array, " 6"]:
        """``-sum m_j [a_j, r_j x a_j]``, ``a_j = 2 omega x r_j' + r_j''`` [N, N m]."""
        a = 2.0 * jnp.cross(omega, v_rel) + a_rel
        return -_flux_wrench(self.mass, r, a)


class VariableMass(eqx.Module):
    """All changing mass of a vehicle, relative to the model's initial mass properties.

    ``Model.mass``, ``r_g`` and ``M_RB`` describe the vehicle at ``m0`` (the state block's
    defaults): ``M_RB(x) = Model.M_RB + sum (m_k - m0_k) U_k + ...`` with ``U_k`` the mass
    matrix per kilogram of element ``k`` about the origin.

    State block ``mass``: tank masses, ballonet air masses, the lifting gas mass (with a
    pressure system), then 6 states per servo-driven moving mass.
    """

    r_e: jax.Array  # (n_e, 3) element positions: tanks, ballonets, gas at the CB [m]
    U: jax.Array  # (n_e, 6, 6) mass matrix per kg about the origin
    m0: jax.Array  # (n_e,) initial masses [kg]
    U_payload: jax.Array  # (n_p, 6, 6) payload mass matrices about the origin
    payload_mass: jax.Array  # (n_p,)
    payload_r: jax.Array  # (n_p, 3)
    tanks: Tanks | None
    pressure: PressureSystem | None
    moving: MovingMasses | None
    n_tanks: int = eqx.field(static=True)
    n_ballonets: int = eqx.field(static=True)
    payload_index: tuple = eqx.field(static=True)
    block: tuple = eqx.field(static=True)  # (start, stop) of the "mass" block in x

    @property
    def n_elements(self) -> int:
        """Number of fixed-place elements of varying mass."""
        return self.m0.shape[0]

    def effective_inputs(
        self, u: Float[Array, " n_u"], x: Float[Array, " n_x"]
    ) -> Float[Array, " n_u"]:
        """Thrust commands of thrusters fed by dry tanks set to zero."""
        if self.tanks is None:
            return u
        return self.tanks.starve(u, x[slice(*self.block)][: self.n_tanks])

    def evaluate(
        self,
        x: Float[Array, " n_x"],
        u: Float[Array, " n_u"],
        model: _RigidBody,
        air: Air,
        nu: Float[Array, " 6"],
        v_wind_b: Float[Array, " 3"],
        gas_temperature: jax.Array | None = None,
        g: ArrayLike = G0,
    ) -> MassState:
        """The ``MassState`` at state ``x``, inputs ``u`` and air data ``air``; the envelope's
        contents at ``gas_temperature`` [K] (default the ambient air's), in gravity ``g``
        [m/s^2]."""
        xm = x[slice(*self.block)]
        m_e = xm[: self.n_elements]
        x_moving = xm[self.n_elements :]
        released = jnp.stack([u[i] for i in self.payload_index]) if self.payload_index else u[:0]
        attached = 1.0 - jnp.clip(released, 0.0, 1.0)
        dm = m_e - self.m0
        dm_p = attached - 1.0
        mass = model.mass + dot(jnp.ones_like(dm), dm) + dot(dm_p, self.payload_mass)
        first = model.mass * model.r_g + matvec(self.r_e.T, dm)
        first = first + matvec(self.payload_r.T, dm_p * self.payload_mass)
        M_RB = model.M_RB + weighted_sum(dm, self.U)
        M_RB = M_RB + weighted_sum(dm_p, self.U_payload)
        omega = nu[3:]
        mdot_in = jnp.zeros(self.n_elements)
        mdot_out = jnp.zeros(self.n_elements)
        v_exit = jnp.zeros((self.n_elements, 3))
        superpressure = jnp.zeros(())
        volume = model.volume
        nt, nb = self.n_tanks, self.n_ballonets
        if self.tanks is not None:
            mdot_out = mdot_out.at[:nt].set(-self.tanks.rates(m_e[:nt], u))
            v_exit = v_exit.at[:nt].set(self.tanks.exit_velocity)
        if self.pressure is not None:
            m_air, m_gas = m_e[nt : nt + nb], m_e[nt + nb]
            g_dot, b_in, b_out, superpressure = self.pressure.rates(
                m_gas, m_air, u, air, gas_temperature, g
            )
            if self.pressure.zero_pressure or self.pressure.elastic:
                volume = self.pressure.displaced_volume(m_gas, air, gas_temperature, m_air)
            mdot_in = mdot_in.at[nt : nt + nb].set(b_in)
            mdot_out = mdot_out.at[nt : nt + nb].set(b_out).at[nt + nb].set(-g_dot)
        mdot = mdot_in - mdot_out
        # Outflow carries the momentum of the element it leaves (per kg: U_k nu) plus its
        # jet; inflow is ambient air, moving with the wind.
        v_in = jnp.broadcast_to(v_wind_b, (self.n_elements, 3))
        tau = {
            "mass_rate": -matvec(weighted_sum(mdot, self.U), nu),
            "momentum_flux": _flux_wrench(mdot_in, self.r_e, v_in)
            - matvec(weighted_sum(mdot_out, self.U), nu)
            - _flux_wrench(mdot_out, self.r_e, v_exit),
        }
        rates = [mdot]
        if self.moving is not None:
            mm = self.moving
            d, v_rel, a_rel, servo_rates = mm.kinematics(x_moving, u)
            r = mm.r0 + d
            M_RB = M_RB + sum(
                _point_mass_matrix(mm.mass[j], r[j]) - _point_mass_matrix(mm.mass[j], mm.r0[j])
                for j in range(mm.mass.shape[0])
            )
            mass_moved = matvec(d.T, mm.mass)
            first = first + mass_moved
            tau["moving_masses"] = mm.wrench(r, v_rel, a_rel, omega)
            rates.append(servo_rates)
        return MassState(
            mass, first / mass, M_RB, tau, jnp.concatenate(rates), superpressure, volume
        )
