"""aemadm-arena: tank-arena tournaments, training and the reproductions of Hu & Xu (IEEE Access 2020).

The command is also ``python -m aemadm_arena``; one module per subcommand.

Every bad argument is answered with the usage line and one line naming the flag and what is allowed,
exit status 2, no traceback; Ctrl-C with a line saying what was kept, exit status 130. A failure of the machine
rather than of the package (no space left, no permission, a read-only file system, a folder that vanished) is one
line naming the path and what to do, exit status 2; only the package's own bugs show a traceback.
"""

from __future__ import annotations

import argparse
import errno
import sqlite3
import sys
from collections.abc import Sequence

import aemadm_arena
from aemadm_arena.cli import check, evaluate, leaderboard_, list_, report, reproduce, tournament, train, watch
from aemadm_arena.errors import ArenaError, PlayError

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
    "check": check,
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


#: what to do about each failure of the machine (an OSError's errno)
ENVIRONMENT = {
    errno.ENOSPC: "no space left on the device: free some space or write elsewhere",
    errno.EDQUOT: "the disk quota is exceeded: free some space or write elsewhere",
    errno.EACCES: "permission denied: fix the permissions or write elsewhere",
    errno.EPERM: "operation not permitted: fix the permissions or write elsewhere",
    errno.EROFS: "the file system is read-only: write elsewhere",
    errno.ENOENT: "a folder it was using vanished: check the path and run the command again",
    errno.EIO: "an input/output error of the device: check the disk",
}
#: the same failures as SQLite words them
SQLITE_ENVIRONMENT = {
    "database or disk is full": ENVIRONMENT[errno.ENOSPC],
    "disk i/o error": "the store's disk failed to read or write (often: no space left): free space or use another --db",
    "attempt to write a readonly database": "the store cannot be written: fix its permissions or use another --db",
    "unable to open database file": "the store cannot be opened: check --db's folder and its permissions",
}


def _environment_failure(exc: BaseException, args: argparse.Namespace) -> str | None:
    """One line for a failure of the machine (naming the path and what to do); None for anything else."""
    if isinstance(exc, sqlite3.OperationalError):
        advice = SQLITE_ENVIRONMENT.get(str(exc).lower())
        store = getattr(args, "db", None)
        return None if advice is None else f"{store or 'the store'}: {advice} ({exc}); nothing stored before was lost"
    if isinstance(exc, OSError) and exc.errno in ENVIRONMENT:
        path = exc.filename if exc.filename is not None else "a file it writes"
        return f"{path}: {ENVIRONMENT[exc.errno]} ({exc.strerror}); what was there before is kept"
    return None


def main(argv: Sequence[str] | None = None) -> int:
    from aemadm_arena.outputs import keeping_other_files

    parser, subparsers = _parser()
    args = parser.parse_args(argv)
    command = subparsers[args.command]
    try:
        with keeping_other_files(getattr(args, "keep_other_files", False)):
            return COMMANDS[args.command].run(args)
    except KeyboardInterrupt:
        print(
            f"\naemadm-arena {args.command}: interrupted; {KEPT.get(args.command, 'nothing more was done')}",
            file=sys.stderr,
        )
        return 130
    except ArenaError as exc:  # bad input, found after parsing (anything else is a bug: its traceback shows)
        line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if isinstance(exc, PlayError):  # something failed while it played: no argument was wrong
            print(f"{command.prog}: error: {line}", file=sys.stderr)
            return 2
        return _usage_error(command, line)
    except ModuleNotFoundError as exc:
        extra = _missing_extra(exc)
        if extra is None:
            raise
        return _usage_error(command, extra)
    except (OSError, sqlite3.OperationalError) as exc:
        failure = _environment_failure(exc, args)
        if failure is None:
            raise
        print(f"{command.prog}: error: {failure}", file=sys.stderr)
        return 2


def _usage_error(command: argparse.ArgumentParser, message: str) -> int:
    command.print_usage(sys.stderr)
    print(f"{command.prog}: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
