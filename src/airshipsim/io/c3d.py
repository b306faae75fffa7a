"""Motion-capture C3D files (VICON and others, via ``ezc3d``) to rigid-body flight records.

A ``MarkerSet`` gives the marker labels and their positions on the vehicle, in body axes (FRD)
relative to the body origin. In every frame the markers seen are fitted by the rigid motion
``m_i = R_nb b_i + p`` that minimises the squared distances (Kabsch 1976 / Umeyama 1991: the
SVD of the cross-covariance of the centred point sets, with the sign fix that keeps ``R`` a
rotation). At least three non-collinear markers are needed; frames with fewer are dropped with a
warning that says how many and why. Lab frames and units as in ``records.FRAMES`` / ``UNITS``
(C3D labs are usually z-up in mm: ``frame="nwu"`` or ``"enu"``; the unit is read from
``POINT:UNITS`` when present).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from airshipsim.io.records import FRAMES, UNITS, FlightRecord

if TYPE_CHECKING:
    import numpy.typing as npt
    from jaxtyping import Float

__all__ = ["MarkerSet", "kabsch", "read_c3d", "write_c3d_markers"]


@dataclass(frozen=True)
class MarkerSet:
    """Markers on the vehicle: ``labels`` and ``positions`` (n, 3), body axes FRD [m]."""

    labels: tuple
    positions: tuple

    def __post_init__(self) -> None:
        p = np.asarray(self.positions, dtype=float)
        if p.shape != (len(self.labels), 3) or len(self.labels) < 3:
            raise ValueError("MarkerSet: at least three labels, one (x, y, z) position each")
        if np.linalg.matrix_rank(p - p.mean(axis=0), tol=1e-9) < 2:
            raise ValueError(
                "MarkerSet: the markers are collinear; a pose needs three that are not"
            )
        object.__setattr__(self, "labels", tuple(self.labels))
        object.__setattr__(self, "positions", tuple(map(tuple, p)))


def kabsch(
    body: npt.ArrayLike, measured: npt.ArrayLike
) -> tuple[Float[np.ndarray, "3 3"], Float[np.ndarray, " 3"]]:
    """``(R, p)`` minimising ``sum |R b_i + p - m_i|^2`` over rotations ``R``.

    Parameters
    ----------
    body, measured : (n, 3) matching points, n >= 3, not collinear [m]
    """
    b = np.asarray(body, dtype=float)
    m = np.asarray(measured, dtype=float)
    b0, m0 = b.mean(axis=0), m.mean(axis=0)
    H = (b - b0).T @ (m - m0)
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(Vt.T @ U.T))
    R = Vt.T @ np.diag([1.0, 1.0, d]) @ U.T
    return R, m0 - R @ b0


def read_c3d(
    path: str | os.PathLike[str],
    markers: MarkerSet,
    frame: str = "nwu",
    unit: str | None = None,
    name: str | None = None,
) -> FlightRecord:
    """Poses of the vehicle from a C3D file, as a ``FlightRecord`` (positions and angles).

    ``unit`` overrides the file's ``POINT:UNITS`` (default ``"mm"`` if the file has none).
    Velocities and rates: ``records.derive_rates``.

    Raises
    ------
    ValueError
        A marker label is not in the file (the file's labels are listed), or no frame has
        three markers.
    """
    import ezc3d

    path = Path(path)
    c3d = ezc3d.c3d(str(path))
    point = c3d["parameters"]["POINT"]
    labels = [str(x).strip() for x in point["LABELS"]["value"]]
    missing = [lab for lab in markers.labels if lab not in labels]
    if missing:
        raise ValueError(f"{path}: markers {missing} are not in the file (it has {labels})")
    file_unit = (point.get("UNITS", {}).get("value") or ["mm"])[0] or "mm"
    scale = UNITS[unit or file_unit]
    rate = float(point["RATE"]["value"][0])
    pts = np.asarray(c3d["data"]["points"], dtype=float)[:3]  # (3, n_labels, n_frames)
    index = [labels.index(lab) for lab in markers.labels]
    T, _ = FRAMES[frame]
    xyz = np.einsum("ij,jkf->fki", T, pts[:, index, :] * scale)  # (frames, markers, 3) NED
    body = np.asarray(markers.positions)
    rows, kept, short = [], [], 0
    for f in range(xyz.shape[0]):
        seen = np.all(np.isfinite(xyz[f]), axis=1)
        if seen.sum() < 3 or np.linalg.matrix_rank(body[seen] - body[seen].mean(0), tol=1e-9) < 2:
            short += 1
            continue
        R, p = kabsch(body[seen], xyz[f][seen])
        psi, theta, phi = Rotation.from_matrix(R).as_euler("ZYX")
        rows.append((f / rate, *p, phi, theta, psi))
        kept.append(f)
    if not rows:
        raise ValueError(f"{path}: no frame shows three of the markers {list(markers.labels)}")
    if short:
        warnings.warn(
            f"{path}: dropped {short} of {xyz.shape[0]} frames with fewer than three "
            "usable markers",
            stacklevel=2,
        )
    columns = ["time", "north", "east", "down", "phi", "theta", "psi"]
    return FlightRecord(name or path.stem, pd.DataFrame(rows, columns=columns), str(path))


def write_c3d_markers(
    path: str | os.PathLike[str],
    labels: Sequence[str],
    positions_m: npt.ArrayLike,
    rate: float,
    frame: str = "nwu",
    unit: str = "mm",
) -> Path:
    """Write marker trajectories (frames, markers, 3) given in NED [m] as a C3D file in the lab
    ``frame`` and ``unit`` (NaN marks a marker not seen). For tests and synthetic data."""
    import ezc3d

    T, _ = FRAMES[frame]
    lab = np.einsum("ij,fkj->ikf", T.T, np.asarray(positions_m, dtype=float)) / UNITS[unit]
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [float(rate)]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    c3d.add_parameter("POINT", "UNITS", [unit])
    points = np.ones((4, lab.shape[1], lab.shape[2]))
    points[:3] = lab
    c3d["data"]["points"] = points
    c3d.write(str(path))
    return Path(path)
