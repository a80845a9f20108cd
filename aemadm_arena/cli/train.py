"""``aemadm-arena train``: train one learner in the arena and save its checkpoint."""

from __future__ import annotations

import argparse

from tqdm import tqdm

from aemadm_arena.cli._args import (
    UsageError,
    add_arena_arguments,
    entrants_for,
    non_negative_int,
    output_file,
    positive_int,
)
from aemadm_arena.tournament import ArenaConfig, parse_spec, train_agent


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("train", help="train a learner in the tank arena and save its checkpoint")
    t.add_argument("agent", help="an entrant spec: name, name:key=value..., or a checkpoint to train further")
    t.add_argument("--opponent", default="tracker", help="entrant spec for every red robot (default: tracker)")
    add_arena_arguments(t)
    t.add_argument("--rounds", type=positive_int, default=500, help="rounds of training (default: 500)")
    t.add_argument("--seed", type=non_negative_int, default=0, help="seed of the training (default: 0)")
    t.add_argument("--subtasks", action="store_true", help="madm/ae-madm: pre-train sub-task tables first (Alg. 1)")
    t.add_argument("--workers", type=positive_int, default=1, help="processes for the sub-task pre-training")
    t.add_argument("--out", required=True, help="the checkpoint to write (.npz)")


def run(args: argparse.Namespace) -> int:
    out = output_file(args.out, "--out", (".npz",))
    if args.team_sizes[0] != 1:
        raise UsageError(f"--team-sizes must be 1,k for train (one learner on blue); got {args.team_sizes}")
    entrant = entrants_for("AGENT", parse_spec, args.agent)
    opponent = entrants_for("--opponent", parse_spec, args.opponent)
    if not entrant.learn:
        raise UsageError(f"{args.agent!r} is frozen (learn=false): nothing to train")
    arena = ArenaConfig(args.team_sizes, args.formation, args.obs_type, args.action_type, args.max_cycles)
    with tqdm(total=args.rounds, desc="train", unit="round", disable=None) as bar:
        agent, pretrained = train_agent(
            entrant,
            opponent,
            arena,
            rounds=args.rounds,
            seed=args.seed,
            subtasks=args.subtasks,
            workers=args.workers,
            progress=bar.update,
        )
    if pretrained is not None:
        for name in pretrained.tables:
            state = "converged" if pretrained.converged[name] else "NOT converged"
            print(f"sub-task {name}: {pretrained.episodes[name]} episodes, {state}")
    agent.save(out)
    print(out)
    return 0
