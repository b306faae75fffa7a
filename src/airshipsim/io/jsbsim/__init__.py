"""JSBSim interoperability: import JSBSim's lighter-than-air aircraft (docs/jsbsim.md)."""

from __future__ import annotations

from airshipsim.io.jsbsim.aircraft import aircraft_file, import_tables, load_aircraft
from airshipsim.vehicle.jsbsim_xml import JSBSimFileError

__all__ = ["load_aircraft", "import_tables", "aircraft_file", "JSBSimFileError"]
