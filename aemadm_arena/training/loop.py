"""The single-agent loop: act, step, learn, one episode after another.

Every training and evaluation loop of the package over a Gymnasium env goes through :func:`transitions`
(a generator, so a caller can stop mid-episode, as a step budget does) or :func:`run_episode`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from aemadm_arena.errors import ArgumentValueError

__all__ = ["Episode", "Transition", "run_episode", "subtask_reward", "transitions"]

#: how a loop turns the env's reward and step info into the reward an agent learns from
RewardOf = Callable[[Any, dict[str, Any]], Any]


@dataclass(frozen=True)
class Transition:
    """One env step as the agent saw it; ``reward`` is what it learnt from."""

    observation: Any
    action: Any
    reward: Any
    next_observation: Any
    terminated: bool
    truncated: bool
    info: dict[str, Any]

    @property
    def done(self) -> bool:
        return bool(self.terminated or self.truncated)


@dataclass(frozen=True)
class Episode:
    """One whole episode: its length, the sum of the rewards learnt from, and the last step's info."""

    steps: int
    total_reward: float
    info: dict[str, Any]


def transitions(
    env: Any, agent: Any, seeds: Iterable[int | None], *, reward: RewardOf | None = None, learn: bool = True
) -> Iterator[Transition]:
    """Episodes of ``agent`` in ``env``, one per seed (``env.reset(seed=...)``), step by step; the agent
    learns from each transition (``reward(env_reward, info)`` if given, else the env's) before it is
    yielded, unless ``learn`` is False."""
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        done = False
        while not done:
            action = agent.act(observation)
            following, env_reward, terminated, truncated, info = env.step(action)
            learnt = env_reward if reward is None else reward(env_reward, info)
            if learn:
                agent.learn(observation, action, learnt, following, terminated, info)
            yield Transition(observation, action, learnt, following, terminated, truncated, info)
            observation, done = following, terminated or truncated


def run_episode(
    env: Any, agent: Any, seed: int | None, *, reward: RewardOf | None = None, learn: bool = True
) -> Episode:
    """One episode of :func:`transitions`."""
    steps, total, info = 0, 0.0, {}
    for step in transitions(env, agent, [seed], reward=reward, learn=learn):
        steps, total, info = steps + 1, total + float(step.reward), step.info
    return Episode(steps, total, info)


def subtask_reward(name: str) -> RewardOf:
    """Learn from one sub-task's reward, ``info["reward_components"][name]`` (Algorithm 1), checked."""

    def reward(_: Any, info: dict[str, Any]) -> float:
        components = info.get("reward_components")
        if not isinstance(components, dict) or name not in components:
            raise ArgumentValueError(f"info['reward_components'] must hold the sub-task {name!r}; got {components!r}")
        return float(components[name])

    return reward
