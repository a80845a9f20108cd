"""aemadm-arena: tank-arena tournaments, training and the reproductions of Hu & Xu (IEEE Access 2020).

The command is also ``python -m aemadm_arena``; one module per subcommand.

Every bad argument is answered with the usage line and one line naming the flag and what is allowed,
exit status 2, no traceback; Ctrl-C with a line saying what was kept, exit status 130.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from collections.abc import Sequence

import aemadm_arena
from aemadm_arena.cli import leaderboard_, list_, reproduce, tournament, train, watch

__all__ = ["main"]

COMMANDS = {
    "list": list_,
    "reproduce": reproduce,
    "watch": watch,
    "tournament": tournament,
    "leaderboard": leaderboard_,
    "train": train,
}
KEPT = {
    "tournament": "every finished match is kept in the store; rerun the same command to resume",
    "reproduce": "nothing was written for the experiment that was running",
    "train": "no checkpoint was written",
}


def _parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    parser = argparse.ArgumentParser(prog="aemadm-arena", description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--version", action="version", version=f"aemadm-arena {aemadm_arena.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in COMMANDS.values():
        module.add_parser(sub)
    return parser, dict(sub.choices)


def _usage_errors() -> tuple[type[BaseException], ...]:
    """What a subcommand raises for bad input (imported only when something was raised: start-up stays light)."""
    from aemadm_arena.qtable import CheckpointError
    from aemadm_arena.tournament.runner import WorkerError

    return (
        ValueError,
        TypeError,
        CheckpointError,
        OSError,
        ImportError,  # an optional extra that is not installed
        sqlite3.DatabaseError,
        WorkerError,  # a worker killed under the run: what finished is kept
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser, subparsers = _parser()
    args = parser.parse_args(argv)
    command = subparsers[args.command]
    try:
        return COMMANDS[args.command].run(args)
    except KeyboardInterrupt:
        print(
            f"\naemadm-arena {args.command}: interrupted; {KEPT.get(args.command, 'nothing more was done')}",
            file=sys.stderr,
        )
        return 130
    except _usage_errors() as exc:  # bad input, found after parsing
        command.print_usage(sys.stderr)
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"{command.prog}: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
