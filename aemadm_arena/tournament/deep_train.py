"""Moved to :mod:`aemadm_arena.training.deep`; this module forwards to it for one release, with a
``DeprecationWarning``."""

from __future__ import annotations

import importlib
import warnings
from typing import Any


def __getattr__(name: str) -> Any:
    module = importlib.import_module("aemadm_arena.training.deep")
    if not hasattr(module, name):
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warnings.warn(
        f"aemadm_arena.tournament.deep_train.{name} moved to aemadm_arena.training.deep.{name}; this alias goes in 0.3",
        DeprecationWarning,
        stacklevel=2,
    )
    return getattr(module, name)
