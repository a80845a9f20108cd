"""Output folders written whole or not at all, and never over a user's files.

Every command that writes a folder of results (``reproduce``, ``evaluate``, ``report``) checks it first
(:func:`check_output_folder`), writes everything into a hidden staging folder beside it and renames that into
place only when every file is written (:func:`write_folder`), so a stopped run leaves the old results whole.

A folder it writes holds a manifest of the files it wrote (:data:`MANIFEST`). An existing folder may be replaced
only when it holds nothing else: an empty folder, or one whose every file is in its manifest. A folder that holds
anything else (a user's ``thesis.txt``, a home folder, ``.``, a link to ``/etc``) is refused in one line before
any work, unless the user asks for ``--keep-other-files`` (:func:`keeping_other_files`): then the results are
written beside those files, which stay as they are, and only the package's own earlier files are replaced.
"""

from __future__ import annotations

import itertools
import json
import os
import shutil
import signal
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Any, TypeVar

from aemadm_arena._files import current_umask
from aemadm_arena.errors import ArgumentValueError, NotWritableError

__all__ = ["MANIFEST", "check_output_folder", "keeping_other_files", "recover", "write_folder"]

T = TypeVar("T")
MANIFEST = ".aemadm-arena-files.json"
MANIFEST_FORMAT = "aemadm-arena/files/1"
KEEP_FLAG = "--keep-other-files"
_KEEP_OTHER_FILES: ContextVar[bool] = ContextVar("keep_other_files", default=False)


@contextmanager
def keeping_other_files(keep: bool = True) -> Iterator[None]:
    """Within this block, output folders that hold files the package did not write are written into, beside
    them (the command line's ``--keep-other-files``), instead of refused."""
    token = _KEEP_OTHER_FILES.set(keep)
    try:
        yield
    finally:
        _KEEP_OTHER_FILES.reset(token)


def check_output_folder(out_dir: str | Path, flag: str = "--out") -> Path:
    """``out_dir`` resolved, or a ``ValueError`` naming the flag: empty, the root, a file, not writable, or
    holding files the package did not write (unless :func:`keeping_other_files`)."""
    if not str(out_dir).strip():
        raise ArgumentValueError(f"{flag} must name a folder; got an empty path")
    out = Path(out_dir).resolve()
    if not out.name:
        raise ArgumentValueError(f"{flag} {str(out_dir)!r} is the root folder; name a folder for the results")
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
    if out.is_dir() and not _KEEP_OTHER_FILES.get():
        _refuse_other_files(out, f"{flag} {str(out_dir)!r}")
    return out


def _own_files(folder: Path) -> set[str]:
    """The files (relative paths) the package wrote into ``folder``, from its manifest (none if unreadable)."""
    try:
        data = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return set()
    files = data.get("files") if isinstance(data, dict) and data.get("format") == MANIFEST_FORMAT else None
    return {f for f in files if isinstance(f, str)} if isinstance(files, list) else set()


def _entries(folder: Path) -> Iterator[str]:
    """Every entry under ``folder`` that is not a folder (files, links, sockets...), relative, links not
    followed; an empty folder counts as an entry of its own."""
    for root, dirs, files in os.walk(folder):
        here = Path(root).relative_to(folder)
        yield from ((here / name).as_posix() for name in files)
        yield from ((here / name).as_posix() for name in dirs if (Path(root) / name).is_symlink())
        if not dirs and not files and here != Path("."):
            yield here.as_posix() + "/"


def _other_files(folder: Path, most: int = 4) -> list[str]:
    """Up to ``most`` entries of ``folder`` that the package did not write (a home folder is not walked whole)."""
    own = _own_files(folder) | {MANIFEST}
    return sorted(itertools.islice((e for e in _entries(folder) if e not in own), most))


def _refuse_other_files(folder: Path, what: str) -> None:
    others = _other_files(folder)
    if others:
        shown = ", ".join(others[:3]) + (" and more" if len(others) > 3 else "")
        raise ArgumentValueError(
            f"{what} holds files aemadm-arena did not write ({shown}); nothing was changed. Name a new or empty "
            f"folder, or pass {KEEP_FLAG} to write beside them (they stay; only aemadm-arena's own files there "
            "are replaced)"
        )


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
    staged.chmod(0o777 & ~current_umask())  # mkdtemp's folder is private; the results are not
    restore = _exit_on_termination()
    try:
        value = fill(staged)
        _write_manifest(staged)
        if not (out.is_dir() and _other_files(out)):
            _swap_in(staged, out)
        elif _KEEP_OTHER_FILES.get():
            _merge_in(staged, out)
            shutil.rmtree(staged, ignore_errors=True)
        else:  # files appeared in out while the work ran: they are not ours to replace
            _refuse_other_files(out, str(out))
        return value
    except BaseException:
        shutil.rmtree(staged, ignore_errors=True)
        raise
    finally:
        restore()


def _write_manifest(staged: Path) -> None:
    files = sorted(set(_entries(staged)) - {MANIFEST})
    text = json.dumps({"format": MANIFEST_FORMAT, "files": files}, indent=2) + "\n"
    (staged / MANIFEST).write_text(text)


def _merge_in(staged: Path, out: Path) -> None:
    """Move the staged files into ``out`` beside files the package did not write, which stay untouched: a file
    of the same name as one of those is refused before anything moves; the package's earlier files that the
    new results do not have are removed, and the manifest is written last."""
    new, own = _own_files(staged), _own_files(out)
    clashes = sorted(f for f in new if (out / f).exists() and f not in own)
    if clashes:
        raise ArgumentValueError(
            f"{out} holds {', '.join(clashes[:3])}, which aemadm-arena did not write and would replace; nothing "
            "was changed. Move it or name another folder"
        )
    for name in sorted(new):
        target = out / name
        target.parent.mkdir(parents=True, exist_ok=True)
        os.replace(staged / name, target)
    for name in sorted(own - new):
        (out / name).unlink(missing_ok=True)
    os.replace(staged / MANIFEST, out / MANIFEST)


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
