"""Where the package writes by default (kept apart so the command line can name them without importing
the tournament)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["DEFAULT_DB"]

DEFAULT_DB = Path("results/tournament.sqlite")
