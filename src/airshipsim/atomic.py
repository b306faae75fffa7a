"""Atomic file output: write to a temporary file in the target folder, then rename.

An interrupted run leaves either the old file or the complete new one, never half a file
(docs/architecture.md). ``os.replace`` is atomic on POSIX and Windows within one file system.
"""

from __future__ import annotations

import glob
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

__all__ = ["atomic_path", "write_text_atomic", "write_bytes_atomic", "remove_stale_temporaries"]

STALE_AGE_S = 3600.0
"""A temporary file without a writer's process id is stale after this long [s]."""

_UMASK = os.umask(0o022)  # read the process umask (os.umask only returns it by setting it)
os.umask(_UMASK)


def atomic_path(path: str | os.PathLike[str], writer: Callable[[Path], object]) -> Path:
    """Call ``writer(tmp_path)`` then move ``tmp_path`` onto ``path``; clean up on failure.

    The file gets the permissions of the file it replaces, or those of any new file
    (``0o666`` less the umask): ``mkstemp`` alone would leave it readable by its owner only.
    """
    path = Path(path)
    if path.parent and not path.parent.exists():
        raise FileNotFoundError(f"{path}: folder {path.parent} does not exist")
    if path.is_dir():
        raise IsADirectoryError(f"{path}: cannot write: it is a folder")
    remove_stale_temporaries(path)
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=path.parent or "."
        )
    except OSError as exc:  # a read-only or virtual folder: name the file asked for
        raise OSError(f"{path}: cannot write: {exc.strerror}") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        writer(tmp_path)
        mode = path.stat().st_mode & 0o777 if path.exists() else 0o666 & ~_UMASK
        os.chmod(tmp_path, mode)
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path


def remove_stale_temporaries(path: str | os.PathLike[str]) -> list[Path]:
    """Delete the temporary files that writers of ``path`` killed mid-write left beside it
    (``.NAME.PID.RANDOM.tmp`` whose process is gone, or older than :data:`STALE_AGE_S`
    without a process id); a live writer's file is left alone. Returns what was removed."""
    import time

    path = Path(path)
    removed = []
    prefix = f".{path.name}."
    for candidate in (path.parent or Path(".")).glob(f"{glob.escape(prefix)}*.tmp"):
        middle = candidate.name[len(prefix) : -len(".tmp")]
        pid = middle.split(".", 1)[0]
        if "." in middle and pid.isdigit():
            stale = not _process_alive(int(pid))
        else:
            try:
                stale = time.time() - candidate.stat().st_mtime > STALE_AGE_S
            except OSError:
                continue
        if stale:
            try:
                candidate.unlink()
            except OSError:
                continue
            removed.append(candidate)
    return removed


def _process_alive(pid: int) -> bool:
    """Whether a process of that id runs on this machine."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_path(path, lambda p: p.write_text(text, encoding="utf-8"))


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    return atomic_path(path, lambda p: p.write_bytes(data))
