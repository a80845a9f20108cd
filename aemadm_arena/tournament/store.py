"""The results store: one SQLite file (stdlib ``sqlite3``, WAL), written only by the parent process.

Tables: ``meta`` (``app``, ``schema_version`` and the tournament's ``config`` as canonical JSON),
``matches`` (one row per finished match) and ``rounds`` (one row per round and robot). Each finished match
is one transaction, so a run killed at any moment leaves every finished match whole and no partial one;
rerunning the same command skips the finished matches.

A store grows into a ladder: opened with a configuration that only adds entrants or opponents to the
stored one (every stored entrant unchanged), it takes the new configuration, and the runner plays only the
pairings not yet played (match keys name the entrants, so the old matches are those of a fresh run of the
full list).

Refused with :class:`StoreError`, the file left as it was: a path that is a directory, a file that is not
SQLite or not ours, another schema version, a store made by another tournament configuration (the message
lists what differs), a file or folder this process may not write, and a store another process is running
(an exclusive ``flock`` on the file, which the OS releases when that process dies, even by SIGKILL).
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, overload

__all__ = ["APP", "SCHEMA_VERSION", "Rounds", "Store", "StoreError", "read_store"]

APP = "aemadm-arena tournament"
SCHEMA_VERSION = 2  # 2: match keys name the entrants (JSON [blue, red, seed index]), ladders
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
MATCH_COLUMNS = ("match_key", "blue", "red", "seed_index", "wall_s")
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


def _ladder(stored: dict[str, Any], wanted: dict[str, Any]) -> tuple[list[str], list[str]]:
    """``(added labels, differences)``: a ladder adds entrants or opponents and changes nothing else."""
    groups = [
        k
        for k in ("entrants", "opponents")
        if all(isinstance(e, dict) and "label" in e for e in [*stored.get(k, []), *wanted.get(k, [])])
    ]
    other = [k for k in sorted(set(stored) | set(wanted)) if k not in groups]
    diff = _differences({k: stored.get(k) for k in other}, {k: wanted.get(k) for k in other})
    added: list[str] = []
    if bool(stored.get("opponents")) != bool(wanted.get("opponents")):
        return added, [*diff, "opponents: a round robin cannot become a tournament against --opponents, or back"]
    for group in groups:
        old = {e["label"]: e for e in stored.get(group, [])}
        new = {e["label"]: e for e in wanted.get(group, [])}
        missing = sorted(set(old) - set(new))
        changed = sorted(k for k in set(old) & set(new) if old[k] != new[k])
        if missing:
            diff.append(f"{group}: this run lacks {', '.join(missing)} (a ladder only adds)")
        if changed:
            diff.append(f"{group}: {', '.join(changed)} changed (store has {[old[k] for k in changed]!r})")
        added += sorted(set(new) - set(old))
    return added, diff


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
        #: labels this run adds to a stored tournament (a ladder); empty for a new store or the same config
        self.added: list[str] = []
        wanted = json.loads(canonical(config))
        if existing:
            stored = json.loads(_read_meta(self.path)["config"])
            if stored != wanted:
                self.added, diff = _ladder(stored, wanted)
                if diff:
                    raise StoreError(
                        f"--db {str(self.path)!r} holds another tournament ({'; '.join(diff)}); "
                        "use another --db or the same arguments"
                    )
        else:
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise StoreError(f"--db {str(self.path)!r}: cannot make its folder ({exc.strerror or exc})") from None
        self._lock = self._open_writable()
        self.con = sqlite3.connect(self.path, isolation_level=None)
        if self.added:
            with self.transaction():
                self.con.execute("UPDATE meta SET value = ? WHERE key = 'config'", (canonical(config),))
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

    def _open_writable(self) -> int:
        """The store's file, opened for writing and locked; a StoreError naming ``--db`` where it cannot be."""
        folder = self.path.parent
        if not os.access(folder, os.W_OK | os.X_OK):
            raise StoreError(
                f"--db {str(self.path)!r}: the folder {str(folder)!r} is not writable (SQLite writes its journal "
                "beside the store); use another --db"
            )
        try:
            lock = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise StoreError(
                f"--db {str(self.path)!r} cannot be opened for writing ({exc.strerror or exc}); use another --db"
            ) from None
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(lock)
            raise StoreError(
                f"--db {str(self.path)!r} is being run by another process; wait for it or use another --db"
            ) from None
        return lock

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


class Rounds(Sequence[dict[str, Any]]):
    """A store's round rows, read at once as tuples: each item is a row's dict (``survived`` and ``won``
    as bools), made when asked for; :meth:`column` gives one column whole (what the leaderboard reads)."""

    def __init__(self, rows: list[tuple[Any, ...]], columns: Sequence[str] = ROUND_COLUMNS) -> None:
        self._rows = rows
        self.columns = tuple(columns)
        self._index = {name: k for k, name in enumerate(self.columns)}

    def __len__(self) -> int:
        return len(self._rows)

    @overload
    def __getitem__(self, index: int) -> dict[str, Any]: ...
    @overload
    def __getitem__(self, index: slice) -> list[dict[str, Any]]: ...
    def __getitem__(self, index: int | slice) -> dict[str, Any] | list[dict[str, Any]]:
        if isinstance(index, slice):
            return [self._row(r) for r in self._rows[index]]
        return self._row(self._rows[index])

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return (self._row(r) for r in self._rows)

    def _row(self, values: tuple[Any, ...]) -> dict[str, Any]:
        row = dict(zip(self.columns, values, strict=True))
        for flag in ("survived", "won"):
            if flag in row:
                row[flag] = bool(row[flag])
        return row

    def column(self, name: str) -> list[Any]:
        """Every row's value of ``name``, in row order (match key, round, robot)."""
        k = self._index[name]
        return [r[k] for r in self._rows]


def read_store(
    path: str | os.PathLike[str], *, columns: Sequence[str] = ROUND_COLUMNS
) -> tuple[dict[str, Any], list[dict[str, Any]], Rounds]:
    """``(config, matches, rounds)`` of a store, read-only, in match-key, round and robot order.

    ``columns`` reads only those round columns (the leaderboard needs
    :data:`~aemadm_arena.tournament.leaderboard.NEEDED`; a store of 100,000 rounds reads in half the time).
    """
    unknown = sorted(set(columns) - set(ROUND_COLUMNS))
    if unknown:
        raise ValueError(f"columns: no round column {', '.join(unknown)} (known: {', '.join(ROUND_COLUMNS)})")
    path = Path(path)
    if not path.exists():
        raise StoreError(f"--db {str(path)!r} does not exist; run a tournament first")
    _check_path(path)
    meta = _read_meta(path)
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        con.execute("BEGIN")  # one snapshot for both tables, even while a tournament writes
        matches = [dict(zip(MATCH_COLUMNS, r, strict=True)) for r in con.execute(
            f"SELECT {', '.join(MATCH_COLUMNS)} FROM matches ORDER BY match_key")]  # fmt: skip
        listed = ", ".join(columns)
        rounds = con.execute(f"SELECT {listed} FROM rounds ORDER BY match_key, round, robot").fetchall()
    finally:
        con.close()
    return json.loads(meta["config"]), matches, Rounds(rounds, columns)
