"""Where the third-party reference data live in the repository (data/reference, see its README)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "data" / "reference"
NESC = REFERENCE / "nesc"
RGBLIMP = REFERENCE / "rgblimp"
