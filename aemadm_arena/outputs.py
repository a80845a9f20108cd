"""Output folders written whole or not at all: checked before any work, staged beside, swapped in at the end.

Every command that writes a folder of results (``reproduce``, ``evaluate``) checks it first
(:func:`check_output_folder`), writes everything into a hidden staging folder beside it and renames that into
place only when every file is written (:func:`write_folder`), so a stopped run leaves the old results whole.
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from aemadm_arena.errors import ArgumentValueError, NotWritableError

__all__ = ["check_output_folder", "recover", "write_folder"]

T = TypeVar("T")


def check_output_folder(out_dir: str | Path, flag: str = "--out") -> Path:
    """``out_dir`` resolved, or a ``ValueError`` naming the flag: empty, a file, or not writable."""
    if not str(out_dir).strip():
        raise ArgumentValueError(f"{flag} must name a folder; got an empty path")
    out = Path(out_dir).resolve()
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ArgumentValueError(f"{flag} {str(out_dir)!r}: {str(existing)!r} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise NotWritableError(f"{flag} {str(out_dir)!r}: no permission to write in {str(existing)!r}")
    try:  # permission bits are not the whole story (read-only mounts, /proc): write a probe now
        fd, probe = tempfile.mkstemp(prefix=".probe-", dir=existing)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise NotWritableError(
            f"{flag} {str(out_dir)!r}: {str(existing)!r} cannot be written ({exc.strerror or exc})"
        ) from None
    return out


def recover(out: Path) -> None:
    """Undo what a killed run left beside ``out``: put a swapped-out copy back, remove staging folders."""
    previous = out.with_name(f".{out.name}.previous")
    if previous.exists() and not out.exists():
        previous.rename(out)  # a run was killed between the two renames of _swap_in
    for stale in out.parent.glob(f".{out.name}.staging-*") if out.parent.exists() else ():
        shutil.rmtree(stale, ignore_errors=True)  # left by a run killed while writing


def write_folder(out: Path, fill: Callable[[Path], T]) -> T:
    """Call ``fill(staged)`` on a fresh staging folder beside ``out``, then put it where ``out`` is; on any
    failure or termination signal the staging folder is removed and ``out`` is left as it was. What an
    earlier killed run left beside ``out`` is undone first (:func:`recover`)."""
    recover(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    staged = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    staged.chmod(0o777 & ~umask)  # mkdtemp's folder is private; the results are not
    restore = _exit_on_termination()
    try:
        value = fill(staged)
        _swap_in(staged, out)
        return value
    except BaseException:
        shutil.rmtree(staged, ignore_errors=True)
        raise
    finally:
        restore()


def _swap_in(staged: Path, out: Path) -> None:
    """Put the folder ``staged`` where ``out`` is: the old results stay whole until the new ones are in place.

    ``out`` is renamed aside, ``staged`` renamed to ``out``, then the old copy removed; a run killed between
    the two renames leaves the old results complete in ``out``'s ``.previous`` sibling, which the next run
    puts back before it starts (:func:`recover`).
    """
    previous = out.with_name(f".{out.name}.previous")
    if previous.exists():
        shutil.rmtree(previous)
    if out.exists():
        out.rename(previous)
    staged.rename(out)
    if previous.exists():
        shutil.rmtree(previous)


def _exit_on_termination() -> Callable[[], None]:
    """Until the returned function is called, SIGTERM and SIGHUP raise SystemExit, so the staging folder is
    removed on the way out (SIGKILL cannot be caught: the next run removes it); a no-op off the main thread."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return lambda: None

    def leave(signum: int, _frame: Any) -> None:
        raise SystemExit(128 + signum)

    wanted = [s for s in (getattr(signal, "SIGTERM", None), getattr(signal, "SIGHUP", None)) if s is not None]
    previous = {s: signal.signal(s, leave) for s in wanted}

    def restore() -> None:
        for s, handler in previous.items():
            signal.signal(s, handler)

    return restore
