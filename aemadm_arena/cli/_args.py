"""Argument types and checks shared by the subcommands: each says what is allowed in one line."""

from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path
from typing import Any

from aemadm_arena._ray import BACKENDS
from aemadm_arena.arena_spec import MAX_TEAM, ArenaOptions, Choice, Formation, option_type
from aemadm_arena.errors import ArgumentValueError

__all__ = [
    "ARENA_FLAGS",
    "UsageError",
    "add_arena_arguments",
    "arena_options",
    "formation",
    "non_negative_int",
    "output_file",
    "positive_int",
    "team_sizes",
]


class UsageError(ArgumentValueError):
    """A bad argument found after parsing; the CLI prints it after the usage line and exits with status 2."""


def _int_at_least(minimum: int, what: str) -> Any:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}; got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {what}; got {value}")
        return value

    return parse


positive_int = _int_at_least(1, "a positive integer")
non_negative_int = _int_at_least(0, "an integer >= 0")


def seconds(text: str) -> float:
    """A time limit in seconds: a finite number >= 0 (0: no limit)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds (a number >= 0; 0: no limit); got {text!r}") from None
    if not 0 <= value < float("inf"):
        raise argparse.ArgumentTypeError(f"expected seconds (a number >= 0; 0: no limit); got {text}")
    return value


def team_sizes(text: str) -> tuple[int, int]:
    parts = text.split(",")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise argparse.ArgumentTypeError(f"expected two integers 'blue,red' such as 1,4; got {text!r}")
    blue, red = int(parts[0]), int(parts[1])
    if not (1 <= blue <= MAX_TEAM and 1 <= red <= MAX_TEAM):
        raise argparse.ArgumentTypeError(f"each team size must be 1 to {MAX_TEAM}; got {text!r}")
    return blue, red


def formation(text: str) -> str:
    return _choice_parser(Formation)(text)


def _choice_parser(kind: type[Choice]) -> Any:
    def parse(text: str) -> str:
        if text not in kind.values():
            raise argparse.ArgumentTypeError(f"expected one of {', '.join(kind.values())}; got {text!r}")
        return text

    return parse


#: the arena's options the subcommands take as flags (``--team-sizes``, ...): each flag's parser, choices,
#: default and help come from the field of that name of :class:`~aemadm_arena.arena_spec.ArenaOptions`
ARENA_FLAGS = ("team_sizes", "formation", "obs_type", "action_type", "max_cycles")


def _flag_parser(name: str, kind: Any) -> Any:
    if name == "team_sizes":
        return team_sizes
    if isinstance(kind, type) and issubclass(kind, Choice):
        return _choice_parser(kind)
    return positive_int


def add_arena_arguments(parser: argparse.ArgumentParser, **needs_default: None) -> None:
    """The arena's flags, one per :data:`ARENA_FLAGS` field of ``ArenaOptions``. ``obs_type=None`` or
    ``action_type=None``: that flag's default is "what the entrants need" (watch), not the option's."""
    declared = {f.name: f for f in fields(ArenaOptions)}
    for name in ARENA_FLAGS:
        option = declared[name]
        kind = option_type(name)
        default = needs_default.get(name, option.default)
        shown = ",".join(map(str, default)) if isinstance(default, tuple) else default
        if default is None:
            shown = "what each side needs, else paper, as in a tournament"
        choices = isinstance(kind, type) and issubclass(kind, Choice)
        parser.add_argument(
            "--" + name.replace("_", "-"),
            type=_flag_parser(name, kind),
            default=str(default) if isinstance(default, Choice) else default,
            metavar="{" + ",".join(kind.values()) + "}" if choices else None,
            help=f"{option.metadata['help']} (default: {shown})",
        )


def arena_options(args: argparse.Namespace) -> dict[str, Any]:
    """The :data:`ARENA_FLAGS` options as parsed, by field name (what ``ArenaConfig(**...)`` takes)."""
    return {name: getattr(args, name) for name in ARENA_FLAGS}


def output_file(path: str, flag: str, suffixes: tuple[str, ...]) -> Path:
    """A file to write: not empty, the right suffix, not a folder, in a folder that exists or can be made."""
    if not path:
        raise UsageError(f"{flag} must name a file; got an empty path")
    out = Path(path)
    if out.suffix.lower() not in suffixes:
        raise UsageError(f"{flag} must name a {' or '.join(suffixes)} file; got {path!r}")
    if out.is_dir():
        raise UsageError(f"{flag} {path!r} is a directory; give a file name")
    parent = out.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{flag} {path!r}: {str(parent)!r} is a file, not a folder")
    import os
    import tempfile

    if not os.access(parent, os.W_OK):
        raise UsageError(f"{flag} {path!r}: no permission to write in {str(parent)!r}")
    try:  # now, not after the work: make the folder and a file in it
        out.parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".probe", dir=out.parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"{flag} {path!r} cannot be written ({exc.strerror or exc})") from None
    return out


def entrants_for(flag: str, parse: Any, *args: Any) -> Any:
    """``parse(*args)``, with an entrant error prefixed by the flag it came from."""
    from aemadm_arena.tournament.entrants import EntrantError

    try:
        return parse(*args)
    except EntrantError as exc:
        message = str(exc)
        raise UsageError(message if message.startswith(f"{flag} ") else f"{flag}: {message}") from None


def add_keep_other_files(parser: argparse.ArgumentParser) -> None:
    """``--keep-other-files``: write into an output folder that holds files the package did not write."""
    parser.add_argument(
        "--keep-other-files",
        action="store_true",
        help="--out may hold files aemadm-arena did not write: they stay as they are, the results go beside them "
        "(without it such a folder is refused; the package's own earlier results are always replaced)",
    )


def add_backend(parser: argparse.ArgumentParser, what: str) -> None:
    """``--backend local|ray`` and ``--address``: where ``what`` run (the results do not depend on it)."""
    parser.add_argument(
        "--backend",
        default="local",
        choices=list(BACKENDS),
        help=f"{what} on local processes, or Ray (the [ray] extra)",
    )
    parser.add_argument(
        "--address", default=None, help="a Ray cluster address (default: $RAY_ADDRESS, else a local Ray)"
    )


def check_backend(args: argparse.Namespace) -> None:
    if args.address and args.backend != "ray":
        raise UsageError("--address is for --backend ray")
