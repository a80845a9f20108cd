"""Reading a store: :func:`read_store`, the checked rows as :class:`Rounds`, each match's numbers packed."""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple, cast, overload

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.tournament.records import TournamentRecord
from aemadm_arena.tournament.store._files import check_path, config_of, connect_readonly, empty_sqlite, read_meta
from aemadm_arena.tournament.store.integrity import LEGACY_DIGESTED, problems
from aemadm_arena.tournament.store.schema import (
    MATCH_COLUMNS,
    NULLABLE,
    ROUND_COLUMNS,
    SCHEMA_VERSION,
    TEXT_COLUMNS,
    MatchRow,
    StoreError,
    column_kind,
)

__all__ = ["Packed", "Rounds", "StoreContents", "read_columns", "read_store"]


@dataclass(frozen=True)
class Packed:
    """One match's numbers as arrays: its robots (name, side, entrant) in name order, and per round and
    robot (round-major) the score total and whether it won (what the leaderboard reads)."""

    key: str
    robots: tuple[tuple[str, str, str], ...]
    totals: NDArray[np.float64]  # (rounds, robots)
    won: NDArray[np.bool_]  # (rounds, robots)

    @property
    def rounds(self) -> int:
        return int(self.totals.shape[0])


class Rounds(Sequence[dict[str, Any]]):
    """A store's round rows, read at once and kept column by column: each item is a row's dict
    (``survived`` and ``won`` as bools), made when asked for; :meth:`column` gives one column whole.
    :attr:`packed` holds each match's numbers where the rows were read with the leaderboard's columns."""

    def __init__(self, columns: Mapping[str, Sequence[Any]], packed: tuple[Packed, ...] | None = None) -> None:
        self.columns = tuple(columns)
        self._columns = dict(columns)
        self._length = len(next(iter(columns.values()), ()))
        self.packed = packed

    @classmethod
    def from_rows(cls, rows: Sequence[tuple[Any, ...]], columns: Sequence[str]) -> Rounds:
        transposed = list(zip(*rows, strict=True)) if rows else [() for _ in columns]
        return cls(dict(zip(columns, transposed, strict=True)))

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
        return self._row(tuple(self._columns[c][index] for c in self.columns))

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return (self._row(values) for values in zip(*(self._columns[c] for c in self.columns), strict=True))

    def _row(self, values: tuple[Any, ...]) -> dict[str, Any]:
        row = dict(zip(self.columns, values, strict=True))
        for flag in ("survived", "won"):
            if flag in row:
                row[flag] = bool(row[flag])
        return row

    def column(self, name: str) -> Sequence[Any]:
        """Every row's value of ``name``, in row order (match key, round, robot)."""
        return self._columns[name]


class StoreContents(NamedTuple):
    """What :func:`read_store` reads: the tournament's configuration, its finished matches (one dict of
    :data:`MATCH_COLUMNS` each) and their rounds."""

    config: TournamentRecord
    matches: list[MatchRow]
    rounds: Rounds


def read_matches(con: sqlite3.Connection) -> list[MatchRow]:
    """Every finished match of an open store, in match-key order."""
    query = f"SELECT {', '.join(MATCH_COLUMNS)} FROM matches ORDER BY match_key"
    return [cast(MatchRow, dict(zip(MATCH_COLUMNS, r, strict=True))) for r in con.execute(query)]


def read_store(path: str | os.PathLike[str], *, columns: Sequence[str] = ROUND_COLUMNS) -> StoreContents:
    """``(config, matches, rounds)`` of a store, read-only, in match-key, round and robot order.

    ``columns`` reads only those round columns (the leaderboard needs
    :data:`~aemadm_arena.tournament.leaderboard.NEEDED`; a store of 100,000 rounds reads in a fraction of
    the time), and checks each match's digest of each column read; a damaged match is refused in one line.
    """
    unknown = sorted(set(columns) - set(ROUND_COLUMNS))
    if unknown:
        raise ArgumentValueError(f"columns: no round column {', '.join(unknown)} (known: {', '.join(ROUND_COLUMNS)})")
    path = Path(path)
    if not path.exists():
        raise StoreError(f"--db {str(path)!r} does not exist; run a tournament first")
    check_path(path)
    if empty_sqlite(path):
        raise StoreError(f"--db {str(path)!r} holds no tournament (its creation did not finish); run one")
    meta = read_meta(path)
    legacy = meta.get("schema_version") != str(SCHEMA_VERSION)
    checked = ("match_key", "round", *(LEGACY_DIGESTED if legacy else ()))  # what the checks need besides
    wanted = tuple(dict.fromkeys(c for c in ROUND_COLUMNS if c in {*columns, *checked}))
    con = connect_readonly(path)
    try:
        con.execute("BEGIN")  # one snapshot for both tables, even while a tournament writes
        matches = read_matches(con)
        table = read_columns(con, wanted)
    finally:
        con.close()
    config = config_of(path, meta)
    found = problems(config, matches, {c: table.column(c) for c in wanted}, legacy=legacy)
    if found:
        key, what = next(iter(sorted(found.items())))
        more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
        raise StoreError(
            f"--db {str(path)!r} is damaged: match {key} {what}{more}; rerun its tournament command to replay "
            "the damaged matches"
        )
    return StoreContents(config, matches, table)


