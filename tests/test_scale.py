"""Monte Carlo sweeps (airshipsim.scale): draws, backends, files, resume, statistics.

Independent answers: per-run results of the local backend against a real
``dask.distributed.LocalCluster`` (bitwise), against a run that was killed or interrupted
(bitwise), and a Monte Carlo mean against its closed form (within 3 standard errors).
"""

import dataclasses
import os

import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from airshipsim import scale as sc
from airshipsim.scale.scenario import ChunkInputs
from vehicles import vehicle

pytestmark = pytest.mark.slow  # compiles large programs: make test, not test-fast

TRIM_U = (0.0, 0.091, 0.0, -0.091, 5.43, 5.43)  # UETT near-trim inputs at 8.3 m/s (seed002)


def uett_sweep(runs=10_000, chunk_size=2000, **kwargs):
    """Short (2 s at dt 0.1) dispersed UETT runs in one turbulence field: speed, heading
    (the field varies along north: each heading sees it differently) and thrust."""
    scenario = sc.Scenario(
        "uett",
        duration=2.0,
        dt=0.1,
        initial=asim.InitialState(position_n=(0.0, 0.0, -67.0), velocity_b=(8.3, 0.0, 0.0)),
        inputs=TRIM_U,
        environment=sc.EnvironmentSetup(
            density=1.225, gravity=9.8, turbulence=sc.TurbulenceSetup(seed=3)
        ),
    )
    plan = sc.RunPlan(
        dispersions=(
            sc.Dispersion("initial.velocity_b[0]", sc.Normal(8.3, 0.3)),
            sc.Dispersion("inputs[4]", sc.Uniform(4.5, 6.5)),
            sc.Dispersion("initial.euler[2]", sc.Uniform(-np.pi, np.pi)),
        ),
        runs=runs,
        seed=2026,
    )
    metrics = (
        sc.parse_metric("final:altitude"),
        sc.parse_metric("max_abs:phi"),
        sc.parse_metric("mean:u"),
        sc.Metric("path_length", function=_path_length),
    )
    return sc.Sweep(scenario, plan, metrics, chunk_size=chunk_size, **kwargs)


def _path_length(time, ch):
    """A user metric: horizontal distance flown [m]."""
    import jax.numpy as jnp

    return jnp.sum(jnp.hypot(jnp.diff(ch["north"]), jnp.diff(ch["east"])))


def assert_same_runs(a, b):
    """Bitwise equality of two result tables (same runs, same columns, same bits)."""
    assert list(a.columns) == list(b.columns)
    assert np.array_equal(a["run"], b["run"])
    for c in a.columns:
        x, y = np.asarray(a[c]), np.asarray(b[c])
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), c


@pytest.fixture(scope="module")
def local_10k(tmp_path_factory):
    sweep = uett_sweep()
    result = sc.run_sweep(sweep, tmp_path_factory.mktemp("local"))
    assert result.ok and len(result.table) == 10_000 and result.table["ok"].all()
    return sweep, result


def test_draws_depend_only_on_seed_and_run_index():
    plan = uett_sweep().plan
    whole = plan.values(range(50))
    part = plan.values([17, 3])
    for path in plan.paths:
        assert part[path] == [whole[path][17], whole[path][3]]
    other = sc.RunPlan(plan.dispersions, runs=plan.runs, seed=plan.seed + 1).values([3])
    assert other[plan.paths[0]] != [whole[plan.paths[0]][3]]


def test_vectorized_initial_states_match_to_state():
    sweep = uett_sweep(runs=5)
    values = sweep.plan.values(range(5))
    values["initial.euler[0]"] = [0.1, -0.2, 0.3, 0.0, 1.0]
    chunk = ChunkInputs(sweep.scenario, values, 5)
    model = sweep.scenario.nominal_model()
    for k in range(5):
        initial = asim.InitialState(
            position_n=(0.0, 0.0, -67.0),
            euler=(values["initial.euler[0]"][k], 0.0, values["initial.euler[2]"][k]),
            velocity_b=(values["initial.velocity_b[0]"][k], 0.0, 0.0),
        )  # tolerance: 1 ulp-level differences of vectorized cos/sin
        np.testing.assert_allclose(chunk.x0[k], initial.to_state(model), rtol=0, atol=1e-15)


