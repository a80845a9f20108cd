"""The shapes of a tournament's JSON: an entrant, the arena, the SPRT and the configuration a store is made for
(``Store``'s ``config``, compared on resume), field by field."""

from __future__ import annotations

from typing import Any, NotRequired, TypedDict

__all__ = ["ArenaRecord", "EntrantRecord", "SPRTRecord", "SPRTReport", "TournamentRecord"]


class EntrantRecord(TypedDict):
    """What identifies an entrant in a store's configuration and an evaluation file."""

    label: str
    agent: str
    params: dict[str, Any]
    checkpoint_sha256: str | None
    learn: bool


class ArenaRecord(TypedDict):
    """The arena as a store's configuration says it (``friendly_fire`` only where it is on, ``version`` only
    where it is not v0's)."""

    team_sizes: list[int]
    formation: str
    obs_type: str
    action_type: str
    max_cycles: int
    friendly_fire: NotRequired[bool]
    version: NotRequired[int]


class SPRTRecord(TypedDict):
    elo0: float
    elo1: float
    alpha: float
    beta: float


class SPRTReport(SPRTRecord):
    """The test's state after the rounds played, with a sentence saying what it decided."""

    llr: float
    lower_bound: float
    upper_bound: float
    rounds: int
    decision: str | None
    verdict: str


class TournamentRecord(TypedDict):
    """The configuration a store is made for: entrants and opponents sorted by label, the arena, the rounds,
    seeds and seed, and the SPRT where one decides when to stop."""

    entrants: list[EntrantRecord]
    opponents: list[EntrantRecord]
    arena: ArenaRecord
    rounds: int
    seeds: int
    seed: int
    sprt: NotRequired[SPRTRecord]
