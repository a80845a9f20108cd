"""The paper's experiments, each a function that returns data plus its plots and report section.

``EXPERIMENTS`` maps the names of ``aemadm-arena reproduce NAME`` to ``reproduce(out_dir, quick=, seeds=,
workers=)`` functions that write their JSON, markdown and PNGs and return the paths written. Each module is
imported when its function is first asked for (they import scipy.stats and matplotlib, which would
otherwise cost every command a second of start-up).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

__all__ = ["EXPERIMENTS"]

_NAMES = ("migration", "wmr", "confrontation", "transfer", "baselines")


class _Experiments(Mapping[str, Callable[..., list[Path]]]):
    """``{name: module.reproduce}``, each module imported on first access."""

    def __getitem__(self, name: str) -> Callable[..., list[Path]]:
        if name not in _NAMES:
            raise KeyError(name)
        return importlib.import_module(f"aemadm_arena.experiments.{name}").reproduce

    def __iter__(self) -> Iterator[str]:
        return iter(_NAMES)

    def __len__(self) -> int:
        return len(_NAMES)


EXPERIMENTS: Mapping[str, Callable[..., list[Path]]] = _Experiments()
