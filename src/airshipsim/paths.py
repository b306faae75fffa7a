"""Where the files that a file names may lie: its own folder, and folders the user allowed.

A vehicle, scenario, sweep or fit file names other files (a table's data, a vehicle, records,
outputs). Each must resolve inside the folder of the file that names it, or inside a folder
the user named on the command line (``--allow DIR``) or in the API (``allow=``): a file
handed over by someone else cannot make the simulator read, report on, or overwrite files
elsewhere on the machine (docs/architecture.md, "Bad input and outputs").
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

__all__ = ["FileScope", "OutsideScopeError"]


class OutsideScopeError(ValueError):
    """A file name that resolves outside the folders a file may refer to."""


@dataclass(frozen=True)
class FileScope:
    """The folder of a file that names other files, and further folders the user allowed.

    ``folder``: the folder of the naming file (a relative name is taken from it).
    ``allowed``: further folders (and everything below them) a name may resolve into.
    """

    folder: Path
    allowed: tuple[Path, ...] = ()

    @classmethod
    def of(
        cls, folder: str | os.PathLike[str], allow: Iterable[str | os.PathLike[str]] = ()
    ) -> FileScope:
        """A scope rooted at ``folder`` (resolved, with links followed) with ``allow``."""
        return cls(Path(folder).resolve(), tuple(Path(a).resolve() for a in allow))

    def moved_to(self, folder: str | os.PathLike[str]) -> FileScope:
        """The same allowed folders, for a file in ``folder`` (a file this one names)."""
        return FileScope(Path(folder).resolve(), self.allowed)

    def resolve(self, name: object) -> Path:
        """``name`` (relative to ``folder``, or absolute) resolved with links followed.

        Raises ``OutsideScopeError`` for a name that is no non-empty string, or that lies
        outside ``folder`` and every allowed folder.
        """
        if not isinstance(name, str | os.PathLike) or not str(name):
            raise OutsideScopeError(f"must be a file name, got {name!r}")
        try:
            resolved = (self.folder / name).resolve()
        except (ValueError, OSError) as exc:  # a NUL byte, a name too long
            raise OutsideScopeError(f"{str(name)!r} is not a usable file name ({exc})") from None
        if any(resolved.is_relative_to(root) for root in (self.folder, *self.allowed)):
            return resolved
        allowed = "".join(f", or {a}" for a in self.allowed)
        raise OutsideScopeError(
            f"{str(name)!r} is outside the folder {self.folder} of the file that names it"
            f"{allowed} (name a further folder with --allow DIR, or allow= in the API)"
        )
