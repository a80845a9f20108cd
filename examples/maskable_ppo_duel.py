"""MaskablePPO (sb3-contrib) on TankDuel-v0 with the full action set: the env's own ``action_masks()``.

    python examples/maskable_ppo_duel.py [--steps 20000] [--out maskable_ppo.zip]

The learner drives body, gun and fire power (``action_type="full"``); firing is masked while the gun is
hot. MaskablePPO reads the mask from ``action_masks()``, so no wrapper is needed.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
from sb3_contrib import MaskablePPO

import aemadm_arena  # noqa: F401  (registers the env ids)


def make_env() -> gym.Env:
    return gym.make(
        "aemadm_arena/TankDuel-v0", opponent="tracker", action_type="full", obs_type="vector", max_cycles=500
    )


def main(argv: list[str] | None = None) -> MaskablePPO:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    model = MaskablePPO("MultiInputPolicy", make_env(), n_steps=256, batch_size=64, seed=args.seed, verbose=0)
    model.learn(total_timesteps=args.steps)
    if args.out:
        model.save(args.out)
    return model


if __name__ == "__main__":
    main()
