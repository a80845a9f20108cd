"""``aemadm-arena tournament``: play every match the store lacks, then print the leaderboard."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from aemadm_arena.cli._args import (
    UsageError,
    add_arena_arguments,
    add_backend,
    arena_options,
    check_backend,
    entrants_for,
    non_negative_int,
    positive_int,
    seconds,
)
from aemadm_arena.paths import DEFAULT_DB

if TYPE_CHECKING:
    from aemadm_arena.tournament import TournamentConfig
    from aemadm_arena.tournament.sprt import SPRT


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser(
        "tournament",
        help="play a tournament in the tank arena and store it (rerun to resume)",
        description="Play every match the store lacks, then print the leaderboard. Rerun the same command to "
        "resume; rerun it with more entrants or opponents on the same --db to play only the new pairings.",
        epilog=ENTRANTS_FILE_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    t.add_argument(
        "--entrants",
        default=None,
        help="comma-separated entrant specs: name, name:key=value..., file.npz, package.module:Name (your own "
        "agent class or factory), a plugin's name; an agent's parameters: aemadm-arena list --agent NAME",
    )
    t.add_argument("--entrants-file", default=None, help="a TOML file of named entrants (format below)")
    t.add_argument("--opponents", default=None, help="entrant specs for red; every entrant plays every opponent")
    add_arena_arguments(t)
    t.add_argument(
        "--arena-version",
        type=int,
        choices=(0, 1),
        default=0,
        help="0: tank_arena-v0 (default); 1: tank_arena-v1, one observation for any team size and the aimable "
        "gun (the arena of ippo, mappo and TankDuel-v1 checkpoints)",
    )
    t.add_argument("--rounds", type=positive_int, default=500, help="rounds per match (default: 500, the paper's)")
    t.add_argument("--seeds", type=positive_int, default=1, help="matches per pairing, each its own seed (default: 1)")
    t.add_argument("--seed", type=non_negative_int, default=0, help="the tournament seed (default: 0)")
    t.add_argument("--db", default=str(DEFAULT_DB), help=f"the SQLite store (default: {DEFAULT_DB})")
    t.add_argument(
        "--record",
        type=non_negative_int,
        default=0,
        help="keep the first N rounds of every match played now as a replay in DB.replays/ (aemadm-arena report "
        "shows them; about 135 bytes per step of a 1 v 1 round, 25 kB for 190 steps; default: 0)",
    )
    t.add_argument("--workers", type=positive_int, default=1, help="worker processes or Ray tasks at once (default: 1)")
    add_backend(t, "the matches")
    t.add_argument(
        "--sprt",
        type=_sprt,
        default=None,
        metavar="elo0=E0,elo1=E1[,alpha=A,beta=B]",
        help="one entrant against one opponent: play rounds until a sequential probability ratio test decides "
        "(H0: at most elo0 Elo stronger; H1: at least elo1) or --rounds runs out; alpha and beta default to 0.05",
    )
    t.add_argument(
        "--drop",
        default=None,
        metavar="LABEL[,LABEL...]",
        help="remove these entrants from the --db store first, with every match they played (the rest stay): "
        "the way on after an entrant broke a run; leave them out of --entrants/--opponents too",
    )
    t.add_argument(
        "--move-time-limit",
        type=seconds,
        default=10.0,
        metavar="SECONDS",
        help="the most one act or learn of an outside entrant (import path, plugin) may take; past it the "
        "tournament stops with a line naming the entrant, finished matches kept (default: 10; 0: no limit)",
    )
    t.add_argument(
        "--match-time-limit",
        type=seconds,
        default=None,
        metavar="SECONDS",
        help="the most one match may take (default: 60 s a round, e.g. 30000 for 500 rounds; 0: no limit)",
    )


ENTRANTS_FILE_HELP = """\
--entrants-file format (TOML), one table per entrant; the table's name is its label:

  [fast-ae-madm]
  agent = "ae-madm"              # a registry name, plugin name or package.module:Name
  alpha = 0.3                    # parameters, as name:key=value in --entrants

  [trained]
  checkpoint = "runs/ae-madm.npz"  # relative to the file
  learn = false                  # frozen: plays, never learns
"""


def _sprt(text: str) -> SPRT:
    from aemadm_arena.tournament.sprt import parse_sprt

    try:
        return parse_sprt(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--sprt ")) from None


def config_from(args: argparse.Namespace) -> TournamentConfig:
    from aemadm_arena.tournament import ArenaConfig, TournamentConfig, parse_entrants

    if not args.entrants and not args.entrants_file:
        raise UsageError("--entrants or --entrants-file is required")
    flag = "--entrants" if args.entrants else "--entrants-file"
    entrants = entrants_for(flag, parse_entrants, args.entrants, args.entrants_file)
    opponents = entrants_for("--opponents", parse_entrants, args.opponents) if args.opponents else []
    arena = ArenaConfig(**arena_options(args), version=args.arena_version)
    if args.sprt is not None and (len(entrants), len(opponents), args.seeds) != (1, 1, 1):
        raise UsageError("--sprt needs exactly one --entrants, one --opponents and --seeds 1")
    return TournamentConfig(tuple(entrants), tuple(opponents), arena, args.rounds, args.seeds, args.seed, args.sprt)


def run(args: argparse.Namespace) -> int:
    check_backend(args)
    from aemadm_arena.tournament import leaderboard, read_store, render, run_tournament
    from aemadm_arena.tournament.leaderboard import NEEDED
    from aemadm_arena.tournament.match import TimeLimits

    config = config_from(args)
    played, total = run_tournament(
        config,
        args.db,
        workers=args.workers,
        backend=args.backend,
        address=args.address,
        log=lambda line: print(line, file=sys.stderr),
        record=args.record,
        limits=TimeLimits(args.move_time_limit, args.match_time_limit),
        drop=[label.strip() for label in args.drop.split(",") if label.strip()] if args.drop else (),
    )
    print(f"{played} matches played now, {total - played} found in {args.db}, {total} in all")
    stored, _, rounds = read_store(args.db, columns=NEEDED)
    print(render(leaderboard(stored, rounds), "table"), end="")
    return 0
