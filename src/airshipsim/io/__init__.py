"""Input and output: atomic file writing, flight records from CSV, the RGBlimp flights."""

from __future__ import annotations

from airshipsim.atomic import write_bytes_atomic, write_text_atomic
from airshipsim.io.records import ColumnMap, FlightRecord, derive_rates, read_record, resample

__all__ = [
    "write_bytes_atomic",
    "write_text_atomic",
    "ColumnMap",
    "FlightRecord",
    "derive_rates",
    "read_record",
    "resample",
]
