"""aemadm-arena: tank-arena tournaments, training and the reproductions of Hu & Xu (IEEE Access 2020).

The command is also ``python -m aemadm_arena``; one module per subcommand.

Every bad argument is answered with the usage line and one line naming the flag and what is allowed,
exit status 2, no traceback; Ctrl-C with a line saying what was kept, exit status 130.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import aemadm_arena
from aemadm_arena.cli import evaluate, leaderboard_, list_, report, reproduce, tournament, train, watch
from aemadm_arena.errors import ArenaError

__all__ = ["main"]

COMMANDS = {
    "list": list_,
    "reproduce": reproduce,
    "watch": watch,
    "tournament": tournament,
    "leaderboard": leaderboard_,
    "train": train,
    "evaluate": evaluate,
    "report": report,
}
KEPT = {
    "tournament": "every finished match is kept in the store; rerun the same command to resume",
    "reproduce": "nothing was written for the experiment that was running",
    "train": "no checkpoint was written",
    "evaluate": "nothing was written",
}


def _parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    parser = argparse.ArgumentParser(prog="aemadm-arena", description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--version", action="version", version=f"aemadm-arena {aemadm_arena.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in COMMANDS.values():
        module.add_parser(sub)
    return parser, dict(sub.choices)


#: optional dependencies (the extras of pyproject.toml): not having one is not a bug
OPTIONAL = {
    "torch": "sb3",
    "stable_baselines3": "sb3",
    "sb3_contrib": "sb3",
    "supersuit": "interop",
    "tianshou": "interop",
    "ray": "ray",
    "imageio_ffmpeg": "video",
}


def _missing_extra(exc: BaseException) -> str | None:
    """The extra to install, where ``exc`` is an optional dependency that is not installed."""
    if isinstance(exc, ModuleNotFoundError) and exc.name is not None:
        extra = OPTIONAL.get(exc.name.split(".")[0])
        if extra is not None:
            return f"{exc.name} is not installed: pip install 'aemadm-arena[{extra}]'"
    return None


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
    except ArenaError as exc:  # bad input, found after parsing (anything else is a bug: its traceback shows)
        return _usage_error(command, str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
    except ModuleNotFoundError as exc:
        message = _missing_extra(exc)
        if message is None:
            raise
        return _usage_error(command, message)


def _usage_error(command: argparse.ArgumentParser, message: str) -> int:
    command.print_usage(sys.stderr)
    print(f"{command.prog}: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
