"""The statistics behind every verdict: scipy's rank tests, bootstrap CIs of differences, Holm's correction.

* Unpaired samples (independent runs of two methods): the two-sided Mann-Whitney U test and a percentile
  bootstrap CI of the difference of the medians.
* Paired samples (the same start poses, the same seeds): the two-sided Wilcoxon signed-rank test and a
  bootstrap CI of the median paired difference. Where pairs share a training (``clusters``), the unit is the
  training: the test runs on the per-cluster medians of the differences and the bootstrap resamples whole
  clusters (a cluster bootstrap), so runs that share one trained policy are not counted as independent.
* Runs that did not converge are censored, never dropped: they enter at ``censor_at`` (the budget), so they
  rank slowest, tied with each other; a difference involving them is a lower bound on the true one.
* The p-values of one figure are adjusted together with Holm's step-down method.

A verdict sentence is made from a :class:`Comparison` by :meth:`Comparison.verdict`; no verdict is typed by
hand anywhere in the reports.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from aemadm_arena.errors import ArgumentValueError

__all__ = [
    "ALPHA",
    "EVEN",
    "Comparison",
    "censor",
    "claim",
    "compare_paired",
    "compare_to_even",
    "compare_unpaired",
    "holm",
    "median_ci",
    "smoke_banner",
    "table",
]

ALPHA = 0.05
RESAMPLES = 4000
EVEN = "an even fight (0.5)"


def censor(values: ArrayLike, at: float) -> NDArray[np.float64]:
    """``values`` with every non-finite entry (a run that never converged) replaced by ``at``."""
    x = np.asarray(values, dtype=np.float64)
    return np.where(np.isfinite(x), x, float(at))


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

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def _median_ci(resampled: NDArray[np.float64]) -> tuple[float, float]:
    return float(np.quantile(resampled, 0.025, method="lower")), float(np.quantile(resampled, 0.975, method="higher"))


def median_ci(values: ArrayLike, *, seed: int = 0) -> tuple[float, float]:
    """A percentile bootstrap 95% CI of the median of ``values`` (one sample, e.g. one value per training seed)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size < 1:
        raise ArgumentValueError("need at least one value")
    rng = np.random.default_rng(seed)
    return _median_ci(np.median(x[rng.integers(0, x.size, (RESAMPLES, x.size))], axis=1))


def compare_unpaired(
    a: ArrayLike, b: ArrayLike, *, censor_at: float, labels: tuple[str, str], seed: int = 0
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
    rng = np.random.default_rng(seed)
    mx = np.median(x[rng.integers(0, x.size, (RESAMPLES, x.size))], axis=1)
    my = np.median(y[rng.integers(0, y.size, (RESAMPLES, y.size))], axis=1)
    low, high = _median_ci(mx - my)
    diff = float(np.median(x) - np.median(y))
    return Comparison(labels[0], labels[1], "Mann-Whitney U", int(x.size), diff, low, high, p, direction=direction)


def compare_paired(
    a: ArrayLike,
    b: ArrayLike,
    *,
    censor_at: float,
    labels: tuple[str, str],
    clusters: Sequence[int] | None = None,
    seed: int = 0,
) -> Comparison:
    """Wilcoxon signed-rank (two-sided) on ``a - b`` and a bootstrap CI of its median.

    With ``clusters`` (one id per pair: the training both runs of a pair came from), the test is on the
    per-cluster medians and the bootstrap resamples clusters.
    """
    d = censor(a, censor_at) - censor(b, censor_at)
    if d.size < 1:
        raise ArgumentValueError("need at least one pair")
    rng = np.random.default_rng(seed)
    if clusters is None:
        units, test = d, "Wilcoxon signed-rank"
        resampled = np.median(d[rng.integers(0, d.size, (RESAMPLES, d.size))], axis=1)
    else:
        ids = np.asarray(clusters)
        if ids.shape != d.shape:
            raise ArgumentValueError(f"clusters must have one id per pair ({d.size}); got {ids.size}")
        groups = [d[ids == c] for c in np.unique(ids)]
        units = np.array([np.median(g) for g in groups])
        test = f"Wilcoxon signed-rank on {len(groups)} per-training medians, cluster bootstrap"
        picks = rng.integers(0, len(groups), (RESAMPLES, len(groups)))
        resampled = np.array([np.median(np.concatenate([groups[i] for i in row])) for row in picks])
    p = 1.0 if np.all(units == 0) else float(stats.wilcoxon(units, zero_method="zsplit").pvalue)
    low, high = _median_ci(resampled)
    diff = float(np.median(d))
    return Comparison(labels[0], labels[1], test, int(units.size), diff, low, high, p, direction=_signed_rank(units))


def compare_to_even(values: ArrayLike, *, label: str, seed: int = 0) -> Comparison:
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


def claim(
    text: str,
    comparison: Comparison,
    *,
    unit: str,
    quick: bool = False,
    higher_is_better: bool = False,
    digits: int = 1,
) -> str:
    """A paper's claim "``a`` is better than ``b``" judged by ``comparison``: reproduced, contradicted or not shown."""
    if not comparison.significant:
        head = "Too few runs to tell" if quick else "Not reproduced (no difference shown)"
    elif comparison.better(higher_is_better):
        head = "Reproduced"
    else:
        head = "Contradicted (the opposite holds)"
    return f"**{head}:** {text} ({comparison.evidence(unit, digits)})."


def table(
    comparisons: Sequence[Comparison],
    *,
    unit: str,
    quick: bool = False,
    lower: str = "faster",
    higher: str = "slower",
    digits: int = 1,
) -> list[str]:
    """Markdown rows: each comparison's difference, CI, p-values and outcome."""
    rows = [
        f"| comparison | difference ({unit}) [95% CI] | test | n | p | Holm p | outcome |",
        "|---|---|---|---|---|---|---|",
    ]
    d = f"+.{digits}f"
    for c in comparisons:
        holm_p = "-" if c.p_holm is None else f"{c.p_holm:.3g}"
        rows.append(
            f"| {c.a} vs {c.b} | {c.difference:{d}} [{c.low:{d}}, {c.high:{d}}] | {c.test} | {c.n} | "
            f"{c.p:.3g} | {holm_p} | {c.outcome(quick=quick, lower=lower, higher=higher)} |"
        )
    return rows


def smoke_banner(command: str) -> str:
    """The first line of every ``--quick`` report."""
    return (
        f"> **Smoke run** (`{command}`): few seeds and short budgets, to check that everything runs. Its numbers "
        "are shown, but a verdict is given only where a test is significant; otherwise it says "
        '"too few runs to tell". The full run\'s report is the one to read.'
    )
