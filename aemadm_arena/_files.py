"""Files written whole or not at all, with the permissions a new file of the user's gets.

``tempfile.mkstemp`` makes its file private (0600): renamed into place as it is, a checkpoint, a replay or a plot
would be unreadable to the user's group while every other file the package writes is not. :func:`replacing`
gives the file the mode a plain ``open`` would (0666 less the umask) before it takes its place.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["current_umask", "replacing"]


def current_umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    umask = os.umask(0)
    os.umask(umask)
    return umask


@contextmanager
def replacing(path: Path, *, suffix: str = ".tmp", durable: bool = False) -> Iterator[Path]:
    """A temporary path beside ``path`` to write; when the block ends it becomes ``path`` in one rename, with a
    new file's usual mode. On any failure (a full disk, a signal) it is removed and ``path`` is as it was.
    ``durable``: the data and the rename reach the disk (fsync) before the block returns."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(handle)
    try:
        yield Path(temporary)
        os.chmod(temporary, 0o666 & ~current_umask())
        if durable:
            with open(temporary, "rb") as written:
                os.fsync(written.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    if durable:
        folder = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)
