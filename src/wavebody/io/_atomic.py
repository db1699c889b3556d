"""Atomic file writers shared by the mesh and result writers of wavebody.io (and the sweep's store).

A file is written to a temporary file in the same folder, synced, then moved over the target
with :func:`os.replace`: readers never see a half-written file and a failed write leaves an
existing file untouched.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_replace(path: str | os.PathLike[str], write, *, suffix: str = ".tmp") -> None:
    """Create ``path`` through a temporary file in the same folder and :func:`os.replace`.

    ``write(tmp)`` writes the content to the temporary path ``tmp`` (a :class:`~pathlib.Path`
    ending in ``suffix``). Readers never see a half-written file, a failed write leaves an existing
    file untouched (the temporary file is removed), and the new file keeps the permissions of the
    file it replaces (0o644 for a new file).
    """
    atomic_replace_all([(path, write)], suffix=suffix)


def _atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8, LF line ends) to ``path`` atomically (:func:`atomic_replace`)."""
    atomic_replace(path, lambda tmp: tmp.write_text(text, encoding="utf-8", newline="\n"))


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (:func:`atomic_replace`)."""
    atomic_replace(path, lambda tmp: tmp.write_bytes(data))



def atomic_replace_all(items, *, suffix: str = ".tmp") -> list[Path]:
    """Create several files together: every one is written to a temporary file first, and only
    when all are written are they moved over their targets, in the order given.

    ``items`` is a sequence of ``(path, write)`` pairs, ``write(tmp)`` as in
    :func:`atomic_replace`. A failed write removes every temporary file and leaves the targets
    untouched, so a set of files that refer to each other (data files and the index naming them,
    put last) is never left half made. Returns the target paths.
    """
    staged: list[tuple[Path, Path, int]] = []
    try:
        for path, write in items:
            target = Path(path)
            try:
                mode = target.stat().st_mode & 0o7777
            except OSError:
                mode = 0o644
            fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=target.parent)
            os.close(fd)
            tmp = Path(name)
            staged.append((target, tmp, mode))
            write(tmp)
            with open(tmp, "rb+") as handle:
                os.fsync(handle.fileno())
            os.chmod(tmp, mode)
        for target, tmp, _mode in staged:
            os.replace(tmp, target)
    except BaseException:
        for _target, tmp, _mode in staged:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        raise
    return [target for target, _tmp, _mode in staged]
