"""Contact wrenches of sphere-shaped vehicles against each other and against walls.

Pure JAX: ``contact_wrenches`` maps positions, attitudes and body velocities of N vehicles to
N body-axis wrenches about each body origin, with no Python loop over vehicles; it can be
jitted, vmapped and differentiated. Geometry is in ``contact_geometry``, the pair search in
``broad_phase``; docs/contact.md gives the equations.

Contact laws (``ContactParameters.law``), as functions of the penetration depth ``d >= 0``
[m], its rate ``d_dot`` [m/s] (positive while compressing) and the tangential velocity
``v_t`` [m/s] of the body's contact point relative to the other body:

``"kelvin_voigt"`` (default, clean)
    ``F_n = max(0, k d + c d_dot)`` along the normal (never pulls: no sticking), with Coulomb
    friction regularized by a linear saturation of the slip velocity,
    ``F_t = -mu F_n v_t / max(|v_t|, v_eps)``.
``"seed000"``
    The fleet law of seed 000 exactly as coded in ``BLIMPAGE.m`` (Derivatives, EQUATIONS.md
    000.1 eqs 10-11): ``F_n = k d + c |d_dot|`` and ``F_t = -c v_t``. Its quirks, kept:

    1. ``c |d_dot|`` is repulsive in both phases: it dissipates while compressing and pushes
       while separating, returning about as much energy as it took; the collision is nearly
       elastic (R0-4 wall hit: out at 2.07 m/s after hitting at 2.10 m/s; the video shows
       about 0.5 m/s), and it contradicts the calibration law the paper fitted k, c with.
    2. The normal force is never negative (no sticking), but it jumps to ``c |d_dot|`` at
       first touch.
    3. Friction is viscous with the damper ``c`` itself, unbounded by ``F_n`` (no Coulomb
       limit, no ``mu``); ``mu`` and ``v_eps`` are ignored.
    4. Airship-airship: the depth is each body's share of the overlap,
       ``delta = (2 R_s - rho) / 2``, but the rate is the full approach speed ``dv . e_p``
       (not ``delta_dot``, half of it), and the contact point is midway between the centres.
       Here the same: ``d = overlap / 2`` for pairs under both seed laws, ``d_dot`` the full
       overlap rate; the contact point is the middle of the overlap (midway between the
       centres for equal radii, as in the code).
    5. Airship-wall: ``d = R_s - dist`` (the full overlap), lever arm ``R_s - delta``. The
       code's contact-point vector points away from the wall ("Possible error"), but with the
       minus sign in its ``v_p`` the contact velocity comes out as ``v + omega x r`` at the
       true point, which is what is used here.
    6. Not reproduced: the index bug in the contact-point velocity of the *other* airship
       (``[-r_y r, +r_y r]`` for ``[-r_y r, +r_x r]``), a kinematics error of the planar code
       that only matters when that airship spins; here every contact point moves rigidly.
``"seed000_calibration"``
    The 1-D wall law of ``Contact.m`` that produced k = 5.95, c = 5.90 (000.1, R0-4):
    ``F_n = k d + c max(d_dot, 0)``: damping only while compressing, none while separating
    (the force at separation is ``k d >= 0``). It has no tangential part in the paper; here
    the tangential term is seed 000's viscous ``-c v_t``. Compression is identical to
    ``"seed000"``, so contact time and maximum penetration agree; the rebound differs.

Pairs: under ``"kelvin_voigt"`` ``d`` is the whole overlap ``r_i + r_j - |c_i - c_j|`` and
``k`` the pair stiffness; two bodies each of stiffness k in series are ``k/2`` on the overlap,
which is what seed 000's half-overlap does.
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ..frames import matvec
from .broad_phase import (
    ContactOverflowError,
    SpherePairs,
    all_pairs,
    grid_pairs,
    neighbour_pairs,
    skin_exceeded,
)
from .contact_geometry import (
    CollisionShapes,
    Walls,
    as_dcm,
    box_contact,
    plane_contact,
    safe_norm,
    segment_contact,
    unit_or,
    world_centres,
)
from .context import FlightState

__all__ = [
    "BROAD_PHASES",
    "LAWS",
    "ContactParameters",
    "FleetContacts",
    "WallContact",
    "contact_law",
    "contact_wrenches",
]

LAWS = ("kelvin_voigt", "seed000", "seed000_calibration")
_SEED_LAWS = ("seed000", "seed000_calibration")
_PAIR_FALLBACK_NORMAL = jnp.array([1.0, 0.0, 0.0])  # normal of two coincident centres


class ContactParameters(eqx.Module):
    """Contact law and its coefficients (numbers are pytree leaves: ``jax.grad`` sees them).

    Attributes
    ----------
    k : stiffness [N/m]; default 5.95, seed 000's wall-collision fit (EQUATIONS.md 000.2)
    c : damping [N s/m]; default 5.90, same fit
    mu : Coulomb friction coefficient [-] (``"kelvin_voigt"`` only); default 0, seed 000 has
        none (its tangential force is viscous)
    v_eps : slip velocity below which friction is linear in ``v_t`` [m/s]
    law : one of ``LAWS`` (static)
    """

    k: jax.Array = eqx.field(default=5.95, converter=jnp.asarray)
    c: jax.Array = eqx.field(default=5.90, converter=jnp.asarray)
    mu: jax.Array = eqx.field(default=0.0, converter=jnp.asarray)
    v_eps: jax.Array = eqx.field(default=1e-3, converter=jnp.asarray)
    law: str = eqx.field(default="kelvin_voigt", static=True)

    def __check_init__(self):
        if self.law not in LAWS:
            raise ValueError(f"ContactParameters.law: {self.law!r} is not one of {LAWS}")
        for name in ("k", "c", "mu", "v_eps"):
            value = getattr(self, name)
            if not isinstance(value, jax.core.Tracer) and bool(jnp.any(value < 0.0)):
                raise ValueError(f"ContactParameters.{name}: must be >= 0, got {value}")
        if not isinstance(self.v_eps, jax.core.Tracer) and bool(self.v_eps <= 0.0):
            raise ValueError(f"ContactParameters.v_eps: must be > 0 [m/s], got {self.v_eps}")


def contact_law(params: ContactParameters, d, d_dot, v_t, n):
    """Normal and tangential contact forces on a body [N].

    Parameters
    ----------
    params : ContactParameters
    d : penetration depth [m]; no force where ``d <= 0``
    d_dot : its rate [m/s], positive while compressing
    v_t : (3,) tangential velocity of the body's contact point relative to the other body [m/s]
    n : (3,) unit normal pointing into the body (the direction of the push)

    Returns
    -------
    (F_n (3,), F_t (3,)) forces on the body [N], in the frame of ``v_t`` and ``n``.
    """
    touching = d > 0.0
    d = jnp.maximum(d, 0.0)
    if params.law == "kelvin_voigt":
        f_n = jnp.maximum(params.k * d + params.c * d_dot, 0.0)
        f_t = -params.mu * f_n * v_t / jnp.maximum(safe_norm(v_t), params.v_eps)
    else:
        rate = jnp.abs(d_dot) if params.law == "seed000" else jnp.maximum(d_dot, 0.0)
        f_n = params.k * d + params.c * rate
        f_t = -params.c * v_t
    return jnp.where(touching, f_n, 0.0) * n, jnp.where(touching, f_t, jnp.zeros(3))


def _point_velocity(x, p_n, R_nb, nu):
    """NED velocity [m/s] of the material point at NED ``x`` of a body at ``p_n``."""
    r_b = matvec(R_nb.T, x - p_n)
    return matvec(R_nb, nu[:3] + jnp.cross(nu[3:], r_b))


def _body_wrench(F, x, p_n, R_nb):
    """Body-axis wrench about the origin [N, N m] of NED force ``F`` at NED point ``x``."""
    F_b = matvec(R_nb.T, F)
    return jnp.concatenate([F_b, jnp.cross(matvec(R_nb.T, x - p_n), F_b)])


def _contact_force(params, depth, n, v_rel):
    """NED contact force on a body [N] from depth, normal into it and relative velocity."""
    v_n = jnp.sum(v_rel * n)
    F_n, F_t = contact_law(params, depth, -v_n, v_rel - v_n * n, n)
    return F_n + F_t


def _pair_wrenches(params, i, j, centres, radii, veh, p_n, R_nb, nu):
    """Wrenches on the vehicles of spheres i and j from their contact (i gets +F, j -F)."""
    vi, vj = veh[i], veh[j]
    delta = centres[i] - centres[j]
    dist = safe_norm(delta)
    n = unit_or(delta, _PAIR_FALLBACK_NORMAL)  # from j into i
    overlap = radii[i] + radii[j] - dist
    x = centres[j] + (radii[j] - 0.5 * overlap) * n
    v_rel = _point_velocity(x, p_n[vi], R_nb[vi], nu[vi]) - _point_velocity(
        x, p_n[vj], R_nb[vj], nu[vj]
    )
    depth = 0.5 * overlap if params.law in _SEED_LAWS else overlap
    F = _contact_force(params, depth, n, v_rel)
    return _body_wrench(F, x, p_n[vi], R_nb[vi]), _body_wrench(-F, x, p_n[vj], R_nb[vj])


def _wall_wrenches(params, geometry, primitives, centres, radii, veh, p_n, R_nb, nu):
    """(M, 6) wrenches of every sphere against every primitive of one wall kind, summed."""

    def one(c, r, v):
        def against(*prim):
            depth, n, x = geometry(c, r, *prim)
            F = _contact_force(params, depth, n, _point_velocity(x, p_n[v], R_nb[v], nu[v]))
            return _body_wrench(F, x, p_n[v], R_nb[v])

        return jnp.sum(jax.vmap(against)(*primitives), axis=0)

    if primitives[0].shape[0] == 0:
        return jnp.zeros((centres.shape[0], 6))
    return jax.vmap(one)(centres, radii, veh)


def contact_wrenches(
    p_n,
    R_nb,
    nu,
    shapes: CollisionShapes,
    walls: Walls | None,
    params: ContactParameters,
    pairs: SpherePairs | None = None,
):
    """Total contact wrench on each of N vehicles, body axes, about each body origin.

    Parameters
    ----------
    p_n : (N, 3) NED positions of the body origins [m]
    R_nb : (N, 3, 3) rotations body to NED, or (N, 4) quaternions ``q_nb`` [-]
    nu : (N, 6) body velocities ``[u, v, w, p, q, r]`` of the origins [m/s, rad/s]
    shapes : CollisionShapes, (N, S) spheres in body axes
    walls : Walls or None (no walls)
    params : ContactParameters
    pairs : SpherePairs, optional
        Candidate sphere pairs; default ``all_pairs(shapes)``. From ``grid_pairs`` for large
        fleets (check its overflow flag).

    Returns
    -------
    jax.Array, shape (N, 6)
        ``[X, Y, Z, L, M, N]`` per vehicle [N, N m]. Pair forces are equal and opposite at
        the contact point; wall forces act at the wall surface point nearest each centre.
    """
    p_n = jnp.asarray(p_n, dtype=float)
    nu = jnp.asarray(nu, dtype=float)
    R = as_dcm(R_nb)
    n_veh, s = shapes.radii.shape
    centres = world_centres(p_n, R, shapes)
    radii = shapes.radii.reshape(-1)
    veh = jnp.repeat(jnp.arange(n_veh), s)
    pairs = all_pairs(shapes) if pairs is None else pairs

    w_i, w_j = jax.vmap(lambda i, j: _pair_wrenches(params, i, j, centres, radii, veh, p_n, R, nu))(
        pairs.i, pairs.j
    )
    keep = pairs.valid[:, None]
    out = jnp.zeros((n_veh, 6))
    out = out.at[veh[pairs.i]].add(jnp.where(keep, w_i, 0.0))
    out = out.at[veh[pairs.j]].add(jnp.where(keep, w_j, 0.0))
    if walls is None:
        return out

    kinds = (
        (plane_contact, (walls.plane_points, walls.plane_normals)),
        (segment_contact, (walls.seg_a, walls.seg_b, walls.seg_two_sided)),
        (box_contact, (walls.box_lo, walls.box_hi)),
    )
    per_sphere = sum(
        _wall_wrenches(params, geometry, prims, centres, radii, veh, p_n, R, nu)
        for geometry, prims in kinds
    )
    per_sphere = jnp.where((radii > 0.0)[:, None], per_sphere, 0.0)
    return out + per_sphere.reshape(n_veh, s, 6).sum(axis=1)


class WallContact(eqx.Module):
    """Force model of one vehicle against walls, for ``build_model(extra_forces=[...])``.

    Attributes
    ----------
    shapes : CollisionShapes of the one vehicle, radii of shape (1, S)
    walls : Walls
    params : ContactParameters
    """

    shapes: CollisionShapes
    walls: Walls
    params: ContactParameters
    name: str = eqx.field(static=True, default="contact")

    def __call__(self, s: FlightState):
        """Contact wrench about the origin, body axes [N, N m]."""
        return contact_wrenches(
            s.p_n[None], s.R_nb[None], s.nu[None], self.shapes, self.walls, self.params
        )[0]


BROAD_PHASES = ("all_pairs", "grid", "neighbour_list")


class FleetContacts(eqx.Module):
    """The fleet's ``interaction``: contacts between all vehicles and with the walls.

    ``FleetContacts(shapes, walls, params)(t, X) -> (N, 6)`` for ``simulate_fleet``: body
    wrenches about each origin from the states ``X`` (N, n_x) (position, quaternion and body
    velocity blocks of the rigid-body layout).

    Candidate pairs (``broad_phase``):

    - ``"all_pairs"`` (default): every pair of spheres of different vehicles, fixed at
      construction (exact; cost N^2), the reference;
    - ``"grid"``: a cell list rebuilt at every evaluation (``grid_pairs``, cost about N);
    - ``"neighbour_list"``: a Verlet list from a cell list, ``skin`` [m] wide, ``max_pairs``
      slots (default one per sphere), built at a step start (``prepare``, which
      ``simulate_fleet`` calls every step) and kept until a sphere has moved by ``skin / 4``;
      the RK4 stages only evaluate those pairs (cost about N, with the smallest constant).

    ``planar=True`` keys the cells on north and east only (a fleet in one plane). If a cell
    overflows its ``max_per_cell``, the list its ``max_pairs``, or a sphere moves by ``skin /
    2`` within a step, the wrenches are NaN, so the run stops as diverged instead of losing
    contacts silently, and ``check(fleet)`` names the first saved time at which a cell or the
    list overflowed.
    """

    shapes: CollisionShapes
    walls: Walls | None
    params: ContactParameters
    pairs: SpherePairs | None
    skin: jax.Array
    broad_phase: str = eqx.field(static=True)
    max_per_cell: int = eqx.field(static=True)
    max_pairs: int = eqx.field(static=True)
    planar: bool = eqx.field(static=True)

    def __init__(
        self,
        shapes,
        walls=None,
        params=None,
        broad_phase="all_pairs",
        max_per_cell=8,
        *,
        skin=0.2,
        max_pairs=None,
        planar=False,
    ):
        if broad_phase not in BROAD_PHASES:
            raise ValueError(f"broad_phase must be one of {BROAD_PHASES}, got {broad_phase!r}")
        if not skin > 0.0:
            raise ValueError(f"FleetContacts: skin must be > 0 [m], got {skin}")
        self.shapes = shapes
        self.walls = walls
        self.params = params if params is not None else ContactParameters()
        self.broad_phase = broad_phase
        self.max_per_cell = int(max_per_cell)
        self.pairs = all_pairs(shapes) if broad_phase == "all_pairs" else None
        self.skin = jnp.asarray(float(skin))
        n_spheres = int(np.prod(shapes.radii.shape))
        self.max_pairs = n_spheres if max_pairs is None else int(max_pairs)
        self.planar = bool(planar)

    def _list(self, X):
        return neighbour_pairs(
            X[:, 0:3], X[:, 3:7], self.shapes, self.skin, self.max_pairs, self.max_per_cell,
            self.planar,
        )  # fmt: skip

    def prepare(self, X, previous=None):
        """Step-start data of the ``"neighbour_list"`` phase (None for the others).

        The list ``previous`` (from the last step) is kept while no sphere has moved by
        ``skin / 4`` since it was built, and rebuilt otherwise: the stages of a step that moves
        every sphere by less than another ``skin / 4`` then never find it incomplete.
        """
        if self.broad_phase != "neighbour_list":
            return None
        build = lambda: (*self._list(X), X[:, 0:3], X[:, 3:7])
        if previous is None:
            return build()
        stale = skin_exceeded(
            X[:, 0:3], X[:, 3:7], previous[2], previous[3], self.shapes, self.skin, 0.25
        )
        return jax.lax.cond(stale, build, lambda: previous)

    def __call__(self, t, X, prepared=None):
        """``(N, 6)`` contact wrenches [N, N m]; ``prepared`` from ``prepare`` at step start."""
        p_n, q_nb, nu = X[:, 0:3], X[:, 3:7], X[:, 7:13]
        if self.pairs is not None:
            return contact_wrenches(p_n, q_nb, nu, self.shapes, self.walls, self.params, self.pairs)
        if self.broad_phase == "grid":
            pairs, overflow = grid_pairs(
                p_n, q_nb, self.shapes, self.max_per_cell, None, self.planar
            )
        else:
            pairs, overflow, p_ref, q_ref = self.prepare(X) if prepared is None else prepared
            overflow = overflow | skin_exceeded(p_n, q_nb, p_ref, q_ref, self.shapes, self.skin)
        tau = contact_wrenches(p_n, q_nb, nu, self.shapes, self.walls, self.params, pairs)
        return jnp.where(overflow, jnp.nan, tau)

    def check(self, fleet):
        """Raise ``ContactOverflowError`` naming the first saved time a cell or list overflowed."""
        if self.pairs is not None:
            return
        if self.broad_phase == "grid":
            flag = lambda X: grid_pairs(
                X[:, 0:3], X[:, 3:7], self.shapes, self.max_per_cell, None, self.planar
            )[1]
        else:
            flag = lambda X: self._list(X)[1]
        bad = np.flatnonzero(np.asarray(jax.vmap(flag)(jnp.asarray(fleet.states))))
        if bad.size:
            listed = self.broad_phase == "neighbour_list"
            what = f", or more than {self.max_pairs} pairs were within the skin," if listed else ""
            raise ContactOverflowError(
                f"a contact grid cell held more than {self.max_per_cell} spheres{what} at "
                f"t = {float(fleet.time[bad[0]]):.6g} s; raise max_per_cell"
                + (" or max_pairs" if listed else "")
            )
