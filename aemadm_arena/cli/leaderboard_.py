"""``aemadm-arena leaderboard``: read a store and print its leaderboard, optionally with plots."""

from __future__ import annotations

import argparse
import sys

from aemadm_arena.paths import DEFAULT_DB


def add_parser(sub: argparse._SubParsersAction) -> None:
    lb = sub.add_parser("leaderboard", help="the leaderboard of a tournament store")
    lb.add_argument("--db", default=str(DEFAULT_DB), help=f"the SQLite store (default: {DEFAULT_DB})")
    lb.add_argument(
        "--format",
        default="table",
        choices=["table", "json", "csv"],
        help="table (rich), json (sorted, stable) or csv: the leaderboard, a blank line, the cross table "
        "(default: table)",
    )
    lb.add_argument(
        "--plot",
        default=None,
        metavar="DIR",
        help="also write score-ratio and fluctuation plots here (their paths go to stderr, so stdout stays the "
        "table, JSON or CSV)",
    )


def run(args: argparse.Namespace) -> int:
    from aemadm_arena.tournament import leaderboard, plot, read_store, render
    from aemadm_arena.tournament.leaderboard import NEEDED

    config, _, rounds = read_store(args.db, columns=NEEDED)
    board = leaderboard(config, rounds)
    paths = plot(board, args.plot) if args.plot is not None else []  # a plot that cannot be made: before stdout
    print(render(board, args.format), end="")
    for path in paths:
        print(f"plot: {path}", file=sys.stderr)
    return 0
