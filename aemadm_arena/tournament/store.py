"""The results store: one SQLite file (stdlib ``sqlite3``, WAL), written only by the parent process.

Tables: ``meta`` (``app``, ``schema_version`` and the tournament's ``config`` as canonical JSON),
``matches`` (one row per finished match, with its round count and a SHA-256 digest of what the leaderboard
reads of its rounds), ``rounds`` (one row per round and robot) and ``packed`` (per match, what the
leaderboard reads, packed: its robots once, every round's totals and winners as two arrays, so a
leaderboard reads one row per match instead of one per robot and round). Each finished match is one
transaction, so a run killed at any moment leaves every finished match whole and no partial one; rerunning the same
command skips the finished matches.

Every read checks each match against its digest and the configuration (its rounds numbered 0.. in order,
as many as the configuration says, every robot in every round; the rows always, and the packed numbers too
where it reads those, as the leaderboard does) and refuses a store whose rounds were edited, deleted or
added, with one line naming the match. The tournament command replays such matches instead (it says how
many). A file whose creation did not finish (an SQLite file with no tables, as a full disk leaves) is made
anew by the next run.

The digest is an integrity check, not a security boundary: an unkeyed SHA-256 catches damage, a truncated
write and a hand edit of a row, but not a forger who edits a match and recomputes its digest. A store is as
trustworthy as whoever could write it.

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

import bisect
import fcntl
import hashlib
import json
import os
import sqlite3
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, overload

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

if TYPE_CHECKING:
    from aemadm_arena.envs.tank_arena.result import RoundResult

__all__ = [
    "APP",
    "SCHEMA_VERSION",
    "Packed",
    "RoundRow",
    "Rounds",
    "Store",
    "StoreContents",
    "StoreError",
    "read_store",
]

APP = "aemadm-arena tournament"
SCHEMA_VERSION = 3  # 2: match keys name the entrants (JSON [blue, red, seed index]), ladders, digests; 3: packed
#: versions this one reads; a version-2 store gains its packed table when a tournament next opens it
READABLE = (2, 3)


@dataclass(frozen=True)
class RoundRow:
    """One robot's round in a match, as stored: the env's :class:`RobotResult` with the round's index, the
    robot's entrant, whether its side won, the round's length and, for epsilon-based learners, the mean
    epsilon it used. The store's ``rounds`` columns are its fields after ``match_key``."""

    round: int
    robot: str
    side: str
    entrant: str
    survival: float
    last_survivor: float
    bullet_damage: float
    bullet_kill: float
    ram_damage: float
    ram_kill: float
    total: float
    damage_dealt: float
    survived: bool
    won: bool
    length: int
    epsilon: float | None

    @classmethod
    def of(
        cls, result: RoundResult, round_index: int, entrants: Sequence[str], epsilons: Sequence[float | None]
    ) -> list[RoundRow]:
        """The rows of one round: one per robot of ``result``, with its entrant's label and mean epsilon."""
        return [
            cls(
                round=round_index,
                entrant=entrant,
                won=result.winner == robot.side,
                length=result.length,
                epsilon=epsilon,
                **asdict(robot),
            )
            for robot, entrant, epsilon in zip(result.robots, entrants, epsilons, strict=True)
        ]

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


