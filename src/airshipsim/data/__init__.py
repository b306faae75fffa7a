"""Data bundled with airshipsim (example records)."""
