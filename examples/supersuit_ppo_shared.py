"""Parameter-shared PPO on the tank arena with SuperSuit and Stable-Baselines3, no wrapper of our own.

    python examples/supersuit_ppo_shared.py [--steps 20000] [--out ppo_shared.zip]

Every robot of both teams is driven by one PPO policy (parameter sharing). ``dead_agents="keep"`` keeps
the agent set fixed for the whole round, which SuperSuit's PettingZoo-to-vector-env conversion needs.
"""

from __future__ import annotations

import argparse

import supersuit as ss
from stable_baselines3 import PPO
from stable_baselines3.common.utils import set_random_seed

from aemadm_arena.envs import tank_arena_v0


def make_vec_env(team_sizes: tuple[int, int] = (2, 2), copies: int = 2):
    env = tank_arena_v0.parallel_env(
        team_sizes=team_sizes, obs_type="vector", action_type="paper", dead_agents="keep", max_cycles=500
    )
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    return ss.concat_vec_envs_v1(vec, copies, num_cpus=1, base_class="stable_baselines3")


def main(argv: list[str] | None = None) -> PPO:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    set_random_seed(args.seed)  # SuperSuit's vector env has no seed(): seed torch and numpy here
    vec = make_vec_env()
    model = PPO("MlpPolicy", vec, n_steps=256, batch_size=256, verbose=0)
    model.learn(total_timesteps=args.steps)
    if args.out:
        model.save(args.out)
    vec.close()
    return model


if __name__ == "__main__":
    main()
