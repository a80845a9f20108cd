"""The leaderboard laid out: a rich table, CSV, the stable JSON, and the session plots.

Everything here reads a :class:`~aemadm_arena.tournament.leaderboard.Leaderboard` and computes nothing.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena._figures import pyplot, save
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.scoring import SESSION, fluctuation
from aemadm_arena.statistics import Interval
from aemadm_arena.tournament.leaderboard import CrossCell, Leaderboard, Rating, ScoreRatio, Standing
from aemadm_arena.tournament.records import SPRTReport

__all__ = ["CAPTION", "COLUMNS", "CROSS_COLUMNS", "comparability_notes", "plot", "render"]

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


def _ci(stat: ScoreRatio | Rating | None, digits: int = 3) -> str:
    if stat is None:
        return "-"
    return Interval(0.0, stat.low, stat.high).format(digits, value=False)


def _group_name(group: int) -> str:
    """Groups as letters, A the largest: A..Z, then AA, AB, ..."""
    name = ""
    group += 1
    while group:
        group, digit = divmod(group - 1, 26)
        name = chr(ord("A") + digit) + name
    return name


def _rank_text(row: Standing, several_groups: bool) -> str:
    if row.rank is None:
        return "-"
    rank = f"{_group_name(row.group)}{row.rank}" if several_groups and row.group is not None else str(row.rank)
    return rank if row.pool == "entrants" else f"opp. {rank}"


def _several_groups(board: Leaderboard) -> bool:
    return any(row.group for row in board.entrants)


def _cells(row: Standing, several_groups: bool = False) -> list[str]:
    per_robot, ratio = row.score_ratio_per_robot, row.score_ratio
    return [
        _rank_text(row, several_groups),
        row.label,
        _num(row.rating.elo, 1),
        _ci(row.rating, 1),
        _num(per_robot.mean if per_robot else None),
        _ci(per_robot),
        _num(ratio.mean if ratio else None),
        str(row.wins),
        str(row.draws),
        str(row.losses),
        str(row.matches),
        str(row.rounds),
    ]


def _cross_cells(cell: CrossCell) -> list[str]:
    stat = cell.score_ratio_per_robot
    return [
        cell.entrant,
        cell.opponent,
        f"{stat.mean:.3f}",
        _ci(stat),
        str(cell.wins),
        str(cell.draws),
        str(cell.losses),
        str(cell.rounds),
    ]


def _csv(board: Leaderboard) -> str:
    """Two tables, the leaderboard and the cross table, each with its header, separated by a blank line."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    writer.writerows(_cells(row, _several_groups(board)) for row in board.entrants)
    writer.writerow([])
    writer.writerow(CROSS_COLUMNS)
    writer.writerows(_cross_cells(cell) for cell in board.cross_table)
    return buffer.getvalue()


def _title(board: Leaderboard) -> str:
    config = board.config
    arena = config["arena"]
    sprt = board.sprt
    rounds = (
        f"up to {config['rounds']} rounds, {sprt['rounds']} played (SPRT)"
        if sprt
        else f"{config['rounds']} rounds x {config['seeds']} seeds"
    )
    version = f", tank_arena-v{arena['version']}" if arena.get("version") else ""
    return f"{arena['team_sizes'][0]} v {arena['team_sizes'][1]} ({arena['formation']}{version}), {rounds}"


def _sprt_line(s: SPRTReport) -> str:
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


def comparability_notes(board: Leaderboard) -> list[str]:
    """What cannot be compared yet: several connected groups, entrants with no match."""
    rows = board.entrants
    lines = []
    if _several_groups(board):
        groups = sorted({row.group for row in rows if row.group is not None})
        listed = "; ".join(f"{_group_name(g)}: {', '.join(r.label for r in rows if r.group == g)}" for g in groups)
        lines.append(
            f"not comparable yet: no played match links these groups, so ratings (mean 0 in each) and ranks "
            f"compare only within a group ({listed})"
        )
    unplayed = [row.label for row in rows if row.group is None]
    if unplayed:
        lines.append(f"no match yet, so no rating: {', '.join(unplayed)}")
    return lines


