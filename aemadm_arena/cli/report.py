"""``aemadm-arena report``: a tournament store (or one recorded round) as an offline web page."""

from __future__ import annotations

import argparse

from aemadm_arena.cli._args import add_keep_other_files
from aemadm_arena.paths import DEFAULT_DB

DEFAULT_OUT = "results/report"


def add_parser(sub: argparse._SubParsersAction) -> None:
    r = sub.add_parser(
        "report",
        help="write a tournament's results page (leaderboard, cross table, curves, replays) as offline HTML",
    )
    r.add_argument("--db", default=None, help=f"the tournament's SQLite store (default: {DEFAULT_DB})")
    r.add_argument("--replay", default=None, help="instead of --db: one replay file written by watch --record")
    r.add_argument("--out", default=DEFAULT_OUT, help=f"folder for index.html and its files (default: {DEFAULT_OUT})")
    add_keep_other_files(r)


def run(args: argparse.Namespace) -> int:
    from aemadm_arena.cli._args import UsageError
    from aemadm_arena.report import replay_page, tournament_page

    if args.db is not None and args.replay is not None:
        raise UsageError("give --db (a tournament) or --replay (one recorded round), not both")
    if args.replay is not None:
        page = replay_page(args.replay, args.out)
    else:
        page = tournament_page(args.db or DEFAULT_DB, args.out)
    print(page)
    return 0
