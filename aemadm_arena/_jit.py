"""numba's ``njit`` for the batched kernels: cached, and compiled without numba's reference counting.

A kernel here only reads and writes arrays its Python caller owns for the length of the call, and
allocates nothing (its scratch arrays are passed in). numba would still count references to every
array view a kernel makes (an atomic increment and decrement each, kept where its pruning pass cannot
pair them): measured at 4096 1 v 1 arenas, that counting was about a third of the batched arena's step.
``_nrt=False`` is numba's option that turns it off; a kernel that tries to allocate then fails to compile
("NRT required but not enabled"), so the rule is checked by the compiler.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba import njit

__all__ = ["kernel"]


def kernel(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``njit(cache=True, _nrt=False, **options)`` (see the module docstring)."""
    flags: dict[str, Any] = {"cache": True, "_nrt": False, **options}  # _nrt is not in numba's type stubs
    return njit(**flags)
