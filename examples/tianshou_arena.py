"""Tianshou's PettingZoo wrapper on the tank arena: DQN for blue against a masked-random red.

    python examples/tianshou_arena.py [--steps 5000]

Tianshou steps the AEC form of the arena, one robot at a time (``PettingZooEnv``), and stores every
transition in a ``VectorReplayBuffer``, which needs infos of one fixed structure from step to step (the
arena's default). Blue is a DQN over the vector observation that honours the action mask; red picks
uniformly among its allowed actions. The recipe prints blue's score ratio against red (Eq 28, 1 v 1) on
fixed evaluation rounds before and after ``--steps`` env steps of training.
"""

from __future__ import annotations

import argparse
import logging

import numpy as np
import torch
from tianshou.algorithm import DQN, MARLRandomDiscreteMaskedOffPolicyAlgorithm, MultiAgentOffPolicyAlgorithm
from tianshou.algorithm.modelfree.dqn import DiscreteQLearningPolicy
from tianshou.algorithm.optim import AdamOptimizerFactory
from tianshou.data import Collector, VectorReplayBuffer
from tianshou.env import DummyVectorEnv, PettingZooEnv
from tianshou.trainer import OffPolicyTrainerParams
from tianshou.utils.net.common import Net

from aemadm_arena.envs import tank_arena_v0


def make_env() -> PettingZooEnv:
    return PettingZooEnv(tank_arena_v0.env(team_sizes=(1, 1), obs_type="vector", action_type="full", max_cycles=500))


def score_ratio(algorithm: MultiAgentOffPolicyAlgorithm, rounds: int, seed: int = 10_000) -> float:
    """Blue's share of both robots' returns (their Robocode scores) over ``rounds`` evaluation rounds."""
    env = DummyVectorEnv([make_env])
    collector = Collector(algorithm.policy, env)
    collector.reset(gym_reset_kwargs={"seed": seed})
    stats = collector.collect(n_episode=rounds)
    returns = np.asarray(stats.returns).reshape(rounds, -1).sum(axis=0)  # per agent, in the env's agent order
    env.close()
    blue, red = float(returns[0]), float(returns[1])
    return blue / (blue + red) if blue + red > 0 else 0.5


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5_000)
    parser.add_argument("--envs", type=int, default=2)
    parser.add_argument("--eval-rounds", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    logging.getLogger("tianshou").setLevel(logging.ERROR)  # its per-agent stats note, once per collect
    torch.manual_seed(args.seed)
    env = make_env()
    inner = env.observation_space["observation"]
    net = Net(state_shape=inner.shape, action_shape=env.action_space.n, hidden_sizes=[64, 64])
    policy = DiscreteQLearningPolicy(
        model=net, action_space=env.action_space, observation_space=inner, eps_training=0.2, eps_inference=0.0
    )
    blue = DQN(policy=policy, optim=AdamOptimizerFactory(lr=1e-3), gamma=0.99, target_update_freq=200)
    red = MARLRandomDiscreteMaskedOffPolicyAlgorithm(env.action_space)
    algorithm = MultiAgentOffPolicyAlgorithm(algorithms=[blue, red], env=env)
    before = score_ratio(algorithm, args.eval_rounds)
    venv = DummyVectorEnv([make_env for _ in range(args.envs)])
    buffer = VectorReplayBuffer(max(args.steps, 1000), buffer_num=args.envs)
    collector = Collector(algorithm.policy, venv, buffer, exploration_noise=True)
    collector.reset(gym_reset_kwargs={"seed": args.seed})
    algorithm.run_training(
        OffPolicyTrainerParams(
            training_collector=collector,
            max_epochs=1,
            epoch_num_steps=args.steps,
            collection_step_num_env_steps=100,
            batch_size=64,
            update_step_num_gradient_steps_per_sample=0.1,
            test_collector=None,
            verbose=False,
            show_progress=False,
        )
    )
    venv.close()
    after = score_ratio(algorithm, args.eval_rounds)
    print(f"Tianshou DQN (blue) against a random red, {args.steps} env steps: blue's score ratio over "
          f"{args.eval_rounds} rounds {before:.3f} before, {after:.3f} after (0.5: an even fight)")  # fmt: skip
    return {"before": before, "after": after, "buffer": float(len(buffer))}


if __name__ == "__main__":
    main()
