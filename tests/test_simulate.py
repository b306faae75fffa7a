"""simulate, simulate_batch, integrate: inputs, controllers, batches, gradients, status, export."""

import warnings

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd
import pytest

import airshipsim as asim
from vehicles import vehicle

INIT = asim.InitialState(position_n=[0, 0, -100.0], euler=[0.0, 0.15, 0.0], velocity_b=[1.0, 0, 0])


def _push(t, x, u):
    """A wrench driven by the inputs: u[0] is a body-x force [N], u[1] a yaw moment [N m]."""
    return jnp.array([u[0], 0.0, 0.0, 0.0, 0.0, u[1]])


@pytest.fixture(scope="module")
def pushed():
    # CG at the centre of volume and isotropic translational added mass (no Munk moment),
    # so a push at the origin does not pitch the vehicle.
    spec = vehicle(cg=(0.0, 0.0, 0.0), M_A=np.diag([5.0, 5.0, 5.0, 0.0, 5.0, 5.0]))
    return asim.build_model(
        spec,
        extra_forces=[asim.ExternalWrench(_push, name="push")],
        input_names=("thrust", "yaw_moment"),
    )


@pytest.mark.slow
def test_input_schedule_is_zero_order_hold(pushed):
    schedule = asim.InputSchedule([0.0, 1.0, 2.5], [[0.0, 0.0], [5.0, 0.0], [0.0, 1.0]])
    traj = asim.simulate(pushed, 4.0, 0.01, initial=INIT, inputs=schedule)
    thrust = traj["input_thrust"]
    assert np.all(thrust[traj.time < 1.0 - 1e-9] == 0.0)
    assert np.all(thrust[(traj.time > 1.0 - 1e-9) & (traj.time < 2.5 - 1e-9)] == 5.0)
    assert np.all(traj["input_yaw_moment"][traj.time > 2.5 - 1e-9] == 1.0)
    np.testing.assert_allclose(traj["push_X"], thrust)
    # With the force on for exactly 1.5 s the surge momentum gained is 7.5 N s (impulse).
    still = asim.simulate(pushed, 4.0, 0.01, initial=INIT)
    assert traj["north"][-1] > still["north"][-1]


@pytest.mark.slow
def test_saved_samples_are_the_step_by_step_states(pushed):
    """The loop writes samples in packs (``integrators._saves_per_pack``: 4 states of 13 per
    outer iteration) and the rest one by one: 23 steps are 5 packs and 3 single saves. Each
    sample must be the state after exactly its number of steps, with the input held over
    that step, as a plain Python loop over ``rk4_step`` gives it (the same arithmetic in
    another compilation: 1e-12 relative, rounding only)."""
    from airshipsim.core.integrators import normalize_quaternion, rk4_step

    schedule = asim.InputSchedule([0.0, 0.05, 0.13], [[0.0, 0.0], [5.0, 0.0], [0.0, 1.0]])
    traj = asim.simulate(pushed, 0.23, 0.01, initial=INIT, inputs=schedule)
    assert len(traj) == 24
    step = jax.jit(
        lambda t, x, u: normalize_quaternion(
            rk4_step(t, x, u, 0.01, pushed, asim.Environment())[0], pushed
        )
    )
    x = INIT.to_state(pushed)
    for k in range(23):
        u = schedule(0.01 * k)
        np.testing.assert_array_equal(traj.inputs[k], u)
        x = step(0.01 * k, x, u)
        np.testing.assert_allclose(traj.states[k + 1], x, rtol=1e-12, atol=1e-14)
    every3 = asim.simulate(pushed, 0.24, 0.01, initial=INIT, inputs=schedule, save_every=3)
    full = asim.simulate(pushed, 0.24, 0.01, initial=INIT, inputs=schedule)
    np.testing.assert_allclose(every3.states, full.states[::3], rtol=1e-12, atol=1e-14)


