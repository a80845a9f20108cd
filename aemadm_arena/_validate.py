"""Argument checks shared by the pure-numpy cores: each raises with the argument's name and what is allowed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, TypeVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError


def as_float_array(value: ArrayLike, name: str, *, ndim: int | None = None, min_ndim: int = 0) -> NDArray[np.float64]:
    """``value`` as a finite float64 array, or a ``TypeError``/``ValueError`` naming ``name``."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged lists and the like
        raise ArgumentTypeError(
            f"{name} must be an array of real numbers; got {type(value).__name__} ({exc})"
        ) from None
    if array.dtype == bool or not (np.issubdtype(array.dtype, np.integer) or np.issubdtype(array.dtype, np.floating)):
        raise ArgumentTypeError(f"{name} must hold real numbers (int or float dtype); got dtype {array.dtype}")
    if ndim is not None and array.ndim != ndim:
        raise ArgumentValueError(f"{name} must be {ndim}-dimensional; got shape {array.shape}")
    if array.ndim < min_ndim:
        raise ArgumentValueError(f"{name} must have at least {min_ndim} dimension(s); got shape {array.shape}")
    if array.size == 0:
        raise ArgumentValueError(f"{name} must not be empty; got shape {array.shape}")
    array = array.astype(np.float64, copy=False)
    if not np.all(np.isfinite(array)):
        raise ArgumentValueError(f"{name} must be finite; got NaN or infinite entries")
    return array


def real(value: Any, name: str) -> float:
    """``value`` as a finite Python float."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ArgumentTypeError(f"{name} must be a real number; got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ArgumentValueError(f"{name} must be finite; got {value}")
    return value


def in_range(
    value: Any, name: str, low: float, high: float, *, low_open: bool = False, high_open: bool = False
) -> float:
    """A real number within ``[low, high]`` (either end optionally open)."""
    value = real(value, name)
    too_low = value <= low if low_open else value < low
    too_high = value >= high if high_open else value > high
    if too_low or too_high:
        lb, rb = ("(" if low_open else "["), (")" if high_open else "]")
        raise ArgumentValueError(f"{name} must lie in {lb}{low}, {high}{rb}; got {value}")
    return value


def positive(value: Any, name: str) -> float:
    """A real number > 0."""
    value = real(value, name)
    if value <= 0:
        raise ArgumentValueError(f"{name} must be > 0; got {value}")
    return value


def integer(value: Any, name: str, *, minimum: int | None = None) -> int:
    """An int (numpy ints accepted, bools and floats refused), optionally >= ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ArgumentTypeError(f"{name} must be an int; got {type(value).__name__}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ArgumentValueError(f"{name} must be >= {minimum}; got {value}")
    return value


_S = TypeVar("_S", bound=str)


def choice(value: Any, name: str, allowed: Sequence[_S]) -> _S:
    """One of ``allowed`` (strings only at the boundary), typed as ``allowed``'s items (a ``Literal``'s)."""
    if value not in allowed:
        raise ArgumentValueError(f"{name} must be one of {', '.join(repr(a) for a in allowed)}; got {value!r}")
    return cast(_S, value)


def restored(state: Any, key: str, like: NDArray[Any], owner: str) -> NDArray[Any]:
    """``state[key]`` checked against the shape and dtype of ``like`` and copied (checkpoint restores).

    The dtype must be ``like``'s exactly: a cast would turn the string ``"nan"`` into NaN and a uint64
    count of 2**64 - 1 into -1 after the values were checked.
    """
    if key not in state:
        raise ArgumentValueError(f"{owner} state is missing {key!r}")
    value = np.asarray(state[key])
    if value.shape != like.shape:
        raise ArgumentValueError(f"{owner} state {key!r} must have shape {like.shape}; got {value.shape}")
    if value.dtype != like.dtype:
        raise ArgumentValueError(f"{owner} state {key!r} must have dtype {like.dtype}; got {value.dtype}")
    return value.copy()


def action_mask(
    mask: ArrayLike | None, n_actions: int, name: str = "action_mask", *, allow_empty: bool = False
) -> NDArray[np.bool_] | None:
    """A boolean mask of length ``n_actions`` with at least one allowed action (unless ``allow_empty``: the
    next state of a transition may allow none), or None."""
    if mask is None:
        return None
    array = np.asarray(mask)
    if array.shape != (n_actions,):
        raise ArgumentValueError(f"{name} must have shape ({n_actions},); got {array.shape}")
    if not (array.dtype == bool or np.issubdtype(array.dtype, np.integer)):
        raise ArgumentTypeError(f"{name} must be bool or int8 (0/1); got dtype {array.dtype}")
    if array.dtype != bool:
        if np.any((array != 0) & (array != 1)):
            raise ArgumentValueError(f"{name} entries must be 0 or 1")
        array = array.astype(bool)
    if not allow_empty and not array.any():
        raise ArgumentValueError(f"{name} allows no action: at least one entry must be True")
    return array


def env_seed(seed: Any) -> int | None:
    """A ``reset(seed=...)`` argument as a Python int (numpy integers accepted) or None; bools refused."""
    if seed is None:
        return None
    return integer(seed, "seed", minimum=0)