def read_columns(con: sqlite3.Connection, columns: Sequence[str]) -> Rounds:
    """The round columns ``columns`` of every row, in (match key, round, robot) order."""
    return _read_compact(con, columns) or Rounds.from_rows(
        con.execute(f"SELECT {', '.join(columns)} FROM rounds ORDER BY match_key, round, robot").fetchall(), columns
    )


def _read_compact(con: sqlite3.Connection, columns: Sequence[str]) -> Rounds | None:
    """The rows read per row only for their numbers: a match's robots (name, side, entrant) are the same in
    every round, so they are read once per match and repeated. None where a match's rows do not have that
    shape (the caller then reads every row, and the checks say what is wrong). With the leaderboard's
    columns, each match's numbers are packed too."""
    counts = con.execute("SELECT match_key, COUNT(*) FROM rounds GROUP BY match_key ORDER BY match_key").fetchall()
    robots: dict[str, list[tuple[str, str, str]]] = {}
    for key, robot, side, entrant in con.execute(
        "SELECT DISTINCT match_key, robot, side, entrant FROM rounds ORDER BY match_key, robot"
    ):
        robots.setdefault(key, []).append((robot, side, entrant))
    if any(n % len(robots[key]) or len({r for r, _, _ in robots[key]}) != len(robots[key]) for key, n in counts):
        return None
    numbers = [c for c in columns if c != "match_key" and c not in TEXT_COLUMNS]
    rows = con.execute(f"SELECT {', '.join(numbers)} FROM rounds ORDER BY match_key, round, robot").fetchall()
    out: dict[str, list[Any]] = {"match_key": []} | {name: [] for name in TEXT_COLUMNS}
    for key, n in counts:
        per_round = robots[key]
        repeat = n // len(per_round)
        out["match_key"] += [key] * n
        for i, name in enumerate(TEXT_COLUMNS):
            out[name] += [robot[i] for robot in per_round] * repeat
    read = dict(out) | _numbers(rows, numbers)
    table = {c: read[c] for c in columns}
    packed = _packs(counts, robots, read) if {"total", "won"} <= set(numbers) else None
    return Rounds(table, packed)


def _numbers(rows: Sequence[tuple[Any, ...]], names: Sequence[str]) -> dict[str, list[Any]]:
    """The numeric columns ``names`` of ``rows``, transposed in one array (SQLite's REAL is a double and its
    integers here are far below 2**53, so a float64 holds each exactly; NULL reads as NaN and back)."""
    matrix = np.asarray(rows, dtype=np.float64).reshape(len(rows), len(names))
    out: dict[str, list[Any]] = {}
    for j, name in enumerate(names):
        column = matrix[:, j]
        if column_kind(name) == "int":
            out[name] = column.astype(np.int64).tolist()
        elif name in NULLABLE:
            out[name] = [None if value != value else value for value in column.tolist()]  # NaN: NULL
        else:
            out[name] = column.tolist()
    return out


def _packs(
    counts: Sequence[tuple[str, int]], robots: Mapping[str, list[tuple[str, str, str]]], read: Mapping[str, Any]
) -> tuple[Packed, ...]:
    totals = np.asarray(read["total"], dtype=np.float64)
    won = np.asarray(read["won"], dtype=bool)
    packs, start = [], 0
    for key, n in counts:
        width = len(robots[key])
        part = slice(start, start + n)
        packs.append(Packed(key, tuple(robots[key]), totals[part].reshape(-1, width), won[part].reshape(-1, width)))
        start += n
    return tuple(packs)
