"""Shared fixtures. Hypothesis runs with a fixed seed (derandomize) so CI is repeatable."""

import jax
import numpy as np
import pytest
from hypothesis import settings

import airshipsim as asim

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
