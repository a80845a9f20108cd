"""The checkpoint format: ``.npz`` arrays plus JSON metadata, written atomically, loaded without pickle.

A checkpoint is one ``.npz`` file (a zip archive with a CRC per member). Besides the named arrays it holds
``__metadata__``: UTF-8 JSON as a ``uint8`` array, with ``schema_version``, ``kind`` and ``shapes`` (every
array's shape and dtype) plus whatever the writer adds (agent name, parameters, env id, seed). Loading
uses ``allow_pickle=False`` and checks the archive, the schema and every shape and dtype against the
metadata; anything wrong raises :class:`CheckpointError` naming the file and the problem. Nothing in the
file is ever executed. A checkpoint is written to a path or to a binary file (``io.BytesIO``: its bytes, for
a checkpoint held in memory) and read from a path or from bytes.
"""

from __future__ import annotations

import io
import json
import math
import os
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._files import replacing
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError, MissingFileError

__all__ = ["MAX_ARRAY_BYTES", "SCHEMA_VERSION", "CheckpointError", "load_checkpoint", "save_checkpoint"]

SCHEMA_VERSION = 1
_METADATA_KEY = "__metadata__"


class CheckpointError(ArgumentValueError):
    """A checkpoint that cannot be trusted: truncated, corrupted, mismatched or carrying pickled objects."""


def save_checkpoint(
    target: str | os.PathLike[str] | BinaryIO, arrays: Mapping[str, ArrayLike], metadata: Mapping[str, Any]
) -> None:
    """Write ``arrays`` and JSON ``metadata`` to a path atomically (temp file, fsync, rename), or to a binary
    file object as it is (``io.BytesIO``)."""
    if not isinstance(target, str | os.PathLike):
        target.write(_encoded(arrays, metadata))
        return
    path = Path(target)
    if path.suffix != ".npz":
        raise ArgumentValueError(f"path must end in .npz; got {str(path)!r}")
    data = _encoded(arrays, metadata)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in path.parent.glob(f".{path.name}.*.tmp"):  # left by a save that was killed
        stale.unlink(missing_ok=True)
    with replacing(path, durable=True) as temporary:
        temporary.write_bytes(data)


def _encoded(arrays: Mapping[str, ArrayLike], metadata: Mapping[str, Any]) -> bytes:
    """The checkpoint's bytes: the arrays and the metadata (with the schema version and every shape)."""
    prepared = {name: np.asarray(a) for name, a in arrays.items()}
    for name, a in prepared.items():
        if name == _METADATA_KEY or not name.isidentifier():
            raise ArgumentValueError(f"array name {name!r} is not allowed (identifiers only, not {_METADATA_KEY!r})")
        if a.dtype == object:
            raise ArgumentTypeError(f"array {name!r} has dtype object, which cannot be saved without pickle")
    meta = {
        **metadata,
        "schema_version": SCHEMA_VERSION,
        "shapes": {name: {"shape": list(a.shape), "dtype": a.dtype.str} for name, a in prepared.items()},
    }
    try:
        text = json.dumps(meta, sort_keys=True, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise ArgumentTypeError(f"metadata must be JSON-serializable with finite numbers ({exc})") from None
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **prepared, **{_METADATA_KEY: np.frombuffer(text.encode(), dtype=np.uint8)})  # type: ignore[arg-type]
    return buffer.getvalue()


_MAX_METADATA_BYTES = 1 << 20
#: the most bytes a checkpoint's arrays may declare, all together (a tabular agent of the paper holds a few
#: KB, a deep policy a few MB): a tampered file cannot make the loader allocate more
MAX_ARRAY_BYTES = 256 << 20
_NPY_HEADER_SLACK = 1 << 12  # an .npy member is its header (at most a few hundred bytes) plus the data


