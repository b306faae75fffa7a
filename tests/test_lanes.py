"""airshipsim.lanes: ``lane_vmap`` against ``jax.vmap``, the reference it must reproduce.

Tolerances: ``lane_vmap`` evaluates the very same scalar operations as ``jax.vmap``; only
``dot_general`` and reductions are summed left to right here where XLA may pair the terms
differently, so results agree to rounding: 1e-12 relative on the right-hand sides (a few
ulp times the conditioning of sums of ~10 terms of mixed sign), exactly where no sum is
reordered.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from jax import lax

import airshipsim as asim
from airshipsim.lanes import lane_vmap

PRESETS = ["uett", "spheroid", "micro_sphere", "mc500", "rgblimp", "tri_turbofan"]


def _states(model, n, rng):
    """``n`` trimmed-neighbourhood states: the initial state with dispersed velocities,
    attitude and actuators (quaternion renormalized)."""
    x0 = np.asarray(asim.InitialState(velocity_b=(5.0, 0.0, 0.0)).to_state(model), dtype=float)
    X = np.tile(x0, (n, 1))
    X[:, 0:3] += rng.normal(0, 5, (n, 3)) - np.array([0.0, 0.0, 50.0])
    X[:, 3:7] += rng.normal(0, 0.1, (n, 4))
    X[:, 3:7] /= np.linalg.norm(X[:, 3:7], axis=1, keepdims=True)
    X[:, 7:13] += rng.normal(0, 0.5, (n, 6))
    X[:, 13:] += rng.normal(0, 0.1, (n, X.shape[1] - 13))
    return jnp.asarray(X)


def _inputs(model, n, rng):
    limits = asim.analysis.input_limits(model)
    lo = np.array([max(limits[k][0], -10.0) for k in model.input_names])
    hi = np.array([min(limits[k][1], 10.0) for k in model.input_names])
    return jnp.asarray(rng.uniform(lo, hi, (n, len(lo))))


def _close(a, b, rtol=1e-12):
    """Every entry to ``rtol`` of the largest value of the array: a component that is a
    near-cancelling sum (a sphere's moments) is rounded at the size of its terms."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and np.all(np.isfinite(b))
    worst = np.max(np.abs(a - b)) / np.abs(b).max()
    assert worst <= rtol, f"largest difference {worst:.2e} of the largest value"


@pytest.mark.slow
@pytest.mark.parametrize("name", PRESETS)
def test_derivatives_of_every_preset_equal_vmap(name, rng):
    model = asim.build_model(name)
    env = asim.Environment(wind=asim.SteadyWind([1.0, -2.0, 0.3]))
    X, U = _states(model, 64, rng), _inputs(model, 64, rng)

    def f(x, u):
        return asim.derivatives(0.3, x, u, model, env)

    _close(jax.jit(lane_vmap(f))(X, U), jax.jit(jax.vmap(f))(X, U))


@pytest.mark.slow
def test_derivatives_in_dryden_turbulence_read_the_field_like_vmap(rng):
    """The wind table is read at per-lane indices (``lookup``): same values as vmap."""
    model = asim.build_model("uett")
    field = asim.DrydenTurbulence.sample(3, 800.0, 67.0, severity="moderate")
    env = asim.Environment(wind=asim.SumWind((asim.SteadyWind([-3.0, 1.0, 0.0]), field)))
    X, U = _states(model, 32, rng), _inputs(model, 32, rng)

    def f(x, u):
        return asim.derivatives(2.0, x, u, model, env)

    _close(jax.jit(lane_vmap(f))(X, U), jax.jit(jax.vmap(f))(X, U))


@pytest.mark.slow
def test_planar_derivatives_with_an_interaction_wrench_equal_vmap(rng):
    model = asim.build_model("micro_sphere", options=asim.ModelOptions(planar=True))
    X = _states(model, 16, rng)
    X = X.at[:, 2].set(0.0).at[:, 3:7].set(jnp.array([1.0, 0, 0, 0]))
    tau = jnp.asarray(rng.normal(0, 0.3, (16, 6)))

    def f(x, w):
        return asim.derivatives(0.0, x, jnp.zeros(model.n_inputs), model, asim.Environment(), w)

    _close(lane_vmap(f)(X, tau), jax.vmap(f)(X, tau))


def _control_flow(x, k):
    """Batched cond, unbatched traced cond, short and long scans, a while loop, a gather
    from a batched table, argmax and integer outputs: every rule and every fallback."""
    y = lax.cond(x[0] > 0.0, lambda v: jnp.sin(v) * 2.0, lambda v: v * v - 1.0, x)
    y = lax.cond(k > 2, lambda v: v + 1.0, lambda v: v - 1.0, y)
    y, ys = lax.scan(lambda c, a: (c * 0.5 + a, c.sum()), y, jnp.arange(3.0))
    y, _ = lax.scan(lambda c, a: (c + jnp.cos(c) * a, None), y, jnp.arange(12.0))
    steps = lax.while_loop(lambda c: c[1] < 2.0,
                           lambda c: (c[0] + 1, c[1] + jnp.abs(c[2]), c[2]),
                           (0, 0.0, x[1] + 0.1))[0]  # fmt: skip
    picked = y[jnp.argmax(y)] + x[jnp.clip(steps, 0, 2)]
    return {"y": y, "ys": ys, "picked": picked, "steps": steps, "flag": y[0] > y[1]}


def test_control_flow_rules_and_fallbacks_equal_vmap(rng):
    X = jnp.asarray(rng.normal(0, 1, (40, 3)))
    got = jax.jit(lane_vmap(_control_flow, in_axes=(0, None)))(X, 3)
    want = jax.jit(jax.vmap(_control_flow, in_axes=(0, None)))(X, 3)
    for key in want:
        assert got[key].dtype == want[key].dtype and got[key].shape == want[key].shape
        np.testing.assert_allclose(got[key], want[key], rtol=1e-14, atol=1e-14)


@pytest.mark.slow
def test_tables_read_at_batched_indices_clamp_like_xla(rng):
    """``dynamic_slice`` clamps its start into the table, ``gather`` in clip mode too."""
    table = jnp.asarray(rng.normal(0, 1, (7, 5)))

    def f(i, j):
        block = lax.dynamic_slice(table, (i, j), (2, 3))
        rows = table.at[jnp.stack([i, i + 4, i - 9])].get(mode="clip")
        return block.sum() + rows[:, 1:3].sum()

    i = jnp.asarray(rng.integers(-3, 10, 50), dtype=jnp.int32)
    j = jnp.asarray(rng.integers(-3, 8, 50), dtype=jnp.int32)
    np.testing.assert_allclose(lane_vmap(f)(i, j), jax.vmap(f)(i, j), rtol=1e-14)


def test_a_shared_traced_table_is_read_without_splitting_it(rng, monkeypatch):
    """A table shared by all lanes and traced (a fleet's sphere centres inside the jitted
    loop) is read as one array at the lanes' indices: only the indices become elements.
    Splitting the centres of 10,000 airships into 30,000 traced slices made the fleet
    benchmark trace for minutes. Same results as ``vmap``, exactly (reads)."""
    from airshipsim.lanes import interpret

    split = []
    real = interpret._objects
    monkeypatch.setattr(interpret, "_objects", lambda x: split.append(np.shape(x)) or real(x))
    table = jnp.asarray(rng.normal(size=(1000, 3)))
    index = jnp.asarray(rng.integers(0, 1000, 64))
    read = lambda t, i: t[i] * 2.0 + t[(i + 1) % 1000, 1]
    got = jax.jit(lane_vmap(read, in_axes=(None, 0)))(table, index)
    np.testing.assert_array_equal(got, jax.vmap(read, in_axes=(None, 0))(table, index))
    assert (1000, 3) not in split and split  # the indices were split, the table never


def test_identities_are_exact_for_signed_zeros_infinities_and_nan():
    """x*1, x*-1, x/1, x/4, x-0, x+(-0): bitwise the vmap result on signed zeros and
    infinities, NaN where vmap has NaN (a NaN's sign bit carries no meaning)."""
    x = jnp.array([0.0, -0.0, 1.5, -2.25, 3e-300, jnp.inf, -jnp.inf, jnp.nan])

    def f(v):
        return jnp.stack([v * 1.0, v * -1.0, v / 1.0, v / 4.0, v - 0.0, v + (-0.0), 1.0 * v])

    got, want = np.asarray(lane_vmap(f)(x)), np.asarray(jax.vmap(f)(x))
    nan = np.isnan(want)
    np.testing.assert_array_equal(np.isnan(got), nan)
    np.testing.assert_array_equal(got[~nan].view(np.int64), want[~nan].view(np.int64))


def test_assume_finite_drops_zero_terms_only_where_values_are_finite():
    x = jnp.array([1.5, -2.0, jnp.inf])

    def f(v):
        return 0.0 * v + (v + 0.0) * 2.0

    exact, fast = lane_vmap(f)(x), lane_vmap(f, assume_finite=True)(x)
    np.testing.assert_array_equal(exact, jax.vmap(f)(x))
    np.testing.assert_array_equal(fast[:2], exact[:2])
    assert np.isnan(exact[2]) and fast[2] == np.inf  # 0 * inf: the documented difference


def test_stored_values_and_unbatched_outputs(rng):
    """Values shared by many outputs are stored (``graph``) without changing them; outputs
    that do not depend on the batch are broadcast like vmap's."""
    X = jnp.asarray(rng.normal(0, 1, (30, 4)))

    def f(x):
        s = jnp.sqrt(jnp.sum(x * x)) + jnp.tanh(x[0] * x[1])
        return jnp.stack([s * x[i] + s * s for i in range(4)]), jnp.arange(3.0)

    (a, c), (b, d) = jax.jit(lane_vmap(f, threshold=1))(X), jax.vmap(f)(X)
    np.testing.assert_allclose(a, b, rtol=1e-13)  # tolerance: the 4-term sum's order
    np.testing.assert_array_equal(c, d)


@pytest.mark.slow
def test_gradients_through_lane_vmap_equal_vmap(rng):
    model = asim.build_model("spheroid")
    X, U = _states(model, 6, rng), _inputs(model, 6, rng)

    def loss(batched, X):
        f = lambda x, u: asim.derivatives(0.0, x, u, model, asim.Environment())
        return jnp.sum(batched(f)(X, U) ** 2)

    g_lanes = jax.grad(lambda X: loss(lane_vmap, X))(X)
    g_vmap = jax.grad(lambda X: loss(jax.vmap, X))(X)
    _close(g_lanes, g_vmap, rtol=1e-10)


@pytest.mark.slow
def test_a_row_of_a_table_is_read_as_one_window(rng):
    """A lookup of a whole row (a Dryden field's 12 coefficients) is one XLA gather of a
    contiguous window per lane, not one gather per element (``lookup`` notes); a sparse
    read (2 of 12 elements) stays two element reads. Values as ``vmap``, exactly (reads
    and one multiplication each)."""
    table = jnp.asarray(rng.normal(size=(64, 12)))
    row = lambda s: table[jnp.floor(s).astype(int) % 64] * s
    ends = lambda s: table[jnp.floor(s).astype(int) % 64][jnp.array([0, 11])] * s
    s = jnp.asarray(rng.uniform(-100.0, 100.0, 50))
    for f, gathers in ((row, 1), (ends, 2)):
        compiled = jax.jit(lane_vmap(f)).lower(s).compile().as_text()
        assert compiled.count(" gather(") == gathers
        np.testing.assert_array_equal(lane_vmap(f)(s), jax.vmap(f)(s))
    i = jnp.asarray(rng.integers(0, 64, 50))
    empty = lambda i: lax.dynamic_slice(table, (i, 0), (0, 3))  # no element to read
    assert lane_vmap(empty)(i).shape == jax.vmap(empty)(i).shape == (50, 0, 3)


def test_bad_arguments_are_reported():
    with pytest.raises(ValueError, match="one common leading size"):
        lane_vmap(lambda a, b: a + b)(jnp.ones(3), jnp.ones(4))
    with pytest.raises(ValueError, match="in_axes must be 0, None"):
        lane_vmap(lambda a, b: a + b, in_axes=(0, 1))(jnp.ones(3), jnp.ones(3))


@pytest.mark.slow
def test_cases_found_in_review_equal_vmap():
    """A widening ``dot_general``, int64 indices beyond int32, an empty reduction and a
    division by a power of two whose reciprocal overflows: each as ``vmap``."""
    a8 = jnp.full((2, 4), 100, jnp.int8)
    dot = lambda a: lax.dot_general(
        a, a8[0], (((0,), (0,)), ((), ())), preferred_element_type=jnp.int32
    )
    np.testing.assert_array_equal(lane_vmap(dot)(a8), jax.vmap(dot)(a8))
    take = lambda i: lax.dynamic_slice(jnp.arange(10.0), (i,), (2,))
    i = jnp.array([2**32, -5, 3], dtype=jnp.int64)
    np.testing.assert_array_equal(lane_vmap(take)(i), jax.vmap(take)(i))
    empty = lambda v: jnp.sum(v, axis=1)
    E = jnp.ones((2, 3, 0))
    np.testing.assert_array_equal(lane_vmap(empty)(E), jax.vmap(empty)(E))
    halve = lambda v: v / 2.0**-1023
    x = jnp.array([[0.25], [1e-3]])
    np.testing.assert_array_equal(lane_vmap(halve)(x), jax.vmap(halve)(x))
