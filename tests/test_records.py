"""Flight records from CSV (io/records.py) and the simulation-vs-record comparison."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from airshipsim.analysis.compare import compare, plot_comparison
from airshipsim.io import rgblimp
from airshipsim.io.records import ColumnMap, derive_rates, read_record
from reference import RGBLIMP

CHANNELS = ("north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


@pytest.fixture(scope="module")
def tumbling():
    """A spheroid released with rates: every attitude angle and body rate moves."""
    init = asim.InitialState(
        position_n=(1.0, -2.0, -50.0),
        euler=(0.2, -0.1, 2.9),
        velocity_b=(1.0, 0.3, -0.2),
        rates_b=(0.3, -0.2, 0.25),
    )
    return asim.simulate("spheroid", 10.0, 0.01, initial=init)


def _zup_csv(traj, path, frame):
    """Write a trajectory the way a z-up motion-capture system would: mm, degrees, FLU body."""
    T = {"enu": np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]]), "nwu": np.diag([1.0, -1, -1])}[
        frame
    ]
    flu = np.diag([1.0, -1, -1])
    from scipy.spatial.transform import Rotation

    p = np.column_stack([traj["north"], traj["east"], traj["down"]]) @ T.T  # T is its own inverse
    R_nb = Rotation.from_euler("ZYX", np.column_stack([traj["psi"], traj["theta"], traj["phi"]]))
    R_file = T @ R_nb.as_matrix() @ flu
    zyx = Rotation.from_matrix(R_file).as_euler("ZYX")
    v = np.column_stack([traj["u"], traj["v"], traj["w"]]) @ flu
    w = np.column_stack([traj["p"], traj["q"], traj["r"]]) @ flu
    df = pd.DataFrame(
        {
            "t_ms": traj.time * 1000.0,
            "X": p[:, 0] * 1000, "Y": p[:, 1] * 1000, "Z": p[:, 2] * 1000,
            "roll": np.degrees(zyx[:, 2]),
            "pitch": np.degrees(zyx[:, 1]),
            "yaw": np.degrees(zyx[:, 0]),
            "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2],
            "wx": np.degrees(w[:, 0]),
            "wy": np.degrees(w[:, 1]),
            "wz": np.degrees(w[:, 2]),
        }
    )  # fmt: skip
    df.to_csv(path, index=False)
    return ColumnMap(
        columns=dict(
            zip(
                CHANNELS,
                ("X", "Y", "Z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz"),
                strict=True,
            )
        ),
        units={
            **dict.fromkeys(("north", "east", "down"), "mm"),
            **dict.fromkeys(("phi", "theta", "psi"), "deg"),
            **dict.fromkeys(("p", "q", "r"), "deg/s"),
        },
        frame=frame,
        time="t_ms",
        time_unit="ms",
    )


@pytest.mark.slow
@pytest.mark.parametrize("frame", ["enu", "nwu"])
def test_zup_millimetre_degree_record_imports_back_to_the_trajectory(tumbling, tmp_path, frame):
    """Frames, units and Euler angles converted exactly (1e-9: CSV round-trip of floats)."""
    cmap = _zup_csv(tumbling, tmp_path / "flight.csv", frame)
    record = read_record(tmp_path / "flight.csv", cmap)
    np.testing.assert_allclose(record.time, tumbling.time, atol=1e-12)
    for c in CHANNELS:
        expected = tumbling[c]
        got = record[c]
        if c == "psi":
            got, expected = np.unwrap(got), np.unwrap(expected)
        np.testing.assert_allclose(got, expected, atol=1e-9, err_msg=c)


def test_savitzky_golay_rates_match_the_true_ones(tumbling, tmp_path):
    """Velocities and rates from positions and angles only: within 1e-5 of the simulated
    ones away from the ends (cubic fit over 0.25 s of a smooth 100 Hz motion: the truncation
    error is O(window^4 d^5x/dt^5))."""
    cmap = _zup_csv(tumbling, tmp_path / "flight.csv", "enu")
    only = ColumnMap(
        columns={k: v for k, v in cmap.columns.items() if k not in ("u", "v", "w", "p", "q", "r")},
        units=cmap.units,
        frame="enu",
        time="t_ms",
        time_unit="ms",
    )
    record = derive_rates(read_record(tmp_path / "flight.csv", only))
    inner = slice(20, -20)
    for c in ("u", "v", "w", "p", "q", "r"):
        np.testing.assert_allclose(record[c][inner], tumbling[c][inner], atol=1e-5, err_msg=c)


def test_bad_records_fail_with_clear_messages(tmp_path):
    good = pd.DataFrame({"t": [0.0, 0.1, 0.2, 0.3], **{k: np.zeros(4) for k in "xyzabc"}})
    cmap = ColumnMap(
        columns=dict(zip(("north", "east", "down", "phi", "theta", "psi"), "xyzabc", strict=True)),
        time="t",
    )
    path = tmp_path / "r.csv"
    good.drop(columns=["y", "b"]).to_csv(path, index=False)
    with pytest.raises(ValueError, match=r"missing columns \['b', 'y'\]"):
        read_record(path, cmap)
    good.assign(t=[0.0, 0.1, 0.1, 0.3]).to_csv(path, index=False)
    with pytest.raises(ValueError, match="not strictly increasing at row 2"):
        read_record(path, cmap)
    good.assign(x=[0.0, np.nan, 1.0, 2.0]).to_csv(path, index=False)
    with pytest.warns(UserWarning, match=r"dropped 1 of 4 rows .* in \['north'\]"):
        record = read_record(path, cmap)
    assert len(record.data) == 3
    with pytest.raises(ValueError, match="unknown unit 'furlong'"):
        ColumnMap(columns=cmap.columns, units={"north": "furlong"})
    with pytest.raises(ValueError, match="needs the attitude"):
        ColumnMap(columns={"north": "x", "east": "y", "down": "z"})
    with pytest.raises(ValueError, match="derive_rates"), pytest.warns(UserWarning):
        read_record(path, cmap).initial_state()


@pytest.mark.slow
def test_rgblimp_through_the_general_importer_replays_as_its_own_reader(tmp_path):
    """File 121 read with a ColumnMap and replayed by compare() gives the RGBlimp reader's
    position RMSE (same simulation: 1e-12)."""
    path = RGBLIMP / "data_121.csv"
    flight = rgblimp.read_rgblimp_csv(path)
    columns = {v: k for k, v in rgblimp.COLUMNS.items()}
    raw = pd.read_csv(path)
    raw["input_thrust_left"] = raw["Fl_series"]
    raw["input_thrust_right"] = raw["Fr_series"]
    raw.to_csv(tmp_path / "121.csv", index=False)
    cmap = ColumnMap(
        columns={
            **columns,
            "input_thrust_left": "input_thrust_left",
            "input_thrust_right": "input_thrust_right",
        },
        time=None,
        sample_rate=rgblimp.SAMPLE_RATE,
    )
    record = read_record(tmp_path / "121.csv", cmap)
    model = asim.build_model(rgblimp.rgblimp_vehicle(flight.rb))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = compare(
            model, record, env=rgblimp.rgblimp_environment(), thresholds={"north": 0.02}
        )
    own = rgblimp.replay_metrics(flight, rgblimp.replay(flight))
    keep = record.time <= 5.0 + 1e-9
    traj = result.trajectory
    error = np.linalg.norm(
        np.column_stack([traj[c] - record[c] for c in ("north", "east", "down")]), axis=1
    )
    np.testing.assert_allclose(np.sqrt(np.mean(error[keep] ** 2)), own.rmse_position, rtol=1e-12)
    table = result.table
    assert set(table.index) >= {"north", "u", "psi"}
    assert (table["rmse"] <= table["max_error"]).all()
    # The model leaves the flight by 2 cm northward at some time, and not before it.
    t_div = table.loc["north", "time_to_diverge"]
    assert np.isfinite(t_div)
    e_north = np.abs(traj["north"] - record["north"])
    assert e_north[traj.time < t_div].max() <= 0.02 < e_north[traj.time == t_div][0]
    out = plot_comparison(result, tmp_path / "overlay.png")
    assert Path(out).stat().st_size > 10_000


def test_c3d_markers_with_noise_and_a_dropped_marker_import_back(tumbling, tmp_path):
    """A 5-marker constellation on the tumbling spheroid, written as C3D (NWU, mm) with 0.5 mm
    seeded noise and one marker lost for a second: the Kabsch poses are within the noise
    (position < 1 mm, attitude < 2e-3 rad: 0.5 mm over a 1.5 m constellation, with margin)."""
    from scipy.spatial.transform import Rotation

    from airshipsim.io.c3d import MarkerSet, read_c3d, write_c3d_markers

    body = np.array([[2.0, 0, 0], [-2.0, 0, 0], [0, 1.2, 0], [0, -1.2, 0.3], [0.5, 0, -1.2]])
    R = Rotation.from_euler(
        "ZYX", np.column_stack([tumbling["psi"], tumbling["theta"], tumbling["phi"]])
    ).as_matrix()
    p = np.column_stack([tumbling["north"], tumbling["east"], tumbling["down"]])
    markers = p[:, None, :] + np.einsum("fij,kj->fki", R, body)
    rng = np.random.default_rng(7)
    markers = markers + rng.normal(0.0, 0.5e-3, markers.shape)
    markers[300:400, 2] = np.nan  # marker "c" occluded for a second
    labels = ("a", "b", "c", "d", "e")
    write_c3d_markers(tmp_path / "flight.c3d", labels, markers, rate=100.0, frame="nwu")
    record = read_c3d(tmp_path / "flight.c3d", MarkerSet(labels, body), frame="nwu")
    assert len(record.data) == len(tumbling.time)
    np.testing.assert_allclose(record.time, tumbling.time, atol=1e-9)
    for c in ("north", "east", "down"):
        np.testing.assert_allclose(record[c], tumbling[c], atol=1e-3, err_msg=c)
    for c in ("phi", "theta"):
        np.testing.assert_allclose(record[c], tumbling[c], atol=2e-3, err_msg=c)
    dpsi = np.angle(np.exp(1j * (record["psi"] - tumbling["psi"])))
    assert np.abs(dpsi).max() < 2e-3
    markers[500:510, :3] = np.nan  # three lost: those frames cannot be fitted
    write_c3d_markers(tmp_path / "gap.c3d", labels, markers, rate=100.0, frame="nwu")
    with pytest.warns(UserWarning, match="dropped 10 of 1001 frames"):
        gap = read_c3d(tmp_path / "gap.c3d", MarkerSet(labels, body), frame="nwu")
    assert len(gap.data) == 991
    with pytest.raises(ValueError, match=r"markers \['z'\] are not in the file"):
        read_c3d(tmp_path / "gap.c3d", MarkerSet(("a", "b", "z"), body[:3]), frame="nwu")


def test_resample_interpolates_wraps_and_holds_inputs():
    """Linear in position (exact for a line), heading across +-pi without a 2 pi jump, inputs
    held from the sample before."""
    from airshipsim.io.records import FlightRecord, resample

    t = np.array([0.0, 0.3, 1.0, 1.2, 2.0])
    data = pd.DataFrame(
        {
            "time": t,
            "north": 2.0 * t + 1.0,
            "psi": np.angle(np.exp(1j * (3.0 + 0.5 * t))),  # passes pi at t = 0.28 s
            "input_thrust_left": [0.0, 1.0, 2.0, 3.0, 4.0],
        }
    )
    out = resample(FlightRecord("r", data), 0.1)
    grid = np.arange(21) * 0.1
    np.testing.assert_allclose(out.time, grid, atol=1e-12)
    np.testing.assert_allclose(out["north"], 2.0 * grid + 1.0, atol=1e-12)
    np.testing.assert_allclose(np.unwrap(out["psi"]), 3.0 + 0.5 * grid, atol=1e-12)
    assert np.all(np.abs(out["psi"]) <= np.pi)
    np.testing.assert_array_equal(
        out["input_thrust_left"][[0, 2, 3, 9, 10, 12, 20]], [0, 0, 1, 1, 2, 3, 4]
    )
    with pytest.raises(ValueError, match="dt must be > 0"):
        resample(FlightRecord("r", data), 0.0)
