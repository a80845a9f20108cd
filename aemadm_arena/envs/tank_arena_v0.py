"""Tank arena: Robocode's rules on a pymunk arena, as a PettingZoo parallel env.

```python
from aemadm_arena.envs import tank_arena_v0
env = tank_arena_v0.parallel_env(team_sizes=(1, 4), formation="wedge", render_mode="rgb_array")
observations, infos = env.reset(seed=42)
while env.agents:
    actions = {agent: env.action_space(agent).sample() for agent in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
```

| | |
|---|---|
| Import | `from aemadm_arena.envs import tank_arena_v0` |
| Actions | Discrete |
| Parallel API | Yes (native); AEC through `tank_arena_v0.env()` |
| Manual control | No |
| Agents | `blue_0 ... blue_{a-1}, red_0 ... red_{b-1}` for `team_sizes=(a, b)` |
| Action shape | `Discrete(4)` (`"paper"`) or `Discrete(60)` (`"full"`) |
| Observation shape | `Discrete(320)` (`"paper"`) or `Box(9 + 8 max(a, b))` (`"vector"`); a `Dict` with `action_mask` for `"full"` actions |
| State shape | `Box(10 n_robots)`, bounded |

## Description

The robot-confrontation experiments of Hu & Xu (2020) ran on Robocode. This env keeps Robocode's rules
(robo-code/robocode `Rules.java`, `RobotPeer.java`, `BulletPeer.java`, `Battle.java`,
`RobotStatistics.java`; all numbers in `aemadm_arena.envs.tank_arena.Rules`): an 800 x 600 arena; 36 x 36
robots whose box never rotates; energy 100; speed up to 8 px/turn, accelerating by 1 and braking by 2;
the body turns `10 - 0.75 |v|` degrees a turn, the gun 20; bullets of power 0.1 to 3 fly at `20 - 3p`
px/turn, deal `4p + 2 max(0, p - 1)` damage and give the shooter `3p` energy back; firing heats the gun by
`1 + p / 5`, which cools by 0.1 a turn, and the gun starts at heat 3; a ram costs both robots 0.6; hitting
a wall costs `max(|v| / 2 - 1, 0)`; a robot at energy 0 is disabled and dies on the next damage; after
450 turns in which less than 10 energy was lost in total, every robot is drained 0.1 a turn.

One turn follows `Battle.runTurn`: robots fire the shots they queued, bullets move and hit (walls,
robots, other bullets), robots in a seeded random order cool their gun, turn, move, hit walls and hit
robots (only the robot moving towards the other is at fault: it stops, and scores the ram), then deaths
are scored. Geometry is pymunk (kinematic bodies, a segment query along each bullet's path so nothing
tunnels, a shape query per moving robot); the kinematics are Robocode's, computed exactly; the gun turns
with the body, as in Robocode. One documented deviation: a bullet hits the *nearest* robot along its path
(Robocode: the first in a random order).

One env step lasts `action_ticks` turns (default 1). Blue starts in the left third of the arena and red in
the right third, each team in `formation` around a seeded centre, facing the other side.

## Agents

Blue is the learner's side, red the opponents'. Teammates do not hurt each other unless
`friendly_fire=True` (Robocode's own behaviour: team damage without score); they always block each other.
Robocode's team leaders and droids are not modelled: every robot is a plain `AdvancedRobot`.

## Action Space

`action_type="paper"`: `Discrete(4)`, the paper's movements, each a Robocode command that replaces the
robot's current one: 0 forward (`setAhead(100)`), 1 backward (`setBack(100)`), 2 turn clockwise
(`setTurnRight(30)` and stop moving), 3 turn anticlockwise. A scripted gunner shared by every robot turns
the gun towards the nearest live enemy every turn and fires when the gun is cool and on target (within
the angle the target's half width subtends), with power 3 under 200 px, 2 under 400 px, else 1.

`action_type="full"`: `Discrete(60)`, the flat index of (body, gun, fire) =
`(body * 3 + gun) * 4 + fire` with body 0 none, 1 forward, 2 backward, 3 turn clockwise, 4 turn
anticlockwise; gun 0 hold, 1 turn clockwise 20 degrees, 2 anticlockwise; fire 0 none, 1-3 the power. The
observation is then `{"observation": ..., "action_mask": int8[60]}` (PettingZoo's placement); firing
actions are masked out while the gun is hot or energy is 0. The same mask is in `infos[agent]["action_mask"]`
and `env.action_mask(agent)` (and `action_masks()` on `TankDuel-v0`, sb3-contrib's convention), so every
library finds it where it looks. Some refuse it in one of those places (AgileRL refuses an `action_mask`
key in the observation; TorchRL's `PettingZooWrapper` fails when it is in both): `action_mask_in="infos"`
keeps the observation plain (no `Dict`) and the mask in the infos, `"observation"` keeps it out of the
infos. `aemadm_arena.arena_spec` encodes and decodes.

## Observation Space

`obs_type="paper"`: `Discrete(320)`, `(heading_bin * 4 + bearing_bin) * 20 + distance_bin`: the absolute
heading in 4 bins centred on north, east, south, west; the bearing of the nearest live enemy relative to
the body in 4 bins centred on ahead, right, behind, left; its distance in 20 bins of 50 px.

`obs_type="vector"`: float32, own `x, y` (scaled to [-1, 1]), `sin, cos` of the heading, velocity / 8,
energy / 100, gun heat / 3, `sin, cos` of the gun relative to the body; then for each enemy (fixed order)
`sin, cos` of its bearing relative to the body, distance / the arena's diagonal (1000 px), `sin, cos` of its heading relative to
ours, velocity / 8, energy / 100 and an alive flag. There are `max(a, b)` enemy slots for every agent, so
all agents share one shape; dead and absent enemies are all zeros. Every bound is finite: energy is at
most `(100 + 2 p_max (1 + T 0.1 / 1.6)) / 100` for a round of `T = max_cycles x action_ticks` turns (only a
hit gives energy back, and the gun cools between shots).

`state()`: for every robot `x, y, sin, cos` of heading, velocity, energy, gun heat, `sin, cos` of the
gun, alive.

## Rewards

The agent's Robocode score gained during the step (`RobotStatistics`): bullet damage dealt, 20% of the
damage its team dealt to a robot it kills by bullet, 1.2 per ram it is at fault for, 30% ram-kill bonus,
50 for each enemy that dies while it lives, and 10 per enemy for each survivor of the winning team.
Rewards stop when a robot dies, in its dying step, in both `dead_agents` modes (so both give the same
return for the same play): a bullet it fired before dying still adds to its Robocode score when it lands
(`infos[agent]["score"]` and `env.round_result()`, as Robocode credits it), but not to its rewards.

`infos[agent]` holds `reward_components`, the paper's sub-task rewards for the step:
`{"attack": +3 per hit on an enemy, -3 per hit taken, "evade": -3 per hit taken, "avoid_collision": -2
per collision with an enemy}`; and `energy`, `score` (this round's total), `alive`, `disabled`, `masked_action`, the
step's `events` (`hits`, `hit_by`, `rams`, `rammed_by`, `deaths`, as counts; as lists of agent names with
`event_names=True`) and, for `"full"` actions, `action_mask`. Every value keeps its keys, types and shapes
from step to step (replay buffers such as Tianshou's need that).

## Termination and Truncation

An agent terminates when it dies; every agent terminates when at most one team has living robots (the
round is over). All agents are truncated after `max_cycles` steps. Agents that are done leave
`env.agents` (`dead_agents="remove"`, PettingZoo's convention). With `dead_agents="keep"` a dead robot stays
in `env.agents` until the round ends, with an all-zero observation of the right shape and dtype (its mask
allows only action 0, "do nothing"), reward 0 and `terminated` False until the round is over; its actions
are ignored (SuperSuit's vector-env conversion needs a fixed agent set). actions passed for them (or for agents that died this cycle) are ignored, as PettingZoo's
AEC conversion expects. An action for an unknown agent, a missing action for a live agent, an action out
of the space or masked out raise `ValueError` naming the agent; every action is checked before any is
applied. With `masked_actions="hold_fire"` (for learners that ignore masks, such as SB3's PPO) a masked
action is carried out without its shot and `infos[agent]["masked_action"]` is True. `action_space(agent)`'s
`sample()` draws among the actions allowed now. A disabled robot's actions are accepted and have no effect.

## Arguments

`tank_arena_v0.parallel_env(team_sizes=(1, 1), formation="line", obs_type="paper", action_type="paper",
friendly_fire=False, max_cycles=2000, action_ticks=1, rules=RULES, render_mode=None, masked_actions="raise",
dead_agents="remove", event_names=False, action_mask_in="both", flat_infos=False)`

- `team_sizes`: `(blue, red)`, each 1 to 8; the paper uses (1, 1), (1, 2) and (1, 4).
- `formation`: `"line"`, `"column"`, `"wedge"`, `"box"` or `"random"` (seeded jitter around the box).
- `obs_type`, `action_type`: see above; one type for both teams, or a `(blue, red)` pair such as
  `obs_type=("vector", "paper")` so a deep policy (blue) meets a tabular one (red). The scripted gunner
  serves the robots with `"paper"` actions only.
- `friendly_fire`: whether teammates' bullets and rams hurt each other.
- `max_cycles`: env steps before truncation (>= 1).
- `action_ticks`: Robocode turns per env step (>= 1).
- `rules`: a `Rules` instance, to change the game's numbers.
- `render_mode`: `None`, `"rgb_array"` (headless) or `"human"` (a pygame window at `render_fps`).
- `masked_actions`: `"raise"` (default) or `"hold_fire"`, what a masked `"full"` action does.
- `dead_agents`: `"remove"` (default) or `"keep"`, whether a dead robot leaves `env.agents` at once.
- `event_names`: `False` (default: `infos[agent]["events"]` holds counts) or `True` (lists of agent names).
- `action_mask_in`: `"both"` (default), `"observation"` or `"infos"`: where a `"full"`-action robot's mask
  goes (`env.action_mask(agent)` has it in every case).
- `flat_infos`: `False` (default) or `True`: infos without nested dicts, for clients that turn every info
  value into a tensor (TorchRL): `reward_attack`, `reward_evade`, `reward_avoid_collision`, `energy`,
  `score`, `alive`, `disabled`, `masked_action`, `events_hits`, `events_hit_by`, `events_rams`,
  `events_rammed_by`, `events_deaths` (and `action_mask`). MADM learners read `reward_components`, so they
  need the nested infos.

## Batched arenas

`BatchedTankArena(num_envs, options)` (`aemadm_arena.envs.tank_arena.batched`) steps N arenas of one set of
options in one call, compiled array code (numba) in place of pymunk, with this env's API in arrays of
shape `(N, ...)` per agent (as VMAS keeps them), autoreset on the next step, and `state()` for centralized
critics. `gymnasium.make_vec("aemadm_arena/TankDuel-v0", num_envs=N)` is the batched TankDuel, and
`aemadm_arena.training.vec_env.sb3_vec_env` its SB3 `VecEnv`; `aemadm-arena train ppo --num-envs N` trains
on it.

Arena `i` of a batch reset with `seed=s` is this env reset with `seed=s + i` (Gymnasium's
`SyncVectorEnv` seeding), and every step gives the same observations, rewards, terminations,
truncations, scores and events for the same actions, bit for bit: no float tolerance (0.0). The compiled
code follows this env's order of operations, CPython's `math.hypot`, Python's `min`, `max`, `%` and `//`,
and numpy's PCG64 draws. Checked: `benchmarks/check_batched.py` over 10,001 rounds of every team size,
formation and type, no mismatch (`docs/benchmarks/batched_check_10k.json`), and a sample in CI. One deliberate difference: when a moving robot is
at fault against two robots in the same tick, the batch rams the lower-indexed one; this env rams the
first pymunk's spatial tree returns (an order with no rule behind it). The round then goes on
differently. The check detects that case on this env's side and counts it apart.

## Version History

- v0: initial version. Later, without changing any trajectory: `dead_agents`, `event_names`,
  `action_mask(agent)`, `infos[agent]["action_mask"]`, `action_mask_in`, `flat_infos`, event counts in infos, finite observation and state
  bounds, a `(blue, red)` pair of observation or action types. Two rules fixes change trajectories only where a float lands exactly on an edge: a bullet whose
  move ends on (or slides along) a robot's edge hits it, and the overdrive stop uses Robocode's `isNear`
  (1e-5). Columns of 6 or more robots (too deep for a third of the arena) start a robot's width clear
  of the middle, where their heads touched; no other start moves. Bullet-bullet collisions are
  Robocode's engine's again (no distance pre-filter: nearly collinear bullets far apart can meet in its
  floating point), which moves trajectories where such a pair occurs. Documented, unchanged: the shared
  scripted gunner serves every robot with `"paper"` actions, scripted bots included, so a
  `sitting-duck` fires with paper actions (its name says how it moves); with `"full"` actions it holds
  fire. With `dead_agents="keep"`, a dead robot's reward is 0 even when a bullet it fired lands after its
  death (it was paid that damage before), so both modes give the same return; `"remove"` trajectories are
  unchanged.
"""