def test_dispersed_vehicles_take_their_own_extra_states():
    """Dispersed MC500 fuel mass: each run's x0 is the base initial state of its own model
    (the fuel state starts at the drawn mass), as ``to_state`` gives it run by run."""
    scenario = sc.Scenario(
        "mc500", duration=0.2, dt=0.1,
        initial=asim.InitialState(position_n=(0.0, 0.0, -100.0), velocity_b=(5.0, 0.0, 0.0)),
    )  # fmt: skip
    values = {"vehicle.tanks[0].mass": [20.0, 30.0, 41.5]}
    chunk = ChunkInputs(scenario, values, 3)
    for k, fuel in enumerate(values["vehicle.tanks[0].mass"]):
        spec = sc.scenario.set_path(scenario.vehicle, "tanks[0].mass", fuel)
        expected = np.asarray(scenario.initial.to_state(asim.build_model(spec)))
        np.testing.assert_array_equal(chunk.x0[k], expected)
        assert chunk.x0[k][13] == fuel


def test_dask_local_cluster_gives_bitwise_identical_runs(local_10k, tmp_path):
    import dask.distributed as distributed  # a dev dependency: fail, never skip

    sweep, local = local_10k
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = sc.run_sweep(sweep, tmp_path / "client", backend=client)
        small = uett_sweep(runs=300, chunk_size=100)  # by scheduler address, own client
        by_address = sc.run_sweep(small, tmp_path / "address", cluster.scheduler_address)
    assert by_address.ok
    assert_same_runs(local.table.iloc[:300].reset_index(drop=True), by_address.table)
    assert remote.ok and remote.completed == list(range(sweep.n_chunks))
    assert_same_runs(local.table, remote.table)
    pd.testing.assert_frame_equal(local.statistics, remote.statistics, check_exact=True)


def test_chunk_size_does_not_change_results(local_10k, tmp_path):
    sweep, local = local_10k
    small = uett_sweep(runs=300, chunk_size=70)
    result = sc.run_sweep(small, tmp_path)
    assert small.n_chunks == 5
    expected = local.table.iloc[:300].reset_index(drop=True)
    assert_same_runs(expected, result.table)


def mixed_sweep():
    """Vehicle, wind and turbulence dispersions (per-run models and environments)."""
    base = uett_sweep(runs=1)
    plan = sc.RunPlan(
        dispersions=(
            sc.Dispersion("vehicle.aerodynamics[0].cd_hull_cross", sc.Uniform(0.4, 0.6)),
            sc.Dispersion("environment.wind[1]", sc.Normal(0.0, 1.0)),
            sc.Dispersion("environment.turbulence.seed", sc.Choice((1, 2, 3))),
            sc.Dispersion("environment.turbulence.offset", sc.Uniform(0.0, 1500.0)),
        ),
        runs=120,
        seed=5,
    )
    return sc.Sweep(base.scenario, plan, base.metrics, chunk_size=20, vmap_size=20)


@pytest.fixture
def shared_compilation_cache(tmp_path, monkeypatch):
    """Worker processes load the kernels this process compiled (JAX's persistent cache)."""
    import jax

    cache = tmp_path / "jax-cache"
    monkeypatch.setenv("JAX_COMPILATION_CACHE_DIR", str(cache))
    monkeypatch.setenv("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0")
    old = (
        jax.config.jax_compilation_cache_dir,
        jax.config.jax_persistent_cache_min_compile_time_secs,
    )
    jax.config.update("jax_compilation_cache_dir", str(cache))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    yield
    jax.config.update("jax_compilation_cache_dir", old[0])
    jax.config.update("jax_persistent_cache_min_compile_time_secs", old[1])


def test_killing_a_worker_loses_no_result(tmp_path, shared_compilation_cache):
    """Worker processes; one is killed (SIGKILL) after two chunks are written."""
    import signal

    import dask.distributed as distributed  # a dev dependency: fail, never skip

    sweep = mixed_sweep()
    local = sc.run_sweep(sweep, tmp_path / "local")
    state = {"killed": None}
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):

        def kill_one(done, total):
            if done >= 40 and state["killed"] is None:
                victim = sorted(client.scheduler_info()["workers"])[0]
                state["killed"] = client.run(os.getpid, workers=[victim])[victim]
                os.kill(state["killed"], signal.SIGKILL)

        result = sc.run_sweep(sweep, tmp_path / "dask", backend=client, progress=kill_one)
    assert state["killed"] is not None
    assert result.ok and len(result.table) == 120 and result.table["run"].is_unique
    assert_same_runs(local.table, result.table)


