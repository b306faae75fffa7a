"""Figures of a fleet run: contacts, arrivals and wall clearance (``summary.json``).

From the saved samples of a ``FleetTrajectory`` (so at the saving rate, ``save_every``):

- airship-airship contacts: pairs of collision spheres of different airships whose centres are
  closer than the sum of their radii (found with a k-d tree per sample, cost ~ N log N);
  ``first_contact_time`` [s] is the first sample with one, ``first_contact_x`` [m] the mean
  north of the airships in contact then, ``contacts`` the number of contact onsets (a pair
  that touches at a sample and did not at the one before);
- ``arrival_times`` [s]: per airship, the first sample within ``arrival_radius`` (1 m) of its
  last waypoint, ``None`` if never;
- ``min_wall_clearance`` [m]: the smallest distance between a sphere's surface and a wall
  over the run (negative: the spring wall was pressed in by that much);
- ``wall_contacts``: per airship, the first time [s] it touched a wall (``None`` if never).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import jax
import jax.numpy as jnp
import numpy as np
from scipy.spatial import cKDTree

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from airshipsim.fleet.trajectory import FleetTrajectory
    from airshipsim.forces.contact_geometry import CollisionShapes, Walls

__all__ = ["contact_events", "fleet_summary", "wall_depths"]


def _centres(fleet: FleetTrajectory, shapes: CollisionShapes) -> tuple[np.ndarray, np.ndarray]:
    """(T, N*S, 3) NED sphere centres [m] and the (N*S,) owners of every saved sample."""
    from airshipsim.forces.contact_geometry import as_dcm, world_centres

    X = jnp.asarray(fleet.states)
    c = jax.vmap(lambda x: world_centres(x[:, 0:3], as_dcm(x[:, 3:7]), shapes))(X)
    n, s = shapes.radii.shape
    return np.asarray(c), np.repeat(np.arange(n), s)


def contact_events(fleet: FleetTrajectory, shapes: CollisionShapes) -> list[set[tuple[int, int]]]:
    """Airship-airship contacts per sample: a list of ``(T,)`` sets of vehicle pairs."""
    centres, owner = _centres(fleet, shapes)
    radii = np.asarray(shapes.radii).reshape(-1)
    live = radii > 0.0
    events = []
    for c in centres:
        tree = cKDTree(c[live])
        index = np.flatnonzero(live)
        pairs = tree.query_pairs(2.0 * radii.max(), output_type="ndarray")
        i, j = index[pairs[:, 0]], index[pairs[:, 1]]
        touching = np.linalg.norm(c[i] - c[j], axis=1) < radii[i] + radii[j]
        touching &= owner[i] != owner[j]
        a, b = owner[i[touching]], owner[j[touching]]
        events.append({(min(p, q), max(p, q)) for p, q in zip(a, b, strict=True)})
    return events


def wall_depths(fleet: FleetTrajectory, shapes: CollisionShapes, walls: Walls) -> np.ndarray:
    """(T, N) deepest penetration [m] of each airship's spheres into any wall (negative: the
    clearance) at every saved sample."""
    from airshipsim.forces.contact_geometry import box_contact, plane_contact, segment_contact

    centres, owner = _centres(fleet, shapes)
    radii = jnp.asarray(shapes.radii).reshape(-1)
    kinds = (
        (plane_contact, (walls.plane_points, walls.plane_normals)),
        (segment_contact, (walls.seg_a, walls.seg_b, walls.seg_two_sided)),
        (box_contact, (walls.box_lo, walls.box_hi)),
    )

    def deepest(c, r):
        depth = -jnp.inf
        for geometry, prims in kinds:
            if prims[0].shape[0]:
                d = jax.vmap(lambda *p, g=geometry: g(c, r, *p)[0])(*prims)
                depth = jnp.maximum(depth, jnp.max(d))
        return depth

    per_sphere = np.asarray(jax.jit(jax.vmap(jax.vmap(deepest, (0, 0)), (0, None)))(
        jnp.asarray(centres), radii
    ))  # fmt: skip
    n = shapes.radii.shape[0]
    per_sphere = np.where(np.asarray(radii) > 0.0, per_sphere, -np.inf)
    return np.max(per_sphere.reshape(len(centres), n, -1), axis=2)


def fleet_summary(
    fleet: FleetTrajectory,
    shapes: CollisionShapes,
    walls: Walls | None,
    waypoints: Sequence[npt.ArrayLike],
    arrival_radius: float = 1.0,
) -> dict[str, Any]:
    """The figures of the module docstring as a JSON-ready dict.

    Parameters
    ----------
    fleet : FleetTrajectory
    shapes : CollisionShapes of the airships
    walls : Walls or None
    waypoints : per airship a (K, 2) array of (north, east) [m]; the last one is the goal
    arrival_radius : [m]
    """
    t = np.asarray(fleet.time)
    north, east = fleet["north"], fleet["east"]
    events = contact_events(fleet, shapes)
    first = next((k for k, e in enumerate(events) if e), None)
    onsets = sum(len(e - p) for p, e in zip([set()] + events[:-1], events, strict=True))
    goals = np.asarray([np.asarray(w)[-1] for w in waypoints])
    dist = np.hypot(north - goals[:, 0], east - goals[:, 1])
    arrivals = [float(t[np.argmax(d < arrival_radius)]) if (d < arrival_radius).any() else None
                for d in dist.T]  # fmt: skip
    summary = {
        "first_contact_time": None if first is None else float(t[first]),
        "first_contact_x": None,
        "arrival_times": arrivals,
        "min_wall_clearance": None,
        "contacts": int(onsets),
        "wall_contacts": [None] * fleet.n_vehicles,
    }
    if first is not None:
        who = sorted({v for pair in events[first] for v in pair})
        summary["first_contact_x"] = float(north[first, who].mean())
    if walls is not None:
        depth = wall_depths(fleet, shapes, walls)
        summary["min_wall_clearance"] = float(-depth.max())
        touched = depth > 0.0
        summary["wall_contacts"] = [
            float(t[np.argmax(col)]) if col.any() else None for col in touched.T
        ]
    return summary
