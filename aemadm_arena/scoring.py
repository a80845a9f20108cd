"""The arena's score ratios (the paper's Eq 28 and its per-robot reading) and their sessions.

Eq 28 as printed: blue's Robocode score over both sides' total, red's total summed over its k robots, so an
even fight gives blue ``1 / (1 + k)``. Per robot (DESIGN 4.9): blue's mean score per robot over the sum of
both sides' means, so an even fight is 0.5 whatever the formation. A ratio where nobody scored is 0.5.
A session is the paper's block of 10 consecutive rounds (Figs 5-8, 11-12); the fluctuation is the change of
the score ratio from one session to the next (Figs 7-8), and its spread over a fight the standard deviation
of those changes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "SESSION",
    "fluctuation",
    "fluctuation_spread",
    "ratio_readings",
    "score_ratio",
    "session_ratios",
    "session_sums",
]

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


def session_ratios(blue: ArrayLike, red: ArrayLike, session: int = SESSION) -> NDArray[np.float64]:
    """Blue's score ratio over each whole session of per-round totals (a shorter last block is dropped, unless
    the fight is shorter than one session: then it is the one session)."""
    blue, red = np.asarray(blue, dtype=np.float64), np.asarray(red, dtype=np.float64)
    n = len(blue) // session * session or len(blue)
    width = min(session, n)
    return score_ratio(blue[:n].reshape(-1, width).sum(axis=1), red[:n].reshape(-1, width).sum(axis=1))


def ratio_readings(
    blue: ArrayLike, red: ArrayLike, red_robots: int, session: int = SESSION
) -> dict[str, NDArray[np.float64]]:
    """Both readings of the per-session ratio from per-round side totals: ``"eq28"`` (red's team total, as
    printed) and ``"per_robot"`` (red's mean robot)."""
    red = np.asarray(red, dtype=np.float64)
    return {"eq28": session_ratios(blue, red, session), "per_robot": session_ratios(blue, red / red_robots, session)}


def fluctuation(sessions: ArrayLike) -> NDArray[np.float64]:
    """The change of the score ratio from each session to the next (along the last axis)."""
    return np.diff(np.asarray(sessions, dtype=np.float64), axis=-1)


def fluctuation_spread(sessions: ArrayLike) -> float:
    """The standard deviation of :func:`fluctuation` over a fight (0 for a fight of one session)."""
    sessions = np.asarray(sessions, dtype=np.float64)
    return float(np.std(fluctuation(sessions))) if sessions.size > 1 else 0.0