class _Interrupt(Exception):
    pass


def test_resume_after_interrupt_has_no_duplicates(local_10k, tmp_path):
    _, local = local_10k
    sweep = uett_sweep(runs=500, chunk_size=100)

    def stop_after_two(done, total):
        if done >= 200:
            raise _Interrupt

    with pytest.raises(_Interrupt):
        sc.run_sweep(sweep, tmp_path, progress=stop_after_two)
    assert len(list(tmp_path.glob("chunk-*.parquet"))) == 2
    result = sc.run_sweep(sweep, tmp_path)
    assert result.resumed == [0, 1] and result.completed == [2, 3, 4]
    assert result.table["run"].is_unique and len(result.table) == 500
    assert_same_runs(local.table.iloc[:500].reset_index(drop=True), result.table)
    with pytest.raises(ValueError, match="another sweep"):
        sc.run_sweep(uett_sweep(runs=400, chunk_size=100), tmp_path)


class _Flaky(sc.LocalBackend):
    """Fails chunk 1 on its first ``failures`` tries."""

    def __init__(self, failures):
        super().__init__()
        self.failures = failures

    def map(self, sweep, chunks):
        for k, result in super().map(sweep, chunks):
            if k == 1 and self.failures > 0:
                self.failures -= 1
                yield k, RuntimeError("worker lost")
            else:
                yield k, result


def test_failed_chunks_are_retried_and_reported(tmp_path):
    sweep = uett_sweep(runs=300, chunk_size=100)
    retried = sc.run_sweep(sweep, tmp_path / "a", backend=_Flaky(1), retries=2)
    assert retried.ok and retried.retried == 1 and len(retried.table) == 300
    broken = sc.run_sweep(sweep, tmp_path / "b", backend=_Flaky(5), retries=1)
    assert broken.failed == {1: "RuntimeError: worker lost"} and len(broken.table) == 200
    again = sc.run_sweep(sweep, tmp_path / "b")
    assert again.completed == [1] and len(again.table) == 300
    assert_same_runs(retried.table, again.table)


def _apex(time, ch):
    return jnp_max(ch["altitude"]) - ch["altitude"][0]


def jnp_max(y):
    import jax.numpy as jnp

    return jnp.max(y)


def test_monte_carlo_mean_converges_to_closed_form(tmp_path):
    """A rigid body without envelope (no buoyancy, no aerodynamics) thrown up with
    w0 ~ U(-12, -8) m/s: apex height w0^2 / (2 g), mean (a^2 + a b + b^2) / (6 g)."""
    g, a, b = 9.80665, 8.0, 12.0
    scenario = sc.Scenario(
        vehicle(volume=0.0, origin="cg"),
        duration=1.5,
        dt=0.02,
        environment=sc.EnvironmentSetup(gravity=g),
    )
    plan = sc.RunPlan(
        (
            sc.Dispersion("initial.velocity_b[2]", sc.Uniform(-b, -a)),
            sc.Dispersion("vehicle.mass_properties.mass", sc.LogNormal(2.0, 0.25)),
        ),
        runs=400,
        seed=11,
    )
    metrics = (sc.Metric("apex", function=_apex),)
    result = sc.run_sweep(sc.Sweep(scenario, plan, metrics, chunk_size=200), tmp_path)
    stats = sc.statistics(result.table, ["apex", "vehicle.mass_properties.mass"])
    expected = (a * a + a * b + b * b) / (6.0 * g)
    # tolerance: 3 standard errors of the sample mean (the apex time w0/g is between samples
    # of 0.02 s: a bias below g (0.01 s)^2 / 2 = 5e-4 m, far inside 3 SE ~ 0.1 m)
    assert abs(stats.loc["apex", "mean"] - expected) < 3 * stats.loc["apex", "sem"]
    mass_mean = np.exp(2.0 + 0.25**2 / 2)  # lognormal mean exp(mu + sigma^2 / 2)
    mass = stats.loc["vehicle.mass_properties.mass"]
    assert abs(mass["mean"] - mass_mean) < 3 * mass["sem"]
    assert np.all(np.isfinite(result.table["apex"]))


