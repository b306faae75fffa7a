"""``FleetContacts``: a fleet's ``interaction`` hook, contacts between vehicles and walls.

The contact law and the wrench of one contact are in ``contact``, the pair search in
``broad_phase``; this module chooses the candidate pairs (all, a cell list, or a Verlet
neighbour list of sphere pairs and of sphere-wall pairs kept across steps) and feeds them to
``contact_wrenches`` in every RK4 stage of ``simulate_fleet``. docs/contact.md gives the
equations.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.forces.broad_phase import (
    ContactOverflowError,
    SpherePairs,
    all_pairs,
    grid_pairs,
    moved_beyond,
    neighbour_pairs,
)
from airshipsim.forces.contact import ContactParameters, contact_wrenches, wall_candidates
from airshipsim.forces.contact_geometry import CollisionShapes, Walls, as_dcm, world_centres
from airshipsim.lanes import resolve_batching

if TYPE_CHECKING:
    from jaxtyping import Array, Bool, Float

    from airshipsim.fleet.trajectory import FleetTrajectory

    # ``prepare``'s lists: (sphere pairs, sphere-wall pairs or None, overflow, centres)
    Prepared = tuple[SpherePairs, tuple[Any, ...] | None, Bool[Array, ""], jax.Array]

__all__ = ["BROAD_PHASES", "FleetContacts"]

BROAD_PHASES = ("all_pairs", "grid", "neighbour_list")


class FleetContacts(eqx.Module):
    """The fleet's ``interaction``: contacts between all vehicles and with the walls.

    ``FleetContacts(shapes, walls, params)(t, X) -> (N, 6)`` for ``simulate_fleet``: body
    wrenches about each origin from the states ``X`` (N, n_x) (position, quaternion and body
    velocity blocks of the rigid-body layout).

    Candidate pairs (``broad_phase``):

    - ``"all_pairs"`` (default): every pair of spheres of different vehicles, fixed at
      construction, and every sphere against every wall (exact; cost N^2), the reference;
    - ``"grid"``: a cell list rebuilt at every evaluation (``grid_pairs``, cost about N),
      every sphere against every wall;
    - ``"neighbour_list"``: Verlet lists, ``skin`` [m] wide, of the sphere pairs (from a cell
      list; ``max_pairs`` slots, default one per sphere) and of the sphere-wall pairs
      (``max_wall_pairs`` slots per wall kind, default one per sphere), built at a step start
      (``prepare``, which ``simulate_fleet`` calls every step) and kept until a sphere has
      moved by ``skin / 4``; the RK4 stages only evaluate those pairs (cost about N, with the
      smallest constant).

    ``planar=True`` keys the cells on north and east only (a fleet in one plane). If a cell
    overflows its ``max_per_cell``, a list its slots, or a sphere moves by ``skin / 2`` within
    a step, the wrenches are NaN, so the run stops as diverged instead of losing contacts
    silently, and ``check(fleet)`` names the first saved time at which a cell or a list
    overflowed. ``batching`` (``"auto"``, ``"vmap"`` or ``"lanes"``, ``airshipsim.lanes``)
    says how the pair and wall wrenches are batched.
    """

    shapes: CollisionShapes
    walls: Walls | None
    params: ContactParameters
    pairs: SpherePairs | None
    skin: jax.Array
    broad_phase: str = eqx.field(static=True)
    max_per_cell: int = eqx.field(static=True)
    max_pairs: int = eqx.field(static=True)
    max_wall_pairs: int = eqx.field(static=True)
    planar: bool = eqx.field(static=True)
    batching: str = eqx.field(static=True)

    def __init__(
        self,
        shapes: CollisionShapes,
        walls: Walls | None = None,
        params: ContactParameters | None = None,
        broad_phase: str = "all_pairs",
        max_per_cell: int = 8,
        *,
        skin: float = 0.2,
        max_pairs: int | None = None,
        max_wall_pairs: int | None = None,
        planar: bool = False,
        batching: str = "auto",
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
        self.max_wall_pairs = n_spheres if max_wall_pairs is None else int(max_wall_pairs)
        self.planar = bool(planar)
        self.batching = resolve_batching(batching)

    def _centres(self, X: Float[Array, "N n_x"]) -> jax.Array:
        return world_centres(X[:, 0:3], as_dcm(X[:, 3:7]), self.shapes)

    def _list(self, X: Float[Array, "N n_x"]) -> Prepared:
        """``(pairs, wall pairs or None, overflow, centres)`` of the lists built at ``X``."""
        pairs, overflow = neighbour_pairs(
            X[:, 0:3], X[:, 3:7], self.shapes, self.skin, self.max_pairs, self.max_per_cell,
            self.planar,
        )  # fmt: skip
        centres = self._centres(X)
        walled = None
        if self.walls is not None:
            radii = self.shapes.radii.reshape(-1)
            walled, full = wall_candidates(
                centres, radii, self.walls, self.skin, self.max_wall_pairs
            )
            overflow = overflow | full
        return pairs, walled, overflow, centres

    def prepare(
        self, X: Float[Array, "N n_x"], previous: Prepared | None = None
    ) -> Prepared | None:
        """Step-start data of the ``"neighbour_list"`` phase (None for the others).

        The lists ``previous`` (from the last step) are kept while no sphere has moved by
        ``skin / 4`` since they were built, and rebuilt otherwise: the stages of a step that
        moves every sphere by less than another ``skin / 4`` then never find them incomplete.
        """
        if self.broad_phase != "neighbour_list":
            return None
        build = lambda: self._list(X)
        if previous is None:
            return build()
        radii = self.shapes.radii.reshape(-1)
        stale = moved_beyond(self._centres(X), previous[3], radii, 0.25 * self.skin)
        return jax.lax.cond(stale, build, lambda: previous)

    def __call__(
        self, t: float | jax.Array, X: Float[Array, "N n_x"], prepared: Prepared | None = None
    ) -> Float[Array, "N 6"]:
        """``(N, 6)`` contact wrenches [N, N m]; ``prepared`` from ``prepare`` at step start."""
        p_n, q_nb, nu = X[:, 0:3], X[:, 3:7], X[:, 7:13]
        if self.pairs is not None:
            return contact_wrenches(
                p_n, q_nb, nu, self.shapes, self.walls, self.params, self.pairs,
                batching=self.batching,
            )  # fmt: skip
        walled = None
        if self.broad_phase == "grid":
            pairs, overflow = grid_pairs(
                p_n, q_nb, self.shapes, self.max_per_cell, None, self.planar
            )
        else:
            # the neighbour-list phase, for which prepare gives the lists
            pairs, walled, overflow, c_ref = (
                cast("Prepared", self.prepare(X)) if prepared is None else prepared
            )
            radii = self.shapes.radii.reshape(-1)
            with jax.named_scope("skin_check"):
                moved = moved_beyond(self._centres(X), c_ref, radii, 0.5 * self.skin)
            overflow = overflow | moved
        tau = contact_wrenches(
            p_n, q_nb, nu, self.shapes, self.walls, self.params, pairs, walled, self.batching
        )
        return jnp.where(overflow, jnp.nan, tau)

    def check(self, fleet: FleetTrajectory) -> None:
        """Raise ``ContactOverflowError`` naming the first saved time a cell or list overflowed."""
        if self.pairs is not None:
            return
        if self.broad_phase == "grid":
            flag = lambda X: grid_pairs(
                X[:, 0:3], X[:, 3:7], self.shapes, self.max_per_cell, None, self.planar
            )[1]
        else:
            flag = lambda X: self._list(X)[2]
        bad = np.flatnonzero(np.asarray(jax.vmap(flag)(jnp.asarray(fleet.states))))
        if bad.size:
            listed = self.broad_phase == "neighbour_list"
            what = (
                f", or more than {self.max_pairs} pairs or {self.max_wall_pairs} wall pairs "
                "of one kind were within the skin,"
                if listed
                else ""
            )
            raise ContactOverflowError(
                f"a contact grid cell held more than {self.max_per_cell} spheres{what} at "
                f"t = {float(fleet.time[bad[0]]):.6g} s; raise max_per_cell"
                + (", max_pairs or max_wall_pairs" if listed else "")
            )
