"""Hand-built operating points for the linear-analysis tests (no trim routine involved).

``neutral_air`` is constant air of density ``m / V`` for a vehicle: the spheroid preset is
sized for 1.225 kg/m^3 to 7 digits (w_dot = 4e-8 m/s^2 at rest there, 3.7e-6 m/s^2 in US 1976
air at sea level), and in ``neutral_air`` rest is an exact equilibrium.

``uett_steady`` solves ``u_dot = w_dot = q_dot = 0`` by Newton's method for the pitch angle,
the heave velocity and the (equal) thrust of the two propellers at a given forward speed,
control surfaces neutral, in the paper's constant air (rho = 1.225 kg/m^3, g = 9.8 m/s^2,
docs/papers 002.4 item 5). The result is a steady straight flight (climbing slightly): the
body velocities and attitude are constant and only the position integrates, so the
deviations obey the linear model exactly to first order.
"""

import jax
import jax.numpy as jnp

import airshipsim as asim

UETT_ENV = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(9.8)
)


def neutral_air(model):
    """Calm, altitude-independent air in which ``model`` is exactly neutrally buoyant."""
    density = float(model.mass) / float(model.volume)
    return asim.Environment(atmosphere=asim.ConstantDensityAtmosphere(density))


def uett_steady(model, airspeed, altitude=67.0, iterations=12):
    """``(x, u)`` of steady straight flight of the ``uett`` preset at ``airspeed`` [m/s]."""
    lay = model.layout
    thrust = [model.input_names.index(n) for n in ("thrust_port", "thrust_starboard")]

    def point(p):
        theta, w, T = p
        x0 = asim.InitialState(position_n=(0.0, 0.0, -altitude)).to_state(model)
        x = x0.at[lay.slice("q_nb")].set(asim.frames.euler_to_quat(0.0, theta, 0.0))
        x = x.at[lay.slice("nu")].set(jnp.array([airspeed, 0.0, w, 0.0, 0.0, 0.0]))
        return x, jnp.zeros(model.n_inputs).at[jnp.array(thrust)].set(T)

    def residual(p):
        x, u = point(p)
        nu_dot = asim.derivatives(0.0, x, u, model, UETT_ENV)[lay.slice("nu")]
        return nu_dot[jnp.array([0, 2, 4])]

    @jax.jit
    def newton_step(p):
        return p - jnp.linalg.solve(jax.jacfwd(residual)(p), residual(p))

    p = jnp.array([0.0, 0.0, 0.1 * airspeed**2])
    for _ in range(iterations):
        p = newton_step(p)
    return point(p)
