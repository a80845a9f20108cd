"""The batched arena's speed, side by side in one run: agent-steps/s at N = 4096 (1 v 1, 1 v 4 and 2 v 2,
paper observations, random actions), the pymunk env per core, memory per arena, and SB3 PPO on batched TankDuel
against ``tracker`` and on CartPole-v1, both at 64 envs on one torch thread.

    python benchmarks/bench_batched.py [--num-envs 4096] [--ppo-steps 20000] [--out FILE]

VMAS is not a dependency; where it is importable (the ``[bench]`` extra), ``simple_tag`` at the same N is
measured too, on one torch thread. The process's memory is read before and after 10M more agent-steps.
Prints one JSON object.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

import numpy as np
from _common import emit, machine

from aemadm_arena.envs.tank_arena.batched import BatchedTankArena, bytes_per_arena
from aemadm_arena.envs.tank_arena.env import TankArenaEnv

GOALS = {"batched_1v1": 2_000_000, "batched_1v4": 1_000_000, "over_pymunk": 40, "ppo_ratio": 0.6,
         "bytes_per_1v1_arena": 8192}  # fmt: skip


def batched_rate(team_sizes: tuple[int, int], num_envs: int, steps: int, warm_up: int = 300) -> float:
    """Agent-steps/s in the steady state: timed after ``warm_up`` steps, when rounds end and restart (an
    autoreset) throughout, with bullets in flight; the first steps of a round alone run faster."""
    arena = BatchedTankArena(num_envs, team_sizes=team_sizes)
    arena.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = [{a: rng.integers(0, 4, num_envs) for a in arena.possible_agents} for _ in range(16)]
    for k in range(warm_up):  # compiled, and past the rounds' first steps, before the clock starts
        arena.step(actions[k % 16])
    start = time.perf_counter()
    for k in range(steps):
        arena.step(actions[k % 16])
    return num_envs * steps * sum(team_sizes) / (time.perf_counter() - start)


def memory_growth(num_envs: int, agent_steps: int) -> tuple[float, float]:
    """The process's peak RSS (MiB) after one step of ``num_envs`` 1 v 1 arenas, and its growth over
    ``agent_steps`` more agent-steps (rounds end and restart throughout)."""
    import resource

    arena = BatchedTankArena(num_envs)
    arena.reset(seed=1)
    rng = np.random.default_rng(1)
    actions = [{a: rng.integers(0, 4, num_envs) for a in arena.possible_agents} for _ in range(16)]
    arena.step(actions[0])
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    for k in range(agent_steps // (2 * num_envs)):
        arena.step(actions[k % 16])
    return before, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 - before


def pymunk_rate(team_sizes: tuple[int, int], steps: int) -> float:
    env = TankArenaEnv(team_sizes=team_sizes)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    done = agent_steps = 0
    start = time.perf_counter()
    while done < steps:
        if not env.agents:
            env.reset()
        actions = {a: int(rng.integers(0, 4)) for a in env.agents}
        env.step(actions)
        agent_steps += len(actions)
        done += 1
    return agent_steps / (time.perf_counter() - start)


def ppo_rate(make_env: Any, steps: int) -> float:
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    model = PPO("MlpPolicy", make_env(), n_steps=64, batch_size=1024, n_epochs=4, device="cpu", seed=0, verbose=0)
    start = time.perf_counter()
    model.learn(steps)
    return model.num_timesteps / (time.perf_counter() - start)


def vmas_rate(num_envs: int, steps: int) -> float | None:
    try:
        import torch
        import vmas
    except ImportError:
        return None
    torch.set_num_threads(1)  # one core, as the arena
    env = vmas.make_env("simple_tag", num_envs=num_envs, device="cpu", continuous_actions=True)
    env.reset()
    actions = [torch.zeros(num_envs, 2) for _ in env.agents]
    start = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    return num_envs * steps * len(env.agents) / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--num-envs", type=int, default=4096)
    parser.add_argument(
        "--steps", type=int, default=300, help="batched steps timed, after 300 of warm-up (default 300)"
    )
    parser.add_argument("--ppo-steps", type=int, default=20_000)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    import gymnasium as gym
    from stable_baselines3.common.env_util import make_vec_env

    import aemadm_arena  # noqa: F401
    from aemadm_arena.training.vec_env import sb3_vec_env

    one = batched_rate((1, 1), args.num_envs, args.steps)
    four = batched_rate((1, 4), args.num_envs, args.steps)
    team = batched_rate((2, 2), args.num_envs, args.steps)  # simple_tag's 4 agents
    single = pymunk_rate((1, 1), 3000)
    duel = ppo_rate(lambda: sb3_vec_env("aemadm_arena/TankDuel-v0", 64, obs_type="vector"), args.ppo_steps)
    cartpole = ppo_rate(lambda: make_vec_env(lambda: gym.make("CartPole-v1"), n_envs=64), args.ppo_steps)
    vmas = vmas_rate(args.num_envs, 20)
    rss, growth = memory_growth(args.num_envs, 10_000_000)
    result = {
        "command": "python benchmarks/bench_batched.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "machine": machine(),
        "num_envs": args.num_envs,
        "batched_1v1_agent_steps_per_s": round(one),
        "batched_1v4_agent_steps_per_s": round(four),
        "batched_2v2_agent_steps_per_s": round(team),
        "pymunk_1v1_agent_steps_per_s": round(single),
        "batched_over_pymunk_1v1": round(one / single, 1),
        "bytes_per_1v1_arena": bytes_per_arena((1, 1)),
        "ppo_tank_duel_64_envs_steps_per_s": round(duel),
        "ppo_cartpole_64_envs_steps_per_s": round(cartpole),
        "ppo_tank_duel_over_cartpole": round(duel / cartpole, 2),
        "vmas_simple_tag_agent_steps_per_s": None if vmas is None else round(vmas),
        "batched_1v1_over_vmas_simple_tag": None if vmas is None else round(one / vmas, 1),
        "batched_2v2_over_vmas_simple_tag": None if vmas is None else round(team / vmas, 1),
        "peak_rss_mib_with_the_batch": round(rss, 1),
        "rss_growth_mib_over_10M_agent_steps": round(growth, 1),
        "goals": GOALS,
    }
    emit(result, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
