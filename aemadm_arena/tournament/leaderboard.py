"""The leaderboard, computed from a store alone: ratings, score ratios, a cross table, per-side results.

Ranked by an Elo rating fitted to every stored round at once with a side term (:mod:`.ratings` says why
that model), so the order does not depend on the order rounds were played or listed, nor on which side an
entrant mostly played. Beside it, per entrant:

* ``score_ratio``: the paper's Eq 28 (its side's score over both sides', red's total over its k robots,
  so an even fight gives blue ``1 / (1 + k)``), the mean over its matches;
* ``score_ratio_per_robot``: the same with each side's mean robot (an even fight is 0.5);
* wins, draws (a round cut off at ``max_cycles`` has no winner) and losses per round, overall and per side;
* the score ratio per session of 10 rounds (Figs 5, 6, 11, 12) and its first difference, the fluctuation
  (Figs 7-8).

The cross table gives each pairing's score ratio per robot (the row's robots against the column's), with
its interval and rounds, both sides pooled, as cutechess-cli and ordo print it.

Intervals are 95% percentile-bootstrap intervals over matches, stratified by pairing and side; a stratum
of a single match is resampled by its sessions instead. Where nothing can be resampled (one match of one
session, or units all alike) the interval is ``None`` (printed ``-``), never a zero-width one. Everything
is computed from the store with fixed bootstrap seeds, in a fixed order: the same on every machine, for
every backend, worker count and order of the stored rounds.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from functools import cached_property
from itertools import groupby
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.scoring import SESSION, fluctuation, score_ratio, session_sums
from aemadm_arena.statistics import TOURNAMENT
from aemadm_arena.tournament.ratings import PRIOR_DRAWS, Pairing, fit_ratings
from aemadm_arena.tournament.records import SPRTReport, TournamentRecord
from aemadm_arena.tournament.sprt import SPRT
from aemadm_arena.tournament.store import Packed, Rounds

__all__ = [
    "NEEDED",
    "SESSION",
    "CrossCell",
    "Leaderboard",
    "Rating",
    "RatingModel",
    "ScoreRatio",
    "SideResult",
    "Sides",
    "Standing",
    "leaderboard",
]

SIDES = ("blue", "red")
#: the round columns the leaderboard reads (``read_store(path, columns=NEEDED)`` reads no others)
NEEDED = ("match_key", "round", "robot", "side", "entrant", "total", "won")
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class ScoreRatio:
    """A mean score ratio over matches with its 95% bootstrap interval (``None``: nothing to resample)."""

    mean: float
    low: float | None
    high: float | None


@dataclass(frozen=True)
class Rating:
    """An Elo rating with its 95% bootstrap interval (``elo`` None: no match played yet)."""

    elo: float | None
    low: float | None
    high: float | None


@dataclass(frozen=True)
class SideResult:
    """An entrant's results on one side (blue or red)."""

    matches: int
    rounds: int
    wins: int
    draws: int
    losses: int
    score_ratio_per_robot: float


@dataclass(frozen=True)
class Sides:
    blue: SideResult | None
    red: SideResult | None


@dataclass(frozen=True)
class Standing:
    """One entrant's row: its rating and rank (within its pool and connected group), its results and curves."""

    label: str
    rating: Rating
    group: int | None  # its connected group of the comparison graph (None: no match yet)
    matches: int
    rounds: int
    wins: int
    draws: int
    losses: int
    win_rate: float | None
    score_ratio: ScoreRatio | None
    score_ratio_per_robot: ScoreRatio | None
    sides: Sides
    sessions: tuple[float, ...]  # the score ratio per session of SESSION rounds, mean over matches
    fluctuation: tuple[float, ...]
    pool: str = "entrants"  # or "opponents", ranked apart where the side term cannot be fitted
    rank: int | None = None


@dataclass(frozen=True)
class CrossCell:
    """A pairing of the cross table: the row entrant's robots against the column's, both sides pooled."""

    entrant: str
    opponent: str
    matches: int
    rounds: int
    wins: int
    draws: int
    losses: int
    score_ratio_per_robot: ScoreRatio


