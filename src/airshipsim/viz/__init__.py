"""Figures and animations of trajectories (matplotlib, plotly)."""

from __future__ import annotations
