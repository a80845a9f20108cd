"""The leaderboard, computed from a store alone: score ratios with bootstrap CIs, win rates, openskill ratings.

Score ratio (the paper's Eq 28) of an entrant in a match: its side's Robocode score over both sides',
summed over the match's rounds; against a formation of k robots the red total is the team's, so an even
fight gives ``1 / (1 + k)`` to blue (DESIGN 4.9). ``score_ratio_per_robot`` is the per-robot reading: the
side's mean score per robot over the sum of both sides' means. Per session of 10 rounds the same ratio
makes the curves of Figs 5, 6, 11 and 12, and its first difference the fluctuation of Figs 7-8; a session
in which neither side scored counts as 0.5.

Ratings: ``openskill``'s Plackett-Luce model, one update per round, in match-key then round order, the
round's winning side ranked first (a round without a winner is a tie). Computed from the store, they are
the same on every machine and for every backend and worker count.
"""

from __future__ import annotations

import csv
import io
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["SESSION", "leaderboard", "plot", "render"]

SESSION = 10
RESAMPLES = 2000


def _ratio(own: float, other: float) -> float:
    return 0.5 if own + other == 0 else own / (own + other)


def _match_tables(rounds: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per match: the entrant on each side, the robots per side, and per round each side's total and winner."""
    matches: dict[str, dict[str, Any]] = {}
    for row in rounds:
        m = matches.setdefault(row["match_key"], {"entrant": {}, "robots": defaultdict(set), "totals": {}, "won": {}})
        m["entrant"][row["side"]] = row["entrant"]
        m["robots"][row["side"]].add(row["robot"])
        totals = m["totals"].setdefault(row["round"], {"blue": 0.0, "red": 0.0})
        totals[row["side"]] += row["total"]
        if row["won"]:
            m["won"][row["round"]] = row["side"]
    return matches


def _ci(values: list[float], seed: int = 0) -> dict[str, float]:
    x = np.asarray(values, dtype=np.float64)
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, x.size, (RESAMPLES, x.size))].mean(axis=1)
    return {
        "mean": float(x.mean()),
        "low": float(np.quantile(means, 0.025, method="lower")),
        "high": float(np.quantile(means, 0.975, method="higher")),
    }


def _ratings(matches: dict[str, dict[str, Any]], labels: list[str]) -> dict[str, dict[str, float]]:
    from openskill.models import PlackettLuce

    model = PlackettLuce()
    ratings = {label: model.rating(name=label) for label in labels}
    for key in sorted(matches):
        m = matches[key]
        blue, red = m["entrant"]["blue"], m["entrant"]["red"]
        for r in sorted(m["totals"]):
            winner = m["won"].get(r)
            ranks = [0.0, 0.0] if winner is None else ([0.0, 1.0] if winner == "blue" else [1.0, 0.0])
            [[ratings[blue]], [ratings[red]]] = model.rate([[ratings[blue]], [ratings[red]]], ranks=ranks)
    return {k: {"mu": v.mu, "sigma": v.sigma, "ordinal": v.ordinal()} for k, v in ratings.items()}


def _sessions(m: dict[str, Any], side: str) -> list[float]:
    other = "red" if side == "blue" else "blue"
    rounds = sorted(m["totals"])
    out = []
    for start in range(0, len(rounds), SESSION):
        chunk = [m["totals"][r] for r in rounds[start : start + SESSION]]
        out.append(_ratio(sum(t[side] for t in chunk), sum(t[other] for t in chunk)))
    return out


