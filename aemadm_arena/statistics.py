"""The statistics core: intervals, the bootstrap, the rank tests and Holm's correction.

Every interval the package reports is an :class:`Interval` from a 95% percentile bootstrap drawn here, and
every test of a verdict is one of the functions below. The callers own what they resample (runs, seeds,
matches, sessions); this module owns how: the draws (a ``numpy.random.Generator`` made by
:func:`aemadm_arena.seeding.np_random` from the caller's seed, so the same data and seed give the same
interval, byte for byte, on every machine), the percentiles and the interval's shape.

A :class:`Bootstrap` holds the two settings that differ between the package's three kinds of result:

============================  =========  ===========  ==================================================
preset                        replicates  percentiles  why
============================  =========  ===========  ==================================================
:data:`TOURNAMENT`            400         linear       each replicate refits every rating (leaderboards)
:data:`EVALUATION`            2,000       linear       rliable's defaults (the evaluation's aggregates)
:data:`EXPERIMENTS`           4,000       outward      the reproductions' verdicts: few seeds, so the
                                                       interval ends at sample points, never between
:data:`SUMMARIES`             2,000       outward      the reproductions' medians of steps (Figs 3, 15)
============================  =========  ===========  ==================================================

"linear" is numpy's default percentile (interpolated between order statistics, as rliable and arch take
it); "outward" takes the order statistic below the 2.5th percentile and the one above the 97.5th (numpy's
``lower`` and ``higher``), so a 10-seed interval never claims a value no replicate gave. Unifying the
counts would move published intervals; it is left for one versioned change.

The tests:

* unpaired samples (independent runs of two methods): the two-sided Mann-Whitney U test and a bootstrap CI
  of the difference of the medians (:func:`compare_unpaired`);
* paired samples (the same start poses, the same seeds): the two-sided Wilcoxon signed-rank test and a
  bootstrap CI of the median paired difference (:func:`compare_paired`). Where pairs share a training
  (``clusters``), the unit is the training: the test runs on the per-cluster medians and the bootstrap
  resamples whole clusters, so runs that share one trained policy are not counted as independent;
* runs that did not converge are censored, never dropped: they enter at ``censor_at`` (the budget);
* the p-values of one figure are adjusted together with Holm's step-down method (:func:`holm`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.seeding import np_random

__all__ = [
    "ALPHA",
    "EVALUATION",
    "EVEN",
    "EXPERIMENTS",
    "SUMMARIES",
    "TOURNAMENT",
    "Bootstrap",
    "Comparison",
    "Interval",
    "TestRecord",
    "censor",
    "compare_paired",
    "compare_to_even",
    "compare_unpaired",
    "holm",
    "median_interval",
]

ALPHA = 0.05
EVEN = "an even fight (0.5)"
Seed = int | np.random.SeedSequence


@dataclass(frozen=True)
class Interval:
    """A point estimate with its 95% interval; ``low`` and ``high`` are None where nothing could be resampled
    (one unit, or units all alike): never a zero-width interval that would claim certainty."""

    value: float
    low: float | None
    high: float | None

    @property
    def known(self) -> bool:
        return self.low is not None and self.high is not None

    def bounds(self) -> list[float]:
        """``[low, high]``; a ``ValueError`` where the interval is unknown."""
        if self.low is None or self.high is None:
            raise ValueError(f"the interval of {self.value} is unknown (nothing could be resampled)")
        return [self.low, self.high]

    def to_dict(self) -> dict[str, float | None]:
        return {"value": self.value, "low": self.low, "high": self.high}

    def format(self, digits: int = 3, *, value: bool = True) -> str:
        """``value [low, high]`` (``[low, high]`` without ``value``); where the interval is unknown, the value
        alone (``-`` without it)."""
        point = f"{self.value:.{digits}f}" if value else ""
        if self.low is None or self.high is None:
            return point or "-"
        bounds = f"[{self.low:.{digits}f}, {self.high:.{digits}f}]"
        return f"{point} {bounds}" if value else bounds


@dataclass(frozen=True)
class Bootstrap:
    """A percentile bootstrap: ``resamples`` replicates, their 2.5th and 97.5th percentiles linear or outward."""

    resamples: int
    rule: Literal["linear", "outward"] = "linear"

    def generator(self, seed: Seed) -> np.random.Generator:
        return np_random(seed)

    def indices(self, rng: np.random.Generator, n: int) -> NDArray[np.int64]:
        """``(resamples, n)`` draws with replacement of ``n`` units."""
        return rng.integers(0, n, (self.resamples, n))

    def resample(self, units: NDArray[Any], rng: np.random.Generator) -> NDArray[Any]:
        """``(resamples, *units.shape)``: the units (rows of ``units``) drawn with replacement."""
        return units[self.indices(rng, len(units))]

    def resample_within(self, matrix: NDArray[np.float64], rng: np.random.Generator) -> NDArray[np.float64]:
        """The stratified bootstrap: ``(resamples, runs, strata)``, each column's runs drawn from its own."""
        runs, strata = matrix.shape
        picks = rng.integers(0, runs, size=(self.resamples, runs, strata))
        return np.take_along_axis(matrix[None], picks, axis=1)

    def bounds(self, replicates: ArrayLike, axis: int | None = None) -> tuple[Any, Any]:
        """The 95% percentile interval of ``replicates`` (floats, or arrays along ``axis``)."""
        r = np.asarray(replicates, dtype=np.float64)
        if self.rule == "outward":
            return np.quantile(r, 0.025, axis=axis, method="lower"), np.quantile(r, 0.975, axis=axis, method="higher")
        low, high = np.quantile(r, [0.025, 0.975], axis=axis)
        return low, high

    def interval(self, value: float, replicates: ArrayLike) -> Interval:
        low, high = self.bounds(replicates)
        return Interval(float(value), float(low), float(high))


