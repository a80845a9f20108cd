"""Why MaskablePPO scores 0.10: does it fire, and where does it aim? (issue 18, item 3: the evidence)

    python docs/results/evaluation/maskable_ppo_probe.py > docs/results/evaluation/maskable_ppo_probe.txt

Plays the reference table's MaskablePPO (docs/results/evaluation/policies/maskable-ppo.npz, 30,000 steps
against tracker) for 10 rounds in ``TankDuel-v0`` (vector observation, full actions) against ``tracker`` and
counts: how often the mask allows a shot (the gun is cool), how often the policy takes it and at which power,
and how far its gun points from the enemy when it fires (the vector observation gives the gun's angle and
the enemy's bearing, each relative to the body, as two sin/cos pairs: the angle between them is not a
feature), and its bullet damage per round.
"""

import gymnasium as gym
import numpy as np

import aemadm_arena  # noqa: F401  (registers the env ids)
import aemadm_arena.agents as agents
from aemadm_arena.arena_spec import FIRE_POWERS, decode_full_action

POLICY = "docs/results/evaluation/policies/maskable-ppo.npz"
ROUNDS = 10


def main() -> None:
    agent = agents.load(POLICY)
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type="full", opponent="tracker")
    steps = could_fire = fired = 0
    powers: list[float] = []
    off: list[float] = []
    damage = []
    for seed in range(ROUNDS):
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            mask = np.asarray(obs["action_mask"]).reshape(-1, len(FIRE_POWERS))
            action = int(agent.act(obs))
            _, _, fire = decode_full_action(action)
            steps += 1
            could_fire += bool(mask[:, 1:].any())
            if fire:
                fired += 1
                powers.append(FIRE_POWERS[fire])
                o = obs["observation"]
                gun, bearing = np.arctan2(o[7], o[8]), np.arctan2(o[9], o[10])
                off.append(abs(float(np.degrees(np.angle(np.exp(1j * (gun - bearing)))))))
            obs, _, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
        damage.append(env.unwrapped.round_result().robots[0].bullet_damage)
    print(f"{ROUNDS} rounds, {steps} steps: the mask allowed a shot on {could_fire}, the policy fired on {fired}")
    print(f"fire powers used: {sorted(set(powers))}")
    print(
        f"gun off the enemy when firing: median {np.median(off):.1f} deg, quartiles "
        f"{np.percentile(off, 25):.1f}-{np.percentile(off, 75):.1f} deg"
    )
    print(f"bullet damage dealt per round: {np.mean(damage):.1f}")


if __name__ == "__main__":
    main()
