"""The store's checks: every round column's digest, and each match against the configuration.

A match's ``digest`` (schema 4) holds one digest per round column, comma-separated in the schema's column
order: BLAKE2b-64 of that column's values over the match's rows in (round, robot) order (texts joined by
NUL, ints as little-endian int64, floats as little-endian float64 with NULL as NaN). A read checks the
columns it reads, so the leaderboard, which reads seven, pays for seven, and a read of every column
(``read_store(path)``, the tournament's own open) checks every column: an edit of any value is refused in
one line naming the match and the column.
Stores of schema 2 and 3 carry one SHA-256 over the seven columns the leaderboard reads
(:func:`legacy_digest`), checked as they were until a tournament upgrades them.

The digest is an integrity check, not a security boundary: it catches damage, a truncated write and a hand
edit, not a forger who edits a match and recomputes its digests.
"""

from __future__ import annotations

import bisect
import hashlib
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from aemadm_arena.tournament.records import TournamentRecord
from aemadm_arena.tournament.store.schema import ROUND_COLUMNS, MatchRow, column_kind

__all__ = ["LEGACY_DIGESTED", "column_digest", "legacy_digest", "match_digest", "problems"]

#: the columns a schema-2 or -3 store's single digest covers (what the leaderboard reads)
LEGACY_DIGESTED = ("match_key", "round", "robot", "side", "entrant", "total", "won")
_DIGESTED = ROUND_COLUMNS[1:]  # every round column but the key, which the match row holds


def _encode(name: str, values: Sequence[Any] | np.ndarray) -> bytes:
    kind = column_kind(name)
    if kind == "text":
        return "\0".join(values).encode("utf-8")
    if kind == "int":
        return np.asarray(values, dtype="<i8").tobytes()
    return np.asarray(values, dtype="<f8").tobytes()  # numpy reads None (SQL NULL) as NaN


def column_digest(name: str, values: Sequence[Any] | np.ndarray) -> str:
    """The digest of one round column of one match (its values in (round, robot) order)."""
    return hashlib.blake2b(_encode(name, values), digest_size=8).hexdigest()


def match_digest(columns: Mapping[str, Sequence[Any] | np.ndarray]) -> str:
    """A match's ``digest``: every round column's digest, in the schema's column order."""
    return ",".join(column_digest(name, columns[name]) for name in _DIGESTED)


def legacy_digest(columns: Mapping[str, Sequence[Any] | np.ndarray]) -> str:
    """The single digest of schema 2 and 3: SHA-256 of the leaderboard's columns of a match's rows."""
    h = hashlib.sha256()
    for name in ("robot", "side", "entrant"):
        h.update("\0".join(columns[name]).encode("utf-8") + b"\1")
    h.update(np.asarray(columns["round"], dtype="<i8").tobytes())
    h.update(np.asarray(columns["total"], dtype="<f8").tobytes())
    h.update(np.asarray(columns["won"], dtype=np.uint8).tobytes())
    return h.hexdigest()


def _digest_problem(stored: str, columns: Mapping[str, Any], legacy: bool) -> str | None:
    if legacy:
        if set(LEGACY_DIGESTED) <= set(columns) and legacy_digest(columns) != stored:
            return "does not match its digest (its rounds were edited)"
        return None
    digests = dict(zip(_DIGESTED, str(stored).split(","), strict=False))
    if len(digests) != len(_DIGESTED) or str(stored).count(",") != len(_DIGESTED) - 1:
        return "has a digest that cannot be read (its match row was edited)"
    edited = [name for name in _DIGESTED if name in columns and column_digest(name, columns[name]) != digests[name]]
    if edited:
        return f"does not match its digest (its rounds were edited: {', '.join(edited)})"
    return None


def problems(
    config: TournamentRecord, matches: Sequence[MatchRow], columns: Mapping[str, Sequence[Any]], *,
    legacy: bool = False,
) -> dict[str, str]:  # fmt: skip
    """``{match key: what is wrong}`` for every match whose rows fail its digests or the configuration.

    ``columns`` are rows in (match key, round, robot) order, holding at least ``match_key`` and ``round``;
    the digests of the columns given are checked (``legacy``: the single digest of schema 2 and 3)."""
    keys = columns["match_key"]
    listed = {m["match_key"]: m for m in matches}
    found = {key: "has rounds but no match row" for key in dict.fromkeys(keys) if key not in listed}
    try:
        robots = int(sum(config["arena"]["team_sizes"]))
        rounds, sprt = int(config["rounds"]), bool(config.get("sprt"))
    except (KeyError, TypeError, ValueError):
        return {"(configuration)": "the stored configuration lacks its arena's team sizes or rounds"}
    round_index = np.asarray(columns["round"], dtype="<i8")
    for key, match in listed.items():
        start, stop = bisect.bisect_left(keys, key), bisect.bisect_right(keys, key)
        n = match["rounds"]
        if stop - start != n * robots:
            found[key] = f"has {stop - start} round rows, its match row says {n} rounds of {robots} robots"
        elif n > rounds or (n < rounds and not sprt) or n < 1:
            found[key] = f"has {n} rounds, the configuration plays {rounds}"
        elif not np.array_equal(round_index[start:stop], np.repeat(np.arange(n), robots)):
            found[key] = "has its rounds out of order or missing"
        else:
            part = {name: values[start:stop] for name, values in columns.items()}
            if (problem := _digest_problem(match["digest"], part, legacy)) is not None:
                found[key] = problem
    return found
