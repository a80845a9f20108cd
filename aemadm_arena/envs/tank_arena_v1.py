"""Tank arena v1: v0's Robocode rules, one observation for any team size and an aimable gun.

```python
from aemadm_arena.envs import tank_arena_v1
env = tank_arena_v1.parallel_env(team_sizes=(2, 2), obs_type="vector", action_type="full")
observations, infos = env.reset(seed=0)
```

| | |
|---|---|
| Import | `from aemadm_arena.envs import tank_arena_v1` |
| Actions | Discrete |
| Parallel API | Yes (native); AEC through `tank_arena_v1.env()` |
| Agents | `blue_0 ... blue_{a-1}, red_0 ... red_{b-1}` for `team_sizes=(a, b)` |
| Action shape | `Discrete(4)` (`"paper"`) or `Discrete(180)` (`"full"`) |
| Observation shape | `Discrete(320)` or `Box(189)`, for every team size; with `action_mask` for `"full"` |

## Description

Everything of :mod:`aemadm_arena.envs.tank_arena_v0` (rules, rewards, infos, ends, arguments) holds,
except for what follows.

## Observation Space

`obs_type="vector"`: the robot's own fields (`OWN_FIELDS`, as v0), then one block of `OTHER_FIELDS_V1`
for each of the 15 other robots an 8 v 8 arena can hold: every other robot of the arena, allies and
enemies, the living nearest first (ties by index), then the dead by index; the slots past the arena's
robots are zeros (`present` 0). A block says whether it is an enemy, whether it lives, the bearing from
the body and from the gun (`sin_gun_bearing` 0 and `cos_gun_bearing` 1 is on target), the distance over
the diagonal, its heading relative to ours, its speed and energy. A dead robot's block keeps `present` and
`enemy`, all else 0. One shape for 1 v 1, 1 v 2, 1 v 4 and 2 v 2: one network plays them all; the deep
agents' `features="robot-set"` reads the blocks with one shared encoder pooled over the present robots, so
their order does not matter (`train ppo:features=robot-set --env aemadm_arena/TankDuel-v1:obs_type=vector`).
The paper's `Discrete(320)` is v0's.

## Action Space

`action_type="full"`: `Discrete(180)`, the flat index of (body, gun turn, fire) =
`(body * 9 + gun_turn) * 4 + fire` (`arena_spec.encode_full_action_v1`): the body as v0's, the gun turned by
one of `GUN_TURNS_DEG_V1` = -20, -8, -3, -1, 0, 1, 3, 8, 20 degrees this step (v0: all 20 degrees or none,
where a hit needs the gun within about 8), and fire power 0 (none), 1, 2 or 3, masked while the gun is
hot. `action_type="paper"`: v0's, with its shared gunner.

## Holding fire

`hold_fire=[agents]` (or `env.set_hold_fire(agents)`): the shared gunner never aims or fires for these
robots. `TankDuel-v1` holds fire for an opponent that does not shoot: `sitting-duck` never fires in v1.

## Version History

- v1: the observation for any team size, the aimable gun, `hold_fire`. v0 is unchanged.
"""

from __future__ import annotations

from typing import Any

from pettingzoo.utils import conversions, wrappers

from aemadm_arena.envs.tank_arena.env_v1 import TankArenaEnvV1
from aemadm_arena.envs.tank_arena_v0 import CheckedActions

__all__ = ["env", "parallel_env", "raw_env"]

raw_env = TankArenaEnvV1


def parallel_env(**kwargs: Any) -> TankArenaEnvV1:
    """The native PettingZoo ``ParallelEnv``."""
    return TankArenaEnvV1(**kwargs)


def env(**kwargs: Any) -> Any:
    """The AEC form: PettingZoo's own conversion, then an action check and its order-enforcing wrapper."""
    return wrappers.OrderEnforcingWrapper(CheckedActions(conversions.parallel_to_aec(TankArenaEnvV1(**kwargs))))