ROUND_COLUMNS = ("match_key", *(f.name for f in fields(RoundRow)))
MATCH_COLUMNS = ("match_key", "blue", "red", "seed_index", "wall_s", "rounds", "digest")
#: the round columns a match's digest covers (what the leaderboard reads)
DIGESTED = ("match_key", "round", "robot", "side", "entrant", "total", "won")
SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE matches (
    match_key TEXT PRIMARY KEY, blue TEXT NOT NULL, red TEXT NOT NULL, seed_index INTEGER NOT NULL,
    wall_s REAL NOT NULL, rounds INTEGER NOT NULL, digest TEXT NOT NULL
);
CREATE TABLE rounds (
    match_key TEXT NOT NULL REFERENCES matches(match_key), round INTEGER NOT NULL, robot TEXT NOT NULL,
    side TEXT NOT NULL, entrant TEXT NOT NULL,
    survival REAL NOT NULL, last_survivor REAL NOT NULL, bullet_damage REAL NOT NULL, bullet_kill REAL NOT NULL,
    ram_damage REAL NOT NULL, ram_kill REAL NOT NULL, total REAL NOT NULL, damage_dealt REAL NOT NULL,
    survived INTEGER NOT NULL, won INTEGER NOT NULL, length INTEGER NOT NULL, epsilon REAL,
    PRIMARY KEY (match_key, round, robot)
);
CREATE TABLE packed (
    match_key TEXT PRIMARY KEY REFERENCES matches(match_key), robots TEXT NOT NULL, totals BLOB NOT NULL,
    won BLOB NOT NULL
);
"""
PACKED_TABLE = SCHEMA[SCHEMA.index("CREATE TABLE packed") :].strip().rstrip(";")


class StoreError(ArgumentValueError):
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
            f"{' and '.join(map(str, READABLE))}"
        )
    return meta


def match_digest(
    rounds: Sequence[int] | np.ndarray, robots: Sequence[str], sides: Sequence[str], entrants: Sequence[str],
    totals: Sequence[float] | np.ndarray, won: Sequence[Any] | np.ndarray,
) -> str:  # fmt: skip
    """SHA-256 of one match's round rows (in round, robot order): what the leaderboard reads of them."""
    h = hashlib.sha256()
    for texts in (robots, sides, entrants):
        h.update("\0".join(texts).encode("utf-8") + b"\1")
    h.update(np.asarray(rounds, dtype="<i8").tobytes())
    h.update(np.asarray(totals, dtype="<f8").tobytes())
    h.update(np.asarray(won, dtype=np.uint8).tobytes())
    return h.hexdigest()


