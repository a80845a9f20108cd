"""Train one learner in the tank arena and keep its checkpoint: how the paper's robots and sub-task tables
are made.

``train_agent`` plays ``rounds`` rounds of the entrant (blue, learning) against the opponent (red, learning
too unless frozen) and returns blue_0's agent. With ``subtasks=True`` (``madm`` and ``ae-madm``), Algorithm 1
(:mod:`aemadm_arena.training.algorithm1`) runs first: one Q-learner per sub-task of the arena (attack, evade,
avoid_collision), each on its own reward, in ``TankDuel-v0`` against the opponent (frozen), in parallel
worker processes, until converged (:func:`pretrain_until_converged`); the agent then starts from those
tables.
"""

from __future__ import annotations

from functools import partial
from typing import Any

from aemadm_arena._validate import integer
from aemadm_arena.envs.tank_duel import TankDuelEnv
from aemadm_arena.seeding import derive_many
from aemadm_arena.tournament.entrants import Entrant, EntrantError
from aemadm_arena.tournament.match import ArenaConfig, fight
from aemadm_arena.tournament.store import RoundRow
from aemadm_arena.training.algorithm1 import SUBTASKS, Pretrained, pretrain_subtasks

__all__ = ["MADM_AGENTS", "duel", "pretrain_until_converged", "train_agent"]

MADM_AGENTS = ("madm", "ae-madm")


def duel(arena: ArenaConfig, opponent: Entrant) -> TankDuelEnv:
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
    """Algorithm 1 in the arena: one epsilon-greedy (0.1) Q-learner per sub-task, in ``TankDuel-v0`` against
    ``opponent`` (frozen), blocks until converged."""
    return pretrain_subtasks(
        partial(duel, arena, opponent),
        SUBTASKS,
        seed=seed,
        block=block,
        max_blocks=max_blocks,
        tolerance=tolerance,
        workers=workers,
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
    rows: list[RoundRow] | None = None,
) -> tuple[Any, Pretrained | None]:
    """Train ``entrant`` on blue for ``rounds`` rounds; returns blue_0's agent (and Algorithm 1's report).
    ``rows``, if given, receives the training rounds' rows (what the learner scored as it learned)."""
    integer(rounds, "rounds", minimum=1)
    if subtasks and entrant.agent not in MADM_AGENTS:
        raise EntrantError(
            f"--subtasks pre-trains sub-task tables for {' and '.join(MADM_AGENTS)}; got {entrant.agent!r}"
        )
    if subtasks and entrant.checkpoint is not None:
        raise EntrantError("--subtasks builds a new agent; it cannot start from a checkpoint")
    env_seed, pretrain_seed, *robot_seeds = derive_many(seed, 2 + sum(arena.team_sizes))
    pretrained = None
    if subtasks:
        pretrained = pretrain_until_converged(arena, opponent, seed=pretrain_seed, workers=workers)
        params = dict(entrant.params) | {"subtask_tables": pretrained.tables}
        entrant = Entrant(entrant.label, entrant.agent, tuple(sorted(params.items(), key=lambda kv: kv[0])))
    played, policies = fight(
        entrant, opponent, arena, rounds=rounds, env_seed=env_seed, robot_seeds=robot_seeds, on_round=progress
    )
    if rows is not None:
        rows.extend(played)
    return policies["blue_0"], pretrained