@dataclass(frozen=True)
class RatingModel:
    model: str
    scale: str
    prior_draws_per_pairing: float
    bootstrap_resamples: int
    side_advantage: Rating | None


@dataclass(frozen=True)
class Leaderboard:
    """What :func:`leaderboard` computes; :func:`~aemadm_arena.tournament.render.render`,
    :func:`~aemadm_arena.tournament.render.plot` and the results page lay it out, and :meth:`to_json` is
    ``leaderboard --format json``."""

    config: TournamentRecord
    session_rounds: int
    rating_model: RatingModel
    entrants: tuple[Standing, ...]
    cross_table: tuple[CrossCell, ...]
    sprt: SPRTReport | None

    def to_json(self) -> dict[str, Any]:
        """Plain JSON data (the stable ``--format json``, sorted when written)."""
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Leaderboard:
        """The leaderboard :meth:`to_json` wrote (a ``leaderboard.json``, a reproduction's stored board)."""

        def ratio(d: dict[str, Any] | None) -> ScoreRatio | None:
            return None if d is None else ScoreRatio(**d)

        def side(d: dict[str, Any] | None) -> SideResult | None:
            return None if d is None else SideResult(**d)

        def rating(d: dict[str, Any] | None) -> Rating | None:
            return None if d is None else Rating(**d)

        standings = tuple(
            Standing(**{
                **row,
                "rating": Rating(**row["rating"]),
                "score_ratio": ratio(row["score_ratio"]),
                "score_ratio_per_robot": ratio(row["score_ratio_per_robot"]),
                "sides": Sides(side(row["sides"]["blue"]), side(row["sides"]["red"])),
                "sessions": tuple(row["sessions"]),
                "fluctuation": tuple(row["fluctuation"]),
            })
            for row in data["entrants"]
        )  # fmt: skip
        cells = tuple(
            CrossCell(**{**c, "score_ratio_per_robot": ScoreRatio(**c["score_ratio_per_robot"])})
            for c in data["cross_table"]
        )
        model = data["rating_model"]
        return cls(
            data["config"],
            data["session_rounds"],
            RatingModel(**{**model, "side_advantage": rating(model["side_advantage"])}),
            standings,
            cells,
            data["sprt"],
        )


@dataclass(frozen=True)
class _Match:
    """One stored match: per round each side's score total and winner (+1 blue, -1 red, 0 none)."""

    key: str
    labels: tuple[str, str]  # (blue, red)
    robots: tuple[int, int]
    totals: NDArray[np.float64]  # (rounds, 2)
    winner: NDArray[np.int8]  # (rounds,)

    @cached_property
    def per_robot(self) -> NDArray[np.float64]:
        return self.totals / np.asarray(self.robots, dtype=np.float64)

    @cached_property
    def shares(self) -> NDArray[np.float64]:
        """Blue's score share per robot in each round: the ratings' and the SPRT's outcome
        (:func:`~aemadm_arena.tournament.match.round_shares` computes the same from a match's rows as it plays)."""
        return score_ratio(self.per_robot[:, 0], self.per_robot[:, 1])

    @cached_property
    def _views(self) -> tuple[Any, Any]:
        swap = [1, 0]
        return (
            (self.totals, self.per_robot, self.winner),
            (self.totals[:, swap], self.per_robot[:, swap], -self.winner),
        )

    def view(self, side: int) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int8]]:
        """(own and other side's totals, own and other per robot, +1/0/-1 from ``side``'s view) per round."""
        return self._views[side]


def _columns(rounds: Sequence[dict[str, Any]]) -> dict[str, Sequence[Any]]:
    """The columns the leaderboard reads, in (match key, round, robot) order."""
    if isinstance(rounds, Rounds):  # read_store's rows: already in that order, read column-wise
        return {name: rounds.column(name) for name in NEEDED}
    ordered = sorted(rounds, key=lambda r: (r["match_key"], r["round"], r["robot"]))
    return {name: [r[name] for r in ordered] for name in NEEDED}