def test_input_shape_errors(pushed):
    with pytest.raises(ValueError, match="2 inputs"):
        asim.simulate(pushed, 1.0, 0.01, inputs=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        asim.InputSchedule([0.0, 0.0], [[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(ValueError, match="whole number of steps"):
        asim.simulate(pushed, 1.005, 0.01)
    with pytest.raises(ValueError, match="method"):
        asim.simulate(pushed, 1.0, 0.01, method="euler-ish")
    with pytest.raises(ValueError, match="duration"):
        asim.simulate(pushed, -1.0, 0.01)


class SurgeHold(asim.Controller):
    """P controller on surge speed with a sample counter as its own state."""

    gain: float
    target: float

    def init(self, x0):
        return jnp.asarray(0)

    def step(self, state, t, x):
        thrust = self.gain * (self.target - x[7])
        return state + 1, jnp.array([thrust, 0.0])


@pytest.mark.slow
def test_controller_runs_at_its_own_rate_and_owns_its_state(pushed):
    ctrl = SurgeHold(dt=0.1, gain=30.0, target=2.0)
    level = asim.InitialState(position_n=[0, 0, 0.0], velocity_b=[1.0, 0, 0])  # neutral at h = 0
    traj = asim.simulate(pushed, 30.0, 0.01, initial=level, controller=ctrl)
    thrust = traj["input_thrust"]
    # Held for 10 steps: the input changes only at multiples of 0.1 s.
    changes = traj.time[1:][np.diff(thrust) != 0]
    np.testing.assert_allclose(np.round(changes / 0.1) * 0.1, changes, atol=1e-9)
    # No drag: the P loop on an integrating plant settles on the target (time constant
    # (m + m11) / gain = 0.5 s, so after 30 s the error is below 1e-6 m/s).
    assert traj["u"][-1] == pytest.approx(2.0, abs=1e-6)
    with pytest.raises(ValueError, match="multiple"):
        asim.simulate(pushed, 1.0, 0.01, controller=SurgeHold(dt=0.015, gain=1.0, target=1.0))


@pytest.mark.slow
def test_vmapped_batch_equals_the_loop_of_single_runs(spheroid_model, rng):
    inits = [
        asim.InitialState(
            position_n=[0, 0, -100.0],
            euler=list(rng.normal(scale=0.1, size=3)),
            velocity_b=list(rng.normal(size=3)),
        )
        for _ in range(4)
    ]
    batch = asim.simulate_batch(spheroid_model, 5.0, 0.01, initial=inits)
    # Chunks of 3 with a remainder of 1 give the same members as one vmap.
    chunked = asim.simulate_batch(spheroid_model, 5.0, 0.01, initial=inits, chunk_size=3)
    np.testing.assert_allclose(chunked.states, batch.states, rtol=0, atol=1e-12)
    for i, init in enumerate(inits):
        single = asim.simulate(spheroid_model, 5.0, 0.01, initial=init)
        np.testing.assert_allclose(batch.states[i], single.states, rtol=0, atol=1e-12)
    # Parameter batch: three masses, one initial state.
    models = [spheroid_model.replace(mass=spheroid_model.mass * f) for f in (0.9, 1.0, 1.1)]
    pbatch = asim.simulate_batch(models, 5.0, 0.01, initial=inits[0])
    for i, model in enumerate(models):
        single = asim.simulate(model, 5.0, 0.01, initial=inits[0])
        np.testing.assert_allclose(pbatch.states[i], single.states, rtol=0, atol=1e-12)
        assert pbatch[i]["down"][-1] == pytest.approx(single["down"][-1], abs=1e-12)
    assert pbatch.states[2, -1, 2] > pbatch.states[0, -1, 2]  # heavier sinks (down grows)


@pytest.mark.slow
def test_gradient_of_final_position_with_respect_to_mass(spheroid_model):
    x0 = INIT.to_state(spheroid_model)

    def final_down(mass):
        model = spheroid_model.replace(mass=mass)
        xs, _, _ = asim.integrate(model, x0, 500, 0.01)
        return xs[-1, 2]

    m0 = spheroid_model.mass
    grad = jax.jit(jax.grad(final_down))(m0)
    h = 1e-4  # central difference, truncation O(h^2) ~ 1e-8 relative
    fd = (final_down(m0 + h) - final_down(m0 - h)) / (2 * h)
    assert float(grad) == pytest.approx(float(fd), rel=1e-6)
    assert float(grad) > 0  # heavier -> further down


@pytest.mark.slow
def test_jit_and_vmap_through_integrate(spheroid_model):
    x0 = jnp.stack([INIT.to_state(spheroid_model)] * 3).at[:, 8].set(jnp.array([0.0, 0.1, 0.2]))
    run = eqx.filter_jit(jax.vmap(lambda x: asim.integrate(spheroid_model, x, 100, 0.01)[0][-1]))
    out = run(x0)
    for i in range(3):
        xs, _, fail = asim.integrate(spheroid_model, x0[i], 100, 0.01)
        np.testing.assert_allclose(out[i], xs[-1], atol=1e-13)
        assert int(fail) == -1


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rk4", "ab2"])
def test_divergence_stops_with_a_status_naming_time_and_state(method):
    def runaway(t, x, u):
        return jnp.array([0.0, 0.0, 0.0, 0.0, 0.0, 5000.0 * x[12] ** 3 + 100.0])

    model = asim.build_model("spheroid", extra_forces=[asim.ExternalWrench(runaway)])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        traj = asim.simulate(model, 60.0, 0.01, initial=INIT, method=method)
    assert not traj.status.ok
    assert traj.status.failed_state == "r"
    assert "diverged" in traj.status.message and "'r'" in traj.status.message
    assert "t = " in traj.status.message
    assert traj.time[-1] <= traj.status.failed_time + 1e-9
    assert np.all(np.isfinite(traj.states))
    assert any(issubclass(w.category, asim.SimulationDivergedWarning) for w in caught)

    # Saving every 10th state locates the divergence to its block of 10 steps.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sparse = asim.simulate(model, 60.0, 0.01, initial=INIT, save_every=10, method=method)
    t_exact, t_block = traj.status.failed_time, sparse.status.failed_time
    assert t_block - 10 * 0.01 < t_exact + 1e-9 <= t_block + 2e-9
    assert sparse.status.failed_state == "r" and np.all(np.isfinite(sparse.states))

    # In a batch only the member that diverged gets a failed status.
    def cubic(t, x, u):
        return jnp.array([0.0, 0.0, 0.0, 0.0, 0.0, 5000.0 * x[12] ** 3])

    cubic_model = asim.build_model("spheroid", extra_forces=[asim.ExternalWrench(cubic)])
    calm = asim.InitialState(position_n=[0, 0, 0.0])
    spun = asim.InitialState(position_n=[0, 0, 0.0], rates_b=[0.0, 0.0, 0.5])
    batch = asim.simulate_batch(cubic_model, 10.0, 0.01, initial=[calm, spun], method=method)
    assert batch.statuses[0].ok
    assert not batch.statuses[1].ok and batch.statuses[1].failed_state == "r"
    with pytest.raises(ValueError, match="same structure"):
        asim.stack_models([cubic_model, asim.build_model("spheroid")])


@pytest.mark.slow
def test_channels_and_atomic_exports(spheroid_model, tmp_path):
    traj = asim.simulate(spheroid_model, 2.0, 0.01, initial=INIT, save_every=10)
    assert len(traj) == 21
    np.testing.assert_allclose(traj["altitude"], -traj["down"])
    for name in (
        "north",
        "east",
        "phi",
        "theta",
        "psi",
        "u",
        "p",
        "airspeed",
        "alpha",
        "beta",
        "gravity_Z",
        "buoyancy_M",
        "coriolis_added_mass_M",
    ):
        assert name in traj.names
    # Weight [N] in body z at pitch theta is m g cos(theta).
    np.testing.assert_allclose(
        traj["gravity_Z"],
        float(spheroid_model.mass) * 9.80665 * np.cos(traj["theta"]) * np.cos(traj["phi"]),
        rtol=1e-12,
    )
    df = traj.to_dataframe()
    assert list(df.columns[:4]) == ["time", "north", "east", "down"]
    csv = traj.to_csv(tmp_path / "run.csv")
    parquet = traj.to_parquet(tmp_path / "run.parquet")
    with_units = df.set_axis([f"{c} [{traj.units[c]}]" for c in df.columns], axis=1)
    pd.testing.assert_frame_equal(pd.read_csv(csv), with_units, check_dtype=False, rtol=1e-15)
    pd.testing.assert_frame_equal(pd.read_parquet(parquet), df)
    assert not list(tmp_path.glob(".*.tmp"))  # no temporary files left behind
    with pytest.raises(FileNotFoundError, match="does not exist"):
        traj.to_csv(tmp_path / "missing" / "run.csv")


@pytest.mark.slow
def test_compiled_model_gives_the_same_run_as_the_traced_one(spheroid_model):
    # compile_model only changes how XLA sees the numbers, not the arithmetic: 1e-12.
    traced = asim.simulate(spheroid_model, 2.0, 0.01, initial=INIT, compile_model=False)
    compiled = asim.simulate(spheroid_model, 2.0, 0.01, initial=INIT, compile_model=True)
    np.testing.assert_allclose(compiled.states, traced.states, rtol=0, atol=1e-12)


def test_atomic_outputs_have_the_permissions_of_an_ordinary_file(tmp_path):
    """A new output is ``0o666`` less the umask (as ``open`` would make it, not ``mkstemp``'s
    owner-only 0o600); a replaced file keeps its own permissions."""
    import os

    from airshipsim.atomic import write_bytes_atomic, write_text_atomic

    umask = os.umask(0o022)
    os.umask(umask)
    new = write_text_atomic(tmp_path / "report.html", "<html></html>")
    assert new.stat().st_mode & 0o777 == 0o666 & ~umask
    os.chmod(new, 0o640)
    write_bytes_atomic(new, b"again")
    assert new.stat().st_mode & 0o777 == 0o640 and new.read_bytes() == b"again"
    assert not list(tmp_path.glob(".*.tmp"))
