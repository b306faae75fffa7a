"""Figures and animations of trajectories (matplotlib, plotly)."""
