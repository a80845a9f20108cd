"""TankDuel batched: ``blue_0`` learning in N arenas at once, a Gymnasium ``VectorEnv`` on the batched arena.

```python
import gymnasium as gym
import aemadm_arena
envs = gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=64, opponent="tracker", obs_type="vector")
observations, infos = envs.reset(seed=0)          # arena i: TankDuel-v0 reset with seed 0 + i
observations, rewards, terminations, truncations, infos = envs.step(envs.action_space.sample())
```

``gymnasium.make_vec`` builds this env by default (``vectorization_mode="vector_entry_point"``) for every
TankDuel version; ``"sync"`` and ``"async"`` still build Gymnasium's own vector envs of single envs. Arena
``i`` of a batch seeded ``s`` is a ``TankDuel-v0`` env seeded ``s + i``, as ``SyncVectorEnv`` seeds, and
every step returns what those envs return, in ``SyncVectorEnv``'s shapes: batched observations, rewards,
terminations and truncations, and infos as dicts of arrays with their ``_name`` masks
(``tests/envs/test_tank_duel_vector.py`` holds the two equal over whole rounds).

The red robots are driven as in ``TankDuel-v0`` (``opponent``, ``make_policy``). A policy whose
``batch(num_envs)`` gives a batched policy (every scripted bot, a deterministic deep policy, and a tabular
learner of the package's strategies on paper actions, each arena's random stream seeded as its own
opponent's) acts for all arenas in one call; any other is built once per arena and acts arena by arena.

The first batched step on a machine compiles the arena's kernels with numba (about a minute on 2 cores)
into numba's cache, which every later process reads; ``python -m aemadm_arena.envs.tank_arena.compile``
does it ahead.

Autoreset: ``autoreset_mode="NextStep"`` (the default, ``metadata["autoreset_mode"]``) or ``"SameStep"``
(an ended arena is reset in the same step; its last observation and infos are in ``infos["final_obs"]``
and ``infos["final_info"]``), the two modes of Gymnasium's vector envs. :func:`aemadm_arena.envs.sb3_vec_env`
gives the SB3 ``VecEnv`` over it.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from aemadm_arena._validate import env_seed, integer
from aemadm_arena.envs.tank_arena.batched import BatchedInfo, BatchedObservation, BatchedTankArena, arena_row
from aemadm_arena.envs.tank_arena.rules import RULES, Rules
from aemadm_arena.envs.tank_duel import LEARNER, TankDuelEnv, TankDuelEnvV1
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.seeding import opponent_seed

__all__ = ["TankDuelVectorEnv", "TankDuelVectorEnvV1"]


class TankDuelVectorEnv(gym.vector.VectorEnv[Any, Any, Any]):
    """``num_envs`` TankDuel arenas stepped together (see the module docstring)."""

    single_class: type[TankDuelEnv] = TankDuelEnv
    version = 0

    def __init__(
        self,
        num_envs: int,
        opponent: Any = "tracker",
        make_policy: Any = None,
        team_sizes: tuple[int, int] = (1, 1),
        autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        rules: Rules = RULES,
        action_ticks: int = 1,
        max_episode_steps: int | None = None,
        **arena_kwargs: Any,
    ) -> None:
        if render_mode is not None:
            raise ArgumentValueError("the batched TankDuel does not render; use gymnasium.make for a single env")
        if max_episode_steps is not None:
            raise ArgumentValueError("TankDuel's episodes end at max_cycles; give max_cycles, not max_episode_steps")
        self.num_envs = integer(num_envs, "num_envs", minimum=1)
        modes = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
        mode = autoreset_mode if isinstance(autoreset_mode, AutoresetMode) else _mode(autoreset_mode)
        if mode is None or mode not in modes:
            raise ArgumentValueError(
                f"autoreset_mode must be one of {[m.value for m in modes]}; got {autoreset_mode!r}"
            )
        self.autoreset_mode = mode
        # one single env checks the arguments as TankDuel-v0 does, and gives the spaces and the opponents' specs
        self._single = self.single_class(
            opponent, make_policy, team_sizes, rules=rules, action_ticks=action_ticks, **arena_kwargs
        )
        self.arena = BatchedTankArena(
            self.num_envs, self._single.arena.options, rules=rules, action_ticks=action_ticks,
            autoreset=self.autoreset_mode is AutoresetMode.NEXT_STEP, version=self.version,
        )  # fmt: skip

        self.metadata = {**self.single_class.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = None
        self.single_observation_space = self._single.observation_space
        self.single_action_space = self._single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._reds = [a for a in self.arena.possible_agents if a != LEARNER]
        self._batched: dict[str, Any] = {}
        self._policies: dict[str, list[Any]] = {}
        self._duel_rngs: list[np.random.Generator | None] = [None] * self.num_envs
        self._observations: dict[str, BatchedObservation] = {}
        self.arena.autoreset_hook = self._autoreset

    # -- opponents ---------------------------------------------------------------------------------
    def _build_opponents(self, seeded: np.ndarray, arena_seeds: list[int]) -> None:
        """A new opponent in each arena of ``seeded``, seeded as TankDuel-v0 seeds it."""
        for k, agent in enumerate(self._reds):
            if agent not in self._batched and agent not in self._policies:
                first = self._policy(agent, opponent_seed(arena_seeds[0], k))
                batch = getattr(first, "batch", None)
                batched = batch(self.num_envs) if callable(batch) else None
                if batched is not None:
                    self._batched[agent] = batched
                else:
                    self._policies[agent] = [first] * self.num_envs
            if agent in self._batched:
                seeds = [opponent_seed(arena_seeds[i], k) if seeded[i] else None for i in range(self.num_envs)]
                self._batched[agent].reset(seeded, seeds)
                continue
            for i in np.flatnonzero(seeded).tolist():
                self._policies[agent][i] = self._policy(agent, opponent_seed(arena_seeds[i], k))
        if self.version == 1:  # as TankDuel-v1: an opponent that does not shoot holds fire
            first = {a: (self._batched.get(a) or self._policies[a][0]) for a in self._reds}
            silent = [a for a, policy in first.items() if getattr(policy, "shoots", True) is False]
            self.arena.set_hold_fire(silent)

    def _policy(self, agent: str, seed: int) -> Any:
        spec_ = self._single._specs[agent]
        if not isinstance(spec_, str):
            return spec_
        assert self._single._factory is not None
        arena = self._single.arena
        return self._single._factory(spec_, arena.observation_space(agent), arena.action_space(agent), seed=seed)

    def _opponent_actions(self, live: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        actions = {}
        for agent in self._reds:
            acting = live[agent]
            observations = self._observations[agent]
            if agent in self._batched:
                actions[agent] = self._batched[agent].act(observations, acting)
                continue
            chosen = np.zeros(self.num_envs, dtype=np.int64)
            policies = self._policies[agent]
            for i in np.flatnonzero(acting).tolist():
                obs = arena_row(observations, i)
                chosen[i] = int(policies[i].act(obs, obs["action_mask"] if isinstance(obs, dict) else None))
            actions[agent] = chosen
        return actions

    # -- the VectorEnv API ---------------------------------------------------------------------------
    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != self.num_envs:
                raise ArgumentValueError(f"seed must be an int or {self.num_envs} ints; got {len(seed)}")
            seeds = [env_seed(s) for s in seed]
        else:
            first = env_seed(seed)
            assert first is not None
            seeds = [first + i for i in range(self.num_envs)]
        self._reset_arenas(np.ones(self.num_envs, dtype=bool), seeds)
        observations = self.arena._observations(np.ones(self.num_envs, dtype=bool))
        self._observations = observations
        infos = self._learner_infos(self.arena._infos(np.ones((self.num_envs, len(self.arena.possible_agents)), bool),
                                                       reset=np.ones(self.num_envs, dtype=bool)))  # fmt: skip
        return observations[LEARNER], infos

    def _autoreset(self, indices: np.ndarray) -> None:
        arenas = np.zeros(self.num_envs, dtype=bool)
        arenas[indices] = True
        self._reset_arenas(arenas, [None] * self.num_envs)

    def _reset_arenas(self, arenas: np.ndarray, seeds: list[int | None]) -> None:
        """TankDuel-v0's reset in each arena of ``arenas``: its own generator draws the arena's seed, and a
        seeded reset (or the first) builds new opponents."""
        arena_seeds, fresh = [0] * self.num_envs, np.zeros(self.num_envs, dtype=bool)
        for i in np.flatnonzero(arenas).tolist():
            if seeds[i] is not None or self._duel_rngs[i] is None:
                self._duel_rngs[i], _ = gym.utils.seeding.np_random(seeds[i])
                fresh[i] = True
            rng = self._duel_rngs[i]
            assert rng is not None
            arena_seeds[i] = int(rng.integers(2**31 - 1))
        indices = np.flatnonzero(arenas)
        self.arena.reset_arenas(indices, [arena_seeds[i] for i in indices.tolist()])
        if fresh.any():
            self._build_opponents(fresh, arena_seeds)

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if not self._observations:
            raise RuntimeError("step() called before reset(); call reset() first")
        arena = self.arena
        stepping = ~arena._needs_reset  # NextStep: the arenas that ended are reset by this step instead
        live = {a: (arena._ri[:, r, 3] != 0) & stepping for r, a in enumerate(arena.possible_agents)}
        learner = np.asarray(actions)
        if learner.shape == (self.num_envs,) and learner.dtype.kind in "iu" and not stepping.all():
            learner = np.where(stepping, learner, 0)  # a reset arena ignores its action, as SyncVectorEnv's
        all_actions = {LEARNER: learner, **self._opponent_actions(live)}
        observations, rewards, terminations, truncations, infos = arena.step(all_actions)
        self._observations = observations
        reward = rewards[LEARNER].astype(np.float64)
        terminated, truncated = terminations[LEARNER], truncations[LEARNER]
        learner_infos = self._learner_infos(infos)
        if self.autoreset_mode is AutoresetMode.SAME_STEP and (terminated | truncated).any():
            learner_infos = self._reset_same_step(terminated | truncated, observations[LEARNER], learner_infos)
        return self._observations[LEARNER], reward, terminated, truncated, learner_infos

    def _reset_same_step(self, ended: np.ndarray, final_obs: Any, step_infos: dict[str, Any]) -> dict[str, Any]:
        """SameStep: reset the arenas that ended; their step's observation and infos go in ``final_obs`` and
        ``final_info``, and the infos' rows become the reset's."""
        self._autoreset(np.flatnonzero(ended))
        self.arena._needs_reset[ended] = False
        self._observations = self.arena._observations(np.ones(self.num_envs, dtype=bool))
        everyone = np.ones((self.num_envs, len(self.arena.possible_agents)), dtype=bool)
        reset_infos = self._learner_infos(self.arena._infos(everyone, reset=ended))
        infos = _merge_rows(step_infos, reset_infos, ended)
        infos["final_obs"], infos["_final_obs"] = _objects(final_obs, ended), ended
        infos["final_info"], infos["_final_info"] = _mask_rows(step_infos, ended), ended
        return infos

    def _learner_infos(self, infos: dict[str, BatchedInfo]) -> dict[str, Any]:
        """``blue_0``'s infos as ``SyncVectorEnv`` batches TankDuel-v0's: every field with its ``_name`` mask."""
        mine = {k: v for k, v in infos[LEARNER].items() if k not in ("live", "reset")}
        scores = self.arena.scores()
        mine["opponents_score"] = np.sum(scores[:, 1:], axis=1) if scores.shape[1] > 1 else np.zeros(self.num_envs)
        return _with_masks(mine, self.num_envs)

    def action_masks(self) -> np.ndarray:
        """``(num_envs, n)`` bool: the learner's allowed actions in every arena (MaskablePPO's convention)."""
        return self.arena.action_mask(LEARNER).astype(bool)

    def close(self, **kwargs: Any) -> None:
        self.arena.close()


def _mode(value: Any) -> AutoresetMode | None:
    try:
        return AutoresetMode(value)
    except ValueError:
        return None


def _with_masks(info: dict[str, Any], n: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    every = np.ones(n, dtype=bool)
    for key, value in info.items():
        out[key] = _with_masks(value, n) if isinstance(value, dict) else value
        out[f"_{key}"] = every
    return out


def _objects(observations: Any, rows: np.ndarray) -> np.ndarray:
    out = np.empty(rows.size, dtype=object)
    for i in np.flatnonzero(rows).tolist():
        out[i] = arena_row(observations, i)
    return out


def _merge_rows(a: dict[str, Any], b: dict[str, Any], rows: np.ndarray) -> dict[str, Any]:
    """``a`` with the ``rows`` of every array taken from ``b`` (same keys)."""
    out: dict[str, Any] = {}
    for key, value in a.items():
        if isinstance(value, dict):
            out[key] = _merge_rows(value, b[key], rows)
        elif key.startswith("_"):
            out[key] = value
        else:
            out[key] = np.where(rows.reshape(-1, *([1] * (np.ndim(value) - 1))), b[key], value)
    return out


def _mask_rows(infos: dict[str, Any], rows: np.ndarray) -> dict[str, Any]:
    """The infos of ``rows`` only, as ``SyncVectorEnv`` batches them: other rows zero, masks ``rows``."""
    out: dict[str, Any] = {}
    for key, value in infos.items():
        if isinstance(value, dict):
            out[key] = _mask_rows(value, rows)
        elif key.startswith("_"):
            out[key] = rows
        else:
            out[key] = np.where(rows.reshape(-1, *([1] * (np.ndim(value) - 1))), value, np.zeros_like(value))
    return out


class TankDuelVectorEnvV1(TankDuelVectorEnv):
    """``TankDuel-v1`` batched: :mod:`aemadm_arena.envs.tank_arena_v1`'s observation and actions."""

    single_class = TankDuelEnvV1
    version = 1
