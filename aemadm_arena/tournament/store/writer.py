"""Writing a store: :class:`Store`, the one writer (the parent process), locked against a second one.

Each finished match is one transaction (its match row, with its round count and digests, and its round
rows), so a run killed at any moment leaves every finished match whole and no partial one. Opening checks
every stored match (every column against its digest, and the configuration) and removes a damaged one to be
replayed; a store of an older schema is upgraded in the same open.
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from aemadm_arena.tournament.records import TournamentRecord
from aemadm_arena.tournament.store._files import check_path, config_of, empty_sqlite, read_meta
from aemadm_arena.tournament.store.integrity import match_digest, problems
from aemadm_arena.tournament.store.reader import read_columns, read_matches
from aemadm_arena.tournament.store.schema import (
    APP,
    ROUND_COLUMNS,
    SCHEMA,
    SCHEMA_VERSION,
    RoundRow,
    StoreError,
    canonical,
)

__all__ = ["Store"]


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
            diff.append(
                f"{group}: this run lacks {', '.join(missing)} (a ladder only adds; to remove an entrant and its "
                f"matches from the store, add --drop {','.join(missing)})"
            )
        if changed:
            diff.append(f"{group}: {', '.join(changed)} changed (store has {[old[k] for k in changed]!r})")
        added += sorted(set(new) - set(old))
    return added, diff


def _without(stored: dict[str, Any], wanted: dict[str, Any], labels: list[str], path: Path) -> dict[str, Any]:
    """The stored configuration less the entrants ``labels``; a StoreError if one is not stored, or still
    wanted by this run."""
    held = {e["label"] for group in ("entrants", "opponents") for e in stored.get(group, [])}
    unknown = [label for label in labels if label not in held]
    if unknown:
        raise StoreError(f"--drop: {str(path)!r} has no entrant {unknown[0]!r} (it holds {', '.join(sorted(held))})")
    kept = [label for label in labels for group in ("entrants", "opponents") for e in wanted.get(group, [])
            if e["label"] == label]  # fmt: skip
    if kept:
        raise StoreError(f"--drop {kept[0]!r}: it is still among this run's entrants; leave it out of them too")
    gone = set(labels)
    return {
        **stored,
        **{g: [e for e in stored.get(g, []) if e["label"] not in gone] for g in ("entrants", "opponents")},
    }


class Store:
    """An open store for one tournament configuration; use as a context manager."""

    def __init__(self, path: str | os.PathLike[str], config: TournamentRecord, *, drop: Sequence[str] = ()) -> None:
        """Open (or make) the store at ``path`` for ``config``: the same tournament, or a ladder of it. ``drop``:
        labels of stored entrants to remove first, with every match they played (the way on after a broken
        entrant: the rest of the store stays, and the run plays on without it)."""
        self.path = Path(path)
        check_path(self.path)
        existing = self.path.exists() and self.path.stat().st_size > 0 and not empty_sqlite(self.path)
        #: labels this run adds to a stored tournament (a ladder); empty for a new store or the same config
        self.added: list[str] = []
        #: matches removed with the dropped entrants
        self.dropped = 0
        wanted = json.loads(canonical(config))
        if drop and not existing:
            raise StoreError(f"--drop: {str(self.path)!r} holds no tournament yet, so nothing can be dropped")
        if existing:
            stored: dict[str, Any] = dict(config_of(self.path, read_meta(self.path)))
            if drop:
                stored = _without(stored, wanted, list(drop), self.path)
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
        #: matches that failed their check on opening (edited or incomplete) and were removed to be replayed
        self.replayed: dict[str, str] = {}
        if existing:
            if drop:
                self._drop_entrants(list(drop), stored)
            self._upgrade_and_check(json.loads(canonical(config)))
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

    def _drop_entrants(self, labels: list[str], remaining: Mapping[str, Any]) -> None:
        """Remove every match ``labels`` played and store ``remaining`` as the configuration, in one transaction."""
        marks = ", ".join("?" * len(labels))
        query = f"SELECT match_key FROM matches WHERE blue IN ({marks}) OR red IN ({marks})"
        keys = [k for (k,) in self.con.execute(query, (*labels, *labels))]
        with self.transaction():
            for table in ("rounds", "matches"):
                self.con.executemany(f"DELETE FROM {table} WHERE match_key = ?", [(k,) for k in keys])
            self.con.execute("UPDATE meta SET value = ? WHERE key = 'config'", (canonical(remaining),))
        self.dropped = len(keys)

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

    @property
    def inherited_fds(self) -> tuple[int, ...]:
        """The descriptors a forked worker inherits and must close: the lock (its ``flock`` lives as long
        as any process holds the descriptor)."""
        return (self._lock,)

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

    def _upgrade_and_check(self, config: TournamentRecord) -> None:
        """Check every stored match, every column, and remove the damaged ones (:attr:`replayed`); a store
        of schema 2 or 3 is checked by its own digest, then takes schema 4: a digest for every column, and
        no packed copy of the numbers (schema 3's ``packed`` table goes)."""
        (version,) = self.con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        legacy = version != str(SCHEMA_VERSION)
        matches = read_matches(self.con)
        table = read_columns(self.con, ROUND_COLUMNS)
        columns = {c: table.column(c) for c in ROUND_COLUMNS}
        self.replayed = problems(config, matches, columns, legacy=legacy)
        with self.transaction():
            for key in self.replayed:
                for table_name in ("rounds", "matches"):
                    self.con.execute(f"DELETE FROM {table_name} WHERE match_key = ?", (key,))
            if legacy:
                self.con.executemany(
                    "UPDATE matches SET digest = ? WHERE match_key = ?",
                    [(digest, key) for key, digest in _digests(columns).items() if key not in self.replayed],
                )
                self.con.execute("DROP TABLE IF EXISTS packed")
                self.con.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),))

    def add_match(
        self, key: str, blue: str, red: str, seed_index: int, wall_s: float, rows: Iterable[RoundRow]
    ) -> None:
        """Store one finished match and all its rounds, with their count and digests, in one transaction."""
        ordered = sorted(({"match_key": key} | row.as_dict() for row in rows), key=lambda r: (r["round"], r["robot"]))
        digest = match_digest({c: [r[c] for r in ordered] for c in ROUND_COLUMNS})
        count = len({r["round"] for r in ordered})
        with self.transaction():
            self.con.execute(
                "INSERT INTO matches VALUES (?, ?, ?, ?, ?, ?, ?)", (key, blue, red, seed_index, wall_s, count, digest)
            )
            self.con.executemany(
                f"INSERT INTO rounds ({', '.join(ROUND_COLUMNS)}) VALUES ({', '.join('?' * len(ROUND_COLUMNS))})",
                [tuple(row[c] for c in ROUND_COLUMNS) for row in ordered],
            )

    def close(self) -> None:
        self.con.close()
        os.close(self._lock)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *_: Any) -> None:
        self.close()


def _digests(columns: dict[str, Sequence[Any]]) -> dict[str, str]:
    """Every match's schema-4 digest, from all round columns in (match key, round, robot) order."""
    keys = columns["match_key"]
    out, start = {}, 0
    while start < len(keys):
        stop = start
        while stop < len(keys) and keys[stop] == keys[start]:
            stop += 1
        out[keys[start]] = match_digest({c: values[start:stop] for c, values in columns.items()})
        start = stop
    return out
