"""The robot migration network of Hu & Xu (2020), Section VI.A, Fig 1.

## Description

A complete binary tree of ``layers`` levels in heap order: the root is node 1 and node ``k`` has the
children ``2k`` (left) and ``2k + 1`` (right). An episode walks from the root down to a leaf. Only the
rightmost leaf, node ``2**layers - 1`` (node 15 for the paper's 4 layers, node 1023 for 10 layers), pays a
reward. The paper tracks ``Q_k``, the value of the move *into* node ``k``: ``Q_15`` on 4 layers is
``Q(7, right)`` and ``Q_3`` on 10 layers is ``Q(1, right)``.

## Action Space

``Discrete(2)``:

| action | move |
|--------|------|
| 0 | to the left child ``2k`` |
| 1 | to the right child ``2k + 1`` |

## Observation Space

``Discrete(2**layers - 1, start=1)``: the number of the node the robot is on, 1 to ``2**layers - 1``.

## Rewards

+1000 on arriving at node ``2**layers - 1``; 0 for every other move.

## Starting State

Node 1, the root, always (the env is deterministic; ``seed`` only seeds ``np_random`` for wrappers).

## Episode End

Terminated on arriving at any leaf, after exactly ``layers - 1`` steps. There is no truncation.

## Arguments

```python
import gymnasium as gym
import aemadm_arena
env = gym.make("aemadm_arena/Migration-v0", layers=4, render_mode="ansi")
```

- ``layers`` (int >= 2, default 4): the depth of the tree; the paper uses 4 and 10.
- ``render_mode``: ``None`` or ``"ansi"`` (a text picture of the tree, or of the path for deep trees).

## Version History

- v0: initial version.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from aemadm_arena._validate import choice, env_seed, integer
from aemadm_arena.errors import ArgumentValueError

__all__ = ["GOAL_REWARD", "MigrationEnv"]

GOAL_REWARD = 1000.0
_MAX_DRAWN_LAYERS = 5


class MigrationEnv(gym.Env[Any, Any]):
    """Binary-tree robot migration (see the module docstring)."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}  # noqa: RUF012 - gymnasium declares it on Env

    def __init__(self, layers: int = 4, render_mode: str | None = None) -> None:
        self.layers = integer(layers, "layers", minimum=2)
        if self.layers > 30:
            raise ArgumentValueError(
                f"layers must be an int in [2, 30] (the tree has 2**layers - 1 nodes); got {layers}"
            )
        if render_mode is not None:
            choice(render_mode, "render_mode", self.metadata["render_modes"])
        self.render_mode = render_mode
        self.n_nodes = 2**self.layers - 1
        self.goal = self.n_nodes
        self.first_leaf = 2 ** (self.layers - 1)
        self.observation_space = spaces.Discrete(self.n_nodes, start=1)
        self.action_space = spaces.Discrete(2)
        self.node = 1
        self.path: list[int] = [1]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        super().reset(seed=env_seed(seed))
        self.node = 1
        self.path = [1]
        return self.node, {"layer": 1}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        if self.node >= self.first_leaf:
            raise RuntimeError("step() called after the episode terminated; call reset() first")
        if isinstance(action, (bool, np.bool_)) or not self.action_space.contains(action):
            raise ArgumentValueError(f"action must be 0 (left) or 1 (right); got {action!r}")
        self.node = 2 * self.node + int(action)
        self.path.append(self.node)
        terminated = self.node >= self.first_leaf
        reward = GOAL_REWARD if self.node == self.goal else 0.0
        return self.node, reward, terminated, False, {"layer": len(self.path)}

    def render(self) -> str | None:
        if self.render_mode != "ansi":
            return None
        if self.layers > _MAX_DRAWN_LAYERS:
            return " -> ".join(str(k) for k in self.path) + "\n"
        width = 4 * self.first_leaf
        rows = []
        for layer in range(self.layers):
            nodes = range(2**layer, 2 ** (layer + 1))
            cell = width // len(nodes)
            rows.append(
                "".join((f"[{k}]" if k == self.node else f"{k}" if k in self.path else ".").center(cell) for k in nodes)
            )
        return "\n".join(rows) + "\n"
