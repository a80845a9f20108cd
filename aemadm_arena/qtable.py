"""Deprecated: the checkpoint format moved to :mod:`aemadm_arena.checkpoint`; this alias goes in 0.3.

``QTable`` (a table with save/load, used by no module of the package) stays here until then.
"""

from __future__ import annotations

import os
import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from aemadm_arena._validate import as_float_array
from aemadm_arena.checkpoint import MAX_ARRAY_BYTES, SCHEMA_VERSION, CheckpointError, load_checkpoint, save_checkpoint
from aemadm_arena.errors import ArgumentValueError

__all__ = ["MAX_ARRAY_BYTES", "SCHEMA_VERSION", "CheckpointError", "QTable", "load_checkpoint", "save_checkpoint"]

warnings.warn(
    "aemadm_arena.qtable is now aemadm_arena.checkpoint; this alias goes in 0.3", DeprecationWarning, stacklevel=2
)


class QTable:
    """A dense ``(n_states, n_actions)`` table of action values."""

    def __init__(self, values: ArrayLike) -> None:
        self.values = as_float_array(values, "values", ndim=2).copy()

    @classmethod
    def zeros(cls, n_states: int, n_actions: int) -> QTable:
        if n_states < 1 or n_actions < 1:
            raise ArgumentValueError(f"n_states and n_actions must be >= 1; got {n_states}, {n_actions}")
        return cls(np.zeros((n_states, n_actions)))

    @property
    def shape(self) -> tuple[int, int]:
        return self.values.shape

    def save(self, path: str | os.PathLike[str], **metadata: Any) -> None:
        save_checkpoint(path, {"q": self.values}, {"kind": "qtable", **metadata})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> QTable:
        arrays, _ = load_checkpoint(path, kind="qtable")
        return cls(arrays["q"])
