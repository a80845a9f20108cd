"""The paper's experiments, each a function that returns data plus its plots and report section.

``EXPERIMENTS`` maps the names of ``aemadm-arena reproduce NAME`` to ``reproduce(out_dir, quick=, seeds=,
workers=)`` functions that write their JSON, markdown and PNGs and return the paths written.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from aemadm_arena.experiments import baselines, confrontation, migration, transfer, wmr

__all__ = ["EXPERIMENTS"]

EXPERIMENTS: dict[str, Callable[..., list[Path]]] = {
    "migration": migration.reproduce,
    "wmr": wmr.reproduce,
    "confrontation": confrontation.reproduce,
    "transfer": transfer.reproduce,
    "baselines": baselines.reproduce,
}
