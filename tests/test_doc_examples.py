"""Every fenced example in README.md and docs/ marked ``<!-- runnable -->`` runs.

A Python block runs in a fresh interpreter, a bash block in bash, both in a temporary
folder with the repository's ``examples/`` beside it, ``airshipsim`` and ``.venv/bin/airshipsim``
resolving to this interpreter's console script. A block passes when it exits with 0; what it
computes is checked by the tests of the feature it shows (this is the one place, with
tests/test_examples.py, where running is the check: the documentation must not rot).
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
BLOCK = re.compile(r"<!-- runnable -->\n```(python|bash)\n(.*?)\n```", re.S)


def _examples():
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for k, (language, code) in enumerate(BLOCK.findall(text)):
            yield pytest.param(language, code, id=f"{page.relative_to(ROOT)}-{k}")


EXAMPLES = list(_examples())


def test_the_pages_mark_examples_as_runnable():
    """README and docs show at least one runnable Python and one runnable shell example."""
    assert {p.values[0] for p in EXAMPLES} == {"python", "bash"}
    assert len(EXAMPLES) >= 6


@pytest.mark.slow
@pytest.mark.parametrize("language,code", EXAMPLES)
def test_runnable_example_runs(language, code, tmp_path):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    bin_dir = tmp_path / ".venv" / "bin"
    bin_dir.mkdir(parents=True)
    script = shutil.which("airshipsim", path=str(Path(sys.executable).parent))
    assert script is not None, "the airshipsim console script is not installed"
    (bin_dir / "airshipsim").symlink_to(script)
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "MPLBACKEND": "Agg"}
    command = [sys.executable, "-c", code] if language == "python" else ["bash", "-e", "-c", code]
    done = subprocess.run(
        command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, f"{language} example failed:\n{done.stdout}\n{done.stderr}"