def load_checkpoint(
    source: str | os.PathLike[str] | bytes, *, kind: str | None = None, name: str | None = None
) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
    """Read a checkpoint written by :func:`save_checkpoint` from a path or its bytes; ``(arrays, metadata)``.

    ``kind``, when given, must match the metadata's ``kind``; ``name`` is what errors call the file (default:
    the path; for bytes, ``"checkpoint"``). The archive is checked before anything large is read: it must be a
    zip holding ``__metadata__``, whose declared shapes and dtypes must match the members' sizes and add up to
    at most :data:`MAX_ARRAY_BYTES`; any malformed or tampered file raises :class:`CheckpointError` naming it.
    """
    if isinstance(source, bytes | bytearray):
        path = Path(name or "checkpoint")
        data: Any = io.BytesIO(bytes(source))
    else:
        path = Path(name) if name is not None else Path(source)
        if not Path(source).exists():
            raise MissingFileError(f"checkpoint {str(path)!r} does not exist")
        if not Path(source).is_file():  # a folder, a device (/dev/zero) or a FIFO: never opened, it may not end
            raise CheckpointError(f"checkpoint {str(path)!r} is not a regular file; a checkpoint is an .npz file")
        data = Path(source)
    if not zipfile.is_zipfile(data):
        raise CheckpointError(f"{path}: not an .npz archive (not a zip file, or truncated); not a checkpoint")
    try:
        if isinstance(data, io.BytesIO):
            data.seek(0)
        with zipfile.ZipFile(data) as archive, np.load(_rewound(data), allow_pickle=False) as npz:
            names = list(npz.files)
            if _METADATA_KEY not in names:
                raise CheckpointError(f"{path}: not an aemadm-arena checkpoint (no {_METADATA_KEY} entry)")
            if archive.getinfo(f"{_METADATA_KEY}.npy").file_size > _MAX_METADATA_BYTES:
                raise CheckpointError(f"{path}: the metadata entry is larger than {_MAX_METADATA_BYTES} bytes")
            metadata = _decode_metadata(path, npz[_METADATA_KEY])
            _check_declared_sizes(path, archive, metadata, [n for n in names if n != _METADATA_KEY])
            arrays = {name: npz[name] for name in names if name != _METADATA_KEY}
    except CheckpointError:
        raise
    except ValueError as exc:
        if "pickle" in str(exc):
            raise CheckpointError(f"{path}: holds pickled objects; refusing to load them") from None
        raise CheckpointError(f"{path}: unreadable array data ({exc})") from None
    except Exception as exc:  # a corrupted archive can fail in zlib, zipfile or numpy in many ways
        raise CheckpointError(f"{path}: truncated or corrupted ({type(exc).__name__}: {exc})") from None
    _check_shapes(path, arrays, metadata)
    if kind is not None and metadata.get("kind") != kind:
        raise CheckpointError(f"{path}: holds a {metadata.get('kind')!r} checkpoint, expected {kind!r}")
    return arrays, metadata


def _rewound(data: Any) -> Any:
    """The same bytes for a second reader: a file path as it is, an in-memory file as a fresh view."""
    return io.BytesIO(data.getvalue()) if isinstance(data, io.BytesIO) else data


def _check_declared_sizes(path: Path, archive: zipfile.ZipFile, metadata: dict[str, Any], names: list[str]) -> None:
    """Every member's uncompressed size must fit its declared shape and dtype, before it is decompressed."""
    shapes = metadata.get("shapes")
    if not isinstance(shapes, dict):
        raise CheckpointError(f"{path}: metadata lacks the 'shapes' table")
    if sorted(shapes) != sorted(names):
        raise CheckpointError(f"{path}: arrays {sorted(names)} do not match the metadata's {sorted(shapes)}")
    declared = 0
    for name in names:
        spec = shapes[name]
        try:
            shape = [int(n) for n in spec["shape"]]
            itemsize = np.dtype(spec["dtype"]).itemsize
        except (KeyError, TypeError, ValueError) as exc:
            raise CheckpointError(f"{path}: the shape or dtype declared for {name!r} is malformed ({exc})") from None
        if any(n < 0 for n in shape):
            raise CheckpointError(f"{path}: array {name!r} declares a negative dimension {shape}")
        expected = math.prod(shape) * itemsize  # Python ints: no overflow on a hostile shape
        declared += expected
        if declared > MAX_ARRAY_BYTES:
            raise CheckpointError(
                f"{path}: its arrays declare more than {MAX_ARRAY_BYTES >> 20} MiB ({name!r} is {spec['dtype']} "
                f"{shape}); refusing to load them"
            )
        actual = archive.getinfo(f"{name}.npy").file_size
        if not expected <= actual <= expected + _NPY_HEADER_SLACK:
            raise CheckpointError(
                f"{path}: array {name!r} declares {spec['dtype']} {shape} ({expected} bytes) but its member holds "
                f"{actual} bytes"
            )


def _decode_metadata(path: Path, raw: NDArray[Any]) -> dict[str, Any]:
    if raw.dtype != np.uint8 or raw.ndim != 1:
        raise CheckpointError(f"{path}: metadata entry must be a 1-D uint8 array; got {raw.dtype} {raw.shape}")
    try:
        metadata = json.loads(raw.tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{path}: metadata is not valid JSON ({exc})") from None
    if not isinstance(metadata, dict):
        raise CheckpointError(f"{path}: metadata must be a JSON object")
    version = metadata.get("schema_version")
    if version != SCHEMA_VERSION:
        raise CheckpointError(f"{path}: schema_version {version!r} is not supported (expected {SCHEMA_VERSION})")
    return metadata


def _check_shapes(path: Path, arrays: dict[str, NDArray[Any]], metadata: dict[str, Any]) -> None:
    shapes = metadata["shapes"]  # its names were matched with the archive's by _check_declared_sizes
    for name, spec in shapes.items():
        a = arrays[name]
        if list(a.shape) != spec.get("shape") or a.dtype.str != spec.get("dtype"):
            raise CheckpointError(
                f"{path}: array {name!r} is {a.dtype.str} {list(a.shape)}, metadata says "
                f"{spec.get('dtype')} {spec.get('shape')}"
            )
