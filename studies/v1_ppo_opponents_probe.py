"""Why PPO v1 beats ``tracker`` but loses to ``walls`` (issue 38 item 3: where a baseline cannot beat walls, show why)

    python studies/v1_ppo_opponents_probe.py > docs/results/evaluation-v1/ppo_opponents_probe.md
    python studies/v1_ppo_opponents_probe.py docs/results/evaluation-v1/policies/maskable-ppo.npz \
        > docs/results/evaluation-v1/maskable_ppo_opponents_probe.md

Another v1 policy of the table (its file as the argument) is probed the same way and named by its algorithm.

Plays the arena-v1 table's PPO policy (docs/results/evaluation-v1/policies/ppo.npz: training seed 3 of 10, 4M
steps against ``tracker``, the median seed) in ``TankDuel-v1`` (PPO: vector observation, full actions; rounds of
1,000 env steps as the suite's protocol) against ``tracker``, ``walls`` and ``spinner``, 100 rounds each (seeds
0-99), each bot two ways: with full actions, aiming its own gun (as PPO trained against ``tracker``), and with
the paper's actions, whose shared gunner aims and fires for it (as the arena-v1 suite plays every bot: a bot
needs no type, so it gets the suite's default, paper). It counts per round: the Robocode score of each side by
category, the shots PPO fires and the ones that hit, the hits it takes, the distance between the robots, and
how the round ends. A probe of one policy (the table's), not a claim over training seeds: it says where the
points go.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import aemadm_arena  # noqa: F401  (registers the env ids)
import aemadm_arena.agents as agents
from aemadm_arena.arena_spec import FIRE_POWERS

POLICY = "docs/results/evaluation-v1/policies/ppo.npz"
LABELS = {"ppo": "PPO", "maskable-ppo": "MaskablePPO", "dqn": "DQN", "ippo": "IPPO", "mappo": "MAPPO"}
#: (bot, its action type): full (it aims its own gun) or paper (the shared gunner aims and fires for it)
OPPONENTS = (("tracker", "full"), ("tracker", "paper"), ("walls", "full"), ("walls", "paper"), ("spinner", "full"),
             ("spinner", "paper"))  # fmt: skip
ROUNDS = 100
CATEGORIES = ("survival", "last_survivor", "bullet_damage", "bullet_kill", "ram_damage", "ram_kill")


def play(agent: agents.Agent, opponent: str, action_type: str) -> dict[str, list[float]]:
    obs_type = "vector" if action_type == "full" else ("vector", "paper")
    env = gym.make("aemadm_arena/TankDuel-v1", obs_type=obs_type, action_type=("full", action_type),
                   opponent=opponent, max_cycles=1000)  # fmt: skip
    arena = env.unwrapped.arena
    out: dict[str, list[float]] = {}
    for seed in range(ROUNDS):
        obs, info = env.reset(seed=seed)
        fired = hits = hit_by = steps = 0
        distances = []
        done = False
        while not done:
            action = int(agent.act(obs))
            if action % len(FIRE_POWERS) and obs["action_mask"][action]:  # a shot the gun could take
                fired += 1
            obs, _, terminated, truncated, info = env.step(action)
            hits += int(info["events"]["hits"])
            hit_by += int(info["events"]["hit_by"])
            me, enemy = arena.world.robots[0], arena.world.robots[1]
            distances.append(math.hypot(me.x - enemy.x, me.y - enemy.y))
            steps += 1
            done = terminated or truncated
        result = arena.round_result()
        ppo, bot = result.robots[0], result.robots[1]
        row = {
            "ppo_total": ppo.total,
            "bot_total": bot.total,
            **{f"ppo_{c}": getattr(ppo, c) for c in CATEGORIES},
            **{f"bot_{c}": getattr(bot, c) for c in CATEGORIES},
            "fired": fired,
            "hits": hits,
            "hit_by": hit_by,
            "distance": float(np.mean(distances)),
            "steps": steps,
            "won": float(result.winner == "blue"),
            "lost": float(result.winner == "red"),
        }
        for key, value in row.items():
            out.setdefault(key, []).append(float(value))
    env.close()
    return out


def main() -> None:
    policy = sys.argv[1] if len(sys.argv) > 1 else POLICY
    agent = agents.load(policy)
    name = LABELS.get(Path(policy).stem, Path(policy).stem)  # the table names a policy file by its algorithm
    played = {f"{bot} ({kind})": play(agent, bot, kind) for bot, kind in OPPONENTS}
    mean = {o: {k: float(np.mean(v)) for k, v in rows.items()} for o, rows in played.items()}
    print(f"## {name} v1 against tracker, walls and spinner: where the points go\n")
    argument = "" if policy == POLICY else f" {policy}"
    print(
        f"Made by `python studies/v1_ppo_opponents_probe.py{argument}` ({policy}, {ROUNDS} rounds per opponent, "
        f"seeds 0-{ROUNDS - 1}, TankDuel-v1, vector observation, full actions, max_cycles 1000). Means per round.\n"
    )
    print(
        f"Each bot with full actions (it aims its own gun, as {name} trained against tracker) and with paper "
        "actions (the shared gunner aims and fires for it, as the arena-v1 suite plays it).\n"
    )
    print("| | " + " | ".join(played) + " |")
    print("|---|" + "---|" * len(played))
    rows = [
        (f"score ratio ({name} / both)", lambda m: m["ppo_total"] / (m["ppo_total"] + m["bot_total"]), "{:.3f}"),
        ("rounds won / lost", lambda m: f"{m['won']:.2f} / {m['lost']:.2f}", "{}"),
        ("env steps a round", lambda m: m["steps"], "{:.0f}"),
        (f"{name}'s score", lambda m: m["ppo_total"], "{:.1f}"),
        ("the bot's score", lambda m: m["bot_total"], "{:.1f}"),
        *[(f"{name}: {c.replace('_', ' ')}", lambda m, c=c: m[f"ppo_{c}"], "{:.1f}") for c in CATEGORIES],
        *[(f"bot: {c.replace('_', ' ')}", lambda m, c=c: m[f"bot_{c}"], "{:.1f}") for c in CATEGORIES],
        (f"shots {name} fires", lambda m: m["fired"], "{:.1f}"),
        ("its hits", lambda m: m["hits"], "{:.1f}"),
        ("its hit rate", lambda m: m["hits"] / max(m["fired"], 1e-9), "{:.3f}"),
        ("hits it takes", lambda m: m["hit_by"], "{:.1f}"),
        ("mean distance between the robots (px)", lambda m: m["distance"], "{:.0f}"),
    ]
    for name, value, fmt in rows:
        print(f"| {name} | " + " | ".join(fmt.format(value(mean[o])) for o in played) + " |")


if __name__ == "__main__":
    main()
