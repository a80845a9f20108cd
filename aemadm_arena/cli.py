"""The ``aemadm-arena`` command (also ``python -m aemadm_arena``)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import gymnasium as gym

import aemadm_arena
import aemadm_arena.agents as agents
from aemadm_arena.envs import ENV_IDS, PETTINGZOO_IDS
from aemadm_arena.experiments import EXPERIMENTS

__all__ = ["main"]


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {value}")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="aemadm-arena", description=__doc__)
    parser.add_argument("--version", action="version", version=f"aemadm-arena {aemadm_arena.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list environments, agents and experiments")
    rep = sub.add_parser("reproduce", help="reproduce a figure of the paper")
    rep.add_argument("experiment", choices=[*EXPERIMENTS, "all"])
    rep.add_argument("--quick", action="store_true", help="a small run that finishes in well under a minute")
    rep.add_argument("--seeds", type=_positive_int, default=None, help="seeds per method (default: 30, quick: 5)")
    rep.add_argument("--out", default="results", help="folder for JSON, markdown and PNGs (default: results)")
    rep.add_argument("--workers", type=_positive_int, default=None, help="worker processes (default: all cores)")
    return parser


def _list() -> None:
    print("environments:")
    for env_id in ENV_IDS:
        print(f"  {env_id}  (gymnasium: {gym.spec(env_id).entry_point})")
    for env_id in PETTINGZOO_IDS:
        print(f"  {env_id}  (pettingzoo: parallel and aec)")
    print("agents:")
    for name in agents.names():
        print(f"  {name}")
    print("experiments:")
    for name in EXPERIMENTS:
        print(f"  {name}")


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "list":
        _list()
    elif args.command == "reproduce":
        names = list(EXPERIMENTS) if args.experiment == "all" else [args.experiment]
        for name in names:
            paths = EXPERIMENTS[name](f"{args.out}/{name}", quick=args.quick, seeds=args.seeds, workers=args.workers)
            for path in paths:
                print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
