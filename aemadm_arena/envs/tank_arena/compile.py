"""Compile the batched arena's kernels into numba's cache now, instead of at the first batched step.

    python -m aemadm_arena.envs.tank_arena.compile

numba compiles a kernel the first time it runs and keeps it in its on-disk cache (``__pycache__`` beside
the source, or ``NUMBA_CACHE_DIR``), so only the first batched step on a machine waits for it (about a
minute on a 2-core machine). This steps one tiny batch of every kind the package builds: the arena of v0 and
v1 with paper and vector observations, the batched scripted bots (v0's and v1's layouts) and a batched
tabular learner, so that what comes after (a training, the tests) finds them compiled.
"""

from __future__ import annotations

import time
import warnings
from typing import Any

import numpy as np


def compile_kernels() -> float:
    """Step a tiny batch of every kind once; returns the seconds it took (compiling, or reading the cache)."""
    import gymnasium as gym

    import aemadm_arena  # noqa: F401  (registers the ids)
    from aemadm_arena.envs.tank_arena.batched import BatchedTankArena

    start = time.perf_counter()
    for version in (0, 1):
        for obs_type in ("paper", "vector"):
            arena = BatchedTankArena(2, team_sizes=(1, 2), obs_type=obs_type, action_type="full", version=version)
            arena.reset(seed=0)
            arena.step({a: arena.sample_actions(a, np.random.default_rng(0)) for a in arena.possible_agents})
    for env_id in ("aemadm_arena/TankDuel-v0", "aemadm_arena/TankDuel-v1"):
        kinds: list[tuple[str, dict[str, Any]]] = [
            ("tracker", {}), ("walls", {"obs_type": "vector", "action_type": "full"}), ("ae-madm", {}),
        ]  # fmt: skip
        for opponent, types in kinds:
            with warnings.catch_warnings():  # Gymnasium's note that v0 has a v1
                warnings.simplefilter("ignore", DeprecationWarning)
                envs = gym.make_vec(env_id, num_envs=2, opponent=opponent, **types)
            envs.reset(seed=0)
            envs.step(np.zeros(2, dtype=np.int64))
            envs.close()
    return time.perf_counter() - start


if __name__ == "__main__":
    print(f"the batched arena's kernels are compiled and cached ({compile_kernels():.0f} s)")
