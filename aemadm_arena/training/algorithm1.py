"""Algorithm 1: one TD learner per sub-task, each on its own reward, until its table converges.

The tables seed MADM and AE-MADM (``make("ae-madm", ..., subtask_tables=...)``). Any Gymnasium env that
puts the sub-task rewards in ``info["reward_components"]`` will do (the tank arena's ``TankDuel-v0``, the
WMR envs); :func:`pretrain_until_converged` runs it in the arena against a frozen opponent.

Convergence criterion (Algorithm 1 says "until convergence" and no more): training goes in blocks of
``block`` episodes; a sub-task's table has converged when, over a whole block, no entry moved by more than
``tolerance`` (default 1%) of the table's largest absolute value, and at least one entry is non-zero; at
most ``max_blocks`` blocks are played, and :class:`Pretrained` says whether each table converged.

Seeds: sub-task ``k``'s learner is seeded with word ``k`` of ``SeedSequence(seed)``, and its episodes with
the words of ``SeedSequence(that seed)``, so a sub-task's table does not depend on the others or on the
worker count.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import partial
from typing import Any, TypedDict

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena._validate import integer
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.seeding import words
from aemadm_arena.training.loop import run_episode, subtask_reward

__all__ = ["LEARNER", "SUBTASKS", "Pretrained", "SubtaskReport", "pretrain_subtasks"]

#: the arena's sub-tasks, in the order MADM's decision matrix has them
SUBTASKS = ("attack", "evade", "avoid_collision")
#: each sub-task's learner unless told otherwise: epsilon-greedy Q-learning with the paper's Table 2 rates
LEARNER = ("epsilon-greedy", {"alpha": 0.1, "gamma": 0.9, "epsilon": 0.1})


class SubtaskReport(TypedDict):
    """How Algorithm 1 went on one sub-task: the episodes it took, whether it converged, the last block's
    relative change (None where it was not finite)."""

    episodes: int
    converged: bool
    change: float | None


@dataclass(frozen=True)
class Pretrained:
    """Algorithm 1's result: a table per sub-task, the episodes each took, whether it converged, and the
    largest change of an entry over the last block relative to the table's largest value (the criterion
    is ``change <= tolerance``)."""

    tables: dict[str, np.ndarray]
    episodes: dict[str, int]
    converged: dict[str, bool]
    change: dict[str, float]

    def report(self) -> dict[str, SubtaskReport]:
        """Per sub-task: episodes, converged and the last block's relative change (JSON-ready)."""
        return {
            name: SubtaskReport(
                episodes=self.episodes[name],
                converged=self.converged[name],
                change=self.change[name] if np.isfinite(self.change[name]) else None,
            )
            for name in self.tables
        }


def _one_subtask(
    subtask: str,
    seed: int,
    *,
    make_env: Callable[[], Any],
    block: int,
    max_blocks: int,
    tolerance: float,
    learner: tuple[str, dict[str, Any]],
) -> tuple[str, np.ndarray, int, bool, float]:
    env = make_env()
    name, params = learner
    agent = agents.make(name, env.observation_space, env.action_space, seed=seed, **params)
    episode_seeds = words(seed, block * max_blocks)
    reward = subtask_reward(subtask)
    episodes, change = 0, float("inf")
    for b in range(max_blocks):
        before = agent.q.copy()  # type: ignore[attr-defined]
        for episode_seed in episode_seeds[b * block : (b + 1) * block]:
            run_episode(env, agent, episode_seed, reward=reward)
            episodes += 1
        q = agent.q  # type: ignore[attr-defined]
        scale = float(np.abs(q).max())
        change = float(np.abs(q - before).max()) / scale if scale > 0 else float("inf")
        if change <= tolerance:
            return subtask, q.copy(), episodes, True, change
    return subtask, agent.q.copy(), episodes, False, change  # type: ignore[attr-defined]


def pretrain_subtasks(
    env: Any,
    subtasks: Sequence[str] = SUBTASKS,
    *,
    seed: int,
    block: int = 20,
    max_blocks: int = 50,
    tolerance: float = 0.01,
    learner: tuple[str, dict[str, Any]] = LEARNER,
    workers: int = 1,
) -> Pretrained:
    """Algorithm 1 on ``env`` (an env, or a function making one: each sub-task gets its own from it, which
    ``workers > 1`` needs, the function being sent to worker processes); ``learner`` is a registry name of
    a tabular learner and its parameters."""
    integer(block, "block", minimum=1)
    integer(max_blocks, "max_blocks", minimum=1)
    integer(workers, "workers", minimum=1)
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not tolerance > 0:
        raise ArgumentValueError(f"tolerance must be a number > 0 (inf: never converged early); got {tolerance!r}")
    names = list(subtasks)
    if not names or len(set(names)) != len(names) or not all(isinstance(n, str) for n in names):
        raise ArgumentValueError(f"subtasks must be distinct names; got {names!r}")
    make_env = env if callable(env) and not hasattr(env, "step") else (lambda: env)
    if workers > 1 and make_env is not env:
        raise ArgumentValueError("workers > 1 needs env to be a picklable function that makes the env, not an env")
    job = partial(
        _one_subtask, make_env=make_env, block=block, max_blocks=max_blocks, tolerance=tolerance, learner=learner
    )
    seeds = words(seed, len(names))
    if workers > 1:
        with ProcessPoolExecutor(max_workers=min(workers, len(names))) as pool:
            results = list(pool.map(job, names, seeds))
    else:
        results = [job(name, s) for name, s in zip(names, seeds, strict=True)]
    return Pretrained(
        {name: q for name, q, *_ in results},
        {name: n for name, _, n, *_ in results},
        {name: ok for name, _, _, ok, _ in results},
        {result[0]: result[4] for result in results},
    )
