"""TorchRL ``EnvBase`` over the batched TankDuel: ``batch_size=[N]``, partial resets, TorchRL's specs.

```python
from aemadm_arena.envs.torchrl_duel import TankDuelTorchRL
env = TankDuelTorchRL(num_envs=256, opponent="tracker", obs_type="vector")
rollout = env.rollout(100, break_when_any_done=False)        # a TensorDict of shape [256, 100]
```

The env is :class:`~aemadm_arena.envs.tank_duel_vector.TankDuelVectorEnv` (vector observations, either
action type), so every arena steps in one compiled call. TorchRL resets the arenas a ``"_reset"`` mask
names (arena ``i`` of a reset seeded ``s`` is TankDuel-v0 seeded ``s + i``); with full actions the
learner's mask is ``"action_mask"``. Needs the ``[interop]`` extra (torchrl); Gymnasium's own
``GymWrapper`` path trips on the arena's nested infos, which this wrapper does not pass on.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from aemadm_arena.envs.tank_duel_vector import TankDuelVectorEnv
from aemadm_arena.errors import ArgumentValueError

__all__ = ["TankDuelTorchRL"]


class TankDuelTorchRL(EnvBase):
    """``num_envs`` TankDuel arenas as one TorchRL env (see the module docstring)."""

    def __init__(self, num_envs: int, *, make_policy: Any = "aemadm_arena.agents:make", **kwargs: Any) -> None:
        if kwargs.get("obs_type", "paper") != "vector":
            raise ArgumentValueError("TankDuelTorchRL needs obs_type='vector' (a tensor observation)")
        self.venv = TankDuelVectorEnv(num_envs, make_policy=make_policy, **kwargs)
        super().__init__(batch_size=torch.Size([num_envs]), device="cpu")
        space: Any = self.venv.single_observation_space
        self._masked = hasattr(space, "spaces")
        box: Any = space["observation"] if self._masked else space
        actions: Any = self.venv.single_action_space
        n = int(actions.n)
        low = torch.as_tensor(box.low).expand(num_envs, *box.shape).clone()
        high = torch.as_tensor(box.high).expand(num_envs, *box.shape).clone()
        observation = {"observation": Bounded(low, high, shape=(num_envs, *box.shape), dtype=torch.float32)}
        if self._masked:
            observation["action_mask"] = Categorical(2, shape=(num_envs, n), dtype=torch.bool)
        self.observation_spec = Composite(observation, shape=(num_envs,))
        self.action_spec = Categorical(n, shape=(num_envs,), dtype=torch.int64)
        self.reward_spec = Unbounded(shape=(num_envs, 1), dtype=torch.float32)
        flag = Categorical(2, shape=(num_envs, 1), dtype=torch.bool)
        self.done_spec = Composite(done=flag, terminated=flag.clone(), truncated=flag.clone(), shape=(num_envs,))
        self._seed: int | None = None

    def _observation(self, observations: Any) -> dict[str, torch.Tensor]:
        if self._masked:
            return {"observation": torch.as_tensor(observations["observation"]),
                    "action_mask": torch.as_tensor(observations["action_mask"] != 0)}  # fmt: skip
        return {"observation": torch.as_tensor(observations)}

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        n = self.venv.num_envs
        keys = () if tensordict is None else tensordict.keys()  # a TensorDict has no `in` of its own
        mask = tensordict["_reset"] if tensordict is not None and "_reset" in keys else None
        if mask is None or not self.venv._observations:
            seed, self._seed = self._seed, None
            observations, _ = self.venv.reset(seed=seed)
        else:
            rows = mask.reshape(n).numpy()
            self.venv._reset_arenas(rows, [None] * n)
            self.venv.arena._needs_reset[rows] = False
            observations = self.venv.arena._observations(np.ones(n, dtype=bool))
            self.venv._observations = observations
            observations = observations["blue_0"]
        done = torch.zeros(n, 1, dtype=torch.bool)
        return TensorDict({**self._observation(observations), "done": done, "terminated": done.clone(),
                           "truncated": done.clone()}, batch_size=self.batch_size)  # fmt: skip

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        actions = tensordict["action"].reshape(self.venv.num_envs).numpy().astype(np.int64)
        observations, rewards, terminated, truncated, _ = self.venv.step(actions)
        term = torch.as_tensor(terminated).reshape(-1, 1)
        trunc = torch.as_tensor(truncated).reshape(-1, 1)
        return TensorDict({**self._observation(observations), "reward": torch.as_tensor(rewards, dtype=torch.float32)
                           .reshape(-1, 1), "done": term | trunc, "terminated": term, "truncated": trunc},
                          batch_size=self.batch_size)  # fmt: skip

    def _set_seed(self, seed: int | None) -> None:
        self._seed = seed
