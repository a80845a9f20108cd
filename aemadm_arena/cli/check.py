"""``aemadm-arena check SPEC``: check an agent against what a tournament relies on (``testing.check_agent``)."""

from __future__ import annotations

import argparse


def add_parser(sub: argparse._SubParsersAction) -> None:
    c = sub.add_parser(
        "check",
        help="check an agent (any entrant spec) against what a tournament relies on, and say what it breaks",
        description="Build the agent for the tank arena's spaces, play two short rounds against sitting-duck and "
        "check: the factory's call, actions in the space and the mask, learn, determinism under a seed, save/load. "
        "Exit status 0: every check passed; 1: some failed (one line each); 2: the spec is not an entrant.",
    )
    c.add_argument(
        "spec", metavar="SPEC", help="an entrant spec: name[:key=value...], package.module:Name, a plugin, a .npz"
    )
    c.add_argument("--obs-type", choices=["paper", "vector"], default=None,
                   help="observations to check it on (default: what it needs, else paper)")  # fmt: skip
    c.add_argument("--action-type", choices=["paper", "full"], default=None,
                   help="actions to check it on (default: what it needs, else paper)")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    import sys

    from aemadm_arena.cli._args import entrants_for
    from aemadm_arena.testing import AgentCheckError, check_agent
    from aemadm_arena.tournament.entrants import parse_spec

    entrants_for("SPEC", parse_spec, args.spec)  # a spec that is no entrant: one usage line, exit 2
    try:
        passed = check_agent(args.spec, obs_type=args.obs_type, action_type=args.action_type)
    except AgentCheckError as failed:
        for line in str(failed).split("; "):
            print(f"FAILED {line}", file=sys.stderr)
        return 1
    for name in passed:
        print(f"passed {name}")
    return 0