@dataclass(frozen=True)
class Packed:
    """One match's packed numbers: its robots (name, side, entrant) in name order, and per round and robot
    (round-major) the score total and whether it won."""

    key: str
    robots: tuple[tuple[str, str, str], ...]
    totals: NDArray[np.float64]  # (rounds, robots)
    won: NDArray[np.bool_]  # (rounds, robots)

    @classmethod
    def of_rows(cls, key: str, ordered: Sequence[Mapping[str, Any]]) -> Packed:
        """From a match's rows in (round, robot) order, every robot in every round."""
        robots = tuple(dict.fromkeys((r["robot"], r["side"], r["entrant"]) for r in ordered))
        shape = (len(ordered) // max(len(robots), 1), len(robots))
        totals = np.array([r["total"] for r in ordered], dtype="<f8").reshape(shape)
        won = np.array([bool(r["won"]) for r in ordered], dtype=bool).reshape(shape)
        return cls(key, robots, totals, won)

    @classmethod
    def of_record(cls, key: str, robots: str, totals: bytes, won: bytes) -> Packed:
        """From its ``packed`` row."""
        names = tuple(tuple(r) for r in json.loads(robots))
        width = max(len(names), 1)
        return cls(
            key,
            names,
            np.frombuffer(totals, dtype="<f8").reshape(-1, width),
            np.frombuffer(won, dtype=np.uint8).astype(bool).reshape(-1, width),
        )

    def record(self) -> tuple[str, str, bytes, bytes]:
        """Its ``packed`` row."""
        return (
            self.key,
            json.dumps([list(r) for r in self.robots]),
            np.ascontiguousarray(self.totals, dtype="<f8").tobytes(),
            self.won.astype(np.uint8).tobytes(),
        )

    @property
    def rounds(self) -> int:
        return int(self.totals.shape[0])

    def columns(self) -> dict[str, list[Any]]:
        """The digested columns of its rows, in (round, robot) order."""
        n = self.rounds
        return {
            "match_key": [self.key] * (n * len(self.robots)),
            "round": np.repeat(np.arange(n), len(self.robots)).tolist(),
            "robot": [r for r, _, _ in self.robots] * n,
            "side": [s for _, s, _ in self.robots] * n,
            "entrant": [e for _, _, e in self.robots] * n,
            "total": self.totals.ravel().tolist(),
            "won": self.won.ravel().astype(int).tolist(),
        }

    def digest(self) -> str:
        """:func:`match_digest` of the rows it packs."""
        n = self.rounds
        return match_digest(
            np.repeat(np.arange(n), len(self.robots)),
            [r for r, _, _ in self.robots] * n,
            [s for _, s, _ in self.robots] * n,
            [e for _, _, e in self.robots] * n,
            self.totals.ravel(),
            self.won.ravel(),
        )


def _pack_or_none(key: str, ordered: Sequence[Mapping[str, Any]]) -> Packed | None:
    """The pack of a match's rows, or None where they are not every robot in every round (damaged)."""
    try:
        return Packed.of_rows(key, ordered)
    except ValueError:
        return None


def _unpack(rows: Iterable[tuple[Any, ...]]) -> dict[str, Packed | None]:
    """``packed`` rows by match key; None for one that cannot be read (its blobs' sizes do not fit)."""
    packs: dict[str, Packed | None] = {}
    for row in rows:
        try:
            packs[row[0]] = Packed.of_record(*row)
        except (ValueError, TypeError):
            packs[row[0]] = None
    return packs


def _packed_problems(
    config: dict[str, Any], matches: Sequence[dict[str, Any]], packs: Mapping[str, Packed | None]
) -> dict[str, str]:
    """``{match key: what is wrong}`` for every match whose packed numbers fail its digest or the configuration."""
    try:
        robots = int(sum(config["arena"]["team_sizes"]))
        rounds, sprt = int(config["rounds"]), bool(config.get("sprt"))
    except (KeyError, TypeError, ValueError):
        return {"(configuration)": "the stored configuration lacks its arena's team sizes or rounds"}
    listed = {m["match_key"]: m for m in matches}
    problems = {key: "has packed numbers but no match row" for key in packs if key not in listed}
    for key, match in listed.items():
        pack, n = packs.get(key), match["rounds"]
        if key not in packs:
            problems[key] = "has no packed numbers"
        elif pack is None or pack.won.shape != pack.totals.shape:
            problems[key] = "has packed numbers that cannot be read"
        elif len(pack.robots) != robots or pack.rounds != n:
            problems[key] = (
                f"packs {pack.rounds} rounds of {len(pack.robots)} robots, its match row says {n} of {robots}"
            )
        elif n > rounds or (n < rounds and not sprt) or n < 1:
            problems[key] = f"has {n} rounds, the configuration plays {rounds}"
        elif pack.digest() != match["digest"]:
            problems[key] = "does not match its digest (its packed numbers were edited)"
    return problems


def _problems(
    config: dict[str, Any], matches: Sequence[dict[str, Any]], columns: Mapping[str, Sequence[Any]]
) -> dict[str, str]:
    """``{match key: what is wrong}`` for every match that fails its digest or the configuration."""
    keys = columns["match_key"]
    listed = {m["match_key"]: m for m in matches}
    problems = {key: "has rounds but no match row" for key in dict.fromkeys(keys) if key not in listed}
    try:
        robots = int(sum(config["arena"]["team_sizes"]))
        rounds, sprt = int(config["rounds"]), bool(config.get("sprt"))
    except (KeyError, TypeError, ValueError):
        return {"(configuration)": "the stored configuration lacks its arena's team sizes or rounds"}
    numbers = {c: np.asarray(columns[c], dtype=dtype) for c, dtype in (("round", "<i8"), ("total", "<f8"),
                                                                       ("won", np.uint8))}  # fmt: skip
    for key, match in listed.items():
        start, stop = bisect.bisect_left(keys, key), bisect.bisect_right(keys, key)
        part = slice(start, stop)
        n = match["rounds"]
        if stop - start != n * robots:
            problems[key] = f"has {stop - start} round rows, its match row says {n} rounds of {robots} robots"
        elif n > rounds or (n < rounds and not sprt) or n < 1:
            problems[key] = f"has {n} rounds, the configuration plays {rounds}"
        elif not np.array_equal(numbers["round"][part], np.repeat(np.arange(n), robots)):
            problems[key] = "has its rounds out of order or missing"
        elif match_digest(
            numbers["round"][part], columns["robot"][part], columns["side"][part], columns["entrant"][part],
            numbers["total"][part], numbers["won"][part],
        ) != match["digest"]:  # fmt: skip
            problems[key] = "does not match its digest (its rounds were edited)"
    return problems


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


def _empty_sqlite(path: Path) -> bool:
    """An SQLite file without a single table: a store whose creation did not finish."""
    try:
        con = connect_readonly(path)
        try:
            return con.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()[0] == 0
        finally:
            con.close()
    except sqlite3.DatabaseError:
        return False


class Store:
    """An open store for one tournament configuration; use as a context manager."""

    def __init__(self, path: str | os.PathLike[str], config: dict[str, Any], *, drop: Sequence[str] = ()) -> None:
        """Open (or make) the store at ``path`` for ``config``: the same tournament, or a ladder of it. ``drop``:
        labels of stored entrants to remove first, with every match they played (the way on after a broken
        entrant: the rest of the store stays, and the run plays on without it)."""
        self.path = Path(path)
        _check_path(self.path)
        existing = self.path.exists() and self.path.stat().st_size > 0 and not _empty_sqlite(self.path)
        #: labels this run adds to a stored tournament (a ladder); empty for a new store or the same config
        self.added: list[str] = []
        #: matches removed with the dropped entrants
        self.dropped = 0
        wanted = json.loads(canonical(config))
        if drop and not existing:
            raise StoreError(f"--drop: {str(self.path)!r} holds no tournament yet, so nothing can be dropped")
        if existing:
            stored = _config_of(self.path, _read_meta(self.path))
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
            self._upgrade()
            if drop:
                self._drop_entrants(list(drop), stored)
            self._drop_damaged(json.loads(canonical(config)))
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

    def _drop_entrants(self, labels: list[str], remaining: dict[str, Any]) -> None:
        """Remove every match ``labels`` played and store ``remaining`` as the configuration, in one transaction."""
        marks = ", ".join("?" * len(labels))
        query = f"SELECT match_key FROM matches WHERE blue IN ({marks}) OR red IN ({marks})"
        keys = [k for (k,) in self.con.execute(query, (*labels, *labels))]
        with self.transaction():
            for table in ("rounds", "packed", "matches"):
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

    def _upgrade(self) -> None:
        """A version-2 store gains its packed table, filled from its rows (a damaged match's pack fails its
        digest like its rows, and is replayed with them)."""
        (version,) = self.con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        if version == str(SCHEMA_VERSION):
            return
        rows = self.con.execute(f"SELECT {', '.join(DIGESTED)} FROM rounds ORDER BY match_key, round, robot").fetchall()
        by_match: dict[str, list[dict[str, Any]]] = {}
        for row in rows:
            by_match.setdefault(row[0], []).append(dict(zip(DIGESTED, row, strict=True)))
        with self.transaction():
            self.con.execute(PACKED_TABLE)
            self.con.executemany(
                "INSERT INTO packed VALUES (?, ?, ?, ?)",
                [pack.record() for key, ordered in by_match.items() if (pack := _pack_or_none(key, ordered))],
            )
            self.con.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),))

    def _drop_damaged(self, config: dict[str, Any]) -> None:
        matches = [dict(zip(MATCH_COLUMNS, r, strict=True)) for r in self.con.execute(
            f"SELECT {', '.join(MATCH_COLUMNS)} FROM matches")]  # fmt: skip
        rows = self.con.execute(f"SELECT {', '.join(DIGESTED)} FROM rounds ORDER BY match_key, round, robot").fetchall()
        table = Rounds(rows, DIGESTED)
        packs = _unpack(self.con.execute("SELECT * FROM packed"))
        self.replayed = _packed_problems(config, matches, packs) | _problems(
            config, matches, {c: table.column(c) for c in DIGESTED}
        )
        if self.replayed:
            with self.transaction():
                for key in self.replayed:
                    for table_name in ("rounds", "packed", "matches"):
                        self.con.execute(f"DELETE FROM {table_name} WHERE match_key = ?", (key,))

    def add_match(
        self, key: str, blue: str, red: str, seed_index: int, wall_s: float, rows: Iterable[RoundRow]
    ) -> None:
        """Store one finished match and all its rounds, with their count and digest, in one transaction."""
        ordered = sorted(({"match_key": key} | row.as_dict() for row in rows), key=lambda r: (r["round"], r["robot"]))

        def column(name: str) -> list[Any]:
            return [r[name] for r in ordered]

        digest = match_digest(*map(column, DIGESTED[1:]))
        count = len({r["round"] for r in ordered})
        with self.transaction():
            self.con.execute(
                "INSERT INTO matches VALUES (?, ?, ?, ?, ?, ?, ?)", (key, blue, red, seed_index, wall_s, count, digest)
            )
            self.con.execute("INSERT INTO packed VALUES (?, ?, ?, ?)", Packed.of_rows(key, ordered).record())
            self.con.executemany(
                f"INSERT INTO rounds VALUES ({', '.join('?' * len(ROUND_COLUMNS))})",
                [tuple(row[c] for c in ROUND_COLUMNS) for row in ordered],
            )

    def close(self) -> None:
        self.con.close()
        os.close(self._lock)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *_: Any) -> None:
        self.close()


