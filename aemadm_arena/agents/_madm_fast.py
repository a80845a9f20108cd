"""The compiled fast path of :class:`~aemadm_arena.agents.MADMAgent` for the paper's small matrices.

``MADMAgent.act`` scores a ``(m + 1) x n_actions`` decision matrix (the arena's: 4 x 4) and ``learn`` updates
m sub-task rows and a reward standardizer. Written with numpy, each is a few dozen ufunc calls on arrays of
four numbers, and the per-call overhead is nearly all the time. These numba kernels do the same arithmetic,
in the same order, on scalars: the results are the reference path's bit for bit, except that a zero may
come out as -0.0 in one and 0.0 in the other (numpy's min of -0.0 and 0.0 may return either; the values
are equal, so every decision is the same). ``tests/agents/test_madm_fast.py`` checks it with hypothesis
over random tables, ties, masks and powers. Numpy adds up to
7 numbers from left to right (8 and more pairwise), so the kernels take at most :data:`MAX_ATTRIBUTES`
attributes and the reference path runs beyond; it also runs for the support's powers above 2, the paper's
support variant, the paper's reward standardization and wherever a range would overflow (the kernels return
False there).

Compiled on first use (about two seconds, then cached on disk by numba).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from aemadm_arena.madm import REPAIRED_VISIBILITY_TOL as VISIBILITY_TOL

__all__ = ["MAX_ATTRIBUTES", "MAX_POWER", "available", "learn_step", "learns", "scores", "state_scores"]

MAX_ATTRIBUTES = 7
# numpy's ``x ** 1`` and ``x ** 2`` are x and x * x; from 3 on it calls a pow that a compiled ``**`` need not
# match to the last bit (hypothesis found one), so powers above 2 take the reference path
MAX_POWER = 2
_kernels: dict[str, Any] = {}


def scores(*, variant: str, power: int, n_attributes: int) -> bool:
    """Whether the kernels score this agent's actions: the repaired support, a power up to :data:`MAX_POWER`,
    at most :data:`MAX_ATTRIBUTES` attributes, numba importable (the reference path runs otherwise)."""
    return variant == "repaired" and power <= MAX_POWER and n_attributes <= MAX_ATTRIBUTES and available()


def learns(*, rule: str, standardization: str) -> bool:
    """Whether the learn kernel applies, given that :func:`scores` does: Q-learning, with the running or the
    scale-only standardization (the paper's reading runs the reference path)."""
    return rule == "q-learning" and standardization in ("running", "scale")


def available() -> bool:
    """Whether numba imports here (a core dependency; without it the reference path runs)."""
    if "scores" not in _kernels:
        try:
            _compile()
        except ImportError:
            return False
    return True


def _compile() -> None:
    from numba import njit

    _kernels["scores"] = njit(cache=True)(_state_scores)
    _kernels["learn"] = njit(cache=True)(_learn)


def state_scores(
    subtask_q: np.ndarray, q: np.ndarray, state: int, power: int, minmax: bool, out: np.ndarray | None = None
) -> np.ndarray | None:
    """VOWA scores (repaired support) of every action in ``state``, or None where the reference must run;
    written into ``out`` (``(n_actions,)`` floats, reused by a caller that reads them at once) if given."""
    if out is None:
        out = np.empty(q.shape[1])
    return out if _kernels["scores"](subtask_q, q, state, power, minmax, VISIBILITY_TOL, out) else None


def learn_step(
    subtask_q: np.ndarray,
    q: np.ndarray,
    transition: tuple[int, int, int, bool],
    next_mask: np.ndarray | None,
    rewards: np.ndarray,
    alpha: float,
    gamma: float,
    learn_subtasks: bool,
    standardizer: Any,
    running: bool,
) -> float:
    """One Q-learning step of MADMAgent: Algorithm 1's on every sub-task table (if ``learn_subtasks``), the
    standardized source reward (``running``: :class:`~aemadm_arena.rewards.RunningStandardizer`, else
    :class:`~aemadm_arena.rewards.RunningScale`, its statistics updated in place), then the source table's
    step on it; returns the source TD error."""
    s, a, s_next, terminated = transition
    mask = _all_allowed(subtask_q.shape[2]) if next_mask is None else next_mask
    # the standardizer's own arrays (updated in place), read as attributes: this runs on every step
    if running:
        count, mean, m2 = standardizer.count, standardizer.mean, standardizer.m2
        warmup, floor = standardizer.warmup, standardizer.sigma_floor
    else:
        count, mean, m2, warmup, floor = _NO_COUNT, standardizer.scale, standardizer.scale, 0, 1.0
    kernel = _kernels["learn"]
    return float(kernel(subtask_q, q, s, a, s_next, terminated, mask, rewards, alpha, gamma, learn_subtasks, running,
                        count, mean, m2, warmup, floor))  # fmt: skip


_NO_COUNT = np.zeros((), dtype=np.int64)


@lru_cache(maxsize=16)
def _all_allowed(n_actions: int) -> np.ndarray:
    mask = np.ones(n_actions, dtype=np.bool_)
    mask.flags.writeable = False
    return mask


def _state_scores(subtask_q, q, s, power, minmax, tol, out):
    m, n_actions = subtask_q.shape[0], q.shape[1]
    k = m + 1
    matrix = np.empty((k, n_actions))
    for i in range(m):
        for a in range(n_actions):
            matrix[i, a] = subtask_q[i, s, a]
    for a in range(n_actions):
        matrix[m, a] = q[s, a]
    if minmax:  # madm._normalize: each attribute to [0, 1] across the actions, a flat one to 0.5
        low_all, high_all = matrix[0, 0], matrix[0, 0]
        for i in range(k):
            for a in range(n_actions):
                low_all, high_all = min(low_all, matrix[i, a]), max(high_all, matrix[i, a])
        if math.isinf(high_all - low_all):
            return False
        for i in range(k):
            low, high = matrix[i, 0], matrix[i, 0]
            for a in range(1, n_actions):
                low, high = min(low, matrix[i, a]), max(high, matrix[i, a])
            span = high - low
            for a in range(n_actions):
                matrix[i, a] = 0.5 if span == 0 else (matrix[i, a] - low) / span
    d = np.empty(k)
    u = np.empty(k)
    sums = np.empty(k)
    low_all, high_all = math.inf, -math.inf
    for a in range(n_actions):
        for i in range(k):
            low_all, high_all = min(low_all, matrix[i, a]), max(high_all, matrix[i, a])
    if math.isinf(high_all - low_all):  # _range_normalized's rescaling: left to the reference
        return False
    for a in range(n_actions):
        for i in range(k):  # sorted from large to small (insertion sort: equal values are equal)
            value, j = matrix[i, a], i
            while j > 0 and d[j - 1] < value:
                d[j] = d[j - 1]
                j -= 1
            d[j] = value
        low, high = d[k - 1], d[0]
        span = high - low
        for i in range(k):
            u[i] = (d[i] - low) / (1.0 if span == 0 else span)
        for i in range(k):  # the support matrix's row sums, visible pairs only (madm._support, _visibility)
            total_i = 0.0
            for j in range(k):
                if i == j:
                    continue
                lo, hi = (i, j) if i < j else (j, i)
                visible = True
                for mid in range(lo + 1, hi):
                    chord = u[hi] + (u[lo] - u[hi]) * ((hi - mid) / (hi - lo))
                    if u[mid] >= chord - tol:
                        visible = False
                        break
                if not visible:
                    total_i += 0.0
                    continue
                distance = abs(u[i] - u[j])
                if power == 2:
                    distance = distance * distance  # numpy's ``** 2`` is a square
                total_i += 1.0 / (1.0 + distance)
            sums[i] = total_i
        total = 0.0
        for i in range(k):
            total += sums[i]
        degenerate = total == 0 or d[0] == d[k - 1]
        weighted = 0.0
        for i in range(k):
            weight = 1.0 / k if degenerate else sums[i] / total
            weighted += weight * d[i]
        out[a] = d[0] if d[0] == d[k - 1] else weighted
    return True


def _learn(
    subtask_q,
    q,
    s,
    a,
    s_next,
    terminated,
    mask,
    rewards,
    alpha,
    gamma,
    learn_subtasks,
    running,
    count,
    mean,
    m2,
    warmup,
    floor,
):
    m, n_actions = subtask_q.shape[0], subtask_q.shape[2]
    if learn_subtasks:  # MADMAgent._learn_subtasks
        bootstrap = np.zeros(m)
        if not terminated:
            for i in range(m):
                best = -math.inf
                for b in range(n_actions):
                    if mask[b]:
                        best = max(best, subtask_q[i, s_next, b])
                bootstrap[i] = gamma * best
        for i in range(m):
            old = subtask_q[i, s, a]
            subtask_q[i, s, a] = old + alpha * ((rewards[i] + bootstrap[i]) - old)
    total = 0.0
    if running:  # RunningStandardizer.update, then the mean across sub-tasks
        count[()] += 1
        n = count[()]
        for i in range(m):
            delta = rewards[i] - mean[i]
            mean[i] += delta / n
            m2[i] += delta * (rewards[i] - mean[i])
        if n > warmup:
            for i in range(m):
                total += (rewards[i] - mean[i]) / max(math.sqrt(m2[i] / max(1, n)), floor)
    else:  # RunningScale.update, then the mean across sub-tasks
        for i in range(m):
            mean[i] = max(mean[i], abs(rewards[i]))
            total += rewards[i] / mean[i] if mean[i] > 0 else 0.0
    source_reward = total / m
    target = source_reward  # _TDLearner._td_update, Q-learning
    if not terminated:
        best = -math.inf
        for b in range(n_actions):
            if mask[b]:
                best = max(best, q[s_next, b])
        target = source_reward + gamma * best
    td_error = target - q[s, a]
    q[s, a] += alpha * td_error
    return td_error