def _packed_match(pack: Packed) -> _Match:
    """A stored match from its packed numbers (what ``read_store(path, columns=NEEDED)`` reads)."""
    is_blue = np.array([side == "blue" for _, side, _ in pack.robots], dtype=bool)
    totals = np.zeros((pack.rounds, 2))
    for robot, blue in enumerate(is_blue):  # robot by robot, in the rows' order: the same sums, bit for bit
        totals[:, 0 if blue else 1] += pack.totals[:, robot]
    winner = np.zeros(pack.rounds, dtype=np.int8)
    winner[pack.won[:, ~is_blue].any(axis=1)] = -1
    winner[pack.won[:, is_blue].any(axis=1)] = 1
    first_blue, first_red = int(np.argmax(is_blue)), int(np.argmax(~is_blue))
    labels = (pack.robots[first_blue][2], pack.robots[first_red][2])
    return _Match(pack.key, labels, (int(is_blue.sum()), int((~is_blue).sum())), totals, winner)


def _matches(rounds: Sequence[dict[str, Any]]) -> list[_Match]:
    if isinstance(rounds, Rounds) and rounds.packed is not None:
        return [_packed_match(pack) for pack in rounds.packed]
    columns = _columns(rounds)
    keys = columns["match_key"]
    blue = np.array([side == "blue" for side in columns["side"]], dtype=bool)
    total = np.array(columns["total"], dtype=np.float64)
    won = np.array(columns["won"], dtype=bool)
    round_index = np.array(columns["round"], dtype=np.int64)
    out = []
    for key in dict.fromkeys(keys):  # the keys are sorted: each match is one run of rows
        start, stop = bisect.bisect_left(keys, key), bisect.bisect_right(keys, key)
        part = slice(start, stop)
        is_blue, rounds_here = blue[part], round_index[part]
        order, slot = np.unique(rounds_here, return_inverse=True)
        side = np.where(is_blue, 0, 1)
        totals = np.zeros((order.size, 2))
        np.add.at(totals, (slot, side), total[part])
        winner = np.zeros(order.size, dtype=np.int8)
        winner[slot[won[part] & is_blue]] = 1
        winner[slot[won[part] & ~is_blue]] = -1
        first = slot == 0  # every robot has a row in every round: count them in the first
        entrants = columns["entrant"][part]
        first_blue, first_red = int(np.argmax(is_blue)), int(np.argmax(~is_blue))
        robots = (int(np.sum(first & is_blue)), int(np.sum(first & ~is_blue)))
        out.append(_Match(key, (entrants[first_blue], entrants[first_red]), robots, totals, winner))
    return out


def _interval(strata: Sequence[Sequence[NDArray[np.float64]]], seed: int) -> ScoreRatio:
    """Mean over matches of ``own / (own + other)``, each match given as its (sessions, 2) sums, with the
    bootstrap interval over matches within each stratum (over sessions where a stratum has one match)."""
    rng = TOURNAMENT.generator(seed)
    ratios = [float(score_ratio(m[:, 0].sum(), m[:, 1].sum())) for stratum in strata for m in stratum]
    replicate_sums = np.zeros(TOURNAMENT.resamples)
    resampled = False
    for stratum in strata:
        if len(stratum) >= 2:
            values = np.array([score_ratio(m[:, 0].sum(), m[:, 1].sum()) for m in stratum])
            replicate_sums += TOURNAMENT.resample(values, rng).sum(axis=1)
            resampled = True
        elif len(stratum) == 1:
            sessions = stratum[0]
            if len(sessions) >= 2:
                picked = TOURNAMENT.resample(sessions, rng).sum(axis=1)
                replicate_sums += score_ratio(picked[:, 0], picked[:, 1])
                resampled = True
            else:
                replicate_sums += score_ratio(sessions[:, 0].sum(), sessions[:, 1].sum())
    mean = float(np.mean(ratios))
    low, high = TOURNAMENT.bounds(replicate_sums / len(ratios))
    if not resampled or high - low <= 1e-12:  # nothing to resample, or all alike: no zero-width interval
        return ScoreRatio(mean, None, None)
    return ScoreRatio(mean, float(low), float(high))


