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
import csv
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from itertools import groupby
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aemadm_arena._files import replacing
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.scoring import SESSION, fluctuation, score_ratio, session_sums
from aemadm_arena.statistics import TOURNAMENT, Interval
from aemadm_arena.tournament.ratings import PRIOR_DRAWS, Pairing, fit_ratings
from aemadm_arena.tournament.sprt import SPRT
from aemadm_arena.tournament.store import Packed, Rounds

__all__ = ["NEEDED", "SESSION", "leaderboard", "plot", "render"]

SIDES = ("blue", "red")
#: the round columns the leaderboard reads (``read_store(path, columns=NEEDED)`` reads no others)
NEEDED = ("match_key", "round", "robot", "side", "entrant", "total", "won")
BOOTSTRAP_SEED = 0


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


def _interval(strata: Sequence[Sequence[NDArray[np.float64]]], seed: int) -> dict[str, float | None]:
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
        return {"mean": mean, "low": None, "high": None}
    return {"mean": mean, "low": float(low), "high": float(high)}


def _record(results: NDArray[np.int8]) -> dict[str, int]:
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


def _side_rows(appearances: Sequence[tuple[int, str, _Match]]) -> dict[str, Any]:
    sides: dict[str, Any] = {}
    for side, name in enumerate(SIDES):
        mine = [m for s, _, m in appearances if s == side]
        if not mine:
            sides[name] = None
            continue
        results = np.concatenate([m.view(side)[2] for m in mine])
        ratios = [float(score_ratio(*m.view(side)[1].sum(axis=0))) for m in mine]
        sides[name] = {
            "matches": len(mine),
            "rounds": int(results.size),
            **_record(results),
            "score_ratio_per_robot": float(np.mean(ratios)),
        }
    return sides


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


def _cross(played: dict[str, list[tuple[int, str, _Match]]], labels: Sequence[str]) -> list[dict[str, Any]]:
    cells = []
    for row in labels:
        met: dict[str, list[tuple[int, str, _Match]]] = {}
        for appearance in played.get(row, []):
            met.setdefault(appearance[1], []).append(appearance)
        for column in sorted(met):
            appearances = met[column]
            results = np.concatenate([m.view(side)[2] for side, _, m in appearances])
            cells.append(
                {
                    "entrant": row,
                    "opponent": column,
                    "matches": len(appearances),
                    "rounds": int(results.size),
                    **_record(results),
                    "score_ratio_per_robot": _interval(_strata(appearances, per_robot=True), BOOTSTRAP_SEED),
                }
            )
    return cells


def _sprt(config: dict[str, Any], matches: Sequence[_Match]) -> dict[str, Any] | None:
    if not config.get("sprt"):
        return None
    test = SPRT(**config["sprt"])
    entrant, opponent = config["entrants"][0]["label"], config["opponents"][0]["label"]
    played = [m for m in matches if m.labels == (entrant, opponent)]
    outcomes = played[0].shares.tolist() if played else []
    return test.report(outcomes, entrant, opponent)


