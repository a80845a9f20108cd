"""Why MaskablePPO scores 0.10: does it fire, and where does it aim? (issue 18, item 3: the evidence)

    python studies/maskable_ppo_probe.py > docs/results/evaluation/maskable_ppo_probe.txt
    python studies/maskable_ppo_probe.py docs/results/deep-fixes/maskable-ppo-aim.npz \
        > docs/results/deep-fixes/maskable_ppo_probe_aim.txt

The second probes a policy trained with the aim features (``aemadm-arena train maskable-ppo:features=aim
--env aemadm_arena/TankDuel-v0:obs_type=vector:action_type=full --opponent tracker --steps 90000 --seed 0``).

Plays the reference table's first MaskablePPO (docs/results/evaluation/policies-30k/maskable-ppo.npz, 30,000
steps against tracker, before d898213; the table's policies are retrained since) for 10 rounds in
``TankDuel-v0`` (vector observation, full actions) against ``tracker`` and counts: how often the mask allows a
shot (the gun is cool), how often the policy takes it and at which power, and how far its gun points from the
enemy when it fires (the vector observation gives the gun's angle and the enemy's bearing, each relative to
the body, as two sin/cos pairs: the angle between them is not a feature), and its bullet damage per round.

Then whether the action space could have aimed better: the full action turns the gun by Robocode's whole
gun turn rate (20 deg a tick) or not at all, and the body by its whole turn rate (10 - 0.75 |v| deg) or not
at all, and the gun rides on the body. For each shot it takes the gun's offset from the enemy one tick
before, the turn the policy chose and the drift it did not choose (the bearing's change from both robots'
motion: the offset's change less the chosen turns), and finds the smallest offset any of the 9 gun and body
turns would have left. The drift is taken as what it was, whatever the turn (a turn also changes where the
robot moves, slightly): an estimate. A shot hits only within about atan(18 / distance) of the enemy's centre
(a robot is 36 units wide), the "needed" column.
"""

import sys

import gymnasium as gym
import numpy as np

import aemadm_arena  # noqa: F401  (registers the env ids)
import aemadm_arena.agents as agents
from aemadm_arena.arena_spec import FIRE_POWERS, BodyAction, GunAction, decode_full_action
from aemadm_arena.envs.tank_arena.rules import Rules

POLICY = "docs/results/evaluation/policies-30k/maskable-ppo.npz"
ROUNDS = 10
RULES = Rules()
TURN = {BodyAction.TURN_CW: 1, BodyAction.TURN_CCW: -1, GunAction.TURN_CW: 1, GunAction.TURN_CCW: -1}


def wrap(degrees: float) -> float:
    return (degrees + 180.0) % 360.0 - 180.0


def offset(o: np.ndarray) -> float:
    """The gun's angle from the enemy, degrees (both are relative to the body in the observation)."""
    return wrap(float(np.degrees(np.arctan2(o[7], o[8]) - np.arctan2(o[9], o[10]))))


def turns(o: np.ndarray, body: BodyAction, gun: GunAction) -> float:
    """How far a tick's body and gun turn move the gun, degrees (the body turn rate slows with speed)."""
    body_rate = RULES.max_turn_rate_deg - RULES.turn_rate_slowdown_deg * abs(float(o[4]) * RULES.max_velocity)
    return TURN.get(body, 0) * body_rate + TURN.get(gun, 0) * RULES.gun_turn_rate_deg


def best_offset(before: np.ndarray, now: np.ndarray, chosen: tuple[BodyAction, GunAction]) -> float:
    """The smallest offset any of the 9 gun and body turns of the tick before would have left."""
    drift = wrap(offset(now) - offset(before) - turns(before, *chosen))
    options = [turns(before, b, g) for b in BodyAction for g in GunAction]
    return min(abs(wrap(offset(before) + turn + drift)) for turn in options)


def main() -> None:
    agent = agents.load(sys.argv[1] if len(sys.argv) > 1 else POLICY)
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type="full", opponent="tracker")
    steps = could_fire = fired = 0
    powers: list[float] = []
    off: list[float] = []
    best: list[float] = []
    needed: list[float] = []
    reachable: list[bool] = []
    damage = []
    for seed in range(ROUNDS):
        obs, _ = env.reset(seed=seed)
        done, before, chosen = False, None, None
        while not done:
            mask = np.asarray(obs["action_mask"]).reshape(-1, len(FIRE_POWERS))
            action = int(agent.act(obs))
            body, gun, fire = decode_full_action(action)
            steps += 1
            could_fire += bool(mask[:, 1:].any())
            o = obs["observation"]
            if fire:
                fired += 1
                powers.append(FIRE_POWERS[fire])
                off.append(abs(offset(o)))
                needed.append(float(np.degrees(np.arctan2(18.0, float(o[11]) * 1000.0))))
                if before is not None:  # not on a round's first step
                    best.append(best_offset(before, o, chosen))
                    reachable.append(best[-1] <= needed[-1])
            before, chosen = o, (body, gun)
            obs, _, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
        damage.append(env.unwrapped.round_result().robots[0].bullet_damage)
    print(f"{ROUNDS} rounds, {steps} steps: the mask allowed a shot on {could_fire}, the policy fired on {fired}")
    print(f"fire powers used: {sorted(set(powers))}")
    print(
        f"gun off the enemy when firing: median {np.median(off):.1f} deg, quartiles "
        f"{np.percentile(off, 25):.1f}-{np.percentile(off, 75):.1f} deg"
    )
    print(
        f"best offset the 9 turns of the tick before could have left: median {np.median(best):.1f} deg, quartiles "
        f"{np.percentile(best, 25):.1f}-{np.percentile(best, 75):.1f} deg"
    )
    print(
        f"needed to hit (atan(18 / distance)): median {np.median(needed):.1f} deg, quartiles "
        f"{np.percentile(needed, 25):.1f}-{np.percentile(needed, 75):.1f} deg"
    )
    print(f"shots where some turn would have put the gun within the needed angle: {np.mean(reachable):.0%}")
    print(f"bullet damage dealt per round: {np.mean(damage):.1f}")


if __name__ == "__main__":
    main()
