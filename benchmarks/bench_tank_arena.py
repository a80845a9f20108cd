"""Tank arena throughput, against PettingZoo's pistonball_v6 in the same run. Prints one JSON object.

    python benchmarks/bench_tank_arena.py [--seconds 3] [--memory-steps 1000000] [--out FILE]

Every env runs with ``render_mode=None`` and uniformly random actions drawn beforehand (masked ones
excluded for ``action_type="full"``), on one core. ``agent_steps_per_s`` is env steps per second times
the number of agents acting. The ratio to pistonball (a pymunk env too) holds whatever the machine's
speed. Goals (issue 3): >= 20,000 agent-steps/s for 1v1 paper mode, >= 10x pistonball, resident memory
within 10% over ``--memory-steps`` steps.
"""

from __future__ import annotations

import argparse
import itertools
import os
import time
from typing import Any

import numpy as np
from _common import emit, machine
from pettingzoo.butterfly import pistonball_v6

from aemadm_arena.envs import tank_arena_v0


def rss_mib() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def run(env: Any, seconds: float, seed: int = 0) -> dict[str, float]:
    """Step ``env`` with random actions for about ``seconds``; resets count as part of the work."""
    rng = np.random.default_rng(seed)
    observations, _ = env.reset(seed=seed)
    steps = agent_steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(200):
            actions = {}
            for agent in env.agents:
                obs = observations[agent]
                if isinstance(obs, dict):
                    allowed = np.flatnonzero(obs["action_mask"])
                    actions[agent] = int(allowed[rng.integers(allowed.size)])
                else:
                    actions[agent] = env.action_space(agent).sample()
            observations, *_ = env.step(actions)
            steps += 1
            agent_steps += len(actions)
            if not env.agents:
                observations, _ = env.reset()
    elapsed = time.perf_counter() - start
    return {"env_steps_per_s": steps / elapsed, "agent_steps_per_s": agent_steps / elapsed}


def memory_flat(steps: int) -> dict[str, float]:
    env = tank_arena_v0.parallel_env()
    rng = np.random.default_rng(1)
    env.reset(seed=1)
    before = None
    for t in range(steps):
        if t == 10_000:
            before = rss_mib()  # after warm-up: caches and the allocator have settled
        env.step({a: int(rng.integers(4)) for a in env.agents})
        if not env.agents:
            env.reset()
    after = rss_mib()
    assert before is not None
    return {"steps": steps, "rss_mib_after_10k": before, "rss_mib_end": after, "growth": after / before - 1}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--memory-steps", type=int, default=1_000_000)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    pistonball = run(pistonball_v6.parallel_env(), args.seconds)
    results = {}
    for (blue, red), obs_type, action_type in itertools.product(
        ((1, 1), (1, 2), (1, 4)), ("paper", "vector"), ("paper", "full")
    ):
        env = tank_arena_v0.parallel_env(team_sizes=(blue, red), obs_type=obs_type, action_type=action_type)
        results[f"{blue}v{red}/{obs_type}/{action_type}"] = run(env, args.seconds)
    one_v_one = results["1v1/paper/paper"]["agent_steps_per_s"]
    memory = memory_flat(args.memory_steps) if args.memory_steps else None
    out = {
        "benchmark": "tank_arena",
        "machine": machine(),
        "seconds_per_measure": args.seconds,
        "pistonball_v6": pistonball,
        "tank_arena": results,
        "ratio_1v1_paper_to_pistonball": one_v_one / pistonball["agent_steps_per_s"],
        "memory": memory,
        "goals": {
            "1v1_paper_at_least_20000_agent_steps_per_s": one_v_one >= 20_000,
            "at_least_10x_pistonball": one_v_one >= 10 * pistonball["agent_steps_per_s"],
            "memory_within_10_percent": None if memory is None else abs(memory["growth"]) <= 0.10,
        },
    }
    emit(out, args.out)


if __name__ == "__main__":
    main()