class Rounds(Sequence[dict[str, Any]]):
    """A store's round rows, read at once and kept column by column: each item is a row's dict
    (``survived`` and ``won`` as bools), made when asked for; :meth:`column` gives one column whole (what
    the leaderboard reads)."""

    def __init__(self, rows: list[tuple[Any, ...]], columns: Sequence[str] = ROUND_COLUMNS) -> None:
        self.columns = tuple(columns)
        transposed = list(zip(*rows, strict=True)) if rows else [() for _ in self.columns]
        self._columns: dict[str, Sequence[Any]] = dict(zip(self.columns, transposed, strict=True))
        self._length = len(rows)

    #: the matches packed, where the rows were read that way (the leaderboard reads these directly)
    packed: tuple[Packed, ...] | None = None

    @classmethod
    def from_packed(cls, packs: Sequence[Packed]) -> Rounds:
        """The digested columns of packed matches (in match-key order); the columns are made when asked for."""
        table = cls([], DIGESTED)
        table.packed = tuple(packs)
        table._columns = {}
        table._length = sum(p.rounds * len(p.robots) for p in packs)
        return table

    @classmethod
    def from_columns(cls, columns: Mapping[str, Sequence[Any]]) -> Rounds:
        """Rows given column by column (each the same length)."""
        table = cls([], tuple(columns))
        table._columns = dict(columns)
        table._length = len(next(iter(columns.values()), ()))
        return table

    def __len__(self) -> int:
        return self._length

    @overload
    def __getitem__(self, index: int) -> dict[str, Any]: ...
    @overload
    def __getitem__(self, index: slice) -> list[dict[str, Any]]: ...
    def __getitem__(self, index: int | slice) -> dict[str, Any] | list[dict[str, Any]]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(self._length))]
        if not -self._length <= index < self._length:
            raise IndexError(f"round row {index} of {self._length}")
        return self._row(tuple(self.column(c)[index] for c in self.columns))

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return (self._row(values) for values in zip(*(self.column(c) for c in self.columns), strict=True))

    def _row(self, values: tuple[Any, ...]) -> dict[str, Any]:
        row = dict(zip(self.columns, values, strict=True))
        for flag in ("survived", "won"):
            if flag in row:
                row[flag] = bool(row[flag])
        return row

    def column(self, name: str) -> Sequence[Any]:
        """Every row's value of ``name``, in row order (match key, round, robot), as one tuple."""
        if not self._columns and self.packed is not None and self._length:
            parts = [p.columns() for p in self.packed]
            self._columns = {c: tuple(v for part in parts for v in part[c]) for c in self.columns}
        return self._columns.get(name, ()) if self.packed is not None else self._columns[name]


