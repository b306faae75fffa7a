"""Seed 000's calibration video tables (README.md here)."""
