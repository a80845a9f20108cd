"""MaskablePPO (sb3-contrib) on TankDuel-v0 with the full action set: the env's own ``action_masks()``.

    python examples/maskable_ppo_duel.py [--steps 20000] [--out maskable_ppo.zip]

The learner drives body, gun and fire power (``action_type="full"``); firing is masked while the gun is
hot. MaskablePPO reads the mask from ``action_masks()``, so no wrapper is needed. ``tracker`` plays with
the paper's observation and moves, the tracker that tournaments and the evaluation suite field. The recipe prints the
policy's per-robot score ratio against ``tracker`` (0.5 is an even fight) on fixed evaluation rounds,
before and after training.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
from sb3_contrib import MaskablePPO

import aemadm_arena  # noqa: F401  (registers the env ids)


def make_env() -> gym.Env:
    # per team (blue, red): the learner's vector and full actions, tracker on the paper's types, as it plays
    # in a tournament and in the evaluation suite (a scripted bot steers by what it observes)
    return gym.make(
        "aemadm_arena/TankDuel-v0",
        opponent="tracker",
        obs_type=("vector", "paper"),
        action_type=("full", "paper"),
        max_cycles=500,
    )


def score_ratio(model: MaskablePPO, rounds: int, seed: int = 10_000) -> float:
    """The mean per-robot score ratio of ``model`` (greedy, masked) against ``tracker`` over ``rounds`` rounds."""
    env, ratios = make_env(), []
    for k in range(rounds):
        observation, _ = env.reset(seed=seed + k)
        done = False
        while not done:
            action, _ = model.predict(observation, action_masks=env.unwrapped.action_masks(), deterministic=True)
            observation, _, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
        ratios.append(env.unwrapped.score_ratio())
    env.close()
    return sum(ratios) / len(ratios)


def main(argv: list[str] | None = None) -> MaskablePPO:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-rounds", type=int, default=3)
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    model = MaskablePPO("MultiInputPolicy", make_env(), n_steps=256, batch_size=64, seed=args.seed, verbose=0)
    before = score_ratio(model, args.eval_rounds)
    model.learn(total_timesteps=args.steps)
    after = score_ratio(model, args.eval_rounds)
    print(f"MaskablePPO, {model.num_timesteps} steps against tracker: per-robot score ratio over "
          f"{args.eval_rounds} greedy rounds {before:.3f} before, {after:.3f} after (0.5: an even fight)")  # fmt: skip
    if args.out:
        model.save(args.out)
    model.score_ratios = (before, after)  # type: ignore[attr-defined]
    return model


if __name__ == "__main__":
    main()
