"""Shared fixtures. Hypothesis runs with a fixed seed (derandomize) so CI is repeatable.

JAX's persistent compilation cache (the CLI's, ``~/.cache/airshipsim/jax`` or
``AIRSHIPSIM_CACHE``) lets a test file reuse what another file, worker or an earlier run
compiled (``_release_compiled_code`` below empties the in-memory cache after each file).
"""

import os

import jax
import numpy as np
import pytest
from hypothesis import settings

import airshipsim as asim
from airshipsim.apps.cli.common import enable_compilation_cache

# Every compiled program, even the small ones of eager calls, goes to the shared cache; the
# CLI and GUI subprocesses the tests start read the same setting from the environment.
os.environ["JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS"] = "0"
enable_compilation_cache()

settings.register_profile("airshipsim", derandomize=True, max_examples=60, deadline=None)
settings.load_profile("airshipsim")


@pytest.fixture(scope="session")
def spheroid_model():
    """The bundled neutrally buoyant spheroid."""
    return asim.build_model("spheroid")


@pytest.fixture(scope="session")
def micro_sphere_model():
    """Seed 000's micro airship (``micro_sphere`` preset)."""
    return asim.build_model("micro_sphere")


@pytest.fixture(scope="module", autouse=True)
def _release_compiled_code():
    """Drop JAX's compiled functions after each test file: a test process otherwise keeps
    every kernel it ever compiled (several GB over the suite)."""
    yield
    jax.clear_caches()


@pytest.fixture
def rng():
    """A seeded generator: randomness is always an argument."""
    return np.random.default_rng(20261212)
