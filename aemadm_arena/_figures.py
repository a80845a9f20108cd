"""The package's figures: matplotlib without a screen, each file written whole (:func:`save`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from aemadm_arena._files import replacing

__all__ = ["pyplot", "save"]


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend: the figures are files, made on machines with no display."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Any, path: Path, *, title: str | None = None) -> Path:
    """Lay ``fig`` out (under ``title``, if given), write it to ``path`` at 100 dpi in one rename (a full disk
    leaves the old file whole) and close it."""
    import matplotlib.pyplot as plt

    if title is not None:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    with replacing(path, suffix=path.suffix or ".png") as temporary:  # the suffix tells matplotlib the format
        fig.savefig(temporary, dpi=100)
    plt.close(fig)
    return path
