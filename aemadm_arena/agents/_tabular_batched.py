"""A frozen tabular learner in a whole batch of arenas, acting for all of them in one compiled call.

:class:`BatchedTabular` is what ``TabularAgent.batch(num_envs)`` and ``MADMAgent.batch(num_envs)`` return:
the learner as it is now (it does not learn in the batch), with one random stream per arena. Frozen, its
action values per state are fixed, and so is what its strategy makes of them, so both are tabled once from
the agent's own code (``_values`` and the strategy's state). The draws are then made as the strategy makes
them, on each arena's PCG64 row (:mod:`aemadm_arena._pcg64`): arena ``i`` plays exactly as the agent
reseeded with its seed would (``tests/envs/test_tank_duel_vector.py`` plays every strategy both ways).

* epsilon-greedy, epsilon-decreasing, AE, VDBE: ``random() < epsilon(state)``, then a uniform action
  (``integers(n)``) or the greedy one, ties broken by ``integers(ties)``;
* softmax, softmax-SA: ``random()`` times the last of the state's cumulative Boltzmann weights, searched
  in them (side right), as :func:`~aemadm_arena.exploration.boltzmann_action`;
* UCB: a uniform untried action where one is left, else greedy on the values plus the bonus.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from aemadm_arena import _pcg64
from aemadm_arena.exploration import (
    _TINY_TEMPERATURE,
    UCB1,
    VDBE,
    AdaptiveExploration,
    EpsilonDecreasing,
    EpsilonGreedy,
    Exploration,
    Softmax,
    SoftmaxAnnealing,
    _EpsilonBased,
)
from aemadm_arena.seeding import np_random

__all__ = ["BatchedTabular", "batchable"]

EPSILON, BOLTZMANN, UCB = 0, 1, 2
_KINDS: dict[type[Exploration], int] = {
    EpsilonGreedy: EPSILON, EpsilonDecreasing: EPSILON, AdaptiveExploration: EPSILON, VDBE: EPSILON,
    Softmax: BOLTZMANN, SoftmaxAnnealing: BOLTZMANN, UCB1: UCB,
}  # fmt: skip


def batchable(agent: Any) -> bool:
    """Whether ``agent`` (a TD learner) can act batched: its strategy is one of the package's own, and it
    plays without action masks (paper actions: a Discrete observation, not a masked dict)."""
    return type(agent.strategy) in _KINDS and not agent.masked


class BatchedTabular:
    """A frozen tabular learner for ``num_envs`` arenas (see the module docstring)."""

    def __init__(self, agent: Any, num_envs: int) -> None:
        strategy = agent.strategy
        self.kind = _KINDS[type(strategy)]
        self.num_envs, self.start, self.action_start = num_envs, int(agent.states.start), int(agent.action_space.start)
        n_states, n_actions = agent.n_states, agent.n_actions
        values = np.stack([np.array(agent._values(s), dtype=np.float64) for s in range(n_states)])
        self.values, self.table = values, np.zeros((n_states, n_actions))
        self.epsilon = np.zeros(n_states)
        self.untried = np.zeros((n_states, n_actions), dtype=np.bool_)
        if isinstance(strategy, _EpsilonBased):
            self.epsilon = np.array([strategy.epsilon(s) for s in range(n_states)], dtype=np.float64)
        elif self.kind == BOLTZMANN:
            self.table = np.stack([_cumulative(values[s], _temperature(strategy)) for s in range(n_states)])
        else:
            counts = strategy.counts
            self.untried = counts == 0
            for s in range(n_states):
                if not self.untried[s].any():  # as UCB1.select: the bonus of a state where all were tried
                    bonus = strategy.c * np.sqrt(2.0 * math.log(counts[s].sum()) / np.maximum(counts[s], 1))
                    self.table[s] = values[s] + bonus
        self.rows = np.zeros((num_envs, _pcg64.ROW), dtype=np.uint64)

    def reset(self, arenas: NDArray[np.bool_], seeds: list[int | None] | None = None) -> None:
        """Restart the random stream of each arena of ``arenas``: from ``seeds[i]`` (the per-arena agent's
        ``reseed``), or fresh entropy."""
        for i in np.flatnonzero(arenas).tolist():
            _pcg64.to_row(np_random(None if seeds is None else seeds[i]), self.rows[i])

    def act(self, observations: Any, acting: NDArray[np.bool_]) -> NDArray[np.int64]:
        states = np.asarray(observations, dtype=np.int64) - self.start
        out = np.zeros(self.num_envs, dtype=np.int64)
        _act(self.kind, states, acting, self.values, self.table, self.epsilon, self.untried, self.rows, out)
        return out + self.action_start


def _temperature(strategy: Any) -> float:
    if isinstance(strategy, Softmax):
        return float(strategy.temperature)
    t = float(strategy.temperature)
    return math.copysign(_TINY_TEMPERATURE, t) if abs(t) < _TINY_TEMPERATURE else t


def _cumulative(values: NDArray[np.float64], temperature: float) -> NDArray[np.float64]:
    """:func:`~aemadm_arena.exploration.boltzmann_action`'s cumulative weights of one state (no mask)."""
    with np.errstate(over="ignore"):
        z = values / temperature
    top = z.max()
    if np.isfinite(top):
        weights = np.exp(z - top)
    else:
        with np.errstate(invalid="ignore", over="ignore"):
            shifted = (values - values.max()) / temperature
        weights = np.exp(np.where(np.isnan(shifted), -np.inf, shifted))
    return np.cumsum(weights)


@njit(cache=True)
def _greedy(values: np.ndarray, row: np.ndarray) -> int:
    best = values[0]
    for a in range(1, values.size):
        if values[a] > best:
            best = values[a]
    ties = 0
    for a in range(values.size):
        if values[a] == best:
            ties += 1
    pick = 0 if ties == 1 else _pcg64.integers(row, ties)
    for a in range(values.size):
        if values[a] == best:
            if pick == 0:
                return a
            pick -= 1
    return 0


@njit(cache=True)
def _act(kind, states, acting, values, table, epsilon, untried, rows, out) -> None:
    n_actions = values.shape[1]
    for n in range(acting.size):
        if not acting[n]:
            continue
        s, row = states[n], rows[n]
        if kind == EPSILON:
            if _pcg64.next_double(row) < epsilon[s]:
                out[n] = _pcg64.integers(row, n_actions)
            else:
                out[n] = _greedy(values[s], row)
        elif kind == BOLTZMANN:
            cumulative = table[s]
            u = _pcg64.next_double(row) * cumulative[-1]
            index = np.searchsorted(cumulative, u, side="right")
            out[n] = min(index, n_actions - 1)
        else:
            left = 0
            for a in range(n_actions):
                if untried[s, a]:
                    left += 1
            if left:
                pick = _pcg64.integers(row, left)
                for a in range(n_actions):
                    if untried[s, a]:
                        if pick == 0:
                            out[n] = a
                            break
                        pick -= 1
            else:
                out[n] = _greedy(table[s], row)
