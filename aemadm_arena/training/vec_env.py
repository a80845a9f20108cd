"""Stable-Baselines3 ``VecEnv`` over a Gymnasium ``VectorEnv``: SB3 trains on the batched TankDuel with no glue.

```python
import gymnasium as gym
from stable_baselines3 import PPO
from aemadm_arena.training.vec_env import sb3_vec_env
env = sb3_vec_env("aemadm_arena/TankDuel-v0", num_envs=64, obs_type="vector")
PPO("MlpPolicy", env).learn(100_000)
```

:func:`sb3_vec_env` builds ``gymnasium.make_vec(id, num_envs, autoreset_mode="SameStep")`` (the batched
arena for every TankDuel id) and wraps it in :class:`SB3VecEnv`, which speaks SB3's protocol: observations
as the network reads them (a masked dict's ``"observation"``, ``features="aim"``), ``dones``, infos with
``terminal_observation`` and ``TimeLimit.truncated``, ``env_method("action_masks")`` for MaskablePPO, and
``seed()`` then ``reset()`` seeding arena ``i`` with ``seed + i``. With ``relative_reward=True`` it pays
TankDuel's zero-sum reward of :class:`~aemadm_arena.training.deep.RelativeReward`, arena by arena.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv

from aemadm_arena.agents.features import check_features, network_observation, network_space
from aemadm_arena.errors import ArgumentValueError

__all__ = ["SB3VecEnv", "sb3_vec_env"]


def sb3_vec_env(env_id: str, num_envs: int, *, features: str = "raw", relative_reward: bool = False,
                **kwargs: Any) -> SB3VecEnv:  # fmt: skip
    """SB3's ``VecEnv`` of ``num_envs`` copies of ``env_id`` (batched where the id has a vector entry point)."""
    options: dict[str, Any] = {"autoreset_mode": AutoresetMode.SAME_STEP, **kwargs}
    venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode=None, **options)
    return SB3VecEnv(venv, features=features, relative_reward=relative_reward)


class SlotsVecEnv(VecEnv):
    """What an SB3 ``VecEnv`` whose slots are rows of one batched arena (not separate envs) says of them:
    no slot is wrapped, no attribute is set per slot."""

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        value = None if attr_name == "render_mode" else getattr(self._attr_owner(), attr_name, None)
        return [value] * len(self._indices(indices))

    def _attr_owner(self) -> Any:
        return self

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        raise ArgumentValueError(f"{type(self).__name__} cannot set {attr_name!r} on the slots of a batched env")

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper[Any, Any, Any, Any]], indices: Any = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices: Any) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)


class SB3VecEnv(SlotsVecEnv):
    """A same-step-autoreset Gymnasium ``VectorEnv`` as an SB3 ``VecEnv`` (see the module docstring)."""

    def __init__(self, venv: Any, *, features: str = "raw", relative_reward: bool = False) -> None:
        mode = venv.metadata.get("autoreset_mode")
        if AutoresetMode(mode if mode is not None else AutoresetMode.NEXT_STEP) is not AutoresetMode.SAME_STEP:
            raise ArgumentValueError(f"SB3VecEnv needs a vector env with autoreset_mode='SameStep'; got {mode}")
        self.venv = venv
        single = venv.single_observation_space
        self._masked = isinstance(single, spaces.Dict) and "action_mask" in single.spaces
        inner = single["observation"] if self._masked else single
        self.features = check_features(features)
        space = inner if self.features == "raw" else network_space(inner, self.features)
        super().__init__(venv.num_envs, space, venv.single_action_space)
        self._actions: np.ndarray | None = None
        self._relative = relative_reward
        self._reds = len(venv.unwrapped.arena.possible_agents) - 1 if relative_reward else 1
        self._opponents_before = np.zeros(self.num_envs)

    def _view(self, observations: Any) -> np.ndarray:
        if self._masked:
            observations = observations["observation"]
        if self.features == "raw":
            return np.asarray(observations)
        return np.stack([network_observation(row, self.features) for row in observations])

    def _one_view(self, observation: Any) -> np.ndarray:
        if self._masked:
            observation = observation["observation"]
        return np.asarray(observation) if self.features == "raw" else network_observation(observation, self.features)

    def reset(self) -> np.ndarray:
        seeds = [s for s in self._seeds]
        seed = None if all(s is None for s in seeds) else seeds
        observations, infos = self.venv.reset(seed=seed, options=self._options[0] or None)
        self._reset_seeds()
        self._reset_options()
        self._opponents_before = np.asarray(infos.get("opponents_score", np.zeros(self.num_envs)), dtype=np.float64)
        return self._view(observations)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> Any:
        assert self._actions is not None, "step_async() first"
        actions = self._actions
        if isinstance(self.action_space, spaces.Discrete):
            actions = actions.reshape(self.num_envs).astype(np.int64)
        observations, rewards, terminations, truncations, infos = self.venv.step(actions)
        dones = terminations | truncations
        rewards = np.asarray(rewards, dtype=np.float64)
        if self._relative:
            rewards = rewards - self._opponents_gained(infos, dones) / self._reds
        out: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if dones.any():
            final = infos["final_obs"]
            for i in np.flatnonzero(dones).tolist():
                out[i]["terminal_observation"] = self._one_view(final[i])
                out[i]["TimeLimit.truncated"] = bool(truncations[i] and not terminations[i])
        return self._view(observations), rewards.astype(np.float32), dones, out

    def _opponents_gained(self, infos: dict[str, Any], dones: np.ndarray) -> np.ndarray:
        now = np.asarray(infos["opponents_score"], dtype=np.float64)
        at_end = np.asarray(infos["final_info"]["opponents_score"], dtype=np.float64) if dones.any() else now
        gained = np.where(dones, at_end, now) - self._opponents_before
        self._opponents_before = now.copy()
        return gained

    def close(self) -> None:
        self.venv.close()

    def _attr_owner(self) -> Any:
        return self.venv.unwrapped

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        rows = self._indices(indices)
        if method_name == "action_masks":
            masks = self.venv.unwrapped.action_masks()
            return [masks[i] for i in rows]
        raise ArgumentValueError(f"SB3VecEnv has no per-env method {method_name!r} (it has: action_masks)")
