"""The store's one schema: the round record, and the tables generated from it.

A round column is a field of :class:`RoundRow` (the env's :class:`RobotResult` and what the tournament adds
to it); the ``rounds`` table, its column list, its SQL types and its digests are derived from those fields,
so a new field is a new column everywhere at once.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING, Any, TypedDict

from aemadm_arena.envs.tank_arena.result import RobotResult
from aemadm_arena.errors import ArgumentValueError

if TYPE_CHECKING:
    from aemadm_arena.envs.tank_arena.result import RoundResult

__all__ = [
    "APP",
    "MATCH_COLUMNS",
    "NULLABLE",
    "READABLE",
    "ROUND_COLUMNS",
    "SCHEMA",
    "SCHEMA_VERSION",
    "TEXT_COLUMNS",
    "MatchRow",
    "RoundRow",
    "StoreError",
    "canonical",
    "column_kind",
]

APP = "aemadm-arena tournament"
#: 2: match keys name the entrants (JSON [blue, red, seed index]), ladders, digests; 3: packed numbers;
#: 4: each round stored once (no packed copy), a digest for every round column
SCHEMA_VERSION = 4
#: versions this one reads; an older store is upgraded to this one when a tournament next opens it
READABLE = (2, 3, 4)


@dataclass(frozen=True)
class RoundRow(RobotResult):
    """One robot's round in a match, as stored: the env's :class:`RobotResult` with the round's index, the
    robot's entrant, whether its side won, the round's length and, for epsilon-based learners, the mean
    epsilon it used. The store's ``rounds`` columns are ``match_key`` and its fields."""

    round: int
    entrant: str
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


_SQL = {"str": "TEXT NOT NULL", "int": "INTEGER NOT NULL", "bool": "INTEGER NOT NULL", "float": "REAL NOT NULL",
        "float | None": "REAL"}  # fmt: skip
_KIND = {"str": "text", "int": "int", "bool": "int", "float": "float", "float | None": "float"}
ROUND_COLUMNS = ("match_key", *(f.name for f in fields(RoundRow)))
_TYPES = {f.name: str(f.type) for f in fields(RoundRow)}
#: the text columns of a round (a match's robots: the same in every round)
TEXT_COLUMNS = tuple(name for name, kind in _TYPES.items() if kind == "str")
#: the round columns that may be NULL (a robot whose agent has no epsilon)
NULLABLE = tuple(name for name, kind in _TYPES.items() if kind.endswith("| None"))


class MatchRow(TypedDict):
    """A finished match, as the ``matches`` table holds it: its key (JSON ``[blue, red, seed index]``), the
    entrants, its wall-clock, how many rounds it played and the digest of its rounds' columns."""

    match_key: str
    blue: str
    red: str
    seed_index: int
    wall_s: float
    rounds: int
    digest: str


MATCH_COLUMNS = tuple(MatchRow.__annotations__)


def column_kind(name: str) -> str:
    """``text``, ``int`` or ``float``: how a round column is digested."""
    return _KIND[_TYPES[name]]


_ROUND_SQL = ",\n    ".join(f"{name} {_SQL[kind]}" for name, kind in _TYPES.items())
SCHEMA = f"""
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE matches (
    match_key TEXT PRIMARY KEY, blue TEXT NOT NULL, red TEXT NOT NULL, seed_index INTEGER NOT NULL,
    wall_s REAL NOT NULL, rounds INTEGER NOT NULL, digest TEXT NOT NULL
);
CREATE TABLE rounds (
    match_key TEXT NOT NULL REFERENCES matches(match_key),
    {_ROUND_SQL},
    PRIMARY KEY (match_key, round, robot)
);
"""


class StoreError(ArgumentValueError):
    """A store that cannot be used as asked; the message names the file and what is wrong."""


def canonical(config: Mapping[str, Any]) -> str:
    return json.dumps(config, sort_keys=True, separators=(",", ":"))
