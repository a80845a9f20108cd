"""``aemadm-arena tournament``: play every match the store lacks, then print the leaderboard."""

from __future__ import annotations

import argparse

from aemadm_arena.cli._args import UsageError, add_arena_arguments, entrants_for, non_negative_int, positive_int
from aemadm_arena.tournament import (
    DEFAULT_DB,
    ArenaConfig,
    TournamentConfig,
    leaderboard,
    parse_entrants,
    read_store,
    render,
    run_tournament,
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("tournament", help="play a tournament in the tank arena and store it (rerun to resume)")
    t.add_argument("--entrants", default=None, help="comma-separated entrant specs: name, name:key=value..., file.npz")
    t.add_argument("--entrants-file", default=None, help="a TOML file of named entrants")
    t.add_argument("--opponents", default=None, help="entrant specs for red; every entrant plays every opponent")
    add_arena_arguments(t)
    t.add_argument("--rounds", type=positive_int, default=500, help="rounds per match (default: 500, the paper's)")
    t.add_argument("--seeds", type=positive_int, default=1, help="matches per pairing, each its own seed (default: 1)")
    t.add_argument("--seed", type=non_negative_int, default=0, help="the tournament seed (default: 0)")
    t.add_argument("--db", default=str(DEFAULT_DB), help=f"the SQLite store (default: {DEFAULT_DB})")
    t.add_argument("--workers", type=positive_int, default=1, help="worker processes or Ray tasks at once (default: 1)")
    t.add_argument(
        "--backend", default="local", choices=["local", "ray"], help="local processes, or Ray (the [ray] extra)"
    )
    t.add_argument("--address", default=None, help="a Ray cluster address (default: $RAY_ADDRESS, else a local Ray)")


def config_from(args: argparse.Namespace) -> TournamentConfig:
    if not args.entrants and not args.entrants_file:
        raise UsageError("--entrants or --entrants-file is required")
    flag = "--entrants" if args.entrants else "--entrants-file"
    entrants = entrants_for(flag, parse_entrants, args.entrants, args.entrants_file)
    opponents = entrants_for("--opponents", parse_entrants, args.opponents) if args.opponents else []
    arena = ArenaConfig(args.team_sizes, args.formation, args.obs_type, args.action_type, args.max_cycles)
    return TournamentConfig(tuple(entrants), tuple(opponents), arena, args.rounds, args.seeds, args.seed)


def run(args: argparse.Namespace) -> int:
    if args.address and args.backend != "ray":
        raise UsageError("--address is for --backend ray")
    config = config_from(args)
    played, total = run_tournament(config, args.db, workers=args.workers, backend=args.backend, address=args.address)
    print(f"{played} matches played now, {total - played} found in {args.db}, {total} in all")
    stored, _, rounds = read_store(args.db)
    print(render(leaderboard(stored, rounds), "table"), end="")
    return 0
