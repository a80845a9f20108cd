"""The batched arena against the pymunk env, step for step: the check behind the batched arena's claim.

:func:`compare` plays ``num_envs`` arenas of one set of options both ways, with the same random allowed
actions, and returns what it compared or raises :class:`MismatchError` naming the arena, the step, the agent
and the field that differ. Arena ``i`` of the batch is reset with ``seed + i``; when its round ends, both
are reset without a seed (their generators go on), as Gymnasium's autoreset does, until ``rounds`` rounds
have ended in every arena. ``tests/envs/tank_arena/test_batched.py`` runs a sample, and
``benchmarks/check_batched.py`` the full sweep of every team size, formation and type.

The one deliberate difference (a robot at fault against two robots in one tick rams the lower-indexed in
the batch, pymunk's first in the order of its spatial tree) is watched for: the pymunk world's ram check
is wrapped to note a tick where the two orders pick different robots. A mismatch in a round after such a
tick is counted as that difference (``Compared.diverged``) and the arena is compared no further; any
other mismatch raises.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from aemadm_arena import arena_spec as spec
from aemadm_arena.envs.tank_arena.batched import BatchedTankArena
from aemadm_arena.envs.tank_arena.env import TankArenaEnv
from aemadm_arena.envs.tank_arena.env_v1 import TankArenaEnvV1
from aemadm_arena.envs.tank_arena.rules import normal_relative_angle

__all__ = ["Compared", "MismatchError", "compare"]


class MismatchError(AssertionError):
    """The batched arena and the pymunk env differ."""


@dataclass(frozen=True)
class Compared:
    rounds: int  # rounds compared to their end
    steps: int  # env steps compared, over all arenas
    agent_steps: int
    diverged: int = 0  # rounds that parted at a double ram (the documented difference)


def _watch_double_rams(env: TankArenaEnv, flagged: list[bool]) -> None:
    """Wrap ``env.world``'s ram check: note (in ``flagged``) a tick where the robot at fault against two or
    more robots meets them in an order whose first is not the lowest index."""
    world = env.world
    assert world is not None
    check = world._hit_robots

    def watched(robot: Any, shapes: list[Any], events: Any) -> None:
        size, at_fault = world.rules.robot_size, []
        for shape in shapes:
            other = world.robots[shape.filter.group - 1]
            if not other.alive or abs(other.x - robot.x) >= size or abs(other.y - robot.y) >= size:
                continue
            bearing = normal_relative_angle(math.atan2(other.x - robot.x, other.y - robot.y) - robot.heading)
            ahead = -math.pi / 2 < bearing < math.pi / 2
            if (robot.velocity > 0 and ahead) or (robot.velocity < 0 and not ahead):
                at_fault.append(other.index)
        if len(at_fault) > 1 and at_fault[0] != min(at_fault):
            flagged[0] = True
        check(robot, shapes, events)

    world._hit_robots = watched  # type: ignore[method-assign]


def _equal(a: Any, b: Any) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.array_equal(a, b))


def _fields(prefix: str, value: Any) -> list[tuple[str, Any]]:
    if isinstance(value, dict):
        return [item for key, v in value.items() for item in _fields(f"{prefix}.{key}" if prefix else key, v)]
    return [(prefix, value)]


def compare(
    options: spec.ArenaOptions,
    num_envs: int = 4,
    rounds: int = 1,
    seed: int = 0,
    action_ticks: int = 1,
    version: int = 0,
    hold_fire: tuple[str, ...] = (),
) -> Compared:
    """Play both ways and compare every output; see the module docstring. ``version`` 1 compares
    ``tank_arena_v1`` (with ``hold_fire``)."""
    batch = BatchedTankArena(num_envs, options, action_ticks=action_ticks, version=version)
    if version == 1:
        batch.set_hold_fire(hold_fire)
        envs: list[TankArenaEnv] = [TankArenaEnvV1(**options.kwargs(), action_ticks=action_ticks, hold_fire=hold_fire)
                                    for _ in range(num_envs)]  # fmt: skip
    else:
        envs = [TankArenaEnv(**options.kwargs(), action_ticks=action_ticks) for _ in range(num_envs)]
    rng = np.random.default_rng(seed)
    b_obs, b_infos = batch.reset(seed=seed)
    flags = [[False] for _ in envs]
    for i, env in enumerate(envs):
        obs, infos = env.reset(seed=seed + i)
        _watch_double_rams(env, flags[i])
        _check(i, 0, obs, infos, None, b_obs, b_infos, None)
    ended = np.zeros(num_envs, dtype=np.int64)
    retired = np.zeros(num_envs, dtype=bool)
    steps = agent_steps = diverged = step = 0
    while ((ended < rounds) & ~retired).any():
        step += 1
        actions = {agent: batch.sample_actions(agent, rng) for agent in batch.possible_agents}
        restarting = [not env.agents for env in envs]
        b_obs, b_rewards, b_term, b_trunc, b_infos = batch.step(actions)
        for i, env in enumerate(envs):
            if retired[i] or ended[i] >= rounds:
                continue
            try:
                if restarting[i]:
                    obs, infos = env.reset()
                    flags[i][0] = False
                    _watch_double_rams(env, flags[i])
                    _check(i, step, obs, infos, None, b_obs, b_infos, None)
                    continue
                chosen = {a: int(actions[a][i]) for a in env.agents}
                out = env.step(chosen)
                _check(i, step, out[0], out[4], out[1:4], b_obs, b_infos, (b_rewards, b_term, b_trunc))
            except MismatchError:
                if not flags[i][0]:
                    raise
                retired[i] = True
                diverged += 1
                continue
            steps += 1
            agent_steps += len(chosen)
            if not env.agents:
                ended[i] += 1
    return Compared(int(ended.sum()), steps, agent_steps, diverged)


def _check(i: int, step: int, obs: dict[str, Any], infos: dict[str, Any], ends: Any, b_obs: Any, b_infos: Any,
           b_ends: Any) -> None:  # fmt: skip
    where = f"arena {i}, step {step}"
    for agent in b_infos:
        live = bool(b_infos[agent]["live"][i])
        if live != (agent in obs):
            raise MismatchError(f"{where}: {agent} is {'live' if live else 'done'} in the batch, not in the env")
    for agent, value in obs.items():
        for name, v in _fields("", value):
            got = b_obs[agent][name.split(".")[-1]][i] if name else b_obs[agent][i]
            if not _equal(got, v):
                raise MismatchError(f"{where}: {agent} observation {name or ''} {got!r} != {v!r}")
        for name, v in _fields("", infos[agent]):
            head, _, tail = name.partition(".")
            got = b_infos[agent][head][tail][i] if tail else b_infos[agent][head][i]
            if not _equal(got, v):
                raise MismatchError(f"{where}: {agent} info {name} {got!r} != {v!r}")
        if ends is not None:
            for label, single, batched in zip(("reward", "terminated", "truncated"), ends, b_ends, strict=True):
                if not _equal(batched[agent][i], single[agent]):
                    raise MismatchError(f"{where}: {agent} {label} {batched[agent][i]!r} != {single[agent]!r}")
