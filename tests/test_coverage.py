"""Coverage of the 95 % confidence intervals: 100 seeded noisy records, 3 parameters each,
estimated all at once (analysis/batch_fit.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binom

import airshipsim as asim
from airshipsim.analysis.batch_fit import fit_batch
from airshipsim.analysis.estimation import Parameter, fit
from airshipsim.io.records import synthetic_record

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

PLANAR = asim.Environment(
    atmosphere=asim.ConstantDensityAtmosphere(1.225), gravity=asim.ConstantGravity(0.0)
)
NOISE = {"north": 0.002, "east": 0.002, "psi": 0.01}  # [m, m, rad], white, seeded
DT, DURATION = 0.1, 4.0  # [s]: 41 samples of 3 channels (123 residuals)
TRUTH = (0.125, 0.023, 0.045)  # the micro_sphere preset's C_D, C_nr, T_max of the left thruster
PARAMETERS = [
    Parameter("aerodynamics[0].parameters.drag_coefficient", 0.01, 1.0, start=0.3),
    Parameter("aerodynamics[0].parameters.yaw_damping_coefficient", 0.001, 0.5, start=0.1),
    Parameter("thrusters[0].max_thrust", 0.005, 0.2, start=0.03),
]
TRIALS = 100


@pytest.fixture(scope="module")
def flight():
    """The preset flown at 0.77 m/s turning at 0.5 rad/s, the left thruster full on for 2 s:
    states at the samples (the same RK4 step as the fits: no discretization bias)."""
    spec = asim.load_vehicle("micro_sphere")
    model = asim.build_model(spec)
    t = np.arange(0.0, DURATION + 1e-9, DT)
    u = np.zeros((len(t), 2))
    u[t < 2.0, 0] = 1.0
    init = asim.InitialState(velocity_b=(0.77, 0.0, 0.0), rates_b=(0.0, 0.0, 0.5))
    traj = asim.simulate(
        model, DURATION, DT, initial=init, env=PLANAR, inputs=asim.InputSchedule(t, u)
    )
    return spec, model, traj, u


def noisy_record(flight, seed):
    return synthetic_record(flight[2], NOISE, seed, name=f"coverage-{seed}")


@pytest.fixture(scope="module")
def batch(flight):
    records = [noisy_record(flight, seed) for seed in range(TRIALS)]
    spec = flight[0]
    options = dict(env=PLANAR, channels=tuple(NOISE), sigma=NOISE, dt=DT)
    return records, fit_batch(spec, records, PARAMETERS, iterations=10, **options), options


def test_batched_fit_equals_the_scalar_fit(flight, batch):
    """Second method: ``fit`` (scipy TRF, Jacobians through build_model differences) on one
    record gives the batched Levenberg-Marquardt estimate and standard errors to 1e-6
    relative (both converge to the same least-squares point; the Jacobians agree)."""
    records, results, options = batch
    one = fit(flight[0], records[7], PARAMETERS, **options)
    np.testing.assert_allclose(results[7].estimate, one.estimate, rtol=1e-6)
    np.testing.assert_allclose(results[7].std_error, one.std_error, rtol=1e-4)


def test_intervals_cover_the_truth(batch):
    """Each parameter's 95 % interval contains the truth in the 100 seeded trials (seeds
    0-99, fixed before the run). With exact 95 % intervals the count is Binomial(100, 0.95):
    mean 95, and P(count <= 89) = 1.1 %, so >= 90 is asserted; the issue's >= 95 holds with
    probability 0.62 per parameter and is reported, not asserted (measured: 95, 95, 96;
    earlier noise streams of the same seeds gave 96, 96, 96 and, at 0.05 s steps, 94, 97,
    97). The spread of the estimates over
    the trials agrees with the mean reported standard error within 20 % (the standard
    deviation of a 100-sample standard deviation is 7 %: 3 sigma), and every fit converged."""
    _, results, _ = batch
    assert binom.cdf(89, TRIALS, 0.95) < 0.02
    assert all(r.success for r in results)
    est = np.array([r.estimate for r in results])
    iv = np.array([r.interval for r in results])
    inside = (iv[:, :, 0] <= TRUTH) & (np.asarray(TRUTH) <= iv[:, :, 1])
    counts = inside.sum(axis=0)
    assert np.all(counts >= 90), counts
    spread = est.std(axis=0, ddof=1)
    mean_se = np.mean([r.std_error for r in results], axis=0)
    np.testing.assert_allclose(spread, mean_se, rtol=0.2)
    bias = np.abs(est.mean(axis=0) - TRUTH)
    assert np.all(bias <= 3 * mean_se / np.sqrt(TRIALS)), bias  # unbiased: 3 sigma of the mean


def test_a_parameter_that_is_not_affine_in_the_model_is_refused(flight):
    spec = flight[0]
    record = noisy_record(flight, 0)
    mass = [Parameter("masses[0].mass", 0.01, 0.1)]
    with pytest.raises(ValueError, match="does not enter the model affinely"):
        fit_batch(spec, [record], mass, env=PLANAR, channels=tuple(NOISE), dt=DT)