def _record(results: NDArray[np.int8]) -> dict[str, int]:
    """``wins``, ``draws`` and ``losses`` of per-round results (+1, 0, -1 from the entrant's view)."""
    return {
        "wins": int(np.sum(results > 0)),
        "draws": int(np.sum(results == 0)),
        "losses": int(np.sum(results < 0)),
    }


def _appearances(matches: Sequence[_Match]) -> dict[str, list[tuple[int, str, _Match]]]:
    """Per label, ``(side, opponent, match)`` for every match it played, blue side first, then by key (one
    pass over the matches, so a board of many entrants does not read them once per entrant)."""
    found: dict[str, list[tuple[int, str, _Match]]] = {}
    for m in matches:
        for side in (0, 1):
            found.setdefault(m.labels[side], []).append((side, m.labels[1 - side], m))
    return {label: sorted(rows, key=lambda t: (t[0], t[1], t[2].key)) for label, rows in found.items()}


def _strata(appearances: Sequence[tuple[int, str, _Match]], per_robot: bool) -> list[list[NDArray[np.float64]]]:
    groups: dict[tuple[int, str], list[NDArray[np.float64]]] = {}
    for side, opponent, m in appearances:
        totals, robots, _ = m.view(side)
        groups.setdefault((side, opponent), []).append(session_sums(robots if per_robot else totals))
    return [groups[k] for k in sorted(groups)]


def _side_rows(appearances: Sequence[tuple[int, str, _Match]]) -> Sides:
    sides: list[SideResult | None] = []
    for side in range(len(SIDES)):
        mine = [m for s, _, m in appearances if s == side]
        if not mine:
            sides.append(None)
            continue
        results = np.concatenate([m.view(side)[2] for m in mine])
        ratios = [float(score_ratio(*m.view(side)[1].sum(axis=0))) for m in mine]
        sides.append(SideResult(len(mine), int(results.size), **_record(results),
                                score_ratio_per_robot=float(np.mean(ratios))))  # fmt: skip
    return Sides(*sides)


def _mean_sessions(appearances: Sequence[tuple[int, str, _Match]]) -> list[float]:
    per_match = [score_ratio(*session_sums(m.view(side)[0]).T) for side, _, m in appearances]
    if not per_match:
        return []
    length = min(len(s) for s in per_match)
    return [float(x) for x in np.mean([s[:length] for s in per_match], axis=0)]


def _pairings(matches: Sequence[_Match]) -> list[Pairing]:
    """Per ordered pairing, the rating's units: its matches, or its one match's sessions."""
    grouped: dict[tuple[str, str], list[_Match]] = {}
    for m in matches:
        grouped.setdefault(m.labels, []).append(m)
    pairings = []
    for (blue, red), group in sorted(grouped.items()):
        shares = [m.shares for m in group]
        if len(group) >= 2:
            units = tuple((len(s), float(s.sum())) for s in shares)
        else:
            units = tuple(zip(session_sums(np.ones_like(shares[0])).astype(int).tolist(),
                              session_sums(shares[0]).tolist(), strict=True))  # fmt: skip
        pairings.append(Pairing(blue, red, units))
    return pairings


def _cross(played: dict[str, list[tuple[int, str, _Match]]], labels: Sequence[str]) -> tuple[CrossCell, ...]:
    cells = []
    for row in labels:
        met: dict[str, list[tuple[int, str, _Match]]] = {}
        for appearance in played.get(row, []):
            met.setdefault(appearance[1], []).append(appearance)
        for column in sorted(met):
            appearances = met[column]
            results = np.concatenate([m.view(side)[2] for side, _, m in appearances])
            ratio = _interval(_strata(appearances, per_robot=True), BOOTSTRAP_SEED)
            cells.append(CrossCell(row, column, len(appearances), int(results.size), **_record(results),
                                   score_ratio_per_robot=ratio))  # fmt: skip
    return tuple(cells)


