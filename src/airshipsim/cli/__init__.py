"""The ``airshipsim`` command (typer). One module per command group; each registers its
commands on the shared ``app`` when imported here.

Exit codes: 0 success; 1 the run diverged (what was computed is still written); 2 bad arguments
or a bad input file (the message names file, table and key).
"""

from . import analysis, bench, compare, describe, fit, fleet, gui, report, simulate, sweep  # noqa: F401
from .common import app

__all__ = ["app", "main"]


def main():
    """Entry point of the ``airshipsim`` console script. An output that cannot be written
    (a folder in its place, a read-only or virtual file system) ends in one error line that
    names it, exit code 2, instead of a traceback; atomic writes leave nothing behind."""
    import sys

    try:
        app()
    except OSError as exc:
        print(f"airshipsim: error: {exc}", file=sys.stderr)
        sys.exit(2)
