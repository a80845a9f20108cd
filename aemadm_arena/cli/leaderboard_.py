"""``aemadm-arena leaderboard``: read a store and print its leaderboard, optionally with plots."""

from __future__ import annotations

import argparse

from aemadm_arena.tournament import DEFAULT_DB, leaderboard, plot, read_store, render


def add_parser(sub: argparse._SubParsersAction) -> None:
    lb = sub.add_parser("leaderboard", help="the leaderboard of a tournament store")
    lb.add_argument("--db", default=str(DEFAULT_DB), help=f"the SQLite store (default: {DEFAULT_DB})")
    lb.add_argument(
        "--format",
        default="table",
        choices=["table", "json", "csv"],
        help="table (rich), json (sorted, stable) or csv (default: table)",
    )
    lb.add_argument("--plot", default=None, metavar="DIR", help="also write score-ratio and fluctuation plots here")


def run(args: argparse.Namespace) -> int:
    config, _, rounds = read_store(args.db)
    board = leaderboard(config, rounds)
    print(render(board, args.format), end="")
    if args.plot is not None:
        for path in plot(board, args.plot):
            print(path)
    return 0