def _sprt(config: TournamentRecord, matches: Sequence[_Match]) -> SPRTReport | None:
    if not config.get("sprt"):
        return None
    test = SPRT(**config["sprt"])
    entrant, opponent = config["entrants"][0]["label"], config["opponents"][0]["label"]
    played = [m for m in matches if m.labels == (entrant, opponent)]
    outcomes = played[0].shares.tolist() if played else []
    return test.report(outcomes, entrant, opponent)


def leaderboard(config: TournamentRecord, rounds: Sequence[dict[str, Any]]) -> Leaderboard:
    """The leaderboard of a store's rounds (``read_store``): ranked by rating, then label."""
    matches = _matches(rounds)
    labels = sorted({e["label"] for e in config["entrants"] + config["opponents"]})
    fit = fit_ratings(labels, _pairings(matches), seed=BOOTSTRAP_SEED)
    played = _appearances(matches)
    # Against --opponents nobody plays both sides: the side term cannot be fitted, so an entrant's rating and
    # an opponent's are not comparable. Each pool is then ranked on its own, entrants first.
    opponents = {e["label"] for e in config["opponents"]} if fit.side_advantage is None else set()
    pools = {label: "opponents" if label in opponents else "entrants" for label in labels}
    rows = [
        _standing_of(label, played.get(label, []), elo, interval, group, pools[label])
        for label, elo, interval, group in zip(fit.labels, fit.elo, fit.interval, fit.group, strict=True)
    ]
    # Ratings compare only within a connected group: each pool and group is ranked on its own; an entrant with
    # no match yet has no rank.
    rows.sort(key=_order)
    ranks: dict[str, int] = {}
    for _, ranked in groupby((r for r in rows if r.group is not None), key=lambda r: (r.pool, r.group)):
        ranks |= {row.label: rank for rank, row in enumerate(ranked, start=1)}
    side = None
    if fit.side_advantage is not None:
        low, high = fit.side_interval or (None, None)
        side = Rating(fit.side_advantage, low, high)
    model = RatingModel(
        model="Bradley-Terry on the score share per robot, with a side term (aemadm_arena.tournament.ratings)",
        scale="Elo, mean 0 over the entrants of each connected group (entrants linked by played matches)",
        prior_draws_per_pairing=PRIOR_DRAWS,
        bootstrap_resamples=TOURNAMENT.resamples,
        side_advantage=side,
    )
    standings = tuple(replace(row, rank=ranks.get(row.label)) for row in rows)
    return Leaderboard(config, SESSION, model, standings, _cross(played, labels), _sprt(config, matches))


def _standing_of(
    label: str, appearances: list[tuple[int, str, _Match]], elo: float | None,
    interval: tuple[float, float] | None, group: int | None, pool: str,
) -> Standing:  # fmt: skip
    results = np.concatenate([m.view(side)[2] for side, _, m in appearances]) if appearances else np.array([])
    sessions = _mean_sessions(appearances)
    return Standing(
        label=label,
        rating=Rating(elo, interval and interval[0], interval and interval[1]),
        group=group,
        matches=len(appearances),
        rounds=int(results.size),
        **_record(results),
        win_rate=float(np.mean(results > 0)) if results.size else None,
        score_ratio=_interval(_strata(appearances, False), BOOTSTRAP_SEED) if appearances else None,
        score_ratio_per_robot=_interval(_strata(appearances, True), BOOTSTRAP_SEED) if appearances else None,
        sides=_side_rows(appearances),
        sessions=tuple(sessions),
        fluctuation=tuple(float(x) for x in fluctuation(sessions)),
        pool=pool,
    )


def _order(row: Standing) -> tuple[Any, ...]:
    """Where a row stands: entrants before opponents, then by group (no match yet last), rating, label."""
    unplayed = row.group is None
    return (row.pool == "opponents", unplayed, row.group or 0, 0.0 if unplayed or row.rating.elo is None
            else -row.rating.elo, row.label)  # fmt: skip
