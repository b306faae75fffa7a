"""Parameter estimation by output error (analysis/estimation.py)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from airshipsim.analysis.estimation import Parameter, fit, get_path, grid_search, set_path
from airshipsim.io.records import FlightRecord

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

PLANAR = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
)
CD = "aerodynamics[0].parameters.drag_coefficient"
CNR = "aerodynamics[0].parameters.yaw_damping_coefficient"
NOISE = {"north": 0.002, "east": 0.002, "psi": 0.01}  # [m, m, rad]


def _record(spec, seed, inputs=None, duration=6.0, spin=1.5):
    """Seed 000's push-and-spin: 0.77 m/s and 1.5 rad/s, sampled at 20 Hz with seeded noise."""
    init = asim.InitialState(velocity_b=(0.77, 0.0, 0.0), rates_b=(0.0, 0.0, spin))
    model = asim.build_model(spec)
    traj = asim.simulate(
        model, duration, 0.01, initial=init, env=PLANAR, save_every=5, inputs=inputs
    )
    rng = np.random.default_rng(seed)
    df = pd.DataFrame({"time": traj.time})
    for c in ("north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"):
        noise = rng.normal(0.0, NOISE[c], len(df)) if c in NOISE else np.zeros(len(df))
        noise[0] = 0.0  # the replay starts from the first sample: a known initial state
        df[c] = traj[c] + noise
    for i, name in enumerate(model.input_names):
        df[f"input_{name}"] = traj.inputs[:, i]
    return FlightRecord(f"synthetic-{seed}", df)


def test_paths_get_and_set():
    spec = asim.load_vehicle("micro_sphere")
    assert get_path(spec, CD) == 0.125
    changed = set_path(spec, "thrusters[1].max_thrust", 0.05)
    assert changed.thrusters[1].max_thrust == 0.05 and spec.thrusters[1].max_thrust == 0.045
    assert get_path(set_path(spec, CNR, 0.2), CNR) == 0.2
    with pytest.raises(ValueError, match="no 'drag' in"):
        get_path(spec, "aerodynamics[0].drag")
    with pytest.raises(ValueError, match="bad parameter path"):
        get_path(spec, "thrusters[x]")


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_drag_and_yaw_damping_are_recovered_within_their_intervals(seed):
    """Truth C_D = 0.125, C_nr = 0.023 (seed 000); start 0.3 and 0.1. The 95 % intervals from
    s^2 (J^T J)^-1 contain the truth (three seeded records; the coverage over many records is
    the statistical test still to come)."""
    spec = asim.load_vehicle("micro_sphere")
    record = _record(spec, seed)
    pars = [Parameter(CD, 0.01, 1.0, start=0.3), Parameter(CNR, 0.001, 0.5, start=0.1)]
    result = fit(spec, record, pars, env=PLANAR, channels=tuple(NOISE), sigma=NOISE, substeps=5)
    assert result.success
    lo, hi = result.interval.T
    assert np.all((lo <= [0.125, 0.023]) & ([0.125, 0.023] <= hi)), result.as_dict()
    # sigma is the true noise: the reduced chi-square is about 1 (n = 363 residuals)
    assert 0.7 < result.cost / (result.n_residuals - 2) < 1.4


def test_grid_search_finds_the_grid_point_nearest_the_truth():
    spec = asim.load_vehicle("micro_sphere")
    record = _record(spec, 4)
    pars = [Parameter(CD), Parameter(CNR)]
    best, cost = grid_search(
        spec, record, pars, [np.arange(0.10, 0.151, 0.005), np.arange(0.015, 0.0301, 0.0025)],
        env=PLANAR, channels=tuple(NOISE), sigma=NOISE, substeps=5,
    )  # fmt: skip
    np.testing.assert_allclose(best, [0.125, 0.0225], atol=1e-12)  # 0.023 lies nearest 0.0225
    assert cost.shape == (11, 7) and np.argmin(cost) == np.ravel_multi_index((5, 3), cost.shape)


