"""The errors the package raises on purpose: bad input or a file it will not trust, with a message for the
person who gave it.

Each is also the built-in error its case has always been (``ArgumentValueError`` is a ``ValueError``, and so
on), so ``except ValueError`` keeps working. The command line answers these, and only these, with one line
and exit status 2: anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

__all__ = [
    "ArenaError",
    "ArgumentTypeError",
    "ArgumentValueError",
    "MissingExtraError",
    "MissingFileError",
    "NotWritableError",
    "PlayError",
]


class ArenaError(Exception):
    """Every error of this package about what it was given."""


class ArgumentValueError(ArenaError, ValueError):
    """A value outside what is allowed; the message names the argument and what is allowed."""


class ArgumentTypeError(ArenaError, TypeError):
    """A value of the wrong type; the message names the argument and the type wanted."""


class MissingExtraError(ArenaError, ImportError):
    """An optional dependency that is not installed; the message says which extra to install."""


class MissingFileError(ArenaError, FileNotFoundError):
    """A file named by the caller that does not exist."""


class NotWritableError(ArenaError, PermissionError):
    """A file or folder named by the caller that this process may not write (or, for a trusted load, read)."""


class PlayError(ArenaError):
    """Something failed while it played (an outside agent raised, broke the rules or took too long): no argument
    was wrong, so the command line shows its one line without the usage."""
