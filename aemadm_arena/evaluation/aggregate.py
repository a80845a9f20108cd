"""Aggregates over a suite, as rliable (Agarwal et al., NeurIPS 2021) recommends, with ``rliable.metrics``.

Scores are a ``(runs, scenarios)`` matrix of per-robot score ratios (0.5: an even fight, 1: the opponents
never scored). Over the whole matrix: the interquartile mean (IQM), the mean and the median of scenario
means, and the optimality gap, each with a 95% stratified-bootstrap interval. The optimality gap is measured
to an even fight, ``gamma = 0.5``: how far below 0.5 the agent's scores fall on average, surplus above 0.5
not counted (0: never worse than even). The probability of improvement P(X > Y) is the Mann-Whitney
probability that a run of X outscores a run of Y on a scenario, averaged over scenarios. A performance
profile is the fraction of all runs and scenarios scoring above each threshold.

The point estimates are rliable's own functions (``rliable.metrics``). The bootstrap is the statistics
core's stratified one (:data:`aemadm_arena.statistics.EVALUATION`), drawn as rliable's
``StratifiedBootstrap`` draws (runs with replacement within each scenario; for P(X > Y), X's and Y's runs
independently; percentile intervals, 2,000 replicates), with each statistic written batched over the
replicates (:data:`BATCHED`, tested equal to rliable's on every replicate). Why not ``rliable.library``: it
costs seconds of import (arch, pandas, seaborn), evaluates a statistic one replicate at a time (P(X > Y)
calls scipy's Mann-Whitney per scenario and replicate: a reference table's comparisons took minutes), and
seeds only through the ``RandomState`` that arch has deprecated. Here each bootstrap draws from a
``numpy.random.Generator`` seeded by the caller, so the same scores and seed give the same intervals, byte
for byte.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Literal, overload

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.evaluation.records import Improvement, IntervalRecord
from aemadm_arena.statistics import EVALUATION

__all__ = [
    "AGGREGATES",
    "BATCHED",
    "EVEN",
    "aggregates",
    "improvement",
    "per_scenario",
    "probability_of_improvement",
    "profiles",
]

EVEN = 0.5
AGGREGATES = ("iqm", "mean", "median", "optimality_gap")

Matrix = NDArray[np.float64]


def _point(scores: Matrix) -> NDArray[np.float64]:
    """rliable's IQM, mean, median and optimality gap of one matrix."""
    from rliable import metrics

    return np.array(
        [
            metrics.aggregate_iqm(scores),
            metrics.aggregate_mean(scores),
            metrics.aggregate_median(scores),
            metrics.aggregate_optimality_gap(scores, gamma=EVEN),
        ]
    )


def _iqm(batch: NDArray[np.float64]) -> NDArray[np.float64]:
    """scipy's ``trim_mean(..., 0.25, axis=None)`` (rliable's IQM) of each ``(runs, scenarios)`` matrix."""
    flat = np.sort(batch.reshape(batch.shape[0], -1), axis=1)
    cut = int(0.25 * flat.shape[1])
    return flat[:, cut : flat.shape[1] - cut].mean(axis=1)


#: each aggregate over a batch ``(replicates, runs, scenarios)``, equal to ``rliable.metrics``' on each matrix
BATCHED: dict[str, Callable[[NDArray[np.float64]], NDArray[np.float64]]] = {
    "iqm": _iqm,
    "mean": lambda b: b.mean(axis=1).mean(axis=1),
    "median": lambda b: np.median(b.mean(axis=1), axis=1),
    "optimality_gap": lambda b: EVEN - np.minimum(b, EVEN).reshape(b.shape[0], -1).mean(axis=1),
}


