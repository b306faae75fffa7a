"""The drawn geometry of a vehicle: each part as points in body axes, from the vehicle file.

No physics here. Every position is the vehicle file's datum position less the body origin
of the built model (``Model.origin_datum``), in FRD body axes (x forward, y starboard, z
down) [m]; the CG and CB markers are the model's ``r_g`` and ``r_b`` (the centre of the
displaced volume, ``Envelope.centre_of_volume``). The renderers (:mod:`.vehicle_view`)
only change the display axes.

- Hull: a surface of revolution of the profile ``radius(s)`` (stations ``s`` aft of the nose),
  rings at cosine-spaced stations plus the stations where the profile has its largest
  radius (a ``DoubleEllipsoid``'s joint, a Gertler hull's ``m L``, a profile's table
  stations), so the drawn length and largest radius are the hull's own. A triaxial
  ``Ellipsoid`` has elliptic rings. An envelope given by its volume only is drawn as the
  prolate spheroid of that volume from its centre to its ``nose`` (without a nose, or with
  one closer than a sphere's radius: the sphere of that volume), and named so.
- Fins: flat planforms in the plane of their roll angle (``FinSet.radial_direction``); the
  tip chord at ``root_radius + span`` from the axis, where the model places the fin, and the
  root edge on the hull surface. With ``[control_surfaces]`` the aft
  ``control_surface_fraction`` of every chord is drawn as the fin's control surface.
- Gondola: its box or ellipsoid; thrusters and rotors: arrows from their position along their
  thrust direction (thruster ``direction`` at zero vectoring, rotor ``axis``).
- Body axes: arrows from the origin along body x, y and z.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.vehicle.hulls import DoubleEllipsoid, Ellipsoid, ProlateSpheroid, Sphere
from airshipsim.vehicle.profiles import GertlerHull, ProfileHull

if TYPE_CHECKING:
    from jaxtyping import Float, Int

    from airshipsim.core.model import Model
    from airshipsim.vehicle.hull_base import AxisymmetricHull
    from airshipsim.vehicle.spec import VehicleSpec

__all__ = ["Part", "PART_KINDS", "vehicle_parts", "hull_stations", "ring_mesh"]

#: What a part can be; ``Part.kind``.
PART_KINDS = (
    "hull",
    "fin",
    "control_surface",
    "gondola",
    "thruster",
    "rotor",
    "cg",
    "cb",
    "axis",
)
_COLOURS = {
    "hull": "lightsteelblue",
    "fin": "slategrey",
    "control_surface": "darkorange",
    "gondola": "saddlebrown",
    "thruster": "crimson",
    "rotor": "purple",
    "cg": "black",
    "cb": "royalblue",
}
_AXIS_COLOURS = ("red", "green", "blue")  # body x, y, z
_CHORD_STRIPS = 8  # strips along a fin's chord (its root edge follows the hull)


@dataclass(frozen=True, eq=False)
class Part:
    """One drawn part.

    Attributes
    ----------
    kind : one of ``PART_KINDS``
    name : the part's name (a fin's, a thruster's) or its kind
    points_b : (n, 3) points in body axes [m]
    triangles : (m, 3) vertex indices of a surface, for ``style="mesh"``
    style : ``"mesh"`` (triangles), ``"line"`` (a polyline through the points, an arrow's
        shaft from its origin to its tip) or ``"marker"`` (one point)
    colour : a CSS colour name
    label : text shown at the last point ("" for none)
    """

    kind: str
    name: str
    points_b: Float[np.ndarray, "n 3"]
    triangles: Int[np.ndarray, "m 3"] | None = None
    style: str = "mesh"
    colour: str = "grey"
    label: str = ""


def hull_stations(hull: AxisymmetricHull | Ellipsoid, n: int = 61) -> Float[np.ndarray, " k"]:
    """Stations [m aft of the nose] of the drawn rings: ``n`` cosine-spaced (odd ``n`` keeps
    the mid-length) plus those where the profile has its largest radius or a kink."""
    n = max(int(n) | 1, 3)
    length = hull.length
    s = 0.5 * length * (1.0 - np.cos(np.linspace(0.0, np.pi, n)))
    extra: list[float] = []
    if isinstance(hull, DoubleEllipsoid):
        extra.append(hull.fore_length)
    elif isinstance(hull, GertlerHull):
        extra.append(hull.m * length)
    elif isinstance(hull, ProfileHull):
        extra.extend(hull.stations)
    return np.unique(np.concatenate([s, extra]))


def ring_mesh(
    axis_points: Float[np.ndarray, "k 3"],
    semi_y: Float[np.ndarray, " k"],
    semi_z: Float[np.ndarray, " k"],
    n_azimuth: int = 36,
) -> tuple[Float[np.ndarray, "n 3"], Int[np.ndarray, "m 3"]]:
    """Points and triangles of a closed surface of elliptic rings: ring ``i`` about
    ``axis_points[i]`` with semi-axes ``semi_y[i]``, ``semi_z[i]`` [m] in the y-z plane."""
    phi = np.linspace(0.0, 2.0 * np.pi, int(n_azimuth), endpoint=False)
    k, a = len(axis_points), phi.size
    ring = np.stack([np.zeros(a), np.cos(phi), np.sin(phi)], axis=1)
    scale = np.stack([np.zeros(k), semi_y, semi_z], axis=1)
    points = axis_points[:, None, :] + scale[:, None, :] * ring[None, :, :]
    i, j = np.meshgrid(np.arange(k - 1), np.arange(a), indexing="ij")
    p00, p01 = i * a + j, i * a + (j + 1) % a
    p10, p11 = p00 + a, p01 + a
    triangles = np.concatenate(
        [np.stack([p00, p10, p11], -1).reshape(-1, 3), np.stack([p00, p11, p01], -1).reshape(-1, 3)]
    )
    return points.reshape(-1, 3), triangles


def _ellipsoid_mesh(
    shape: Ellipsoid, nose_b: np.ndarray, n_stations: int, n_azimuth: int
) -> tuple[np.ndarray, np.ndarray]:
    s = hull_stations(shape, n_stations)
    f = np.sqrt(np.clip(1.0 - ((s - shape.a) / shape.a) ** 2, 0.0, None))
    axis = nose_b[None, :] - np.outer(s, [1.0, 0.0, 0.0])
    return ring_mesh(axis, shape.b * f, shape.c * f, n_azimuth)


def _hull_part(spec: VehicleSpec, origin: np.ndarray, n_stations: int, n_azimuth: int) -> Part:
    env = spec.envelope
    assert env is not None  # the caller checks
    hull = env.hull
    name = "hull"
    if hull is None:  # volume only: a spheroid of that volume from the centre to the nose
        centre = env.centre_of_volume
        a = float(env.nose[0] - centre[0]) if env.nose is not None else 0.0
        radius = (3.0 * env.displaced_volume / (4.0 * np.pi)) ** (1.0 / 3.0)
        if a > radius:
            b = np.sqrt(3.0 * env.displaced_volume / (4.0 * np.pi * a))
            hull = ProlateSpheroid(2.0 * a, 2.0 * b)
            name = "envelope (volume and nose only: spheroid of that volume)"
        else:
            a = radius
            hull = Sphere(2.0 * radius)
            name = "envelope (volume only: sphere of that volume)"
        nose = centre + np.array([a, 0.0, 0.0])
    else:
        nose = env.nose_position
    if isinstance(hull, Ellipsoid):
        points, triangles = _ellipsoid_mesh(hull, nose - origin, n_stations, n_azimuth)
    else:
        s = hull_stations(hull, n_stations)
        axis = (nose - origin)[None, :] - np.outer(s, [1.0, 0.0, 0.0])
        radius = np.asarray(hull.radius(s), dtype=float)
        points, triangles = ring_mesh(axis, radius, radius, n_azimuth)
    return Part("hull", name, points, triangles, colour=_COLOURS["hull"])


def _strip(root: np.ndarray, tip: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points and triangles of the ruled strip between two polylines of equal length."""
    m = len(root)
    points = np.concatenate([root, tip])
    k = np.arange(m - 1)
    triangles = np.concatenate(
        [np.stack([k, k + m, k + 1], 1), np.stack([k + m, k + m + 1, k + 1], 1)]
    )
    return points, triangles