def leaderboard(config: dict[str, Any], rounds: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The leaderboard of a store's rounds (``read_store``): ranked by rating, then label; plain JSON data."""
    matches = _matches(rounds)
    labels = sorted({e["label"] for e in config["entrants"] + config["opponents"]})
    fit = fit_ratings(labels, _pairings(matches), seed=BOOTSTRAP_SEED)
    rating = dict(zip(fit.labels, zip(fit.elo, fit.interval, fit.group, strict=True), strict=True))
    played = _appearances(matches)
    rows = []
    for label in labels:
        appearances = played.get(label, [])
        results = np.concatenate([m.view(side)[2] for side, _, m in appearances]) if appearances else np.array([])
        elo, interval, group = rating[label]
        sessions = _mean_sessions(appearances)
        rows.append(
            {
                "label": label,
                "rating": {"elo": elo, "low": interval and interval[0], "high": interval and interval[1]},
                "group": group,
                "matches": len(appearances),
                "rounds": int(results.size),
                **_record(results),
                "win_rate": float(np.mean(results > 0)) if results.size else None,
                "score_ratio": _interval(_strata(appearances, False), BOOTSTRAP_SEED) if appearances else None,
                "score_ratio_per_robot": _interval(_strata(appearances, True), BOOTSTRAP_SEED) if appearances else None,
                "sides": _side_rows(appearances),
                "sessions": sessions,
                "fluctuation": [float(x) for x in fluctuation(sessions)],
            }
        )
    # Against --opponents nobody plays both sides: the side term cannot be fitted, so an entrant's rating and
    # an opponent's are not comparable. Each pool is then ranked on its own, entrants first.
    opponents = {e["label"] for e in config["opponents"]} if fit.side_advantage is None else set()
    for row in rows:
        row["pool"] = "opponents" if row["label"] in opponents else "entrants"
    # Ratings compare only within a connected group: each pool and group is ranked on its own; an entrant with
    # no match yet has no rank.
    rows.sort(key=_standing)
    for row in rows:
        row["rank"] = None
    for _, ranked in groupby((r for r in rows if r["group"] is not None), key=lambda r: (r["pool"], r["group"])):
        for rank, row in enumerate(ranked, start=1):
            row["rank"] = rank
    side = None
    if fit.side_advantage is not None:
        low, high = fit.side_interval or (None, None)
        side = {"elo": fit.side_advantage, "low": low, "high": high}
    return {
        "config": config,
        "session_rounds": SESSION,
        "rating_model": {
            "model": "Bradley-Terry on the score share per robot, with a side term (aemadm_arena.tournament.ratings)",
            "scale": "Elo, mean 0 over the entrants of each connected group (entrants linked by played matches)",
            "prior_draws_per_pairing": PRIOR_DRAWS,
            "bootstrap_resamples": TOURNAMENT.resamples,
            "side_advantage": side,
        },
        "entrants": rows,
        "cross_table": _cross(played, labels),
        "sprt": _sprt(config, matches),
    }


def _standing(row: dict[str, Any]) -> tuple[Any, ...]:
    """Where a row stands: entrants before opponents, then by group (no match yet last), rating, label."""
    unplayed = row["group"] is None
    return (row["pool"] == "opponents", unplayed, row["group"] or 0, 0.0 if unplayed else -row["rating"]["elo"],
            row["label"])  # fmt: skip


COLUMNS = (
    "rank",
    "entrant",
    "rating",
    "rating 95% CI",
    "per robot",
    "per robot 95% CI",
    "score ratio",
    "wins",
    "draws",
    "losses",
    "matches",
    "rounds",
)
CROSS_COLUMNS = ("entrant", "opponent", "score ratio per robot", "95% CI", "wins", "draws", "losses", "rounds")
CAPTION = (
    "rating: Elo from a Bradley-Terry fit of every round's score share per robot, with a side term, mean 0; "
    "rating 95% CI: bootstrap over matches; per robot: score ratio per robot (an even fight is 0.5) and its "
    "95% CI; score ratio: the paper's Eq 28 (against a formation of k an even fight is 1 / (1 + k)); "
    "wins/draws/losses: rounds (a draw: no side left alone at max_cycles); '-': too little play (or no "
    "variation) for an interval"
)


def _num(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _ci(stat: dict[str, Any] | None, digits: int = 3) -> str:
    if stat is None:
        return "-"
    return Interval(stat.get("mean", 0.0), stat.get("low"), stat.get("high")).format(digits, value=False)


def _group_name(group: int) -> str:
    """Groups as letters, A the largest: A..Z, then AA, AB, ..."""
    name = ""
    group += 1
    while group:
        group, digit = divmod(group - 1, 26)
        name = chr(ord("A") + digit) + name
    return name


def _rank_text(row: dict[str, Any], several_groups: bool) -> str:
    if row["rank"] is None:
        return "-"
    rank = f"{_group_name(row['group'])}{row['rank']}" if several_groups else str(row["rank"])
    return rank if row.get("pool", "entrants") == "entrants" else f"opp. {rank}"


def _several_groups(board: dict[str, Any]) -> bool:
    return any(row.get("group") for row in board["entrants"])


def _cells(row: dict[str, Any], several_groups: bool = False) -> list[str]:
    per_robot, ratio = row["score_ratio_per_robot"], row["score_ratio"]
    return [
        _rank_text(row, several_groups),
        row["label"],
        _num(row["rating"]["elo"], 1),
        _ci(row["rating"], 1),
        _num(per_robot and per_robot["mean"]),
        _ci(per_robot),
        _num(ratio and ratio["mean"]),
        str(row["wins"]),
        str(row["draws"]),
        str(row["losses"]),
        str(row["matches"]),
        str(row["rounds"]),
    ]


def _cross_cells(cell: dict[str, Any]) -> list[str]:
    stat = cell["score_ratio_per_robot"]
    return [
        cell["entrant"],
        cell["opponent"],
        f"{stat['mean']:.3f}",
        _ci(stat),
        str(cell["wins"]),
        str(cell["draws"]),
        str(cell["losses"]),
        str(cell["rounds"]),
    ]


def _csv(board: dict[str, Any]) -> str:
    """Two tables, the leaderboard and the cross table, each with its header, separated by a blank line."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    writer.writerows(_cells(row, _several_groups(board)) for row in board["entrants"])
    writer.writerow([])
    writer.writerow(CROSS_COLUMNS)
    writer.writerows(_cross_cells(cell) for cell in board["cross_table"])
    return buffer.getvalue()


def _title(board: dict[str, Any]) -> str:
    config = board["config"]
    arena = config["arena"]
    sprt = board.get("sprt")
    rounds = (
        f"up to {config['rounds']} rounds, {sprt['rounds']} played (SPRT)"
        if sprt
        else f"{config['rounds']} rounds x {config['seeds']} seeds"
    )
    version = f", tank_arena-v{arena['version']}" if arena.get("version") else ""
    return f"{arena['team_sizes'][0]} v {arena['team_sizes'][1]} ({arena['formation']}{version}), {rounds}"


def _sprt_line(s: dict[str, Any]) -> str:
    """The test's state in words: where the LLR stands against the bounds it stops at."""
    llr, lower, upper = s["llr"], s["lower_bound"], s["upper_bound"]
    where = (
        f"at or above the upper bound {upper:.3f}"
        if llr >= upper
        else f"at or below the lower bound {lower:.3f}"
        if llr <= lower
        else f"between the bounds {lower:.3f} and {upper:.3f}"
    )
    return (
        f"SPRT elo0={s['elo0']:g} elo1={s['elo1']:g} alpha={s['alpha']:g} beta={s['beta']:g}: after {s['rounds']} "
        f"rounds the log-likelihood ratio is {llr:.3f}, {where}; {s['verdict']}"
    )


def comparability_notes(board: dict[str, Any]) -> list[str]:
    """What cannot be compared yet: several connected groups, entrants with no match."""
    rows = board["entrants"]
    lines = []
    if _several_groups(board):
        groups = sorted({row["group"] for row in rows if row["group"] is not None})
        listed = "; ".join(
            f"{_group_name(g)}: {', '.join(r['label'] for r in rows if r['group'] == g)}" for g in groups
        )
        lines.append(
            f"not comparable yet: no played match links these groups, so ratings (mean 0 in each) and ranks "
            f"compare only within a group ({listed})"
        )
    unplayed = [row["label"] for row in rows if row["group"] is None]
    if unplayed:
        lines.append(f"no match yet, so no rating: {', '.join(unplayed)}")
    return lines


def _side_line(board: dict[str, Any]) -> str:
    side = board["rating_model"]["side_advantage"]
    if side is None:
        line = (
            "side advantage: not fitted (the pairings cannot tell it from the ratings: every entrant played one "
            "side only, or too few pairings yet)"
        )
        pools = "; entrants and opponents are ranked apart, entrants first; compare entrants with entrants"
        return line + (pools if board["config"]["opponents"] else "")
    interval = "" if side["low"] is None else f" [{side['low']:.1f}, {side['high']:.1f}]"
    return f"side advantage (blue over red, Elo): {side['elo']:.1f}{interval}"


#: the most entrants whose cross table is drawn as a matrix on a terminal (160 columns wide)
MATRIX_MAX = 12


def _matrix(board: dict[str, Any]) -> Any:
    from rich.table import Table

    labels = [row["label"] for row in board["entrants"]]
    cells = {(c["entrant"], c["opponent"]): c for c in board["cross_table"]}
    table = Table(title="cross table: score ratio per robot of the row against the column, 95% CI, rounds")
    table.add_column("")
    for label in labels:
        table.add_column(_plain(label), justify="right")
    for row in labels:
        texts = []
        for column in labels:
            cell = cells.get((row, column))
            if cell is None:
                texts.append("")
                continue
            stat = cell["score_ratio_per_robot"]
            texts.append(f"{stat['mean']:.3f}\n{_ci(stat, 2)}\n{cell['rounds']} rounds")
        table.add_row(_plain(row), *texts)
    return table


def _plain(label: str) -> str:
    """A label as plain text on a terminal: rich markup escaped, control characters written as escapes."""
    from rich.markup import escape

    shown = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in label)
    return escape(shown)


def _width() -> int:
    """The terminal's width where the output goes to one (or ``COLUMNS``), else 160 columns: a table written to a
    file or a pipe is the same wherever it was made."""
    import os
    import shutil
    import sys

    if sys.stdout.isatty() or os.environ.get("COLUMNS", "").isdigit():
        return max(80, shutil.get_terminal_size((160, 24)).columns)
    return 160


def render(board: dict[str, Any], fmt: str) -> str:
    """The leaderboard as ``table`` (rich), ``json`` (sorted keys, byte-stable) or ``csv`` (two tables)."""
    if fmt == "json":
        return json.dumps(board, indent=2, sort_keys=True, allow_nan=False) + "\n"
    if fmt == "csv":
        return _csv(board)
    from rich.console import Console
    from rich.table import Table

    console = Console(file=io.StringIO(), width=_width(), force_terminal=False)
    if all(row["group"] is None for row in board["entrants"]):
        labels = ", ".join(row["label"] for row in board["entrants"])
        console.print(_plain(f"{_title(board)}: no match played yet ({len(board['entrants'])} entrants: {labels})"))
        return console.file.getvalue()  # type: ignore[attr-defined]
    table = Table(title=_title(board), caption=CAPTION)
    for column in COLUMNS:
        table.add_column(column, justify="left" if column == "entrant" else "right")
    several = _several_groups(board)
    for row in board["entrants"]:
        cells = _cells(row, several)
        cells[1] = _plain(cells[1])
        table.add_row(*cells)
    console.print(table)
    for line in comparability_notes(board):
        console.print(_plain(line))
    console.print(_side_line(board))
    if board["cross_table"] and len(board["entrants"]) <= MATRIX_MAX:
        console.print(_matrix(board))
    elif board["cross_table"]:
        console.print(
            f"cross table: {len(board['entrants'])} entrants are too many columns for a terminal (at most "
            f"{MATRIX_MAX}); --format csv lists every pairing, report draws it as a heat map"
        )
    if board.get("sprt"):
        console.print(_plain(_sprt_line(board["sprt"])))
    return console.file.getvalue()  # type: ignore[attr-defined]


def plot(board: dict[str, Any], out_dir: str | Path) -> list[Path]:
    """Score ratio per session per entrant (Figs 5, 6, 11, 12 style) and its fluctuation (Figs 7-8 style).

    Raises ``ValueError`` when no entrant has two sessions (``SESSION`` rounds each) to draw.
    """
    if Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise ArgumentValueError(f"--plot {str(out_dir)!r} is a file; name a folder for the plots")
    if not any(len(row["sessions"]) >= 2 for row in board["entrants"]):
        rounds = board["config"]["rounds"]
        raise ArgumentValueError(
            f"--plot: the curves need 2 sessions of {SESSION} rounds per match; this store has {rounds} rounds "
            "a match (raise --rounds)"
        )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, transform, ylabel in (
        ("score_ratio", lambda s: s, "score ratio (Eq 28), mean over matches"),
        ("fluctuation", fluctuation, "change of the score ratio from the session before"),
    ):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for index, row in enumerate(board["entrants"]):
            sessions = np.asarray(row["sessions"], dtype=np.float64)
            if sessions.size < 2:
                continue
            y = transform(sessions)
            x = np.arange(1, y.size + 1) + (1 if name == "fluctuation" else 0)
            ax.plot(x, y, label=row["label"], ls=("-", "--", ":", "-.")[index % 4], lw=1.3)
        ax.set(xlabel=f"session ({SESSION} rounds)", ylabel=ylabel)
        if name == "fluctuation":
            ax.axhline(0.0, color="k", lw=0.8)
        ax.legend(fontsize=7)
        fig.tight_layout()
        paths.append(_save_atomically(fig, out / f"{name}.png"))
        plt.close(fig)
    return paths


def _save_atomically(fig: Any, path: Path) -> Path:
    """Write the figure beside ``path`` and rename it over: a full disk leaves the old file whole."""
    with replacing(path, suffix=".png") as temporary:
        fig.savefig(temporary, dpi=100)
    return path
