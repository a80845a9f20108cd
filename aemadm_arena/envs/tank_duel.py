"""TankDuel: the tank arena as a single-agent Gymnasium env, ``blue_0`` against policy-driven red robots.

## Description

``blue_0`` of :mod:`aemadm_arena.envs.tank_arena_v0` is the learner; every red robot is driven by a fixed
policy: any object with ``act(observation, action_mask=None)`` (a scripted bot by default, or a frozen
trained agent). One episode is one Robocode round. Everything else (rules, spaces, rewards, rendering) is
the tank arena's: see its docs page.

## Action and Observation Spaces

``blue_0``'s: ``Discrete(4)`` or ``Discrete(60)``; ``Discrete(320)``, a ``Box``, or a ``Dict`` with
``action_mask`` for ``action_type="full"``.

## Rewards

``blue_0``'s Robocode score gained in the step; ``info`` is ``blue_0``'s (``reward_components``,
``energy``, ``score``, ``events``, and ``action_mask`` for ``full`` actions) plus ``opponents_score``, the
red team's round score so far. ``action_masks()`` gives the learner's mask as booleans (sb3-contrib's
``MaskablePPO`` reads it there).

## Episode End

Terminated when ``blue_0`` dies or the round is over; truncated after ``max_cycles`` steps.

## Arguments

```python
import gymnasium as gym
import aemadm_arena
env = gym.make("aemadm_arena/TankDuel-v0", opponent="tracker", team_sizes=(1, 2), formation="wedge")
```

- ``opponent``: a registry name (built for every red robot with ``make_policy``), one policy object for
  all red robots, or a mapping red agent name -> name or policy. Default ``"tracker"``.
- ``make_policy``: ``(name, observation_space, action_space, *, seed) -> policy``, or a
  ``"module:function"`` string naming one; registered as ``"aemadm_arena.agents:make"``. This env imports
  no agents: the factory is configuration.
- ``team_sizes``: ``(1, red)``; the other keyword arguments are the tank arena's. Its ``obs_type`` and
  ``action_type`` apply to both teams unless given as a ``(blue, red)`` pair, and a scripted bot steers
  by what it observes, so it plays differently on ``vector`` and ``paper`` observations. Tournaments,
  ``reproduce baselines``, the evaluation suite and ``aemadm-arena train`` field a scripted opponent
  with the paper's types; to train against the bot that scores you, give them per team:
  ``obs_type=("vector", "paper"), action_type=("full", "paper")``.

## Vectorized

``gymnasium.make_vec("aemadm_arena/TankDuel-v0", num_envs=N)`` builds the batched arena
(:mod:`aemadm_arena.envs.tank_duel_vector`): arena ``i`` seeded ``s`` is this env seeded ``s + i``, step for
step, and ``vectorization_mode="sync"`` (Gymnasium's ``SyncVectorEnv`` of this env) is its reference. The
scripted opponents act for every arena in one call. ``aemadm_arena.training.vec_env.sb3_vec_env`` gives
SB3's ``VecEnv`` over it, and ``aemadm-arena train ppo --num-envs N`` trains on it.

## Version History

- v1 (``aemadm_arena/TankDuel-v1``): on :mod:`aemadm_arena.envs.tank_arena_v1` (one observation for any team
  size, the aimable gun); an opponent that does not shoot (``sitting-duck``) never fires, the shared
  gunner included. ``make_vec`` gives it batched too.
- v0: initial version; ``action_masks()`` added, ``info["events"]`` holds counts (see the arena's page).
  Later, with no trajectory changed: a ``vector_entry_point``, the batched arena.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any, Protocol

import gymnasium as gym
import numpy as np

from aemadm_arena._validate import env_seed
from aemadm_arena.envs.tank_arena.env import TankArenaEnv
from aemadm_arena.envs.tank_arena.env_v1 import TankArenaEnvV1
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.seeding import opponent_seed

__all__ = ["Policy", "TankDuelEnv", "TankDuelEnvV1"]

LEARNER = "blue_0"
#: one agent's observation of the arena: a paper state, a vector, or PettingZoo's masked dict of one
ArenaObservation = int | np.integer[Any] | np.ndarray | dict[str, np.ndarray]


class Policy(Protocol):
    """What plays a robot of the tank arena (here a red one; in a tournament's match any): the package's
    agents and any object with their ``act``."""

    def act(self, observation: Any, action_mask: Any = None) -> Any: ...


def _load_factory(factory: Callable[..., Any] | str | None) -> Callable[..., Any] | None:
    if factory is None or callable(factory):
        return factory
    if isinstance(factory, str) and ":" in factory:
        module, _, attr = factory.partition(":")
        return getattr(importlib.import_module(module), attr)
    raise ArgumentTypeError(f"make_policy must be a callable or a 'module:function' string; got {factory!r}")


class TankDuelEnv(gym.Env[Any, Any]):
    """``blue_0`` learns; the red robots follow fixed policies (see the module docstring)."""

    metadata = TankArenaEnv.metadata
    arena_class: type[TankArenaEnv] = TankArenaEnv

    def __init__(
        self,
        opponent: Any = "tracker",
        make_policy: Callable[..., Any] | str | None = None,
        team_sizes: tuple[int, int] = (1, 1),
        render_mode: str | None = None,
        **arena_kwargs: Any,
    ) -> None:
        if tuple(team_sizes)[:1] != (1,):
            raise ArgumentValueError(
                f"team_sizes must be (1, red) in TankDuel: blue_0 is the only learner; got {team_sizes!r}"
            )
        self.arena = self.arena_class(team_sizes=team_sizes, render_mode=render_mode, **arena_kwargs)
        self.render_mode = render_mode
        self.observation_space = self.arena.observation_space(LEARNER)
        self.action_space = self.arena.action_space(LEARNER)
        self._factory = _load_factory(make_policy)
        self._reds = [a for a in self.arena.possible_agents if a != LEARNER]
        self._specs = self._opponent_specs(opponent)
        self.policies: dict[str, Policy] = {}
        self._build_policies(0)  # a misspelled opponent or parameter fails here, in make(), not at reset()
        self.policies = {}
        self._observations: dict[str, ArenaObservation] = {}

    def _opponent_specs(self, opponent: Any) -> dict[str, str | Policy]:
        """Red agent name -> registry name or policy object, checked."""
        specs = dict(opponent) if isinstance(opponent, Mapping) else dict.fromkeys(self._reds, opponent)
        if set(specs) != set(self._reds):
            raise ArgumentValueError(
                f"opponent mapping must name exactly the red agents {self._reds}; got {sorted(specs)}"
            )
        for spec in specs.values():
            if isinstance(spec, str):
                if self._factory is None:
                    raise ArgumentValueError(
                        f"opponent {spec!r} is a name: pass make_policy (for example 'aemadm_arena.agents:make') "
                        "or give policy objects"
                    )
            elif not callable(getattr(spec, "act", None)):
                raise ArgumentTypeError(
                    f"an opponent must be a name or have act(observation, action_mask=None); got {spec!r}"
                )
        return specs

    def _build_policies(self, seed: int) -> None:
        self.policies = {}
        for k, agent in enumerate(self._reds):
            spec = self._specs[agent]
            if isinstance(spec, str):
                assert self._factory is not None
                obs_space, act_space = self.arena.observation_space(agent), self.arena.action_space(agent)
                spec = self._factory(spec, obs_space, act_space, seed=opponent_seed(seed, k))
            self.policies[agent] = spec

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=env_seed(seed))
        arena_seed = int(self.np_random.integers(2**31 - 1))
        if seed is not None or not self.policies:
            self._build_policies(arena_seed)
        self._observations, infos = self.arena.reset(seed=arena_seed, options=options)
        return self._observations[LEARNER], self._info(infos)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        if not self._observations:
            raise RuntimeError("step() called before reset(); call reset() first")
        if LEARNER not in self.arena.agents:
            raise RuntimeError("step() called after the episode ended; call reset() first")
        actions = {LEARNER: action}
        for agent in self.arena.agents:
            if agent != LEARNER:
                obs = self._observations[agent]
                mask = obs["action_mask"] if isinstance(obs, dict) else None
                actions[agent] = self.policies[agent].act(obs, mask)
        self._observations, rewards, terminations, truncations, infos = self.arena.step(actions)
        return (
            self._observations[LEARNER],
            float(rewards[LEARNER]),
            bool(terminations[LEARNER]),
            bool(truncations[LEARNER]),
            self._info(infos),
        )

    def _info(self, infos: dict[str, Any]) -> dict[str, Any]:
        assert self.arena.world is not None
        opponents = float(
            np.sum([self.arena.world.robots[i].stats.total for i in range(1, len(self.arena.world.robots))])
        )
        return {**infos[LEARNER], "opponents_score": opponents}

    def action_masks(self) -> np.ndarray:
        """The learner's allowed actions now, as booleans (sb3-contrib's ``MaskablePPO`` convention)."""
        return self.arena.action_mask(LEARNER).astype(bool)

    def round_result(self) -> Any:
        """The arena's :meth:`~aemadm_arena.envs.tank_arena.TankArenaEnv.round_result`: every robot's score."""
        return self.arena.round_result()

    def score_ratio(self) -> float:
        """The learner's per-robot score ratio of the round so far: its score over its own plus the red robots'
        mean (0.5 where nobody scored; DESIGN 4.9)."""
        from aemadm_arena.scoring import score_ratio

        robots = self.arena.round_result().robots
        red = [r.total for r in robots if r.side == "red"]
        return float(score_ratio(robots[0].total, sum(red) / len(red)))

    def render(self) -> np.ndarray | None:
        return self.arena.render()

    def close(self) -> None:
        self.arena.close()


class TankDuelEnvV1(TankDuelEnv):
    """TankDuel on :mod:`aemadm_arena.envs.tank_arena_v1` (one observation for any team size, an aimable
    gun); an opponent whose policy does not shoot (``shoots = False``: ``sitting-duck``) never fires, the
    shared gunner included."""

    arena_class = TankArenaEnvV1
    metadata = TankArenaEnvV1.metadata

    def _build_policies(self, seed: int) -> None:
        super()._build_policies(seed)
        silent = [agent for agent, policy in self.policies.items() if getattr(policy, "shoots", True) is False]
        self.arena.set_hold_fire(silent)