def _fin_parts(spec: VehicleSpec, origin: np.ndarray) -> list[Part]:
    fins, env = spec.fins, spec.envelope
    if fins is None or env is None or env.hull is None:
        return []
    hull = env.hull
    fin_set = fins.fin_set()
    fin = fin_set.fin
    nose = env.nose_position - origin
    surfaces = spec.control_surfaces is not None and fins.control_surface_fraction > 0.0
    hinge = 1.0 - fins.control_surface_fraction if surfaces else 1.0
    pieces = [("fin", 0.0, hinge)] + ([("control_surface", hinge, 1.0)] if surfaces else [])
    tip_le = fin.root_le_station + fin.tip_le_offset
    parts = []
    for name, roll in zip(fin_set.names, fin_set.roll_angles, strict=True):
        e_r = fin_set.radial_direction(roll)
        r_root = fin_set.root_radius(hull, roll)
        for kind, t0, t1 in pieces:
            t = np.linspace(t0, t1, _CHORD_STRIPS + 1)
            s_root = fin.root_le_station + t * fin.root_chord
            s_tip = tip_le + t * fin.tip_chord
            on_hull = (
                np.full_like(s_root, r_root)
                if isinstance(hull, Ellipsoid)
                else np.asarray(hull.radius(s_root), dtype=float)
            )
            root = nose - np.outer(s_root, [1.0, 0.0, 0.0]) + np.outer(on_hull, e_r)
            tip = nose - np.outer(s_tip, [1.0, 0.0, 0.0]) + (r_root + fin.span) * e_r
            points, triangles = _strip(root, tip)
            parts.append(Part(kind, name, points, triangles, colour=_COLOURS[kind]))
    return parts


