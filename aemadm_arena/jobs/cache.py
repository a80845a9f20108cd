"""Finished jobs of a ``reproduce`` run kept on disk, so a run that is stopped resumes where it was.

A full reproduction can take longer than a machine stays up. While ``reproduce NAME --out DIR`` runs, every
finished job's result is written to ``.DIR.NAME.jobs-FINGERPRINT/`` beside ``DIR``; run the same command
again and the finished jobs are read back instead of run again. The fingerprint is a hash of the
experiment's name, its configuration (without ``workers``: results do not depend on it) and the package's
source files, so a cache is used only by the code and configuration that made it; caches of another
fingerprint are removed when a run starts, and the run's own cache when its results are in place.

Results are stored in the package's safe format, never pickled: a ``.npz`` file (``allow_pickle=False``)
holding a JSON tree of the result and its arrays. Only plain values, arrays, bytes and the dataclasses of
:data:`TYPES` can be stored; anything else is a ``TypeError`` naming it.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import asdict, fields, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.tournament.entrants import Entrant
from aemadm_arena.training import Pretrained

__all__ = ["TYPES", "cache_folder", "decode", "encode", "job_cache", "load", "load_kept", "resuming", "save"]

TYPES: dict[str, type] = {"Entrant": Entrant, "Pretrained": Pretrained}
FORMAT = 1
CURRENT: ContextVar[Path | None] = ContextVar("job_cache", default=None)
_PACKAGE = Path(__file__).resolve().parents[1]


def _source_digest() -> str:
    digest = hashlib.sha256()
    for path in sorted(_PACKAGE.rglob("*.py")):
        digest.update(str(path.relative_to(_PACKAGE)).encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def cache_folder(out: Path, name: str, config: Any) -> Path:
    """The cache of ``name`` run with ``config`` by this code, beside the output folder ``out``."""
    settings = {k: v for k, v in asdict(config).items() if k != "workers"}
    key = json.dumps({"name": name, "config": settings, "code": _source_digest()}, sort_keys=True, default=str)
    return out.parent / f".{out.name}.{name}.jobs-{hashlib.sha256(key.encode()).hexdigest()[:16]}"


def remove_others(out: Path, name: str, keep: Path) -> None:
    """Remove the caches of ``name`` beside ``out`` made by other code or configurations."""
    for stale in out.parent.glob(f".{out.name}.{name}.jobs-*") if out.parent.exists() else ():
        if stale != keep:
            _remove_tree(stale)


def _remove_tree(folder: Path) -> None:
    for path in folder.glob("*"):
        path.unlink(missing_ok=True)
    folder.rmdir()


@contextmanager
def job_cache(folder: Path) -> Iterator[Path]:
    """Within this block, :func:`aemadm_arena.jobs.run_jobs` keeps finished jobs in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    token = CURRENT.set(folder)
    try:
        yield folder
    finally:
        CURRENT.reset(token)


@contextmanager
def resuming(out: Path, name: str, config: Any) -> Iterator[Path]:
    """Within this block the jobs of ``name`` run with ``config`` are kept in their cache beside ``out``
    (caches of other code or configurations removed first); yields that folder, which the caller removes
    once the results are in place."""
    cache = cache_folder(out, name, config)
    remove_others(out, name, keep=cache)
    with job_cache(cache):
        yield cache


def encode(value: Any, arrays: list[np.ndarray]) -> Any:
    """``value`` as a JSON tree; arrays and bytes go to ``arrays`` and are referred to by index."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | float | np.integer | np.floating):
        number = value.item() if isinstance(value, np.generic) else value
        return {"float": repr(float(number))} if isinstance(number, float) else number
    if isinstance(value, np.ndarray):
        arrays.append(value)
        return {"array": len(arrays) - 1}
    if isinstance(value, bytes):
        arrays.append(np.frombuffer(value, dtype=np.uint8))
        return {"bytes": len(arrays) - 1}
    if isinstance(value, list | tuple):
        return {"list" if isinstance(value, list) else "tuple": [encode(v, arrays) for v in value]}
    if isinstance(value, dict):
        if not all(isinstance(k, str | int) for k in value):
            raise ArgumentTypeError("a job result's dict keys must be str or int")
        return {"dict": [[encode(k, arrays), encode(v, arrays)] for k, v in value.items()]}
    kind = type(value).__name__
    if is_dataclass(value) and TYPES.get(kind) is type(value):
        return {"dataclass": kind, "fields": {f.name: encode(getattr(value, f.name), arrays) for f in fields(value)}}
    raise ArgumentTypeError(
        f"a job result cannot hold a {kind}; allowed: plain values, arrays, bytes, {', '.join(TYPES)}"
    )


def decode(tree: Any, arrays: Callable[[int], np.ndarray]) -> Any:
    """The value :func:`encode` made ``tree`` from."""
    if tree is None or isinstance(tree, bool | str | int):
        return tree
    if "dataclass" in tree:
        return TYPES[tree["dataclass"]](**{k: decode(v, arrays) for k, v in tree["fields"].items()})
    ((tag, body),) = tree.items()
    if tag == "float":
        return float(body)
    if tag == "array":
        return arrays(body)
    if tag == "bytes":
        return arrays(body).tobytes()
    if tag in ("list", "tuple"):
        items = [decode(v, arrays) for v in body]
        return items if tag == "list" else tuple(items)
    if tag == "dict":
        return {decode(k, arrays): decode(v, arrays) for k, v in body}
    raise ArgumentValueError(f"unknown tag {tag!r} in a job cache file")


def save(path: Path, value: Any) -> None:
    """Write ``value`` to ``path`` (atomically: a stopped write leaves no file)."""
    arrays: list[np.ndarray] = []
    tree = encode(value, arrays)
    buffer = io.BytesIO()
    header = np.frombuffer(json.dumps({"format": FORMAT, "value": tree}).encode(), dtype=np.uint8)
    named: dict[str, Any] = {"__tree__": header, **{f"a{i}": a for i, a in enumerate(arrays)}}
    np.savez(buffer, **named)
    partial = path.with_name(path.name + ".partial")
    partial.write_bytes(buffer.getvalue())
    os.replace(partial, path)


def load_kept(path: Path) -> tuple[bool, Any]:
    """``(True, value)`` for a readable cache file, else ``(False, None)``, the damaged file removed (a job
    whose file cannot be read is run again)."""
    if not path.exists():
        return False, None
    try:
        return True, load(path)
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile):
        path.unlink(missing_ok=True)
        return False, None


def load(path: Path) -> Any:
    """The value :func:`save` wrote to ``path``."""
    with np.load(path, allow_pickle=False) as data:
        header = json.loads(data["__tree__"].tobytes())
        if header.get("format") != FORMAT:
            raise ArgumentValueError(f"{path}: job cache format {header.get('format')!r}, expected {FORMAT}")
        return decode(header["value"], lambda i: data[f"a{i}"])
