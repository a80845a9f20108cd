"""Reward standardization for the source task: the paper's Eq 14-17 and the running form we ship.

Eq 14-17 z-score the m sub-task rewards of one time step *across sub-tasks* and average the z-scores.
The average of z-scores is 0 by construction, so the source task's reward is identically 0
(``docs/ERRATA.md``, item 1). :func:`standardize_across_subtasks` and :func:`source_reward_paper` compute it
as printed, to show that.

Two repaired forms, both per sub-task and over time, then averaged across sub-tasks:

* :class:`RunningScale` (scale only): each sub-task's reward divided by the largest ``|r|`` that sub-task
  has produced so far. Sign-preserving (a cost stays a cost), zero stays zero, invariant to each sub-task's
  positive scale, and stationary once the largest reward has been seen (a rare event is worth ``+-1``
  however rare it is).
* :class:`RunningStandardizer` (z-score): each sub-task's reward standardized with its running mean and
  standard deviation (Welford's algorithm). Centring is shift-variant: a constant per-step cost becomes 0
  (or a living bonus once the mean is below it), and an event seen once in n steps is worth about
  ``sqrt(n)``, so the reward drifts as training goes on.

Why the largest ``|r|`` and not a running RMS: an RMS shrinks with an event's frequency, so a rare event is
again worth about ``1 / sqrt(frequency)``; the maximum does not depend on how often a reward occurs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._validate import as_float_array, integer, positive, restored
from aemadm_arena.errors import ArgumentValueError

__all__ = ["RunningScale", "RunningStandardizer", "source_reward_paper", "standardize_across_subtasks"]


def standardize_across_subtasks(rewards: ArrayLike) -> NDArray[np.float64]:
    """Eq 14-16 as printed: ``R_k = (r_k - mu) / sigma`` with mu, sigma over the m sub-tasks of one step.

    The last axis holds the sub-tasks. Guard, only so the result is finite: where sigma is 0 (all
    sub-task rewards equal; "0" meaning below 1e-12 of the rewards' magnitude, which rounding leaves
    for equal values) every ``R_k`` is 0.
    """
    r = as_float_array(rewards, "rewards", min_ndim=1)
    mu = r.mean(axis=-1, keepdims=True)
    sigma = r.std(axis=-1, keepdims=True)
    spread = sigma > 1e-12 * np.maximum(1.0, np.abs(r).max(axis=-1, keepdims=True))
    return np.where(spread, (r - mu) / np.where(spread, sigma, 1.0), 0.0)


def source_reward_paper(rewards: ArrayLike) -> float | NDArray[np.float64]:
    """Eq 17 as printed: the mean of :func:`standardize_across_subtasks`. It is 0 up to rounding, always."""
    mean = standardize_across_subtasks(rewards).mean(axis=-1)
    return float(mean) if mean.ndim == 0 else mean


class RunningStandardizer:
    """Per-sub-task running standardization over time, then the average across sub-tasks.

    For each sub-task k, after adding the current reward to its statistics:
    ``z_k = (r_k - mean_k) / max(std_k, sigma_floor)``. During the first ``warmup`` samples the statistics
    are collected but ``z_k = 0``: a mean and deviation from a handful of samples say little.
    Including the current sample bounds a single outlier among n samples by ``|z| <= sqrt(n - 1)``.

    Args:
        n_subtasks: number of sub-tasks m (>= 1).
        warmup: samples per sub-task before standardized values are emitted (>= 0).
        sigma_floor: lower bound on the deviation used for scaling (> 0), so constant rewards give 0/floor.
    """

    def __init__(self, n_subtasks: int, *, warmup: int = 10, sigma_floor: float = 1e-6) -> None:
        self.n_subtasks = integer(n_subtasks, "n_subtasks", minimum=1)
        self.warmup = integer(warmup, "warmup", minimum=0)
        self.sigma_floor = positive(sigma_floor, "sigma_floor")
        self.count = np.zeros((), dtype=np.int64)
        self.mean = np.zeros(self.n_subtasks)
        self.m2 = np.zeros(self.n_subtasks)

    @property
    def std(self) -> NDArray[np.float64]:
        """Population standard deviation of each sub-task's rewards so far."""
        return np.sqrt(self.m2 / max(1, int(self.count)))

    def update(self, rewards: ArrayLike) -> NDArray[np.float64]:
        """Add one step's sub-task rewards to the statistics and return their standardized values ``z``."""
        r = as_float_array(rewards, "rewards", ndim=1)
        if r.size != self.n_subtasks:
            raise ArgumentValueError(f"rewards must have {self.n_subtasks} entries (one per sub-task); got {r.size}")
        self.count += 1
        delta = r - self.mean
        self.mean += delta / int(self.count)
        self.m2 += delta * (r - self.mean)
        if int(self.count) <= self.warmup:
            return np.zeros(self.n_subtasks)
        return (r - self.mean) / np.maximum(self.std, self.sigma_floor)

    def __call__(self, rewards: ArrayLike) -> float:
        """:meth:`update`, then the mean across sub-tasks: the source task's reward for this step."""
        return float(self.update(rewards).mean())

    def params(self) -> dict[str, Any]:
        return {"warmup": self.warmup, "sigma_floor": self.sigma_floor}

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {"count": self.count, "mean": self.mean, "m2": self.m2}

    def load_state_dict(self, state: dict[str, NDArray[Any]]) -> None:
        for key, current in self.state_dict().items():
            setattr(self, key, restored(state, key, current, "standardizer"))


class RunningScale:
    """Per-sub-task scale-only normalisation over time, then the average across sub-tasks.

    For each sub-task k: ``scale_k = max(|r_k|`` seen so far, including the current reward``)`` and
    ``u_k = r_k / scale_k`` (0 while a sub-task has only produced zeros). So ``|u_k| <= 1``, ``sign(u_k) =
    sign(r_k)``, and multiplying one sub-task's rewards by any ``c > 0`` leaves its ``u_k`` unchanged.
    """

    def __init__(self, n_subtasks: int) -> None:
        self.n_subtasks = integer(n_subtasks, "n_subtasks", minimum=1)
        self.scale = np.zeros(self.n_subtasks)

    def update(self, rewards: ArrayLike) -> NDArray[np.float64]:
        """Add one step's sub-task rewards to the scales and return the scaled rewards ``u``."""
        r = as_float_array(rewards, "rewards", ndim=1)
        if r.size != self.n_subtasks:
            raise ArgumentValueError(f"rewards must have {self.n_subtasks} entries (one per sub-task); got {r.size}")
        self.scale = np.maximum(self.scale, np.abs(r))
        return np.divide(r, self.scale, out=np.zeros_like(r), where=self.scale > 0)

    def __call__(self, rewards: ArrayLike) -> float:
        """:meth:`update`, then the mean across sub-tasks: the source task's reward for this step."""
        return float(self.update(rewards).mean())

    def params(self) -> dict[str, Any]:
        return {}

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {"scale": self.scale}

    def load_state_dict(self, state: dict[str, NDArray[Any]]) -> None:
        scale = restored(state, "scale", self.scale, "scale")
        if not np.all(np.isfinite(scale)) or np.any(scale < 0):
            raise ArgumentValueError("scale state 'scale' must be finite and >= 0")
        self.scale = scale