TOURNAMENT = Bootstrap(400)
EVALUATION = Bootstrap(2000)
EXPERIMENTS = Bootstrap(4000, "outward")
SUMMARIES = Bootstrap(2000, "outward")


def median_interval(values: ArrayLike, *, seed: Seed = 0, bootstrap: Bootstrap = EXPERIMENTS) -> Interval:
    """The median of one sample (e.g. one value per training seed) with its bootstrap interval."""
    x = np.asarray(values, dtype=np.float64)
    if x.size < 1:
        raise ArgumentValueError("need at least one value")
    medians = np.median(bootstrap.resample(x, bootstrap.generator(seed)), axis=1)
    return bootstrap.interval(float(np.median(x)), medians)


def censor(values: ArrayLike, at: float) -> NDArray[np.float64]:
    """``values`` with every non-finite entry (a run that never converged) replaced by ``at``."""
    x = np.asarray(values, dtype=np.float64)
    return np.where(np.isfinite(x), x, float(at))


class TestRecord(TypedDict):
    """A :class:`Comparison` as JSON (``Comparison.to_dict``)."""

    a: str
    b: str
    test: str
    n: int
    difference: float
    low: float
    high: float
    p: float
    p_holm: float | None
    direction: int


@dataclass(frozen=True)
class Comparison:
    """``a`` against ``b`` on one measure (lower is better): the test, its p-values and the CI of the difference."""

    a: str
    b: str
    test: str
    n: int  # runs of a (unpaired), pairs (paired) or clusters (clustered)
    difference: float  # median(a) - median(b), or the median of the paired differences a - b
    low: float
    high: float
    p: float
    p_holm: float | None = None
    direction: int = 0  # the test statistic's side: -1 a ranks lower, +1 higher, 0 neither

    @property
    def significant(self) -> bool:
        p = self.p if self.p_holm is None else self.p_holm
        return bool(p < ALPHA)

    @property
    def a_is_lower(self) -> bool:
        """Whether ``a`` is the lower one, by the test's statistic (the signed-rank sum, or U against its
        mean); only when the statistic sits exactly in the middle, by the median difference and its CI."""
        if self.direction:
            return self.direction < 0
        return self.difference < 0 or (self.difference == 0 and self.low + self.high < 0)

    def evidence(self, unit: str, digits: int = 1) -> str:
        p_text = f"p = {self.p:.3g}" + ("" if self.p_holm is None else f", Holm-adjusted {self.p_holm:.3g}")
        d = f"+.{digits}f"
        unit = f" {unit}" if unit else ""
        against = self.direction and np.sign(self.difference) not in (0, self.direction)
        note = "; the ranks and the median difference point opposite ways" if against else ""
        return (
            f"{self.test}, {p_text}; difference {self.difference:{d}}{unit} [95% CI {self.low:{d}}, "
            f"{self.high:{d}}], n = {self.n}{note}"
        )

    def outcome(self, *, quick: bool = False, lower: str = "faster", higher: str = "slower") -> str:
        """A few words: ``a`` is faster / slower than ``b``, or no difference shown (too few runs, if quick)."""
        if not self.significant:
            return "too few runs to tell" if quick else "no difference shown"
        return f"{lower if self.a_is_lower else higher} than {self.b}"

    def better(self, higher_is_better: bool) -> bool:
        """Whether ``a`` is significantly better than ``b``."""
        return self.significant and (self.a_is_lower != higher_is_better)

    def verdict(self, *, unit: str, quick: bool = False) -> str:
        """One sentence: which is faster, by how much, and on what evidence (or that nothing is shown)."""
        if not self.significant:
            return f"{self.a} vs {self.b}: {self.outcome(quick=quick)} ({self.evidence(unit)})."
        word = "FASTER than" if self.a_is_lower else "SLOWER than"
        return f"{self.a} is {word} {self.b} ({self.evidence(unit)})."

    def to_dict(self) -> TestRecord:
        return TestRecord(
            a=self.a, b=self.b, test=self.test, n=self.n, difference=self.difference, low=self.low,
            high=self.high, p=self.p, p_holm=self.p_holm, direction=self.direction,
        )  # fmt: skip