class StoreContents(NamedTuple):
    """What :func:`read_store` reads: the tournament's configuration, its finished matches (one dict of
    :data:`MATCH_COLUMNS` each) and their rounds."""

    config: dict[str, Any]
    matches: list[dict[str, Any]]
    rounds: Rounds


def read_store(path: str | os.PathLike[str], *, columns: Sequence[str] = ROUND_COLUMNS) -> StoreContents:
    """``(config, matches, rounds)`` of a store, read-only, in match-key, round and robot order.

    ``columns`` reads only those round columns (the leaderboard needs
    :data:`~aemadm_arena.tournament.leaderboard.NEEDED`; a store of 100,000 rounds reads in half the time).
    """
    unknown = sorted(set(columns) - set(ROUND_COLUMNS))
    if unknown:
        raise ArgumentValueError(f"columns: no round column {', '.join(unknown)} (known: {', '.join(ROUND_COLUMNS)})")
    columns = tuple(dict.fromkeys([*columns, *(c for c in DIGESTED if c not in columns)]))  # the check reads them
    path = Path(path)
    if not path.exists():
        raise StoreError(f"--db {str(path)!r} does not exist; run a tournament first")
    _check_path(path)
    if _empty_sqlite(path):
        raise StoreError(f"--db {str(path)!r} holds no tournament (its creation did not finish); run one")
    meta = _read_meta(path)
    con = connect_readonly(path)
    try:
        con.execute("BEGIN")  # one snapshot for both tables, even while a tournament writes
        matches = [dict(zip(MATCH_COLUMNS, r, strict=True)) for r in con.execute(
            f"SELECT {', '.join(MATCH_COLUMNS)} FROM matches ORDER BY match_key")]  # fmt: skip
        packs = _read_packed(con, meta) if set(columns) <= set(DIGESTED) else None
        table = _read_compact(con) if set(columns) <= set(DIGESTED) else None
        if table is None:
            listed = ", ".join(columns)
            rows = con.execute(f"SELECT {listed} FROM rounds ORDER BY match_key, round, robot").fetchall()
            table = Rounds(rows, columns)
    finally:
        con.close()
    config = _config_of(path, meta)
    # the rows are checked even where the packed numbers are what is read: a user's SQL reads the rows
    problems = _problems(config, matches, {c: table.column(c) for c in DIGESTED})
    if packs is not None:
        problems |= _packed_problems(config, matches, packs)
        table = Rounds.from_packed([p for m in matches if (p := packs.get(m["match_key"])) is not None])
    if problems:
        key, what = next(iter(sorted(problems.items())))
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise StoreError(
            f"--db {str(path)!r} is damaged: match {key} {what}{more}; rerun its tournament command to replay "
            "the damaged matches"
        )
    return StoreContents(config, matches, table)


