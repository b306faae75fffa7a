"""Scenario files (TOML) for single runs, fleets and sweeps: one reader per kind over shared
helpers, one error type (``ScenarioError``).
"""

from __future__ import annotations
