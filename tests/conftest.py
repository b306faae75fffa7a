"""Shared fixtures. Hypothesis runs with a fixed seed (derandomize) so CI is repeatable.

JAX's persistent compilation cache (``.cache/jax`` in the repository, or
``JAX_COMPILATION_CACHE_DIR``) lets a test file reuse what another file or worker compiled
(``_release_compiled_code`` below empties the in-memory cache after each file).
"""

import os
from pathlib import Path

import jax
import numpy as np
import pytest
from hypothesis import settings

import airshipsim as asim

jax.config.update(
    "jax_compilation_cache_dir",
    os.environ.get("JAX_COMPILATION_CACHE_DIR", str(Path(__file__).parents[1] / ".cache" / "jax")),
)
jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.2)
jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)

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