def test_parameters_the_data_cannot_separate_are_reported():
    """Both thrusters at their limit in a straight run, only the distance along it measured:
    it sees the sum of the limits (their difference only in second order, through the yaw)."""
    spec = asim.load_vehicle("micro_sphere")
    record = _record(spec, 5, inputs=np.array([1.0, 1.0]), duration=4.0, spin=0.0)
    pars = [
        Parameter("thrusters[0].max_thrust", 0.01, 0.1),
        Parameter("thrusters[1].max_thrust", 0.01, 0.1),
    ]
    with pytest.warns(UserWarning, match="correlated"):
        result = fit(spec, record, pars, env=PLANAR, channels=("north",), sigma=NOISE, substeps=5)
    assert any("hardly separate" in w for w in result.warnings)


def test_seed000_push_test_from_its_video_data():
    """docs/papers 000.1 Drag.m: 21 marker times, initial speed from the quadratic fit
    (0.774 m/s, 000.3 R0-3). The least-squares C_D is 0.136 with a 95 % interval of about
    0.105-0.167 that contains the paper's 0.125; at 0.125 the model overshoots the last
    marker by 2.8 cm (R0-3: 1.552 m against 1.524 m), which is why the data prefer more drag.
    The grid search at 0.005 steps agrees with the gradient fit to its step."""
    from airshipsim.papers.cases.seed000_calibration import PLANAR as planar
    from airshipsim.papers.cases.seed000_calibration import fit_push, push_record

    record = push_record()
    np.testing.assert_allclose(record["u"][0], 0.7741, atol=1e-4)
    result = fit_push()
    lo, hi = result.interval[0]
    assert lo < 0.125 < hi
    assert abs(result.estimate[0] - 0.125) < 0.015
    best, _ = grid_search(
        asim.load_vehicle("micro_sphere"), record, [Parameter(CD)], [np.arange(0.10, 0.16, 0.005)],
        env=planar(), channels=("north",), dt=0.01,
    )  # fmt: skip
    assert abs(best[0] - result.estimate[0]) <= 0.0025 + 1e-12


def test_seed000_spin_test_gives_t_max_and_c_nr_and_rejects_0_23():
    """Rotation.m's video (9 quarter turns, thruster on for 7.94 s): T_max = 0.041 N (95 %
    0.036-0.045: contains the paper's 0.045) and C_nr = 0.019 (95 % about 0.015-0.023: near
    docs/papers 000.3 R0-2's grid optimum 0.020, far from the printed 0.23). With C_nr = 0.23
    the damping stops the spin: the cost is hundreds of times larger (R0-2: 219 vs 0.75)."""
    from airshipsim.papers.cases.seed000_calibration import PLANAR as planar
    from airshipsim.papers.cases.seed000_calibration import fit_spin, spin_record

    result = fit_spin()
    (t_lo, t_hi), (c_lo, c_hi) = result.interval
    assert t_lo < 0.045 < t_hi and 0.035 < result.estimate[0] < 0.05
    assert c_lo < 0.020 < c_hi and 0.015 < result.estimate[1] < 0.025
    pars = [Parameter("thrusters[0].max_thrust"), Parameter(CNR)]
    _, cost = grid_search(
        asim.load_vehicle("micro_sphere"), spin_record(), pars, [[0.045], [0.023, 0.23]],
        env=planar(), channels=("psi",), dt=0.01,
    )  # fmt: skip
    assert cost[0, 1] > 100 * cost[0, 0]
    # R0-2's costs, 0.75 and 219, to their printed digits (219: half a unit is 0.23 %; 0.5 %
    # allows the port's Euler steps against RK4 here)
    assert cost[0, 0] == pytest.approx(0.75, abs=0.005)
    assert cost[0, 1] == pytest.approx(219.0, rel=5e-3)


def test_a_parameter_that_changes_nothing_is_named():
    """No thrust in the record (inputs 0): T_max has no effect, its Jacobian column is zero."""
    spec = asim.load_vehicle("micro_sphere")
    record = _record(spec, 6, duration=3.0)
    pars = [Parameter(CD, 0.01, 1.0, start=0.2), Parameter("thrusters[0].max_thrust", 0.01, 0.1)]
    with pytest.warns(UserWarning, match="thrusters.0..max_thrust does not change the compared"):
        result = fit(spec, record, pars, env=PLANAR, channels=tuple(NOISE), sigma=NOISE, substeps=5)
    assert not any(CD in w and "does not change" in w for w in result.warnings)
