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
    The fleet law of seed 000 exactly as coded in ``BLIMPAGE.m`` (Derivatives, docs/papers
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

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import equinox as eqx
import jax
import jax.numpy as jnp

from airshipsim.forces.broad_phase import SpherePairs, all_pairs
from airshipsim.forces.contact_geometry import (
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
from airshipsim.forces.context import FlightState
from airshipsim.frames import dot, matvec
from airshipsim.lanes import batch_map

if TYPE_CHECKING:
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "LAWS",
    "ContactParameters",
    "WallContact",
    "contact_law",
    "contact_wrenches",
    "wall_candidates",
]

LAWS = ("kelvin_voigt", "seed000", "seed000_calibration")
_SEED_LAWS = ("seed000", "seed000_calibration")
_PAIR_FALLBACK_NORMAL = jnp.array([1.0, 0.0, 0.0])  # normal of two coincident centres

# A wall primitive's contact geometry ``(c, r, *primitive) -> (depth, normal, point)``
# (``contact_geometry.plane_contact``, ``segment_contact``, ``box_contact``).
_Geometry = Callable[..., tuple[jax.Array, jax.Array, jax.Array]]
# Listed (sphere, primitive) pairs of one wall kind: ``(sphere (K,) int, primitive (K,) int,
# valid (K,) bool)`` (``wall_candidates``).
_Listed = tuple[jax.Array, jax.Array, jax.Array]


class ContactParameters(eqx.Module):
    """Contact law and its coefficients (numbers are pytree leaves: ``jax.grad`` sees them).

    Attributes
    ----------
    k : stiffness [N/m]; default 5.95, seed 000's wall-collision fit (docs/papers 000.2)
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

    def __check_init__(self) -> None:
        if self.law not in LAWS:
            raise ValueError(f"ContactParameters.law: {self.law!r} is not one of {LAWS}")
        for name in ("k", "c", "mu", "v_eps"):
            value = getattr(self, name)
            if not isinstance(value, jax.core.Tracer) and bool(jnp.any(value < 0.0)):
                raise ValueError(f"ContactParameters.{name}: must be >= 0, got {value}")
        if not isinstance(self.v_eps, jax.core.Tracer) and bool(self.v_eps <= 0.0):
            raise ValueError(f"ContactParameters.v_eps: must be > 0 [m/s], got {self.v_eps}")


def contact_law(
    params: ContactParameters,
    d: jax.Array,
    d_dot: jax.Array,
    v_t: Float[Array, " 3"],
    n: Float[Array, " 3"],
) -> tuple[Float[Array, " 3"], Float[Array, " 3"]]:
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


def _kinematics(
    p_n: Float[Array, "N 3"], R_nb: Float[Array, "N 3 3"], nu: Float[Array, "N 6"]
) -> Float[Array, "N 9"]:
    """(N, 9) ``[p_n, v_n, omega_n]`` per vehicle: origin position [m], velocity [m/s] and
    angular velocity [rad/s] in NED, so that a contact needs no rotation of its own."""
    rotate = jax.vmap(matvec)
    return jnp.concatenate([p_n, rotate(R_nb, nu[:, :3]), rotate(R_nb, nu[:, 3:])], axis=1)


def _point_velocity(x: Float[Array, " 3"], kin: Float[Array, " 9"]) -> Float[Array, " 3"]:
    """NED velocity [m/s] of the material point at NED ``x`` of a body with ``kin``."""
    return kin[3:6] + jnp.cross(kin[6:9], x - kin[0:3])


def _ned_wrench(
    F: Float[Array, " 3"], x: Float[Array, " 3"], kin: Float[Array, " 9"]
) -> Float[Array, " 6"]:
    """NED wrench about the body origin [N, N m] of NED force ``F`` at NED point ``x``."""
    return jnp.concatenate([F, jnp.cross(x - kin[0:3], F)])


def _contact_force(
    params: ContactParameters, depth: jax.Array, n: Float[Array, " 3"], v_rel: Float[Array, " 3"]
) -> Float[Array, " 3"]:
    """NED contact force on a body [N] from depth, normal into it and relative velocity."""
    v_n = dot(v_rel, n)
    F_n, F_t = contact_law(params, depth, -v_n, v_rel - v_n * n, n)
    return F_n + F_t


def _pair_wrenches(
    params: ContactParameters,
    i: jax.Array,
    j: jax.Array,
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    veh: jax.Array,
    kin: Float[Array, "N 9"],
) -> tuple[Float[Array, " 6"], Float[Array, " 6"]]:
    """NED wrenches on the vehicles of spheres i and j from their contact (i +F, j -F)."""
    ki, kj = kin[veh[i]], kin[veh[j]]
    delta = centres[i] - centres[j]
    dist = safe_norm(delta)
    n = unit_or(delta, _PAIR_FALLBACK_NORMAL)  # from j into i
    overlap = radii[i] + radii[j] - dist
    x = centres[j] + (radii[j] - 0.5 * overlap) * n
    v_rel = _point_velocity(x, ki) - _point_velocity(x, kj)
    depth = 0.5 * overlap if params.law in _SEED_LAWS else overlap
    F = _contact_force(params, depth, n, v_rel)
    return _ned_wrench(F, x, ki), _ned_wrench(-F, x, kj)


def _wall_wrench(
    params: ContactParameters,
    geometry: _Geometry,
    prim: tuple[jax.Array, ...],
    c: Float[Array, " 3"],
    r: jax.Array,
    kin: Float[Array, " 9"],
) -> Float[Array, " 6"]:
    """NED wrench on the vehicle (``kin``) of its sphere (centre ``c``, radius ``r``)
    against one wall primitive ``prim`` (zero when apart)."""
    depth, n, x = geometry(c, r, *prim)
    F = _contact_force(params, depth, n, _point_velocity(x, kin))
    return _ned_wrench(F, x, kin)


def _wall_wrenches(
    params: ContactParameters,
    geometry: _Geometry,
    primitives: tuple[jax.Array, ...],
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    kin: Float[Array, "M 9"],
) -> Float[Array, "M 6"]:
    """(M, 6) NED wrenches of every sphere (vehicle ``kin`` per sphere) against every
    primitive of one wall kind, summed."""

    def one(c, r, k):
        against = lambda *prim: _wall_wrench(params, geometry, prim, c, r, k)
        return jnp.sum(jax.vmap(against)(*primitives), axis=0)

    if primitives[0].shape[0] == 0:
        return jnp.zeros((centres.shape[0], 6))
    return jax.vmap(one)(centres, radii, kin)


def _listed_wall_wrenches(
    params: ContactParameters,
    geometry: _Geometry,
    primitives: tuple[jax.Array, ...],
    listed: _Listed,
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    kin: Float[Array, "M 9"],
    batching: str = "auto",
) -> Float[Array, "M 6"]:
    """(M, 6) NED wall wrenches per sphere from the listed (sphere, primitive) pairs only."""
    sphere, prim, valid = listed
    if sphere.shape[0] == 0:
        return jnp.zeros((centres.shape[0], 6))
    one = lambda i, k: _wall_wrench(
        params, geometry, tuple(a[k] for a in primitives), centres[i], radii[i], kin[i]
    )
    w = batch_map(one, batching=batching)(sphere, prim)
    return jnp.zeros((centres.shape[0], 6)).at[sphere].add(jnp.where(valid[:, None], w, 0.0))


def _wall_kinds(walls: Walls) -> tuple[tuple[_Geometry, tuple[jax.Array, ...]], ...]:
    """``(geometry, primitives)`` of the three wall kinds: planes, segments, boxes."""
    return (
        (plane_contact, (walls.plane_points, walls.plane_normals)),
        (segment_contact, (walls.seg_a, walls.seg_b, walls.seg_two_sided)),
        (box_contact, (walls.box_lo, walls.box_hi)),
    )


def _depths(
    geometry: _Geometry,
    primitives: tuple[jax.Array, ...],
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
) -> Float[Array, "M P"]:
    """(M, P) penetration depths [m] of every sphere against every primitive of one kind."""
    if primitives[0].shape[0] == 0:
        return jnp.zeros((centres.shape[0], 0))
    one = lambda c, r: jax.vmap(lambda *prim: geometry(c, r, *prim)[0])(*primitives)
    return jax.vmap(one)(centres, radii)


def wall_candidates(
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    walls: Walls,
    skin: jax.Array | float,
    max_slots: int,
) -> tuple[tuple[_Listed, ...], jax.Array]:
    """Verlet list of the walls: the (sphere, primitive) pairs closer than ``skin`` [m].

    Parameters
    ----------
    centres : (M, 3) NED sphere centres [m]; radii : (M,) [m] (0: padding, never listed)
    walls : Walls
    skin : margin [m]: complete while no sphere has moved by ``skin`` (a wall does not move,
        so a depth changes by at most the sphere's displacement; ``FleetContacts`` checks
        ``skin / 2``, the bound of its sphere pairs); one-sided segments are listed when near
        from either side
    max_slots : static number of slots per wall kind (at most ``M`` x primitives used)

    Returns
    -------
    (tuple per kind of ``(sphere (K,), primitive (K,), valid (K,))``, overflow: bool) --
    ``overflow`` when a kind has more close pairs than slots.
    """
    lists: list[_Listed]
    lists, overflow = [], jnp.asarray(False)
    for geometry, primitives in _wall_kinds(walls):
        if geometry is segment_contact:  # near from either side: one may cross the line
            primitives = (*primitives[:2], jnp.ones_like(primitives[2]))
        n_prim = primitives[0].shape[0]
        slots = min(max_slots, centres.shape[0] * n_prim)
        depth = _depths(geometry, primitives, centres, radii)
        close = (depth > -skin) & (radii > 0.0)[:, None]
        (flat,) = jnp.nonzero(close.reshape(-1), size=slots, fill_value=0)
        count = jnp.sum(close)
        valid = (jnp.arange(slots) < count) & close.reshape(-1)[flat]
        lists.append((flat // max(n_prim, 1), flat % max(n_prim, 1), valid))
        overflow = overflow | (count > slots)
    return tuple(lists), overflow


def contact_wrenches(
    p_n: Float[ArrayLike, "N 3"],
    R_nb: Float[ArrayLike, "N 3 3"] | Float[ArrayLike, "N 4"],
    nu: Float[ArrayLike, "N 6"],
    shapes: CollisionShapes,
    walls: Walls | None,
    params: ContactParameters,
    pairs: SpherePairs | None = None,
    wall_pairs: Sequence[_Listed] | None = None,
    batching: str = "auto",
) -> Float[Array, "N 6"]:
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
    wall_pairs : tuple of three ``(sphere (K,) int, primitive (K,) int, valid (K,) bool)``, optional
        Candidate (sphere, primitive) pairs of the planes, segments and boxes, from
        ``wall_candidates``; default every sphere against every primitive.

    Returns
    -------
    jax.Array, shape (N, 6)
        ``[X, Y, Z, L, M, N]`` per vehicle [N, N m]. Pair forces are equal and opposite at
        the contact point; wall forces act at the wall surface point nearest each centre.
    """
    n_veh, s = shapes.radii.shape
    radii = shapes.radii.reshape(-1)
    veh = jnp.repeat(jnp.arange(n_veh), s)
    pairs = all_pairs(shapes) if pairs is None else pairs
    with jax.named_scope("contact_kinematics"):  # phase names: bench/profile_fleet.py
        p_n = jnp.asarray(p_n, dtype=float)
        nu = jnp.asarray(nu, dtype=float)
        R = as_dcm(R_nb)
        centres = world_centres(p_n, R, shapes)
        kin = _kinematics(p_n, R, nu)
    with jax.named_scope("pair_contacts"):
        w_i, w_j = batch_map(
            lambda i, j: _pair_wrenches(params, i, j, centres, radii, veh, kin), batching=batching
        )(pairs.i, pairs.j)
        keep = pairs.valid[:, None]
        out = jnp.zeros((n_veh, 6))  # NED wrenches about each origin
        out = out.at[veh[pairs.i]].add(jnp.where(keep, w_i, 0.0))
        out = out.at[veh[pairs.j]].add(jnp.where(keep, w_j, 0.0))
    out = _add_wall_wrenches(out, walls, params, wall_pairs, centres, radii, veh, kin, batching)
    with jax.named_scope("contact_to_body"):
        to_body = jax.vmap(
            lambda R_i, w: jnp.concatenate([matvec(R_i.T, w[:3]), matvec(R_i.T, w[3:])])
        )
        return to_body(R, out)  # r_b x F_b = R^T (r x F): one rotation per vehicle


@jax.named_scope("wall_contacts")
def _add_wall_wrenches(
    out: Float[Array, "N 6"],
    walls: Walls | None,
    params: ContactParameters,
    wall_pairs: Sequence[_Listed] | None,
    centres: Float[Array, "M 3"],
    radii: Float[Array, " M"],
    veh: jax.Array,
    kin: Float[Array, "N 9"],
    batching: str = "auto",
) -> Float[Array, "N 6"]:
    """``out`` (N, 6) NED wrenches plus those of every sphere against ``walls`` (or None)."""
    if walls is None:
        return out
    kin_s = kin[veh]
    if wall_pairs is None:
        per_sphere = sum(
            _wall_wrenches(params, geometry, prims, centres, radii, kin_s)
            for geometry, prims in _wall_kinds(walls)
        )
    else:
        per_sphere = sum(
            _listed_wall_wrenches(params, geometry, prims, listed, centres, radii, kin_s, batching)
            for (geometry, prims), listed in zip(_wall_kinds(walls), wall_pairs, strict=True)
        )
    per_sphere = jnp.where((radii > 0.0)[:, None], per_sphere, 0.0)
    return out + per_sphere.reshape(out.shape[0], -1, 6).sum(axis=1)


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

    def __call__(self, s: FlightState) -> Float[Array, " 6"]:
        """Contact wrench about the origin, body axes [N, N m]."""
        return contact_wrenches(
            s.p_n[None], s.R_nb[None], s.nu[None], self.shapes, self.walls, self.params
        )[0]