def _box(centre: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    triangles = np.array([t for a, b, c, d in faces for t in ((a, b, c), (a, c, d))])
    return centre + 0.5 * size * corners, triangles


def _gondola_part(spec: VehicleSpec, origin: np.ndarray, n_azimuth: int) -> list[Part]:
    g = spec.gondola
    if g is None:
        return []
    centre = np.asarray(g.position, dtype=float) - origin
    size = np.array([g.length, g.width, g.height])
    if g.shape == "box":
        points, triangles = _box(centre, size)
    else:
        shape = Ellipsoid(*(0.5 * size))
        nose = centre + np.array([shape.a, 0.0, 0.0])
        points, triangles = _ellipsoid_mesh(shape, nose, 25, n_azimuth)
    return [Part("gondola", "gondola", points, triangles, colour=_COLOURS["gondola"])]


def _arrow(
    kind: str,
    name: str,
    start: np.ndarray,
    direction: np.ndarray,
    length: float,
    colour: str,
    label: str | None = None,
) -> list[Part]:
    """An arrow: its shaft (a line from ``start`` to the tip) and a cone at the tip."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    tip = start + length * d
    text = name if label is None else label
    shaft = Part(kind, name, np.stack([start, tip]), style="line", colour=colour, label=text)
    helper = np.eye(3)[int(np.argmin(np.abs(d)))]
    u = np.cross(d, helper)
    u /= np.linalg.norm(u)
    w = np.cross(d, u)
    phi = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    base = tip - 0.25 * length * d
    rim = base + 0.08 * length * (np.outer(np.cos(phi), u) + np.outer(np.sin(phi), w))
    n = len(phi)
    triangles = [(n, i, (i + 1) % n) for i in range(n)]
    head = Part(kind, name, np.vstack([rim, tip[None, :]]), np.array(triangles), colour=colour)
    return [shaft, head]


def vehicle_parts(
    spec: VehicleSpec,
    model: Model,
    *,
    n_stations: int = 61,
    n_azimuth: int = 36,
    arrow_length: float | None = None,
) -> list[Part]:
    """The parts of ``spec`` to draw, in body axes about ``model``'s origin (module note).

    Parameters
    ----------
    spec : VehicleSpec
    model : Model
        ``build_model(spec)``: gives the body origin, the CG and the CB.
    n_stations, n_azimuth : rings along the hull and points around each ring [-]
    arrow_length : length of the thruster, rotor and body-axis arrows [m]; default a quarter
        of the vehicle's largest extent (at least 0.05 m)

    Returns
    -------
    list of Part
        Hull, fins, control surfaces, gondola, thrusters, rotors, CG, CB (with an envelope)
        and the body axes, in that order.
    """
    origin = np.asarray(model.origin_datum, dtype=float)
    parts: list[Part] = []
    if spec.envelope is not None:
        parts.append(_hull_part(spec, origin, n_stations, n_azimuth))
    parts += _fin_parts(spec, origin)
    parts += _gondola_part(spec, origin, n_azimuth)
    mounts = [("thruster", t.name, t.position, t.direction) for t in spec.thrusters]
    mounts += [("rotor", r.name, r.position, r.axis) for r in spec.rotors]
    if arrow_length is None:
        points = [p.points_b for p in parts] + [np.asarray(m[2]) - origin for m in mounts]
        cloud = np.vstack([np.zeros((1, 3)), *[np.reshape(p, (-1, 3)) for p in points]])
        arrow_length = max(0.25 * float(np.max(np.ptp(cloud, axis=0))), 0.05)
    for kind, name, position, direction in mounts:
        start = np.asarray(position, dtype=float) - origin
        parts += _arrow(kind, name, start, np.asarray(direction), arrow_length, _COLOURS[kind])
    markers = [("cg", "CG", np.asarray(model.r_g, dtype=float))]
    if spec.envelope is not None:
        markers.append(("cb", "CB", np.asarray(model.r_b, dtype=float)))
    for kind, name, point in markers:
        parts.append(
            Part(kind, name, point[None, :], style="marker", colour=_COLOURS[kind], label=name)
        )
    for i, (axis, colour) in enumerate(zip("xyz", _AXIS_COLOURS, strict=True)):
        parts += _arrow(
            "axis", f"body {axis}", np.zeros(3), np.eye(3)[i], arrow_length, colour, axis
        )
    return parts
