"""Vehicle geometry at model build time: hulls, fins, gondolas and their mass properties.

This is the public entry point. The code lives in :mod:`.hull_base` (common hull machinery, hull
integrals), :mod:`.hulls` (closed-form shapes), :mod:`.profiles` (tables, Gertler series),
:mod:`.fins` and :mod:`.parts` (gondola bodies, inertia utilities). Everything is plain NumPy/SciPy,
evaluated once when a model is built, never inside the JAX equations of motion.

Conventions
-----------
- SI units; FRD body axes (x forward, y starboard, z down); the hull axis lies along body x.
- Axial station ``s`` is measured AFT from the nose tip, ``s`` in ``[0, length]``. The axis
  point at station ``s`` has datum-frame ``x = x_nose - s`` (``hull.axis_point(s, nose)``).
- Inertia tensors are full 3x3 numpy arrays with off-diagonals ``-∫ x y dm``. Hull inertias
  are about the hull's own centroid (volume or shell). Move them with
  ``airshipsim.vehicle.mass.parallel_axis``.
- Every shape is a frozen dataclass validated in ``__post_init__``. Invalid input raises
  ``SpecError`` (a ``ValueError``) naming the class, the field and the value, e.g.
  ``[Sphere] diameter: must be > 0, got -1.0``.

Hulls (all give ``length``, ``max_diameter``, ``fineness``, ``volume``, ``reference_area``,
``surface_area``, ``centre_of_volume``, ``shell_centroid``, ``section_area(s)``,
``solid_inertia(mass)``, ``shell_inertia(mass)``). The axisymmetric ones add ``radius(s)``,
``side_area``, ``axis_point(s)`` and ``hull_integrals(x0)``:

- ``Sphere(diameter)``, ``ProlateSpheroid(length, diameter)``,
  ``DoubleEllipsoid(fore_length, aft_length, radius)`` (UETT: 3.9, 5.1, 1.1),
  ``ProfileHull(stations, radii, interpolation="pchip")``,
  ``GertlerHull(length, diameter, m, r0, r1, cp)`` and ``standard_hull("GNVR" | "NPL", length)``.
- ``Ellipsoid(a, b, c)``: triaxial, not axisymmetric (``semi_axes`` instead of ``radius``).

Parts: ``Fin``, ``FinSet``, ``FinMass``, ``Box``, ``EllipsoidBody``.
Utilities: ``solid_box_inertia``, ``thin_plate_inertia``, ``rotate_inertia``,
``rotation_matrix``.
"""

from __future__ import annotations

from airshipsim.vehicle.fins import FIN_LAYOUTS, Fin, FinMass, FinSet
from airshipsim.vehicle.hull_base import AxisymmetricHull, HullIntegrals
from airshipsim.vehicle.hulls import DoubleEllipsoid, Ellipsoid, ProlateSpheroid, Sphere
from airshipsim.vehicle.mass import parallel_axis
from airshipsim.vehicle.parts import (
    Box,
    EllipsoidBody,
    rotate_inertia,
    rotation_matrix,
    solid_box_inertia,
    thin_plate_inertia,
)
from airshipsim.vehicle.profiles import GERTLER_PROFILES, GertlerHull, ProfileHull, standard_hull

__all__ = [
    "AxisymmetricHull",
    "Sphere",
    "ProlateSpheroid",
    "Ellipsoid",
    "DoubleEllipsoid",
    "ProfileHull",
    "GertlerHull",
    "GERTLER_PROFILES",
    "standard_hull",
    "HullIntegrals",
    "Fin",
    "FinSet",
    "FinMass",
    "FIN_LAYOUTS",
    "Box",
    "EllipsoidBody",
    "solid_box_inertia",
    "thin_plate_inertia",
    "rotate_inertia",
    "rotation_matrix",
    "parallel_axis",
]
