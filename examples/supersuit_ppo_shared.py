"""Parameter-shared PPO on the tank arena with SuperSuit and Stable-Baselines3, no wrapper of our own.

    python examples/supersuit_ppo_shared.py [--steps 20000] [--out ppo_shared.zip]

Every robot of both teams is driven by one PPO policy (parameter sharing). ``dead_agents="keep"`` keeps
the agent set fixed for the whole round, which SuperSuit's PettingZoo-to-vector-env conversion needs. The
recipe prints the shared policy's per-robot score ratio as one robot against two ``tracker`` bots
(``TankDuel-v0`` 1 v 2, the same observation shape) on fixed rounds, before and after training.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import supersuit as ss
from stable_baselines3 import PPO
from stable_baselines3.common.utils import set_random_seed

import aemadm_arena  # noqa: F401  (registers the env ids)
from aemadm_arena.envs import tank_arena_v0


def make_vec_env(team_sizes: tuple[int, int] = (2, 2), copies: int = 2):
    env = tank_arena_v0.parallel_env(
        team_sizes=team_sizes, obs_type="vector", action_type="paper", dead_agents="keep", max_cycles=500
    )
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    return ss.concat_vec_envs_v1(vec, copies, num_cpus=1, base_class="stable_baselines3")


def score_ratio(model: PPO, rounds: int, seed: int = 10_000) -> float:
    """The mean per-robot score ratio of ``model`` (greedy) as blue against two trackers over ``rounds`` rounds."""
    env = gym.make("aemadm_arena/TankDuel-v0", opponent="tracker", team_sizes=(1, 2), obs_type="vector",
                   max_cycles=500)  # fmt: skip
    ratios = []
    for k in range(rounds):
        observation, _ = env.reset(seed=seed + k)
        done = False
        while not done:
            action, _ = model.predict(observation, deterministic=True)
            observation, _, terminated, truncated, _ = env.step(int(action))
            done = terminated or truncated
        ratios.append(env.unwrapped.score_ratio())
    env.close()
    return sum(ratios) / len(ratios)


def main(argv: list[str] | None = None) -> PPO:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-rounds", type=int, default=3)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    set_random_seed(args.seed)  # SuperSuit's vector env has no seed(): seed torch and numpy here
    vec = make_vec_env()
    model = PPO("MlpPolicy", vec, n_steps=256, batch_size=256, verbose=0)
    before = score_ratio(model, args.eval_rounds)
    model.learn(total_timesteps=args.steps)
    after = score_ratio(model, args.eval_rounds)
    print(f"parameter-shared PPO, {model.num_timesteps} steps of self-play 2 v 2: as one robot against two "
          f"trackers, per-robot score ratio over {args.eval_rounds} greedy rounds {before:.3f} before, "
          f"{after:.3f} after (0.5: an even fight)")  # fmt: skip
    model.score_ratios = (before, after)  # type: ignore[attr-defined]
    if args.out:
        model.save(args.out)
    vec.close()
    return model


if __name__ == "__main__":
    main()
