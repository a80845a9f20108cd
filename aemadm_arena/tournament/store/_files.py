"""Opening a store's file: is it ours, which schema, read-only connections (also on read-only media)."""

from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path
from typing import cast

from aemadm_arena.errors import ArgumentTypeError
from aemadm_arena.tournament.records import TournamentRecord
from aemadm_arena.tournament.store.schema import APP, READABLE, StoreError

__all__ = ["check_path", "config_of", "connect_readonly", "empty_sqlite", "read_meta"]


def check_path(path: Path) -> None:
    if path.is_dir():
        raise StoreError(f"--db {str(path)!r} is a directory; give a file path such as results/tournament.sqlite")
    if path.exists():
        with path.open("rb") as f:
            head = f.read(16)
        if head and head != b"SQLite format 3\x00":
            raise StoreError(
                f"--db {str(path)!r} is not an SQLite file (not an aemadm-arena store); refusing to touch it"
            )


def read_meta(path: Path) -> dict[str, str]:
    """The ``meta`` table of an existing file, opened read-only, or a StoreError saying it is not ours."""
    try:
        con = connect_readonly(path)
        try:
            meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
        finally:
            con.close()
    except sqlite3.DatabaseError as exc:
        raise StoreError(f"--db {str(path)!r} is not an aemadm-arena store ({exc})") from None
    if meta.get("app") != APP:
        raise StoreError(f"--db {str(path)!r} is an SQLite file but not an aemadm-arena store")
    if meta.get("schema_version") not in [str(v) for v in READABLE]:
        raise StoreError(
            f"--db {str(path)!r} has schema version {meta.get('schema_version')}; this version reads "
            f"{', '.join(map(str, READABLE))}"
        )
    return meta


def config_of(path: Path, meta: dict[str, str]) -> TournamentRecord:
    """The stored configuration, with the keys the leaderboard reads, or a StoreError naming the store."""
    try:
        config = json.loads(meta["config"])
        for group in ("entrants", "opponents"):
            if not all(isinstance(e, dict) and isinstance(e["label"], str) for e in config[group]):
                raise ArgumentTypeError(f"{group} must be a list of entrants with labels")
        [int(n) for n in config["arena"]["team_sizes"]]
        int(config["rounds"]), int(config["seeds"])
    except (KeyError, TypeError, ValueError, json.JSONDecodeError) as exc:
        raise StoreError(f"--db {str(path)!r}: its stored configuration is not a tournament's ({exc!r})") from None
    return cast(TournamentRecord, config)  # the keys the leaderboard reads checked


def connect_readonly(path: Path) -> sqlite3.Connection:
    """A read-only connection to the store at ``path``, also on read-only media.

    A store is in WAL mode, and SQLite reads a WAL file through its ``-shm`` index, which it must create
    beside the file when it is absent: on a read-only file system (a DVD, a read-only mount, a folder of
    another user) that fails. There nothing can write the store, so it is opened as immutable instead
    (no locks, no ``-shm``): the same snapshot a writable folder gives.
    """
    uri = Path(path).absolute().as_uri()
    con = sqlite3.connect(f"{uri}?mode=ro", uri=True)
    try:
        con.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()
        return con
    except sqlite3.OperationalError:
        con.close()
        if os.access(Path(path).absolute().parent, os.W_OK) and not _read_only_media(Path(path)):
            raise
    return sqlite3.connect(f"{uri}?mode=ro&immutable=1", uri=True)


def _read_only_media(path: Path) -> bool:
    """Whether the file system holding ``path`` is mounted read-only (root may write anywhere else)."""
    try:
        return bool(os.statvfs(path).f_flag & os.ST_RDONLY)
    except OSError:
        return False


def empty_sqlite(path: Path) -> bool:
    """An SQLite file without a single table: a store whose creation did not finish."""
    try:
        con = connect_readonly(path)
        try:
            return con.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()[0] == 0
        finally:
            con.close()
    except sqlite3.DatabaseError:
        return False