def test_bad_paths_and_metrics_are_named():
    sweep = uett_sweep(runs=2)
    with pytest.raises(ValueError, match="must start with one of"):
        sc.Sweep(
            sweep.scenario, sc.RunPlan((sc.Dispersion("mass", sc.Normal(1, 0)),)), sweep.metrics
        )
    with pytest.raises(ValueError, match="no 'nope'"):
        sc.Sweep(
            sweep.scenario,
            sc.RunPlan((sc.Dispersion("vehicle.nope", sc.Normal(1, 0)),)),
            sweep.metrics,
        )
    with pytest.raises(ValueError, match="statistic"):
        sc.parse_metric("median:altitude")
    # a channel the runs do not have is refused before any run (not in every chunk)
    with pytest.raises(ValueError, match="metric 'final_eastt': no channel 'eastt'"):
        sc.Sweep(sweep.scenario, sweep.plan, (sc.parse_metric("final:eastt"),))


def test_a_vehicle_number_the_model_ignores_is_refused_and_one_it_uses_passes():
    """The UETT's [mass_properties] overrides the parts' masses, so its helium mass changes
    no model (a dispersion of it would be silently void); the total mass and a drag
    coefficient do change it."""
    scenario = uett_sweep(runs=2).scenario
    metrics = (sc.parse_metric("final:altitude"),)
    with pytest.raises(ValueError, match=r"gas_mass'.*same.*mass_properties\.mass"):
        sc.Sweep(
            scenario,
            sc.RunPlan((sc.Dispersion("vehicle.envelope.gas_mass", sc.Normal(3.87, 0.04)),)),
            metrics,
        )
    for path in (
        "vehicle.mass_properties.mass",
        "vehicle.aerodynamics[0].cd_hull_cross",
        "vehicle.mass_properties.cg[0]",
    ):  # fmt: skip  (cg[0] = -1: 1.01 x + 0.01 = x)
        sc.Sweep(scenario, sc.RunPlan((sc.Dispersion(path, sc.Normal(1.0, 0.1)),)), metrics)
    # a part mass under [mass_properties] must stay 0: no other value builds
    with pytest.raises(ValueError, match="'vehicle.gondola.mass': the vehicle refuses any other"):
        sc.Sweep(
            scenario,
            sc.RunPlan((sc.Dispersion("vehicle.gondola.mass", sc.Normal(0.1, 0.01)),)),
            metrics,
        )


def test_process_pool_gives_the_same_runs(tmp_path):
    scenario = sc.Scenario(
        "spheroid", duration=1.0, dt=0.1, initial=asim.InitialState(position_n=(0, 0, -100.0))
    )
    plan = sc.RunPlan((sc.Dispersion("initial.velocity_b[0]", sc.Uniform(1.0, 2.0)),), runs=300)
    sweep = sc.Sweep(scenario, plan, (sc.parse_metric("final:north"),), chunk_size=100)
    local = sc.run_sweep(sweep, tmp_path / "local")
    pool = sc.run_sweep(sweep, tmp_path / "pool", backend=sc.LocalBackend(processes=2))
    assert pool.ok and pool.completed == [0, 1, 2]
    assert_same_runs(local.table, pool.table)


CALM = sc.EnvironmentSetup(density=1.225, gravity=9.8)
LEVEL = sc.TrimSetup("level", airspeed=8.3, altitude=67.0)
HOLD = tuple(sc.parse_metric(m) for m in ("final:altitude", "min:altitude", "mean:u"))