def leaderboard(config: dict[str, Any], rounds: list[dict[str, Any]]) -> dict[str, Any]:
    """The leaderboard of a store's rounds (``read_store``): sorted by rating, then label; plain JSON data."""
    matches = _match_tables(rounds)
    labels = sorted({e["label"] for e in config["entrants"] + config["opponents"]})
    stats: dict[str, dict[str, list[Any]]] = {k: defaultdict(list) for k in labels}
    for key in sorted(matches):
        m = matches[key]
        for side, other in (("blue", "red"), ("red", "blue")):
            s = stats[m["entrant"][side]]
            own = sum(t[side] for t in m["totals"].values())
            theirs = sum(t[other] for t in m["totals"].values())
            n_own, n_other = len(m["robots"][side]), len(m["robots"][other])
            s["ratio"].append(_ratio(own, theirs))
            s["per_robot"].append(_ratio(own / n_own, theirs / n_other))
            s["won"].append(sum(1 for w in m["won"].values() if w == side))
            s["rounds"].append(len(m["totals"]))
            s["sessions"].append(_sessions(m, side))
            s["opponent"].append(m["entrant"][other])
    ratings = _ratings(matches, labels)
    rows = []
    for label in labels:
        s = stats[label]
        played = int(sum(s["rounds"]))
        rows.append(
            {
                "label": label,
                "matches": len(s["ratio"]),
                "rounds": played,
                "score_ratio": _ci(s["ratio"]) if s["ratio"] else None,
                "score_ratio_per_robot": _ci(s["per_robot"]) if s["per_robot"] else None,
                "win_rate": (sum(s["won"]) / played) if played else None,
                "rating": ratings[label],
                "sessions": (sessions := _mean_sessions(s["sessions"])),
                "fluctuation": [float(x) for x in np.diff(sessions)],
            }
        )
    rows.sort(key=lambda r: (-r["rating"]["ordinal"], r["label"]))
    return {"config": config, "session_rounds": SESSION, "entrants": rows}


def _mean_sessions(per_match: list[list[float]]) -> list[float]:
    if not per_match:
        return []
    length = min(len(s) for s in per_match)
    return [float(x) for x in np.mean([s[:length] for s in per_match], axis=0)]


COLUMNS = (
    "rank",
    "entrant",
    "rating",
    "mu",
    "sigma",
    "score ratio",
    "95% CI",
    "per robot",
    "win rate",
    "matches",
    "rounds",
)


def _cells(rank: int, row: dict[str, Any]) -> list[str]:
    ratio, per_robot, rating = row["score_ratio"], row["score_ratio_per_robot"], row["rating"]
    return [
        str(rank),
        row["label"],
        f"{rating['ordinal']:.2f}",
        f"{rating['mu']:.2f}",
        f"{rating['sigma']:.2f}",
        "-" if ratio is None else f"{ratio['mean']:.3f}",
        "-" if ratio is None else f"[{ratio['low']:.3f}, {ratio['high']:.3f}]",
        "-" if per_robot is None else f"{per_robot['mean']:.3f}",
        "-" if row["win_rate"] is None else f"{row['win_rate']:.3f}",
        str(row["matches"]),
        str(row["rounds"]),
    ]


def render(board: dict[str, Any], fmt: str) -> str:
    """The leaderboard as ``table`` (rich), ``json`` (sorted keys, byte-stable) or ``csv`` (with a header)."""
    if fmt == "json":
        return json.dumps(board, indent=2, sort_keys=True, allow_nan=False) + "\n"
    rows = [_cells(rank, row) for rank, row in enumerate(board["entrants"], start=1)]
    if fmt == "csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(COLUMNS)
        writer.writerows(rows)
        return buffer.getvalue()
    from rich.console import Console
    from rich.table import Table

    arena = board["config"]["arena"]
    title = (
        f"{arena['team_sizes'][0]} v {arena['team_sizes'][1]} ({arena['formation']}), "
        f"{board['config']['rounds']} rounds x {board['config']['seeds']} seeds"
    )
    table = Table(title=title)
    for column in COLUMNS:
        table.add_column(column, justify="left" if column == "entrant" else "right")
    for row in rows:
        table.add_row(*row)
    console = Console(file=io.StringIO(), width=140, force_terminal=False)
    console.print(table)
    return console.file.getvalue()  # type: ignore[attr-defined]


def plot(board: dict[str, Any], out_dir: str | Path) -> list[Path]:
    """Score ratio per session per entrant (Figs 5, 6, 11, 12 style) and its fluctuation (Figs 7-8 style)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, transform, ylabel in (
        ("score_ratio", lambda s: s, "score ratio (Eq 28), mean over matches"),
        ("fluctuation", lambda s: np.diff(s), "change of the score ratio from the session before"),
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
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
        fig.tight_layout()
        path = out / f"{name}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths
