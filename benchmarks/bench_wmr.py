"""WMR visual-servoing env throughput (both plants, both observation types). Prints one JSON object.

    python benchmarks/bench_wmr.py [--seconds 3] [--out FILE]

Random beta indices, ``render_mode=None``, resets counted as part of the work, one core.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import emit, machine

from aemadm_arena.envs.wmr.env import WMRServoEnv


def run(env: WMRServoEnv, seconds: float) -> float:
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for action in rng.integers(env.action_space.n, size=200).tolist():
            _, _, terminated, truncated, _ = env.step(action)
            steps += 1
            if terminated or truncated:
                env.reset()
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    results = {
        f"{plant}/{obs_type}": run(WMRServoEnv(plant=plant, obs_type=obs_type), args.seconds)
        for plant in ("nominal", "real")
        for obs_type in ("tabular", "vector")
    }
    out = {
        "benchmark": "wmr",
        "machine": machine(),
        "env_steps_per_s": results,
    }
    emit(out, args.out)


if __name__ == "__main__":
    main()
