"""Moved to :mod:`aemadm_arena.training` (``train_agent``, ``pretrain_until_converged``, ``Pretrained``);
this module forwards to it for one release, with a ``DeprecationWarning``."""

from __future__ import annotations

import importlib
import warnings
from typing import Any

_MOVED = {"Pretrained", "SUBTASKS", "MADM_AGENTS", "pretrain_until_converged", "train_agent"}


def __getattr__(name: str) -> Any:
    if name not in _MOVED:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warnings.warn(
        f"aemadm_arena.tournament.train.{name} moved to aemadm_arena.training.{name}; this alias goes in 0.3",
        DeprecationWarning,
        stacklevel=2,
    )
    return (
        getattr(importlib.import_module("aemadm_arena.training"), name)
        if name != "MADM_AGENTS"
        else getattr(importlib.import_module("aemadm_arena.training.arena"), name)
    )
