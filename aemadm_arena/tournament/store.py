"""The results store: one SQLite file (stdlib ``sqlite3``, WAL), written only by the parent process.

Tables: ``meta`` (``app``, ``schema_version`` and the tournament's ``config`` as canonical JSON),
``matches`` (one row per finished match) and ``rounds`` (one row per round and robot). Each finished match
is one transaction, so a run killed at any moment leaves every finished match whole and no partial one;
rerunning the same command skips the finished matches.

Refused with :class:`StoreError`, the file left as it was: a path that is a directory, a file that is not
SQLite or not ours, another schema version, a store made by another tournament configuration (the message
lists what differs), and a store another process is running (an exclusive ``flock`` on the file, which the
OS releases when that process dies, even by SIGKILL).
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
from collections.abc import Iterable
from pathlib import Path
from typing import Any

__all__ = ["APP", "SCHEMA_VERSION", "Store", "StoreError", "read_store"]

APP = "aemadm-arena tournament"
SCHEMA_VERSION = 1
ROUND_COLUMNS = (
    "match_key",
    "round",
    "robot",
    "side",
    "entrant",
    "survival",
    "last_survivor",
    "bullet_damage",
    "bullet_kill",
    "ram_damage",
    "ram_kill",
    "total",
    "damage_dealt",
    "survived",
    "won",
    "length",
    "epsilon",
)
SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE matches (
    match_key TEXT PRIMARY KEY, blue TEXT NOT NULL, red TEXT NOT NULL, seed_index INTEGER NOT NULL,
    wall_s REAL NOT NULL
);
CREATE TABLE rounds (
    match_key TEXT NOT NULL REFERENCES matches(match_key), round INTEGER NOT NULL, robot TEXT NOT NULL,
    side TEXT NOT NULL, entrant TEXT NOT NULL,
    survival REAL NOT NULL, last_survivor REAL NOT NULL, bullet_damage REAL NOT NULL, bullet_kill REAL NOT NULL,
    ram_damage REAL NOT NULL, ram_kill REAL NOT NULL, total REAL NOT NULL, damage_dealt REAL NOT NULL,
    survived INTEGER NOT NULL, won INTEGER NOT NULL, length INTEGER NOT NULL, epsilon REAL,
    PRIMARY KEY (match_key, round, robot)
);
"""


class StoreError(ValueError):
    """A store that cannot be used as asked; the message names the file and what is wrong."""


def canonical(config: dict[str, Any]) -> str:
    return json.dumps(config, sort_keys=True, separators=(",", ":"))


def _differences(stored: dict[str, Any], wanted: dict[str, Any]) -> list[str]:
    keys = sorted(set(stored) | set(wanted))
    return [
        f"{k}: store has {stored.get(k)!r}, this run {wanted.get(k)!r}" for k in keys if stored.get(k) != wanted.get(k)
    ]


def _check_path(path: Path) -> None:
    if path.is_dir():
        raise StoreError(f"--db {str(path)!r} is a directory; give a file path such as results/tournament.sqlite")
    if path.exists():
        with path.open("rb") as f:
            head = f.read(16)
        if head and head != b"SQLite format 3\x00":
            raise StoreError(
                f"--db {str(path)!r} is not an SQLite file (not an aemadm-arena store); refusing to touch it"
            )


def _read_meta(path: Path) -> dict[str, str]:
    """The ``meta`` table of an existing file, opened read-only, or a StoreError saying it is not ours."""
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        try:
            meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
        finally:
            con.close()
    except sqlite3.DatabaseError as exc:
        raise StoreError(f"--db {str(path)!r} is not an aemadm-arena store ({exc})") from None
    if meta.get("app") != APP:
        raise StoreError(f"--db {str(path)!r} is an SQLite file but not an aemadm-arena store")
    if meta.get("schema_version") != str(SCHEMA_VERSION):
        raise StoreError(
            f"--db {str(path)!r} has schema version {meta.get('schema_version')}; this version reads {SCHEMA_VERSION}"
        )
    return meta


class Store:
    """An open store for one tournament configuration; use as a context manager."""

    def __init__(self, path: str | os.PathLike[str], config: dict[str, Any]) -> None:
        self.path = Path(path)
        _check_path(self.path)
        existing = self.path.exists() and self.path.stat().st_size > 0
        if existing:
            stored = json.loads(_read_meta(self.path)["config"])
            diff = _differences(stored, json.loads(canonical(config)))
            if diff:
                raise StoreError(
                    f"--db {str(self.path)!r} holds another tournament ({'; '.join(diff)}); "
                    "use another --db or the same arguments"
                )
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._lock = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self._lock)
            raise StoreError(
                f"--db {str(self.path)!r} is being run by another process; wait for it or use another --db"
            ) from None
        self.con = sqlite3.connect(self.path, isolation_level=None)
        self.con.execute("PRAGMA journal_mode=WAL")
        self.con.execute("PRAGMA synchronous=NORMAL")
        if not existing:
            with self.transaction():  # DDL is transactional in SQLite: a killed creation leaves an empty file
                for statement in SCHEMA.split(";"):
                    if statement.strip():
                        self.con.execute(statement.replace("CREATE TABLE", "CREATE TABLE IF NOT EXISTS"))
                self.con.executemany(
                    "INSERT OR REPLACE INTO meta VALUES (?, ?)",
                    [("app", APP), ("schema_version", str(SCHEMA_VERSION)), ("config", canonical(config))],
                )

    def transaction(self) -> Any:
        store = self

        class _Tx:
            def __enter__(self) -> None:
                store.con.execute("BEGIN IMMEDIATE")

            def __exit__(self, kind: Any, *_: Any) -> None:
                store.con.execute("ROLLBACK" if kind else "COMMIT")

        return _Tx()

    def finished(self) -> set[str]:
        return {key for (key,) in self.con.execute("SELECT match_key FROM matches")}

    def add_match(self, key: str, blue: str, red: str, seed_index: int, wall_s: float, rows: Iterable[dict]) -> None:
        """Store one finished match and all its rounds in one transaction."""
        with self.transaction():
            self.con.execute("INSERT INTO matches VALUES (?, ?, ?, ?, ?)", (key, blue, red, seed_index, wall_s))
            self.con.executemany(
                f"INSERT INTO rounds VALUES ({', '.join('?' * len(ROUND_COLUMNS))})",
                [tuple(({"match_key": key} | row)[c] for c in ROUND_COLUMNS) for row in rows],
            )

    def close(self) -> None:
        self.con.close()
        os.close(self._lock)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *_: Any) -> None:
        self.close()


def read_store(path: str | os.PathLike[str]) -> tuple[dict[str, Any], list[dict[str, Any]], list[dict[str, Any]]]:
    """``(config, matches, rounds)`` of a store, read-only, in match-key, round and robot order."""
    path = Path(path)
    if not path.exists():
        raise StoreError(f"--db {str(path)!r} does not exist; run a tournament first")
    _check_path(path)
    meta = _read_meta(path)
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    con.row_factory = sqlite3.Row
    try:
        matches = [dict(r) for r in con.execute("SELECT * FROM matches ORDER BY match_key")]
        rounds = [dict(r) for r in con.execute("SELECT * FROM rounds ORDER BY match_key, round, robot")]
    finally:
        con.close()
    for row in rounds:
        row["survived"], row["won"] = bool(row["survived"]), bool(row["won"])
    return json.loads(meta["config"]), matches, rounds
