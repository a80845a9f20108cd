"""TorchRL's ``PettingZooWrapper`` on the tank arena: REINFORCE for blue against a random red, a few iterations.

    python examples/torchrl_arena.py [--iterations 20] [--steps 400]

TorchRL turns every info value into a tensor, so the arena runs with ``flat_infos=True`` (no nested
dicts) and ``action_mask_in="infos"`` (TorchRL's wrapper fails when the mask is in the observation too).
Both robots are in one TensorDict: blue samples from a small masked-softmax policy that learns, red picks
uniformly among its allowed actions. Each iteration collects ``--steps`` env steps and takes one
REINFORCE step on blue's discounted returns. The recipe prints blue's score ratio against red (Eq 28,
per robot) on fixed evaluation rounds before and after training; a few iterations are a smoke run, not a
trained policy.
"""

from __future__ import annotations

import argparse
import warnings

import torch
from tensordict import TensorDict
from torch import nn
from torchrl.envs.libs.pettingzoo import PettingZooWrapper

from aemadm_arena.envs import tank_arena_v0

KWARGS = {"obs_type": "vector", "action_type": "full", "action_mask_in": "infos", "flat_infos": True}


def make_env(max_cycles: int) -> PettingZooWrapper:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # TorchRL's "tested with PettingZoo 1.24.3" note
        env = tank_arena_v0.parallel_env(max_cycles=max_cycles, **KWARGS)
        return PettingZooWrapper(env=env, use_mask=True, categorical_actions=True, done_on_any=False)


class Players(nn.Module):
    """Blue's policy (a masked softmax over 60 actions) and red's uniform choice among its allowed ones."""

    def __init__(self, n_observations: int, n_actions: int, seed: int) -> None:
        super().__init__()
        torch.manual_seed(seed)
        self.blue = nn.Sequential(nn.Linear(n_observations, 64), nn.Tanh(), nn.Linear(64, n_actions))
        self.generator = torch.Generator().manual_seed(seed)

    def forward(self, td: TensorDict, greedy: bool = False) -> TensorDict:
        logits = self.blue(td["blue", "observation"]).masked_fill(~td["blue", "action_mask"], -1e9)
        dist = torch.distributions.Categorical(logits=logits)
        td["blue", "action"] = logits.argmax(-1) if greedy else dist.sample()
        td["blue", "log_prob"] = dist.log_prob(td["blue", "action"])
        red = td["red", "action_mask"].float()
        td["red", "action"] = torch.multinomial(red.reshape(-1, red.shape[-1]), 1, generator=self.generator).reshape(
            red.shape[:-1]
        )
        return td


def score_ratio(env: PettingZooWrapper, players: Players, rounds: int, seed: int) -> tuple[float, float]:
    """Blue's Robocode score over both robots' scores, summed over ``rounds`` greedy rounds (0.5 where nobody
    scored), and blue's mean score per round."""
    blue = red = 0.0
    with torch.no_grad():
        for k in range(rounds):
            env.set_seed(seed + k)
            rollout = env.rollout(10_000, policy=lambda td: players(td, greedy=True), break_when_any_done=True)
            blue += float(rollout["next", "blue", "reward"].sum())
            red += float(rollout["next", "red", "reward"].sum())
    return (blue / (blue + red) if blue + red > 0 else 0.5), blue / rounds


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--steps", type=int, default=400, help="env steps collected per iteration")
    parser.add_argument("--max-cycles", type=int, default=400)
    parser.add_argument("--eval-rounds", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    env = make_env(args.max_cycles)
    n_obs = env.observation_spec["blue", "observation"].shape[-1]
    players = Players(n_obs, 60, args.seed)
    optimizer = torch.optim.Adam(players.blue.parameters(), lr=3e-3)
    before = score_ratio(env, players, args.eval_rounds, seed=10_000)
    rounds = 0
    for _ in range(args.iterations):
        log_probs, returns = [], []
        collected = 0
        while collected < args.steps:  # whole rounds (TorchRL resets the arena between them)
            env.set_seed(args.seed + rounds)
            rollout = env.rollout(args.steps - collected, policy=lambda td: players(td), break_when_any_done=True)
            rounds, collected = rounds + 1, collected + rollout.shape[0]
            rewards = rollout["next", "blue", "reward"].reshape(-1)
            running, discounted = 0.0, torch.zeros_like(rewards)
            for t in reversed(range(rewards.shape[0])):
                running = float(rewards[t]) + 0.99 * running
                discounted[t] = running
            log_probs.append(rollout["blue", "log_prob"].reshape(-1))
            returns.append(discounted)
        ret = torch.cat(returns)
        advantages = (ret - ret.mean()) / (ret.std() + 1e-8)
        loss = -(torch.cat(log_probs) * advantages).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    after = score_ratio(env, players, args.eval_rounds, seed=10_000)
    steps = args.iterations * args.steps
    print(f"TorchRL REINFORCE, blue against a random red, {steps} env steps ({args.iterations} iterations):")
    print(f"  over {args.eval_rounds} greedy rounds, blue's score ratio {before[0]:.3f} before, {after[0]:.3f} after;"
          f" its score per round {before[1]:.1f} before, {after[1]:.1f} after")  # fmt: skip
    env.close()
    return {"ratio_before": before[0], "ratio_after": after[0], "score_before": before[1], "score_after": after[1],
            "steps": float(steps)}  # fmt: skip


if __name__ == "__main__":
    main()
