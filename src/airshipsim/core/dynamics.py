"""THE right-hand side: ``derivatives(t, x, u, model, env) -> x_dot`` (docs/theory.md).

Equations of motion about the body origin, in body axes (Fossen 2021, eq. 6.1 and 10.x with
relative velocity; Gomes & Ramos 1998 for airships)::

    (M_RB + M_A) nu_dot = - C_RB(nu) nu - C_A(nu_r) nu_r + tau_static + tau_forces
                          + tau_fluid_acceleration
    p_n_dot  = R_nb nu[:3]
    q_nb_dot = 0.5 q_nb ⊗ [0, omega]

with ``nu_r = nu - nu_c``, ``nu_c = [R_nb.T v_wind_n, 0]``. The added-mass force reacts to
the acceleration relative to the air, ``M_A (nu_dot - nu_c_dot)``, where
``nu_c_dot = [R_nb.T (dv/dt + J p_dot) - omega x v_c_b, 0]`` is the exact rate of the
body-axis wind met along the body's path (``J`` the wind's spatial gradient); ``M_A nu_c_dot``
is therefore moved to the right-hand side together with the Froude-Krylov force
``rho V Dv/Dt`` (``tau_fluid_acceleration``, ``Dv/Dt`` the air particle's acceleration). A
body with the density and mass distribution of air then moves exactly with any uniform,
time-varying wind.

Planar restriction (``ModelOptions(planar=True)``, seed 000's 3-DOF model): the same wrenches,
with the motion constrained to the horizontal plane. ``w = p = q = 0`` and the attitude stays
level; the constraint forces (``Z, L, M``: the vertical force balance and the roll/pitch
moments) do no work, so the planar accelerations solve the reduced system
``M_PP [u, v, r]_dot = tau_P`` on the rows and columns ``(u, v, r)`` of ``M_RB + M_A``
(d'Alembert), and ``w_dot = p_dot = q_dot = 0``. When ``M`` does not couple the plane to the
other axes (CG and centre of added mass on the body z axis at the origin's height), this is
the 6-DOF solution with the ``w, p, q`` rows zeroed. A planar state must be level and have
``w = p = q = 0`` (``require_planar``); it then stays so exactly.

Extra wrench: ``derivatives(..., tau_extra)`` adds a body wrench about the origin to the sum,
labelled ``interaction`` in ``wrenches``: the hook through which a fleet feeds inter-vehicle
forces (contacts) computed from all vehicles' states into every RK4 stage (``fleet.py``).

Round, rotating earth (``Environment(earth=asim.WGS84())``, docs/earth.md): the position is
ECEF, the attitude relative to the local NED frame, ``nu`` relative to the Earth. The rigid
body's inertial velocities are ``nu_i = nu + [Omega x r_e, Omega]`` (``Omega`` the Earth's
rate, ``r_e`` the ECEF position, both in body axes), and Kirchhoff's equations
``M_RB nu_i_dot + C_RB(nu_i) nu_i = tau`` hold for them; the difference from the
Earth-relative form is the wrench ``earth_rotation`` (Coriolis, centrifugal and gyroscopic
terms, ``earth_rotation_wrench``). Weight uses the J2 gravitation, buoyancy the gravitation
less the Earth-fixed air's centrifugal acceleration (what its pressure gradient balances)::

    p_e_dot  = R_en R_nb nu[:3]
    q_nb_dot = 0.5 q_nb ⊗ [0, omega - R_nb.T omega_en]     (omega_en the transport rate)

Named simplification: the added-mass terms act relative to the Earth-fixed air as in a
non-rotating fluid (the fluid's own Coriolis terms, of order ``Omega M_A v``, are left out).

Assumptions: on the default flat earth, NED is inertial; rigid body; the air is an ideal fluid
for the added-mass terms; air data, gravity and wind are uniform over the vehicle and sampled at
the centre of volume (the CG for a vehicle without envelope; at the CG with
``ModelOptions(environment_at="cg")``). JSBSim's treatment of the added mass (no Coriolis
terms, local density, a start-up ramp) is reproduced by named options (``ModelOptions``,
``added_mass_scale``).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, cast

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.core.power import PowerFlows, power_flows
from airshipsim.core.rigid_body import coriolis_force, earth_rotation_wrench
from airshipsim.core.thermal import contents_heat_flows
from airshipsim.environment.earth import RoundEarth
from airshipsim.forces.aerostatics import buoyancy_wrench, fluid_acceleration_wrench, gravity_wrench
from airshipsim.forces.context import FlightState
from airshipsim.frames import dot, force_wrench, matmul, matvec, quat_rate, quat_to_dcm
from airshipsim.state import RIGID_BODY_LAYOUT

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

    from airshipsim.core.model import Model
    from airshipsim.core.thermal import HeatFlows
    from airshipsim.core.variable_mass import MassState
    from airshipsim.environment.environment import Environment

__all__ = [
    "derivatives",
    "wrenches",
    "mass_state",
    "heat_flows",
    "electrical_power",
    "flight_state",
    "planar_accelerations",
    "solve_3x3",
    "solve_mass_matrix",
    "inverse_3x3",
    "added_mass_scale",
    "require_planar",
    "PLANAR_DOF",
]

PLANAR_DOF = (0, 1, 5)  # u, v, r: the velocities of the planar 3-DOF model (seed 000)


def flight_state(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
) -> tuple[FlightState, Float[Array, " 6"], Float[Array, " 3"]]:
    """The shared ``FlightState`` and the wind terms at one instant.

    Returns
    -------
    state : FlightState
    nu_c_dot : jax.Array, shape (6,)
        Rate of the body-axis wind velocity met by the centre of volume,
        ``[R_nb.T (dv/dt + J p_dot) - omega x v_c_b, 0]``.
    a_wind_b : jax.Array, shape (3,)
        Acceleration of the air, body axes [m/s^2].
    """
    lay = model.layout
    u = model.positions(u)
    if model.actuators is not None:
        u = model.actuators.effective_inputs(u, x[lay.slice("actuators")])
    if model.variable_mass is not None:
        u = model.variable_mass.effective_inputs(u, x)
    p_n = x[lay.slice("p_n")]
    q_nb = x[lay.slice("q_nb")]
    nu = x[lay.slice("nu")]
    R_nb = quat_to_dcm(q_nb)
    # The environment is sampled at the centre of volume: a material point, so the motion
    # does not depend on the choice of body origin (tested), and the point where the air
    # data of an airship are referenced; or at the CG (ModelOptions.environment_at).
    at_cg = model.options.environment_at == "cg"
    r_env_n = matvec(R_nb, model.r_g if at_cg else model.r_b)
    earth = env.earth
    point = None
    if isinstance(earth, RoundEarth):
        # The local NED frame at the ground point below the origin: wind and altitude are
        # read there, so fields that vary with altitude and time apply as on the flat earth.
        point = earth.point(p_n, r_env_n)
        p_n = jnp.stack([jnp.zeros(()), jnp.zeros(()), -point.height])
    p_b_n = p_n + r_env_n
    altitude = -p_b_n[2]
    # Environment declares atmosphere and gravity as eqx.Module (callable modules).
    air = env.atmosphere(altitude)  # type: ignore[operator]
    g = env.gravity(altitude) if point is None else point.gravity_n[2]  # type: ignore[operator]
    wind = env.wind
    if point is not None:
        # a field over latitude and longitude, read from the vehicle's own place (Wind.at);
        # the force models see it there too, through the state's environment
        wind = env.wind.at(point.latitude, point.longitude)
        env = eqx.tree_at(lambda e: e.wind, env, wind)
    v_wind_n, a_wind_n = wind(t, p_b_n)
    if point is not None:
        # the wind's inertial acceleration on a turning earth: its Coriolis part
        a_wind_n = a_wind_n + 2.0 * jnp.cross(point.omega_ie_n, v_wind_n)
    v_c_b = matvec(R_nb.T, v_wind_n)
    a_wind_b = matvec(R_nb.T, a_wind_n)
    nu_r = nu - jnp.concatenate([v_c_b, jnp.zeros(3)])
    if point is not None and model.options.air_rates == "inertial":
        nu_r = nu_r + jnp.concatenate([jnp.zeros(3), matvec(R_nb.T, point.omega_ie_n)])
    # The wind the body meets changes along its own path: dv/dt + J p_dot (Thomasson 2000).
    # For a uniform field this is the air's acceleration a_wind (zero for a steady one).
    p_b_dot_n = matvec(R_nb, nu[:3] + jnp.cross(nu[3:], model.r_b))
    seen_n = wind.rate_along(t, p_b_n, p_b_dot_n)
    nu_c_dot = jnp.concatenate([matvec(R_nb.T, seen_n) - jnp.cross(nu[3:], v_c_b), jnp.zeros(3)])
    # t may be a Python float (FlightState.t is declared a jax.Array).
    state = FlightState(t, x, u, R_nb, nu, nu_r, air, g, altitude, p_n, env, point)  # type: ignore[arg-type]
    return state, nu_c_dot, a_wind_b


def planar_accelerations(M: Float[Array, "6 6"], tau: Float[Array, " 6"]) -> Float[Array, " 6"]:
    """``nu_dot`` of the planar restriction: ``M_PP [u, v, r]_dot = tau_P``, the rest zero.

    Parameters
    ----------
    M : (6, 6) mass matrix ``M_RB + M_A`` about the origin [kg, kg m, kg m^2]
    tau : (6,) total body wrench about the origin [N, N m]

    Returns
    -------
    jax.Array, shape (6,)
        ``[u_dot, v_dot, 0, 0, 0, r_dot]`` [m/s^2, rad/s^2].
    """
    # Static element reads and a stack (no gather or scatter): the same numbers, and a
    # program ``lanes`` runs element by element.
    M_PP = jnp.stack([jnp.stack([M[i, j] for j in PLANAR_DOF]) for i in PLANAR_DOF])
    a = solve_3x3(M_PP, jnp.stack([tau[i] for i in PLANAR_DOF]))
    full = dict(zip(PLANAR_DOF, a, strict=True))
    zero = jnp.zeros((), dtype=a.dtype)
    return jnp.stack([full.get(i, zero) for i in range(6)])


def solve_3x3(A: Float[Array, "3 3"], b: Float[Array, " 3"]) -> Float[Array, " 3"]:
    """``A^-1 b`` of a non-singular 3x3 system by Cramer's rule.

    Elementwise arithmetic only, so that under ``vmap`` over thousands of vehicles it fuses
    into one loop instead of a batched LU factorization (which cost 60x more on a CPU at
    N = 1000, bench/fleet.py). ``x_k = det(A with column k replaced by b) / det A``, the
    determinants as triple products of the columns ``c0 . (c1 x c2)``.
    """
    c0, c1, c2 = A[:, 0], A[:, 1], A[:, 2]
    c12 = jnp.cross(c1, c2)
    det = dot(c0, c12)
    dots = [dot(b, c12), dot(c0, jnp.cross(b, c2)), dot(c0, jnp.cross(c1, b))]
    return jnp.stack(dots) / det


def inverse_3x3(A: Float[Array, "3 3"]) -> Float[Array, "3 3"]:
    """``A^-1`` of a non-singular 3x3 matrix: its adjugate over its determinant.

    The rows of the adjugate are the cross products of ``A``'s columns, ``c1 x c2``,
    ``c2 x c0``, ``c0 x c1``; elementwise arithmetic, as in ``solve_3x3``.
    """
    c0, c1, c2 = A[:, 0], A[:, 1], A[:, 2]
    adjugate = jnp.stack([jnp.cross(c1, c2), jnp.cross(c2, c0), jnp.cross(c0, c1)])
    return adjugate / dot(c0, adjugate[0])


def solve_mass_matrix(M: Float[Array, "6 6"], tau: Float[Array, " 6"]) -> Float[Array, " 6"]:
    """``nu_dot = M^-1 tau`` of a 6x6 mass matrix by its 3x3 blocks (the Schur complement).

    With ``M = [[A, B], [C, D]]`` (translation first) and ``S = D - C A^-1 B``::

        nu_dot[3:] = S^-1 (tau[3:] - C A^-1 tau[:3]),  nu_dot[:3] = A^-1 (tau[:3] - B nu_dot[3:])

    which needs ``A`` (the mass with the translational added mass) and ``S`` non-singular:
    true of every mass matrix, whose kinetic energy ``nu^T M nu / 2`` is positive. Elementwise
    arithmetic only: a LAPACK LU factorization per evaluation (``jnp.linalg.solve``) is two
    kernels of its own on CPU (docs/jsbsim.md, "Speed on the same vehicle").
    """
    A, B, C, D = M[:3, :3], M[:3, 3:], M[3:, :3], M[3:, 3:]
    A_inv = inverse_3x3(A)
    A_inv_B = matmul(A_inv, B)
    A_inv_tau = matvec(A_inv, tau[:3])
    a_rot = solve_3x3(D - matmul(C, A_inv_B), tau[3:] - matvec(C, A_inv_tau))
    return jnp.concatenate([A_inv_tau - matvec(A_inv_B, a_rot), a_rot])


def added_mass_scale(t: ArrayLike, density: ArrayLike, model: Model) -> jax.Array:
    """The factor on ``M_A`` at time ``t`` [s] and air density ``density`` [kg/m^3]: 1, or the
    ``ModelOptions`` density ratio and start-up ramp (JSBSim's treatment)."""
    options = model.options
    scale = jnp.ones(())
    if options.added_mass_reference_density is not None:
        scale = scale * density / options.added_mass_reference_density
    if options.added_mass_ramp is not None:
        t0, t1 = options.added_mass_ramp
        scale = scale * jnp.clip((jnp.asarray(t) - t0) / (t1 - t0), 0.0, 1.0)
    return scale


def require_planar(x: npt.ArrayLike, where: str = "initial state") -> None:
    """Raise ``ValueError`` unless ``x`` is a planar state: level (roll = pitch = 0, i.e.
    ``q1 = q2 = 0``) with ``w = p = q = 0`` (to 1e-12)."""
    x = np.asarray(x, dtype=float)
    q0, nu0 = RIGID_BODY_LAYOUT.slice("q_nb").start, RIGID_BODY_LAYOUT.slice("nu").start
    names = ("q1", "q2", "w", "p", "q")
    values = x[[q0 + 1, q0 + 2, nu0 + 2, nu0 + 3, nu0 + 4]]
    bad = [f"{n} = {v:.3g}" for n, v in zip(names, values, strict=True) if abs(v) > 1e-12]
    if bad:
        raise ValueError(
            f"{where}: a planar model needs a level attitude and w = p = q = 0, got "
            + ", ".join(bad)
        )


def _evaluate(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
    tau_extra: ArrayLike | None = None,
) -> tuple[dict[str, Float[Array, " 6"]], MassState | None, Float[Array, "6 6"], FlightState]:
    """Every wrench of the momentum equation, with varying mass the ``MassState``, the
    added-mass matrix in effect (``added_mass_scale``) and the ``FlightState``."""
    s, nu_c_dot, a_wind_b = flight_state(t, x, u, model, env)
    vm = model.variable_mass
    if vm is None:
        ms = None
        mass, r_g, M_RB = model.mass, model.r_g, model.M_RB
    else:
        T_gas = None if model.thermal is None else x[model.thermal.block[0]]
        g_static = s.g
        if s.earth is not None and model.options.buoyancy_gravity == "gravitation":
            g_static = jnp.linalg.norm(s.earth.gravitation_n)  # the hydrostatic head's, too
        ms = vm.evaluate(x, s.u, model, s.air, s.nu, s.nu[:3] - s.nu_r[:3], T_gas, g_static)
        mass, r_g, M_RB = ms.mass, ms.r_g, ms.M_RB
    M_A = model.M_A * added_mass_scale(t, s.air.density, model)
    volume = model.volume
    pressure = None if vm is None else vm.pressure
    if ms is not None and pressure is not None and (pressure.zero_pressure or pressure.elastic):
        # a slack or stretching envelope: the displaced volume and, in proportion, the added mass
        volume = ms.volume
        M_A = M_A * (volume / model.volume)
        s = s._replace(volume=volume)
    if s.earth is None:
        tau = {
            "gravity": gravity_wrench(mass, r_g, s.g, s.R_nb),
            "buoyancy": buoyancy_wrench(s.air.density, volume, model.r_b, s.g, s.R_nb),
        }
    else:
        gravitation_b = matvec(s.R_nb.T, s.earth.gravitation_n)
        gravity_b = matvec(s.R_nb.T, s.earth.gravity_n)
        if model.options.buoyancy_gravity == "gravitation":
            down_b = s.R_nb.T[:, 2]
            gravity_b = jnp.linalg.norm(s.earth.gravitation_n) * down_b
        tau = {
            "gravity": force_wrench(mass * gravitation_b, r_g),
            "buoyancy": force_wrench(-s.air.density * volume * gravity_b, model.r_b),
        }
    if model.options.fluid_acceleration:
        tau["fluid_acceleration"] = fluid_acceleration_wrench(
            s.air.density, volume, model.r_b, a_wind_b
        ) + matvec(M_A, nu_c_dot)
    for force in model.forces:
        tau[force.name] = force(s)
    tau["coriolis_rigid_body"] = -coriolis_force(M_RB, s.nu)
    if s.earth is not None:
        R_bn = s.R_nb.T
        r_e_b = matvec(R_bn, matvec(s.earth.R_en.T, s.earth.r_e))
        omega_ie_b = matvec(R_bn, s.earth.omega_ie_n)
        tau["earth_rotation"] = earth_rotation_wrench(M_RB, s.nu, r_e_b, omega_ie_b)
    if model.options.added_mass_coriolis:
        coriolis_A = -coriolis_force(M_A, s.nu_r)
        if not model.options.munk_moment:
            v_r = s.nu_r[:3]
            munk = jnp.cross(matvec(M_A[:3, :3], v_r), v_r)  # (M_A11 v_r) x v_r
            coriolis_A = coriolis_A - jnp.concatenate([jnp.zeros(3), munk])
        tau["coriolis_added_mass"] = coriolis_A
    if ms is not None:
        tau.update(ms.tau)
    if tau_extra is not None:
        tau["interaction"] = jnp.asarray(tau_extra, dtype=float).reshape(6)
    return tau, ms, M_A, s


def wrenches(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
    tau_extra: ArrayLike | None = None,
) -> dict[str, Float[Array, " 6"]]:
    """Every contribution to the right-hand side of the momentum equation [N, N m].

    Returns
    -------
    dict of str to jax.Array, shape (6,)
        Body-axis wrenches about the origin: ``gravity``, ``buoyancy``,
        ``fluid_acceleration`` (Froude-Krylov + added-mass reaction to the air's
        acceleration), one per force model, and the inertial terms ``coriolis_rigid_body``
        (``-C_RB(nu) nu``) and ``coriolis_added_mass`` (``-C_A(nu_r) nu_r``, Munk moment
        included unless ``options.munk_moment`` is off). With varying mass also
        ``mass_rate`` (``-M_RB_dot nu``), ``momentum_flux`` and ``moving_masses``
        (``variable_mass.py``). With ``tau_extra`` also ``interaction``.
    """
    return _evaluate(t, x, u, model, env, tau_extra)[0]


def mass_state(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
) -> MassState:
    """The ``MassState`` (mass, CG, ``M_RB``, superpressure ...) of a varying-mass vehicle."""
    if model.variable_mass is None:
        raise ValueError(f"vehicle {model.name!r} has no varying mass")
    return cast("MassState", _evaluate(t, x, u, model, env)[1])  # not None with variable_mass


def derivatives(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
    tau_extra: ArrayLike | None = None,
) -> Float[Array, " n_x"]:
    """State derivative ``x_dot`` of the vehicle: the only right-hand side in airshipsim.

    Parameters
    ----------
    t : float
        Time [s].
    x : jax.Array, shape (n_x,)
        State ``[p_n (m), q_nb (-), nu (m/s, rad/s), actuators]`` (see ``model.layout``).
    u : jax.Array, shape (n_u,)
        Inputs (actuator commands).
    model : Model
        The vehicle (``build_model``).
    env : Environment
        Atmosphere, gravity and wind.
    tau_extra : jax.Array, shape (6,), optional
        Additional body wrench about the origin [N, N m], e.g. a fleet's contact forces on
        this vehicle; ``None`` adds nothing.

    Returns
    -------
    jax.Array, shape (n_x,)
        ``[p_n_dot (m/s), q_nb_dot (1/s), nu_dot (m/s^2, rad/s^2), extra]``.

    Notes
    -----
    Pure: no mutation, no randomness, no I/O, no value-dependent Python branching. The
    quaternion is not renormalized here; the integrators do it after each step. With
    ``model.options.planar`` the accelerations are those of the planar restriction
    (``planar_accelerations``, module docstring).
    """
    tau, ms, M_A, s = _evaluate(t, x, u, model, env, tau_extra)
    total = jax.tree_util.tree_reduce(jnp.add, list(tau.values()))
    lay = model.layout
    q_nb = x[lay.slice("q_nb")]
    nu = x[lay.slice("nu")]
    varying = ms is not None or model.options.scales_added_mass
    M = (model.M_RB if ms is None else ms.M_RB) + M_A  # solved when it changes
    if model.options.planar:
        nu_dot = planar_accelerations(M, total)
    elif not varying:
        nu_dot = matvec(model.M_inv, total)
    else:
        nu_dot = solve_mass_matrix(M, total)
    if not isinstance(env.earth, RoundEarth):
        R_nb = quat_to_dcm(q_nb)
        parts = [matvec(R_nb, nu[:3]), quat_rate(q_nb, nu[3:]), nu_dot]
    else:
        if model.options.planar:
            raise ValueError("a planar model flies on the flat earth only")
        v_n = matvec(s.R_nb, nu[:3])
        omega_en_n = env.earth.transport_rate_n(s.earth.latitude, s.earth.height, v_n)
        omega_nb_b = nu[3:] - matvec(s.R_nb.T, omega_en_n)
        parts = [matvec(s.earth.R_en, v_n), quat_rate(q_nb, omega_nb_b), nu_dot]
    if model.actuators is not None:
        parts.append(model.actuators.rates(model.positions(u), x[lay.slice("actuators")]))
    if ms is not None:
        parts.append(ms.x_dot)
    if model.thermal is not None:
        heat = contents_heat_flows(t, x, s, cast("MassState", ms), model, env)
        parts.append(heat.rates())
    if model.power is not None:
        electric = power_flows(t, x, s, ms, model, env)
        parts.append(jnp.stack([electric.energy_rate, electric.flows["demand"], electric.unmet]))
    return jnp.concatenate(parts)


def heat_flows(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
) -> HeatFlows:
    """The heat flows [W] and temperature rates [K/s] of a ``[thermal]`` vehicle."""
    _, ms, _, s = _evaluate(t, x, u, model, env)
    if ms is None:
        raise ValueError(f"vehicle {model.name!r} has no [thermal] model")
    return contents_heat_flows(t, x, s, ms, model, env)


def electrical_power(
    t: ArrayLike,
    x: Float[Array, " n_x"],
    u: Float[Array, " n_u"],
    model: Model,
    env: Environment,
) -> PowerFlows:
    """The electrical powers [W] and the battery's energy rate [W] of a ``[power]`` vehicle."""
    _, ms, _, s = _evaluate(t, x, u, model, env)
    return power_flows(t, x, s, ms, model, env)
