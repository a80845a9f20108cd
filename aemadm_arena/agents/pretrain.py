"""Algorithm 1: train one TD learner per sub-task, each on its own reward, to seed MADM / AE-MADM.

The env is used only through the Gymnasium API (``reset``/``step``) and must put the sub-task rewards in
``info["reward_components"]``, as the tank arena's ``TankDuel-v0`` and the WMR envs do. Agents import no
envs: pass any such env in.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aemadm_arena._validate import integer
from aemadm_arena.agents.tabular import TabularAgent

__all__ = ["pretrain_subtasks"]


def pretrain_subtasks(
    env: Any,
    subtasks: Sequence[str],
    *,
    episodes: int,
    seed: int,
    strategy: str = "epsilon-greedy",
    **params: Any,
) -> dict[str, NDArray[np.float64]]:
    """One Q-table per sub-task (Algorithm 1), learnt for ``episodes`` episodes each on that sub-task's reward.

    Each sub-task's learner acts with its own ``strategy`` (epsilon-greedy by default) and TD ``params``
    (``alpha``, ``gamma``, ``rule``, and the strategy's) and is seeded ``seed + k`` (k: the sub-task's
    position); episode ``e`` of every learner starts from ``env.reset(seed=SeedSequence(seed).generate_state
    (episodes)[e])``, so the sub-tasks see the same start states.
    Returns ``{sub-task: (n_states, n_actions) table}``, ready for ``make("ae-madm", ..., subtask_tables=...)``.
    """
    episodes = integer(episodes, "episodes", minimum=1)
    names = list(subtasks)
    if not names or len(set(names)) != len(names):
        raise ValueError(f"subtasks must be distinct names; got {names!r}")
    episode_seeds = np.random.SeedSequence(integer(seed, "seed", minimum=0)).generate_state(episodes).tolist()
    tables = {}
    for k, name in enumerate(names):
        learner = TabularAgent(
            name, env.observation_space, env.action_space, seed=seed + k, strategy=strategy, **params
        )
        for episode_seed in episode_seeds:
            obs, _ = env.reset(seed=int(episode_seed))
            done = False
            while not done:
                action = learner.act(obs)
                next_obs, _, terminated, truncated, info = env.step(action)
                components = info.get("reward_components")
                if components is None or name not in components:
                    raise ValueError(f"info['reward_components'] must hold the sub-task {name!r}; got {components!r}")
                learner.learn(obs, action, float(components[name]), next_obs, terminated, info)
                obs, done = next_obs, terminated or truncated
        tables[name] = learner.q.copy()
    return tables
