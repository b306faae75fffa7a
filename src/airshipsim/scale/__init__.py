"""Batched Monte Carlo and parameter sweeps, in this process or on a Dask cluster.

``Sweep(scenario, plan, metrics)`` defines the runs; ``run_sweep(sweep, out, backend)`` runs
them chunk by chunk (vmapped JAX), streams each chunk to Parquet and returns the per-run
table and its statistics. See docs/scale.md.
"""

from __future__ import annotations

from airshipsim.scale.backends import DaskBackend, LocalBackend
from airshipsim.scale.distributions import (
    Choice,
    Dispersion,
    Grid,
    Integers,
    LogNormal,
    Normal,
    RunPlan,
    Uniform,
)
from airshipsim.scale.metrics import Metric, parse_metric
from airshipsim.scale.runner import SweepResult, read_results, run_sweep, statistics
from airshipsim.scale.scenario import EnvironmentSetup, Scenario, TrimSetup, TurbulenceSetup
from airshipsim.scale.sweep import Sweep

__all__ = [
    "Choice",
    "DaskBackend",
    "Dispersion",
    "EnvironmentSetup",
    "Grid",
    "Integers",
    "LocalBackend",
    "LogNormal",
    "Metric",
    "Normal",
    "RunPlan",
    "Scenario",
    "Sweep",
    "TrimSetup",
    "SweepResult",
    "TurbulenceSetup",
    "Uniform",
    "parse_metric",
    "read_results",
    "run_sweep",
    "statistics",
]
