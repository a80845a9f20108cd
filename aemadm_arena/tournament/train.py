"""Train one learner in the arena and keep its checkpoint: how the paper's robots and sub-task tables are made.

``train_agent`` plays ``rounds`` rounds of the entrant (blue, learning) against the opponent (red, learning
too unless frozen) and returns blue_0's agent. With ``subtasks=True`` (``madm`` and ``ae-madm``), Algorithm 1
runs first: one Q-learner per sub-task of the arena (attack, evade, avoid_collision), each on its own
reward from ``info["reward_components"]``, in ``TankDuel-v0`` against the opponent (frozen), in parallel
worker processes, until converged (:func:`pretrain_until_converged`); the agent then starts from those
tables.

Convergence criterion (Algorithm 1 says "until convergence" and no more): training goes in blocks of
``block`` episodes; a sub-task's table has converged when, over a whole block, no entry moved by more than
``tolerance`` (default 1%) of the table's largest absolute value, and at least one entry is non-zero; at
most ``max_blocks`` blocks are played, and the report says whether each table converged.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena._validate import integer
from aemadm_arena.envs.tank_duel import TankDuelEnv
from aemadm_arena.tournament.entrants import Entrant, EntrantError
from aemadm_arena.tournament.match import ArenaConfig, fight, seed_ints

__all__ = ["SUBTASKS", "Pretrained", "pretrain_until_converged", "train_agent"]

SUBTASKS = ("attack", "evade", "avoid_collision")
MADM_AGENTS = ("madm", "ae-madm")


@dataclass(frozen=True)
class Pretrained:
    """Algorithm 1's result: a table per sub-task, the episodes each took, whether it converged, and the
    largest change of an entry over the last block relative to the table's largest value (the criterion
    is ``change <= tolerance``)."""

    tables: dict[str, np.ndarray]
    episodes: dict[str, int]
    converged: dict[str, bool]
    change: dict[str, float]

    def report(self) -> dict[str, dict[str, Any]]:
        """Per sub-task: episodes, converged and the last block's relative change (JSON-ready)."""
        return {
            name: {
                "episodes": self.episodes[name],
                "converged": self.converged[name],
                "change": self.change[name] if np.isfinite(self.change[name]) else None,
            }
            for name in self.tables
        }


def _duel(arena: ArenaConfig, opponent: Entrant) -> TankDuelEnv:
    """TankDuel-v0 against frozen copies of ``opponent`` (rebuilt from its initial state every episode)."""

    def factory(name: str, observation_space: Any, action_space: Any, *, seed: int) -> Any:
        return opponent.build(observation_space, action_space, seed=seed)

    return TankDuelEnv(
        opponent=opponent.label,
        make_policy=factory,
        team_sizes=arena.team_sizes,
        formation=arena.formation,
        obs_type=arena.obs_type,
        action_type=arena.action_type,
        max_cycles=arena.max_cycles,
    )


def _pretrain_one(
    subtask: str, seed: int, *, arena: ArenaConfig, opponent: Entrant, block: int, max_blocks: int, tolerance: float
) -> tuple[str, np.ndarray, int, bool, float]:
    env = _duel(arena, opponent)
    learner = agents.make(
        "epsilon-greedy", env.observation_space, env.action_space, seed=seed, alpha=0.1, gamma=0.9, epsilon=0.1
    )
    episode_seeds = np.random.SeedSequence(seed).generate_state(block * max_blocks).tolist()
    episodes, change = 0, float("inf")
    for b in range(max_blocks):
        before = learner.q.copy()  # type: ignore[attr-defined]
        for episode_seed in episode_seeds[b * block : (b + 1) * block]:
            obs, _ = env.reset(seed=int(episode_seed))
            done = False
            while not done:
                action = learner.act(obs)
                nxt, _, terminated, truncated, info = env.step(action)
                learner.learn(obs, action, float(info["reward_components"][subtask]), nxt, terminated, info)
                obs, done = nxt, terminated or truncated
            episodes += 1
        q = learner.q  # type: ignore[attr-defined]
        scale = float(np.abs(q).max())
        change = float(np.abs(q - before).max()) / scale if scale > 0 else float("inf")
        if change <= tolerance:
            return subtask, q.copy(), episodes, True, change
    return subtask, learner.q.copy(), episodes, False, change  # type: ignore[attr-defined]


def pretrain_until_converged(
    arena: ArenaConfig,
    opponent: Entrant,
    *,
    seed: int,
    block: int = 20,
    max_blocks: int = 50,
    tolerance: float = 0.01,
    workers: int = 1,
) -> Pretrained:
    """Algorithm 1 in the arena: one epsilon-greedy (0.1) Q-learner per sub-task, blocks until converged."""
    integer(block, "block", minimum=1)
    integer(max_blocks, "max_blocks", minimum=1)
    job = partial(
        _pretrain_one, arena=arena, opponent=opponent, block=block, max_blocks=max_blocks, tolerance=tolerance
    )
    seeds = [int(s) for s in np.random.SeedSequence(seed).generate_state(len(SUBTASKS))]
    if workers > 1:
        with ProcessPoolExecutor(max_workers=min(workers, len(SUBTASKS))) as pool:
            results = list(pool.map(job, SUBTASKS, seeds))
    else:
        results = [job(name, s) for name, s in zip(SUBTASKS, seeds, strict=True)]
    return Pretrained(
        {name: q for name, q, *_ in results},
        {name: n for name, _, n, *_ in results},
        {name: ok for name, _, _, ok, _ in results},
        {result[0]: result[4] for result in results},
    )


def train_agent(
    entrant: Entrant,
    opponent: Entrant,
    arena: ArenaConfig,
    *,
    rounds: int,
    seed: int,
    subtasks: bool = False,
    workers: int = 1,
    progress: Any = None,
) -> tuple[Any, Pretrained | None]:
    """Train ``entrant`` on blue for ``rounds`` rounds; returns blue_0's agent (and Algorithm 1's report)."""
    integer(rounds, "rounds", minimum=1)
    if subtasks and entrant.agent not in MADM_AGENTS:
        raise EntrantError(
            f"--subtasks pre-trains sub-task tables for {' and '.join(MADM_AGENTS)}; got {entrant.agent!r}"
        )
    if subtasks and entrant.checkpoint is not None:
        raise EntrantError("--subtasks builds a new agent; it cannot start from a checkpoint")
    env_seed, pretrain_seed, *robot_seeds = seed_ints(np.random.SeedSequence(seed), 2 + sum(arena.team_sizes))
    pretrained = None
    if subtasks:
        pretrained = pretrain_until_converged(arena, opponent, seed=pretrain_seed, workers=workers)
        params = dict(entrant.params) | {"subtask_tables": pretrained.tables}
        entrant = Entrant(entrant.label, entrant.agent, tuple(sorted(params.items(), key=lambda kv: kv[0])))
    _, policies = fight(
        entrant, opponent, arena, rounds=rounds, env_seed=env_seed, robot_seeds=robot_seeds, on_round=progress
    )
    return policies["blue_0"], pretrained
