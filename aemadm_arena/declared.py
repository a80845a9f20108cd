"""Declared parameters: a frozen dataclass whose fields carry their default, help, choices and check.

A declaration is the one owner of what a component takes. Building one checks every value (its choices, its
range, the relations between fields) and normalises it (an int where a float is declared becomes a float), so
an instance is valid by construction: the component that receives it checks nothing again, and what it records
(:meth:`Declared.record`, a checkpoint's parameters) is derived from it. :meth:`Declared.parse` reads a mapping of
names to values (an entrant spec's, a checkpoint's) and refuses a name it does not declare, listing those it
does.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, TypeVar

from aemadm_arena._validate import in_range, integer, positive, real
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = ["Check", "Declared", "NoParams", "at_least", "between", "finite", "flag", "names", "param", "whole"]

Check = Callable[[Any, str], Any]  # (value, name) -> the value normalised, or an error naming ``name``
_D = TypeVar("_D", bound="Declared")


def param(
    default: Any,
    help: str,
    *,
    choices: tuple[Any, ...] | None = None,
    check: Check | None = None,
    recorded: bool = True,
) -> Any:
    """A declared parameter: its default, one line of help, where it is a choice the choices, and the check
    (with its normalisation) a given value passes. ``None`` is accepted where it is the default (it means
    "decided by the component"). ``recorded=False``: not part of :meth:`Declared.record` (a Python-only input
    such as pre-trained tables, which a checkpoint keeps as arrays)."""
    metadata = {"help": help, "choices": choices, "check": check, "recorded": recorded}
    return field(default=default, metadata=metadata)


@dataclass(frozen=True)
class Declared:
    """What every declaration offers: the checks at construction, :meth:`parse`, :meth:`record`, and its
    parameters' defaults, types and help for the docs and the CLI."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None and f.default is None:
                continue
            choices, check = f.metadata.get("choices"), f.metadata.get("check")
            if choices is not None and value not in choices:
                allowed = ", ".join(repr(c) for c in choices)
                raise ArgumentValueError(f"{f.name} must be one of {allowed}; got {value!r}")
            if check is not None:
                object.__setattr__(self, f.name, check(value, f.name))
        for cls in reversed(type(self).__mro__):  # each part's relations between its fields, TD's first
            relations = cls.__dict__.get("_relations")
            if relations is not None:
                relations(self)

    @classmethod
    def parse(cls: type[_D], params: Mapping[str, Any], *, owner: str) -> _D:
        """An instance from ``params``; a name it does not declare is refused (a ``TypeError``, as Python
        refuses an unexpected keyword), naming ``owner`` (text such as ``"'ucb'"``) and listing the names it
        takes."""
        declared = [f.name for f in fields(cls)]
        unknown = sorted(set(params) - set(declared))
        if unknown:
            close = difflib.get_close_matches(unknown[0], declared, n=2, cutoff=0.6)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            raise ArgumentTypeError(
                f"{owner} takes no parameter {', '.join(repr(u) for u in unknown)} "
                f"(it takes: {', '.join(sorted(declared)) or 'none'}){hint}"
            )
        return cls(**params)

    @classmethod
    def of(cls: type[_D], params: Declared | Mapping[str, Any] | None, *, owner: str) -> _D:
        """``params`` as an instance: one already made (of this declaration), a mapping parsed, or None (every
        default)."""
        if isinstance(params, Declared):
            if not isinstance(params, cls):
                raise ArgumentTypeError(f"params of {owner} must be a {cls.__name__}; got a {type(params).__name__}")
            return params
        return cls.parse(params or {}, owner=owner)

    def record(self) -> dict[str, Any]:
        """The values as JSON-ready data (tuples as lists), the unrecorded ones left out."""
        return {f.name: _json_ready(getattr(self, f.name)) for f in fields(self) if f.metadata.get("recorded", True)}

    def part(self, declaration: type[Declared]) -> dict[str, Any]:
        """The values of the fields that ``declaration`` (one of this one's parts) declares."""
        return {f.name: getattr(self, f.name) for f in fields(declaration)}

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        return {f.name: f.default for f in fields(cls) if f.default is not MISSING}

    @classmethod
    def help(cls) -> dict[str, str]:
        out = {}
        for f in fields(cls):
            choices = f.metadata.get("choices")
            text = str(f.metadata.get("help", ""))
            out[f.name] = text + (f" ({' | '.join(map(str, choices))})" if choices else "")
        return out

    @classmethod
    def types(cls) -> dict[str, str]:
        return {f.name: str(f.type) for f in fields(cls)}


def _json_ready(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, Mapping):
        return {k: _json_ready(v) for k, v in value.items()}
    return value


# -- the checks ------------------------------------------------------------------------------------


def finite(value: Any, name: str) -> float:
    """A finite real number, as a float."""
    return real(value, name)


def between(low: float, high: float, *, low_open: bool = False, high_open: bool = False) -> Check:
    """A real number within ``[low, high]`` (either end optionally open)."""

    def check(value: Any, name: str) -> float:
        return in_range(value, name, low, high, low_open=low_open, high_open=high_open)

    return check


def at_least(minimum: float, *, open: bool = False) -> Check:
    """A real number ``>= minimum`` (``> minimum`` when ``open``)."""
    if open and minimum == 0:
        return positive
    return between(minimum, float("inf"), low_open=open, high_open=True)


def whole(minimum: int | None = None) -> Check:
    """An int (numpy ints accepted; bools and floats refused), optionally ``>= minimum``."""

    def check(value: Any, name: str) -> int:
        return integer(value, name, minimum=minimum)

    return check


def flag(value: Any, name: str) -> bool:
    """A bool (1 and 0 are not)."""
    if not isinstance(value, bool):
        raise ArgumentTypeError(f"{name} must be a bool; got {type(value).__name__}")
    return value


def names(value: Any, name: str) -> tuple[str, ...]:
    """Distinct non-empty names, as a tuple."""
    if isinstance(value, str) or not isinstance(value, (list, tuple)):
        raise ArgumentTypeError(f"{name} must be a list of names; got {type(value).__name__}")
    if not value or not all(isinstance(x, str) and x for x in value) or len(set(value)) != len(value):
        raise ArgumentValueError(f"{name} must be distinct non-empty names; got {list(value)!r}")
    return tuple(value)


@dataclass(frozen=True)
class NoParams(Declared):
    """An agent that takes no parameters (the scripted bots)."""
