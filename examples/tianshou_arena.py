"""Tianshou's PettingZoo wrapper on the tank arena: a multi-agent collector filling a replay buffer.

    python examples/tianshou_arena.py [--steps 5000]

Tianshou steps the AEC form of the arena, one robot at a time, and stores every transition in a
``VectorReplayBuffer``, which needs infos of one fixed structure from step to step (the arena's default).
The robots here pick random allowed actions (Tianshou's masked random policy); swap in a trained
algorithm per agent for learning.
"""

from __future__ import annotations

import argparse

from tianshou.algorithm import MARLRandomDiscreteMaskedOffPolicyAlgorithm, MultiAgentOffPolicyAlgorithm
from tianshou.data import Collector, VectorReplayBuffer
from tianshou.env import DummyVectorEnv, PettingZooEnv

from aemadm_arena.envs import tank_arena_v0


def make_env() -> PettingZooEnv:
    return PettingZooEnv(tank_arena_v0.env(team_sizes=(1, 1), obs_type="vector", action_type="full", max_cycles=500))


def main(argv: list[str] | None = None) -> VectorReplayBuffer:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5_000)
    parser.add_argument("--envs", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    env = make_env()
    venv = DummyVectorEnv([make_env for _ in range(args.envs)])
    random = [MARLRandomDiscreteMaskedOffPolicyAlgorithm(env.action_space) for _ in env.agents]
    algorithm = MultiAgentOffPolicyAlgorithm(algorithms=random, env=env)
    buffer = VectorReplayBuffer(args.steps, buffer_num=args.envs)
    collector = Collector(algorithm.policy, venv, buffer)
    collector.reset(gym_reset_kwargs={"seed": args.seed})
    collector.collect(n_step=args.steps)
    venv.close()
    return buffer


if __name__ == "__main__":
    main()
