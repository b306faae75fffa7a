"""Fins, fin sets, gondola bodies and inertia utilities (NumPy, build time).

Conventions as in :mod:`airshipsim.vehicle.hulls`: SI units, FRD body axes, stations ``s``
measured aft of the nose tip (datum ``x = x_nose - s``), full 3x3 inertia tensors.

A fin's roll angle is measured about the hull axis from the top. 0 is the top fin (pointing
up, -z), 90 deg starboard (+y), 180 deg bottom (+z) and 270 deg port (-y). The outward radial
unit vector at roll ``phi`` is ``(0, sin phi, -cos phi)``.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from airshipsim.vehicle.hull_base import positive_field
from airshipsim.vehicle.hulls import Ellipsoid
from airshipsim.vehicle.validation import as_float

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = [
    "rotation_matrix",
    "rotate_inertia",
    "solid_box_inertia",
    "thin_plate_inertia",
    "Box",
    "EllipsoidBody",
]


def rotation_matrix(axis: npt.ArrayLike, angle: float) -> Float[np.ndarray, "3 3"]:
    """Rotation matrix of a right-handed rotation by ``angle`` about ``axis`` (Rodrigues).

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis (normalised here).
    angle : float
        Rotation angle [rad].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        ``R`` such that ``R @ v`` is ``v`` rotated.
    """
    k = np.asarray(axis, dtype=float)
    norm = float(np.linalg.norm(k))
    if k.shape != (3,) or not norm > 0.0:
        raise ValueError(f"axis must be a non-zero 3-vector, got {axis!r}")
    k = k / norm
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def rotate_inertia(inertia: npt.ArrayLike, R: npt.ArrayLike) -> Float[np.ndarray, "3 3"]:
    """Inertia tensor re-expressed after rotating the body by ``R``: ``R I R^T`` [kg m^2].

    Parameters
    ----------
    inertia : array_like, shape (3, 3)
        Inertia in the body's own axes [kg m^2].
    R : array_like, shape (3, 3)
        Orthogonal matrix whose columns are the body's axes in the target frame.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        The inertia in the target frame [kg m^2].
    """
    I = np.asarray(inertia, dtype=float)
    R = np.asarray(R, dtype=float)
    if I.shape != (3, 3) or R.shape != (3, 3):
        raise ValueError(f"inertia and R must be 3x3, got {I.shape} and {R.shape}")
    if not np.allclose(R @ R.T, np.eye(3), rtol=0.0, atol=1e-9):
        raise ValueError("R must be orthogonal (R R^T = I)")
    return R @ I @ R.T


def solid_box_inertia(mass: float, lx: float, ly: float, lz: float) -> Float[np.ndarray, "3 3"]:
    """Inertia of a uniform solid box about its centre, edges along the axes [kg m^2].

    ``m/12 diag(ly^2 + lz^2, lx^2 + lz^2, lx^2 + ly^2)``; a zero edge gives a thin plate.

    Parameters
    ----------
    mass : float
        Mass [kg], >= 0.
    lx, ly, lz : float
        Edge lengths along x, y, z [m], >= 0.
    """
    m, x, y, z = (
        as_float("solid_box_inertia", key, value, minimum=0.0)
        for key, value in (("mass", mass), ("lx", lx), ("ly", ly), ("lz", lz))
    )
    return m / 12.0 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])


def thin_plate_inertia(mass: float, lx: float, ly: float) -> Float[np.ndarray, "3 3"]:
    """Inertia of a thin uniform rectangular plate in the x-y plane (normal z) [kg m^2].

    ``m/12 diag(ly^2, lx^2, lx^2 + ly^2)`` about its centre; rotate it with ``rotate_inertia``.
    """
    return solid_box_inertia(mass, lx, ly, 0.0)


@dataclass(frozen=True)
class _Dimensions:
    """Overall extents along x, y, z [m], validated > 0 (shared by the gondola bodies)."""

    length: float
    width: float
    height: float

    def __post_init__(self) -> None:
        for key in ("length", "width", "height"):
            positive_field(self, key)


@dataclass(frozen=True)
class Box(_Dimensions):
    """Rectangular box (gondola, payload), edges along the body axes.

    Parameters
    ----------
    length, width, height : float
        Edge lengths along x, y, z [m], > 0.
    """

    @property
    def volume(self) -> float:
        """``l w h`` [m^3]."""
        return self.length * self.width * self.height

    @property
    def surface_area(self) -> float:
        """``2 (l w + l h + w h)`` [m^2]."""
        l, w, h = self.length, self.width, self.height
        return 2.0 * (l * w + l * h + w * h)

    @property
    def frontal_area(self) -> float:
        """Area projected on the y-z plane ``w h`` [m^2]."""
        return self.width * self.height

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of the uniform solid box about its centre [kg m^2]."""
        return solid_box_inertia(mass, self.length, self.width, self.height)


@dataclass(frozen=True)
class EllipsoidBody(_Dimensions):
    """Ellipsoidal body (gondola, pod) given by its overall dimensions.

    Parameters
    ----------
    length, width, height : float
        Overall extents along x, y, z [m], > 0 (twice the semi-axes).
    """

    @property
    def ellipsoid(self) -> Ellipsoid:
        """The same body as an ``Ellipsoid`` of semi-axes ``(l/2, w/2, h/2)``."""
        return Ellipsoid(self.length / 2, self.width / 2, self.height / 2)

    @property
    def volume(self) -> float:
        """``pi/6 l w h`` [m^3]."""
        return math.pi / 6.0 * self.length * self.width * self.height

    @property
    def surface_area(self) -> float:
        """Surface area [m^2]."""
        return self.ellipsoid.surface_area

    @property
    def frontal_area(self) -> float:
        """Area projected on the y-z plane ``pi/4 w h`` [m^2]."""
        return math.pi / 4.0 * self.width * self.height

    def solid_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of the uniform solid about its centre [kg m^2]."""
        return self.ellipsoid.solid_inertia(mass)

    def shell_inertia(self, mass: float) -> Float[np.ndarray, "3 3"]:
        """Inertia of a thin uniform shell about its centre [kg m^2]."""
        return self.ellipsoid.shell_inertia(mass)