def compare_unpaired(
    a: ArrayLike, b: ArrayLike, *, censor_at: float, labels: tuple[str, str], seed: Seed = 0
) -> Comparison:
    """Mann-Whitney U (two-sided) and a bootstrap CI of ``median(a) - median(b)``; non-converged runs censored."""
    x, y = censor(a, censor_at), censor(b, censor_at)
    if x.size < 1 or y.size < 1:
        raise ArgumentValueError("both samples need at least one run")
    if np.all(x == x[0]) and np.all(y == x[0]):
        p, direction = 1.0, 0
    else:
        test = stats.mannwhitneyu(x, y)
        p, direction = float(test.pvalue), int(np.sign(float(test.statistic) - x.size * y.size / 2))
    rng = EXPERIMENTS.generator(seed)
    mx = np.median(EXPERIMENTS.resample(x, rng), axis=1)
    my = np.median(EXPERIMENTS.resample(y, rng), axis=1)
    low, high = EXPERIMENTS.bounds(mx - my)
    diff = float(np.median(x) - np.median(y))
    return Comparison(
        labels[0], labels[1], "Mann-Whitney U", int(x.size), diff, float(low), float(high), p, direction=direction
    )


def compare_paired(
    a: ArrayLike,
    b: ArrayLike,
    *,
    censor_at: float,
    labels: tuple[str, str],
    clusters: Sequence[int] | None = None,
    seed: Seed = 0,
) -> Comparison:
    """Wilcoxon signed-rank (two-sided) on ``a - b`` and a bootstrap CI of its median.

    With ``clusters`` (one id per pair: the training both runs of a pair came from), the test is on the
    per-cluster medians and the bootstrap resamples clusters.
    """
    d = censor(a, censor_at) - censor(b, censor_at)
    if d.size < 1:
        raise ArgumentValueError("need at least one pair")
    rng = EXPERIMENTS.generator(seed)
    if clusters is None:
        units, test = d, "Wilcoxon signed-rank"
        resampled = np.median(EXPERIMENTS.resample(d, rng), axis=1)
    else:
        ids = np.asarray(clusters)
        if ids.shape != d.shape:
            raise ArgumentValueError(f"clusters must have one id per pair ({d.size}); got {ids.size}")
        groups = [d[ids == c] for c in np.unique(ids)]
        units = np.array([np.median(g) for g in groups])
        test = f"Wilcoxon signed-rank on {len(groups)} per-training medians, cluster bootstrap"
        picks = EXPERIMENTS.indices(rng, len(groups))
        resampled = np.array([np.median(np.concatenate([groups[i] for i in row])) for row in picks])
    p = 1.0 if np.all(units == 0) else float(stats.wilcoxon(units, zero_method="zsplit").pvalue)
    low, high = EXPERIMENTS.bounds(resampled)
    diff = float(np.median(d))
    return Comparison(
        labels[0], labels[1], test, int(units.size), diff, float(low), float(high), p, direction=_signed_rank(units)
    )


def compare_to_even(values: ArrayLike, *, label: str, seed: Seed = 0) -> Comparison:
    """Score ratios (one per training seed) against an even fight: Wilcoxon signed-rank on ``values - 0.5``."""
    x = np.asarray(values, dtype=np.float64)
    return compare_paired(x, np.full(x.size, 0.5), censor_at=0.0, labels=(label, EVEN), seed=seed)


def _signed_rank(d: NDArray[np.float64]) -> int:
    """The side of Wilcoxon's statistic: the sign of (rank sum of positive differences - of negative ones);
    zero differences split evenly between the two, as ``zero_method="zsplit"`` does."""
    ranks = stats.rankdata(np.abs(d))
    return int(np.sign(ranks[d > 0].sum() - ranks[d < 0].sum()))


def holm(comparisons: Sequence[Comparison]) -> list[Comparison]:
    """The comparisons of one figure with Holm's step-down adjusted p-values (``p_holm``), in the same order."""
    m = len(comparisons)
    order = sorted(range(m), key=lambda i: comparisons[i].p)
    adjusted, running = [0.0] * m, 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * comparisons[i].p))
        adjusted[i] = running
    return [replace(c, p_holm=adjusted[i]) for i, c in enumerate(comparisons)]