def _read_packed(con: sqlite3.Connection, meta: Mapping[str, str]) -> dict[str, Packed | None] | None:
    """Every match's packed numbers, or None for a store without them (version 2: the rows are read)."""
    if meta.get("schema_version") != str(SCHEMA_VERSION):
        return None
    return _unpack(con.execute("SELECT * FROM packed ORDER BY match_key"))


def _read_compact(con: sqlite3.Connection) -> Rounds | None:
    """The digested columns, reading per row only the numbers: a match's robots (name, side, entrant) are the
    same in every round, so they are read once per match and repeated. None where a match's rows do not
    have that shape (the caller then reads every row, and the checks say what is wrong)."""
    counts = con.execute("SELECT match_key, COUNT(*) FROM rounds GROUP BY match_key ORDER BY match_key").fetchall()
    robots: dict[str, list[tuple[str, str, str]]] = {}
    for key, robot, side, entrant in con.execute(
        "SELECT DISTINCT match_key, robot, side, entrant FROM rounds ORDER BY match_key, robot"
    ):
        robots.setdefault(key, []).append((robot, side, entrant))
    if any(n % len(robots[key]) or len({r for r, _, _ in robots[key]}) != len(robots[key]) for key, n in counts):
        return None
    numbers = con.execute("SELECT round, total, won FROM rounds ORDER BY match_key, round, robot").fetchall()
    keys: list[str] = []
    names: list[str] = []
    sides: list[str] = []
    entrants: list[str] = []
    for key, n in counts:
        per_round = robots[key]
        repeat = n // len(per_round)
        keys += [key] * n
        names += [r for r, _, _ in per_round] * repeat
        sides += [s for _, s, _ in per_round] * repeat
        entrants += [e for _, _, e in per_round] * repeat
    rounds, totals, won = zip(*numbers, strict=True) if numbers else ((), (), ())
    return Rounds.from_columns(
        {
            "match_key": keys,
            "round": rounds,
            "robot": names,
            "side": sides,
            "entrant": entrants,
            "total": totals,
            "won": won,
        }
    )


def _config_of(path: Path, meta: dict[str, str]) -> dict[str, Any]:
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
    return config
