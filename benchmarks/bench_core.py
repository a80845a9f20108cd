"""Throughput of the cores, agents and the migration env. Prints one JSON object; never a timed test.

    python benchmarks/bench_core.py [--repeat 5] [--out FILE]

Each figure is the best of ``--repeat`` timed blocks (the least disturbed one), per second or in
microseconds. Goals (issue 2): an AE-MADM decision on a 4-action state with 3 sub-task tables under 20 us
amortized in the batched path and under 100 us unbatched.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from _common import emit, machine

import aemadm_arena
import aemadm_arena.agents as agents
from aemadm_arena.envs.migration import MigrationEnv
from aemadm_arena.madm import vowa_scores

N_STATES, N_ACTIONS, N_SUBTASKS = 320, 4, 3
SUBTASKS = ("attack", "evade", "avoid_collision")


def best_seconds(fn: Callable[[], object], number: int, repeat: int) -> float:
    """Seconds per call of ``fn``: the best of ``repeat`` blocks of ``number`` calls."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - start) / number)
    return min(times)


def trained_ae_madm(seed: int = 0) -> agents.MADMAgent:
    space_s, space_a = gym.spaces.Discrete(N_STATES), gym.spaces.Discrete(N_ACTIONS)
    rng = np.random.default_rng(seed)
    tables = {name: rng.normal(size=(N_STATES, N_ACTIONS)) for name in SUBTASKS}
    agent = agents.make("ae-madm", space_s, space_a, seed=seed, subtask_tables=tables)
    agent.q[:] = rng.normal(size=(N_STATES, N_ACTIONS))
    return agent  # type: ignore[return-value]


def bench_vowa(repeat: int) -> dict[str, float]:
    rng = np.random.default_rng(0)
    matrix = rng.normal(size=(N_SUBTASKS + 1, N_ACTIONS))
    stacked = rng.normal(size=(N_STATES, N_SUBTASKS + 1, N_ACTIONS))
    single = best_seconds(lambda: vowa_scores(matrix), 2000, repeat)
    batched = best_seconds(lambda: vowa_scores(stacked), 50, repeat)
    agent = trained_ae_madm()
    decision = best_seconds(lambda: agent.act(17), 2000, repeat)
    table = best_seconds(agent.all_scores, 50, repeat)
    return {
        "vowa_scores_single_state_per_s": 1 / single,
        "vowa_scores_batched_states_per_s": N_STATES / batched,
        "ae_madm_decision_unbatched_us": decision * 1e6,
        "ae_madm_decision_batched_amortized_us": table / N_STATES * 1e6,
    }


def bench_act_learn(repeat: int) -> dict[str, float]:
    space_s, space_a = gym.spaces.Discrete(N_STATES), gym.spaces.Discrete(N_ACTIONS)
    rng = np.random.default_rng(1)
    states = rng.integers(N_STATES, size=4096)
    rewards = rng.normal(size=(4096, N_SUBTASKS))
    out = {}
    for name in agents.names():
        agent = agents.make(name, space_s, space_a, seed=0)
        step = {"t": 0}

        def one(agent=agent, step=step) -> None:
            t = step["t"] = (step["t"] + 1) % 4095
            s, s_next = int(states[t]), int(states[t + 1])
            info = {"reward_components": dict(zip(SUBTASKS, rewards[t].tolist(), strict=True))}
            agent.learn(s, agent.act(s), float(rewards[t, 0]), s_next, False, info)

        out[name] = 1 / best_seconds(one, 2000, repeat)
    return out


def bench_migration_env(repeat: int) -> dict[str, float]:
    out = {}
    for label, env in (
        ("raw_layers_10", MigrationEnv(10)),
        ("gym_make_layers_10", gym.make("aemadm_arena/Migration-v0", layers=10)),
    ):
        env.reset(seed=0)
        moves = np.random.default_rng(0).integers(2, size=9).tolist()

        def episode(env=env, moves=moves) -> None:
            env.reset()
            for move in moves:
                env.step(move)

        out[label] = len(moves) / best_seconds(episode, 2000, repeat)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--out", default=None, help="also write the JSON here")
    args = parser.parse_args()
    vowa = bench_vowa(args.repeat)
    result = {
        "benchmark": "core",
        "aemadm_arena": aemadm_arena.__version__,
        "machine": machine(),
        "vowa": vowa,
        "act_learn_steps_per_s": bench_act_learn(args.repeat),
        "migration_env_steps_per_s": bench_migration_env(args.repeat),
        "goals": {
            "ae_madm_decision_batched_under_20us": vowa["ae_madm_decision_batched_amortized_us"] < 20,
            "ae_madm_decision_unbatched_under_100us": vowa["ae_madm_decision_unbatched_us"] < 100,
        },
    }
    emit(result, args.out)


if __name__ == "__main__":
    main()
