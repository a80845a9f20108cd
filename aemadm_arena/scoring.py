"""The arena's score ratios (the paper's Eq 28 and its per-robot reading) and their sessions.

Eq 28 as printed: blue's Robocode score over both sides' total, red's total summed over its k robots, so an
even fight gives blue ``1 / (1 + k)``. Per robot (DESIGN 4.9): blue's mean score per robot over the sum of
both sides' means, so an even fight is 0.5 whatever the formation. A ratio where nobody scored is 0.5.
A session is the paper's block of 10 consecutive rounds (Figs 5-8, 11-12).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["SESSION", "score_ratio", "session_sums"]

SESSION = 10


def score_ratio(own: ArrayLike, other: ArrayLike) -> NDArray[np.float64]:
    """``own / (own + other)`` elementwise, 0.5 where both are 0."""
    own, other = np.asarray(own, dtype=np.float64), np.asarray(other, dtype=np.float64)
    total = own + other
    return np.divide(own, total, out=np.full(np.broadcast(own, other).shape, 0.5), where=total > 0)


def session_sums(values: ArrayLike, session: int = SESSION) -> NDArray[np.float64]:
    """Sums over consecutive blocks of ``session`` rows (the last block may be shorter), along axis 0."""
    x = np.asarray(values, dtype=np.float64)
    starts = np.arange(0, x.shape[0], session)
    return np.add.reduceat(x, starts, axis=0) if x.shape[0] else x[:0]