def improvement(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """rliable's ``probability_of_improvement`` over batches ``(replicates, runs, scenarios)``: per scenario
    the Mann-Whitney U over ``runs_x * runs_y`` (a tie counts half), averaged over scenarios."""
    greater = (x[:, :, None, :] > y[:, None, :, :]).mean(axis=(1, 2))
    ties = (x[:, :, None, :] == y[:, None, :, :]).mean(axis=(1, 2))
    return (greater + 0.5 * ties).mean(axis=1)


def _matrix(scores: Matrix, name: str = "scores") -> Matrix:
    x = np.asarray(scores, dtype=np.float64)
    if x.ndim != 2 or 0 in x.shape or not np.isfinite(x).all():
        raise ValueError(f"{name} must be a finite (runs, scenarios) matrix; got shape {x.shape}")
    return x


def _interval(value: float, replicates: NDArray[np.float64]) -> IntervalRecord:
    interval = EVALUATION.interval(value, replicates)
    low, high = interval.bounds()
    return {"value": interval.value, "low": low, "high": high}


def aggregates(scores: Matrix, *, seed: int) -> dict[str, IntervalRecord]:
    """IQM, mean, median and optimality gap of a ``(runs, scenarios)`` matrix, each with its 95% interval."""
    x = _matrix(scores)
    point = _point(x)
    batch = EVALUATION.resample_within(x, EVALUATION.generator(seed))
    return {name: _interval(point[i], BATCHED[name](batch)) for i, name in enumerate(AGGREGATES)}


def per_scenario(scores: Matrix, *, seed: int) -> list[IntervalRecord]:
    """Each scenario's mean over runs with its 95% bootstrap interval (its runs resampled)."""
    from rliable import metrics

    x = _matrix(scores)
    batch = EVALUATION.resample_within(x, EVALUATION.generator(seed)).mean(axis=1)
    return [_interval(metrics.aggregate_mean(x[:, j : j + 1]), batch[:, j]) for j in range(x.shape[1])]


@overload
def probability_of_improvement(
    x: Matrix, y: Matrix, *, seed: int, interval: Literal[True] = True
) -> IntervalRecord: ...
@overload
def probability_of_improvement(x: Matrix, y: Matrix, *, seed: int, interval: Literal[False]) -> Improvement: ...
def probability_of_improvement(
    x: Matrix, y: Matrix, *, seed: int, interval: bool = True
) -> IntervalRecord | Improvement:
    """P(X > Y) over the scenarios (both ``(runs, scenarios)``, the runs may differ), with a 95% interval
    (X's and Y's runs resampled independently, within each scenario) when ``interval``."""
    from rliable import metrics

    x, y = _matrix(x, "x"), _matrix(y, "y")
    if x.shape[1] != y.shape[1]:
        raise ValueError(f"x and y must score the same scenarios; got {x.shape[1]} and {y.shape[1]}")
    value = float(metrics.probability_of_improvement(x, y))
    if not interval:
        return {"value": value}
    rng = EVALUATION.generator(seed)
    return _interval(value, improvement(EVALUATION.resample_within(x, rng), EVALUATION.resample_within(y, rng)))


def profiles(
    scores: Mapping[str, Matrix], taus: NDArray[np.float64], *, seed: int
) -> dict[str, dict[str, list[float]]]:
    """Each entrant's performance profile (the fraction of all its runs and scenarios above each tau), with
    95% bootstrap intervals: ``{label: {"value", "low", "high"}}``, one list entry per tau."""
    taus = np.asarray(taus, dtype=np.float64)

    out = {}
    for i, (label, matrix) in enumerate(scores.items()):
        x = _matrix(matrix, label)
        batch = EVALUATION.resample_within(x, EVALUATION.generator(np.random.SeedSequence([seed, i])))
        replicates = (batch[:, None] > taus[None, :, None, None]).mean(axis=(2, 3))
        low, high = EVALUATION.bounds(replicates, axis=0)
        value = (x[None] > taus[:, None, None]).mean(axis=(1, 2))
        out[label] = {"value": value.tolist(), "low": low.tolist(), "high": high.tolist()}
    return out