from __future__ import annotations

from typing import Any

from pettingzoo.utils import conversions, wrappers
from pettingzoo.utils.wrappers import BaseWrapper

from aemadm_arena.envs.tank_arena.env import TankArenaEnv
from aemadm_arena.errors import ArgumentValueError

__all__ = ["env", "parallel_env", "raw_env"]

raw_env = TankArenaEnv


def parallel_env(**kwargs: Any) -> TankArenaEnv:
    """The native PettingZoo ``ParallelEnv``."""
    return TankArenaEnv(**kwargs)


class CheckedActions(BaseWrapper):
    """Rejects an action outside the acting agent's space at once, naming the agent and the value (PettingZoo's
    ``AssertOutOfBoundsWrapper`` raises a bare ``AssertionError``)."""

    def step(self, action: Any) -> None:
        agent = self.agent_selection
        done = self.terminations.get(agent, False) or self.truncations.get(agent, False)
        if not done and not self.action_space(agent).contains(action):
            raise ArgumentValueError(f"action for {agent!r} must be in {self.action_space(agent)}; got {action!r}")
        super().step(action)


def env(**kwargs: Any) -> Any:
    """The AEC form: PettingZoo's own conversion, then an action check and its order-enforcing wrapper."""
    aec = CheckedActions(conversions.parallel_to_aec(TankArenaEnv(**kwargs)))
    return wrappers.OrderEnforcingWrapper(aec)