def _side_line(board: Leaderboard) -> str:
    side = board.rating_model.side_advantage
    if side is None:
        line = (
            "side advantage: not fitted (the pairings cannot tell it from the ratings: every entrant played one "
            "side only, or too few pairings yet)"
        )
        pools = "; entrants and opponents are ranked apart, entrants first; compare entrants with entrants"
        return line + (pools if board.config["opponents"] else "")
    interval = "" if side.low is None or side.high is None else f" [{side.low:.1f}, {side.high:.1f}]"
    return f"side advantage (blue over red, Elo): {side.elo:.1f}{interval}"


#: the most entrants whose cross table is drawn as a matrix on a terminal (160 columns wide)
MATRIX_MAX = 12


def _matrix(board: Leaderboard) -> Any:
    from rich.table import Table

    labels = [row.label for row in board.entrants]
    cells = {(c.entrant, c.opponent): c for c in board.cross_table}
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
            stat = cell.score_ratio_per_robot
            texts.append(f"{stat.mean:.3f}\n{_ci(stat, 2)}\n{cell.rounds} rounds")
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


def render(board: Leaderboard, fmt: str) -> str:
    """The leaderboard as ``table`` (rich), ``json`` (sorted keys, byte-stable) or ``csv`` (two tables)."""
    if fmt == "json":
        return json.dumps(board.to_json(), indent=2, sort_keys=True, allow_nan=False) + "\n"
    if fmt == "csv":
        return _csv(board)
    from rich.console import Console
    from rich.table import Table

    console = Console(file=io.StringIO(), width=_width(), force_terminal=False)
    if all(row.group is None for row in board.entrants):
        labels = ", ".join(row.label for row in board.entrants)
        console.print(_plain(f"{_title(board)}: no match played yet ({len(board.entrants)} entrants: {labels})"))
        return console.file.getvalue()  # type: ignore[attr-defined]
    table = Table(title=_title(board), caption=CAPTION)
    for column in COLUMNS:
        table.add_column(column, justify="left" if column == "entrant" else "right")
    several = _several_groups(board)
    for row in board.entrants:
        cells = _cells(row, several)
        cells[1] = _plain(cells[1])
        table.add_row(*cells)
    console.print(table)
    for line in comparability_notes(board):
        console.print(_plain(line))
    console.print(_side_line(board))
    if board.cross_table and len(board.entrants) <= MATRIX_MAX:
        console.print(_matrix(board))
    elif board.cross_table:
        console.print(
            f"cross table: {len(board.entrants)} entrants are too many columns for a terminal (at most "
            f"{MATRIX_MAX}); --format csv lists every pairing, report draws it as a heat map"
        )
    if board.sprt:
        console.print(_plain(_sprt_line(board.sprt)))
    return console.file.getvalue()  # type: ignore[attr-defined]


def plot(board: Leaderboard, out_dir: str | Path) -> list[Path]:
    """Score ratio per session per entrant (Figs 5, 6, 11, 12 style) and its fluctuation (Figs 7-8 style).

    Raises ``ValueError`` when no entrant has two sessions (``SESSION`` rounds each) to draw.
    """
    if Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise ArgumentValueError(f"--plot {str(out_dir)!r} is a file; name a folder for the plots")
    if not any(len(row.sessions) >= 2 for row in board.entrants):
        rounds = board.config["rounds"]
        raise ArgumentValueError(
            f"--plot: the curves need 2 sessions of {SESSION} rounds per match; this store has {rounds} rounds "
            "a match (raise --rounds)"
        )
    plt = pyplot()

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, transform, ylabel in (
        ("score_ratio", lambda s: s, "score ratio (Eq 28), mean over matches"),
        ("fluctuation", fluctuation, "change of the score ratio from the session before"),
    ):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for index, row in enumerate(board.entrants):
            sessions = np.asarray(row.sessions, dtype=np.float64)
            if sessions.size < 2:
                continue
            y = transform(sessions)
            x = np.arange(1, y.size + 1) + (1 if name == "fluctuation" else 0)
            ax.plot(x, y, label=row.label, ls=("-", "--", ":", "-.")[index % 4], lw=1.3)
        ax.set(xlabel=f"session ({SESSION} rounds)", ylabel=ylabel)
        if name == "fluctuation":
            ax.axhline(0.0, color="k", lw=0.8)
        ax.legend(fontsize=7)
        paths.append(save(fig, out / f"{name}.png"))
    return paths