def test_runs_start_from_their_own_trims(tmp_path):
    """Scenario.trim: each dispersed UETT flies level from its own trim (a trim is an
    equilibrium of the same right-hand side, so RK4 keeps it: altitude 67 m to 1e-6 m over
    5 s); from the nominal trim the same masses climb or sink. A grid over trim.airspeed
    flies each speed's own trim; a speed with no trim is a failed run at t = 0."""
    scenario = sc.Scenario("uett", duration=5.0, dt=0.05, environment=CALM, trim=LEVEL)
    masses = sc.RunPlan((sc.Dispersion("vehicle.mass_properties.mass", sc.Normal(27.94, 0.2)),),
                        runs=4, seed=1)  # fmt: skip
    own = sc.run_sweep(sc.Sweep(scenario, masses, HOLD), tmp_path / "own").table
    np.testing.assert_allclose(own["final_altitude"], 67.0, atol=1e-6)
    np.testing.assert_allclose(own["min_altitude"], 67.0, atol=1e-6)
    nominal_trim = asim.trim(scenario.nominal_model(), "level", airspeed=8.3, altitude=67.0,
                             env=scenario.steady_environment())  # fmt: skip
    nominal = sc.Scenario(
        "uett", duration=5.0, dt=0.05, environment=CALM,
        initial=nominal_trim.initial_state(scenario.nominal_model()), inputs=tuple(nominal_trim.u),
    )  # fmt: skip
    drift = sc.run_sweep(sc.Sweep(nominal, masses, HOLD), tmp_path / "nominal").table
    assert np.max(np.abs(drift["final_altitude"] - 67.0)) > 1e-2

    speeds = sc.RunPlan(grids=(sc.Grid("trim.airspeed", (6.0, 11.0, 60.0, 0.0)),))
    table = sc.run_sweep(sc.Sweep(scenario, speeds, HOLD), tmp_path / "speeds").table
    assert table["ok"].tolist() == [True, True, False, False]  # no trim; level needs V > 0
    assert table["fail_time"].iloc[2:].tolist() == [0.0, 0.0]
    for speed, mean_u in zip(table["trim.airspeed"][:2], table["mean_u"][:2], strict=True):
        op = asim.trim(scenario.nominal_model(), "level", airspeed=speed, altitude=67.0,
                       env=scenario.steady_environment())  # fmt: skip
        assert mean_u == pytest.approx(float(op.x[7]), abs=1e-6)  # u = V cos(alpha)


def test_trimmed_scenarios_refuse_what_the_trim_replaces():
    with pytest.raises(ValueError, match="a trim, or an initial state and inputs, not both"):
        sc.Scenario("uett", duration=1.0, trim=LEVEL, inputs=TRIM_U)
    with pytest.raises(ValueError, match="the nominal vehicle does not trim"):
        sc.Scenario("uett", duration=1.0, environment=CALM, trim=sc.TrimSetup(airspeed=60.0))
    scenario = sc.Scenario("uett", duration=1.0, dt=0.1, environment=CALM, trim=LEVEL)
    with pytest.raises(ValueError, match=r"inputs\[4\]: the runs start from their trims"):
        sc.Sweep(scenario, sc.RunPlan((sc.Dispersion("inputs[4]", sc.Normal(5, 1)),)), HOLD)
    with pytest.raises(ValueError, match="trim.turn_rate: a level trim takes no turn_rate"):
        sc.Sweep(scenario, sc.RunPlan(grids=(sc.Grid("trim.turn_rate", (0.0, 0.05)),)), HOLD)
    kinds = sc.Grid("trim.kind", ("level", "climb"))
    sc.Sweep(scenario, sc.RunPlan(grids=(kinds, sc.Grid("trim.gamma", (0.0, 0.05)))), HOLD)
    with pytest.raises(ValueError, match=r"trim.kind: \['loop'\] are not trim kinds"):
        sc.Sweep(scenario, sc.RunPlan(grids=(sc.Grid("trim.kind", ("level", "loop")),)), HOLD)
    with pytest.raises(ValueError, match="this scenario has no Scenario.trim"):
        sc.Sweep(uett_sweep(runs=2).scenario,
                 sc.RunPlan(grids=(sc.Grid("trim.airspeed", (6.0,)),)), HOLD)  # fmt: skip
    with pytest.raises(ValueError, match="TrimSetup.kind must be one of"):
        sc.TrimSetup("lvl")
    shorter = dataclasses.replace(scenario, duration=0.5)  # a trimmed scenario keeps inputs None
    assert shorter.inputs is None and shorter.trim == scenario.trim
    with pytest.raises(ValueError, match="level flight takes no gamma = 0.1"):
        sc.Scenario(
            "uett", duration=1.0, environment=CALM, trim=sc.TrimSetup(airspeed=8.3, gamma=0.1)
        )
