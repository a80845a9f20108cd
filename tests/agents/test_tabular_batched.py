"""A frozen tabular learner acts batched as each arena's own copy of it, reseeded, acts alone: every
strategy, on tables with distinct values and with ties, step after step."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.agents._tabular_batched import BatchedTabular

TABULAR = ("epsilon-greedy", "epsilon-decreasing", "softmax", "softmax-sa", "ae", "vdbe", "ucb", "madm", "ae-madm")


def _as_if_trained(agent, rng):
    """Tables and strategy state as learning leaves them: distinct values with some exact ties."""
    agent.q = np.round(rng.normal(size=agent.q.shape), 1)
    strategy = agent.strategy
    if hasattr(strategy, "epsilons"):
        strategy.epsilons = rng.uniform(0, 1, strategy.epsilons.shape)
    if hasattr(strategy, "counts"):
        strategy.counts = rng.integers(0, 3, strategy.counts.shape)  # some states still have untried actions
    if hasattr(strategy, "steps"):
        strategy.steps = np.array(rng.integers(0, 3000))
    if hasattr(strategy, "temperature") and strategy.name == "softmax-sa":
        strategy.temperature = np.array(0.05)
    return agent


@pytest.mark.parametrize("name", TABULAR)
def test_batched_is_each_arena_alone(name):
    rng = np.random.default_rng(list(TABULAR).index(name))
    agent = _as_if_trained(agents.make(name, spaces.Discrete(320), spaces.Discrete(4), seed=0), rng)
    if name in ("madm", "ae-madm"):
        agent.subtask_q = np.round(rng.normal(size=(3, 320, 4)), 1)
        agent.subtasks = ("attack", "evade", "avoid_collision")
    n, seeds = 40, [int(s) for s in rng.integers(0, 2**31, 40)]
    batched = agent.batch(n)
    assert isinstance(batched, BatchedTabular)
    batched.reset(np.ones(n, dtype=bool), seeds)
    alone = []
    for seed in seeds:
        copy_ = copy.deepcopy(agent)
        copy_.reseed(seed)
        alone.append(copy_)
    for _ in range(60):
        states = rng.integers(0, 320, n)
        acting = rng.uniform(size=n) < 0.8
        together = batched.act(states, acting)
        expected = [alone[i].act(int(states[i])) if acting[i] else 0 for i in range(n)]
        assert together.tolist() == expected


def test_masked_or_outside_strategies_act_arena_by_arena():
    masked = spaces.Dict({"observation": spaces.Discrete(320), "action_mask": spaces.Box(0, 1, (60,), np.int8)})
    agent = agents.make("epsilon-greedy", masked, spaces.Discrete(60), seed=0)
    assert agent.batch(4) is None
