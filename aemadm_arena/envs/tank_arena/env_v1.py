"""The tank arena v1: v0's rules and world, one vector observation for any team size, an aimable gun, and
robots that hold fire. Its docs page is :mod:`aemadm_arena.envs.tank_arena_v1`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from aemadm_arena import arena_spec as spec
from aemadm_arena.envs.tank_arena import spaces as arena_spaces
from aemadm_arena.envs.tank_arena.env import _BODY_COMMANDS, MaskedDiscrete, TankArenaEnv
from aemadm_arena.envs.tank_arena.world import Robot
from aemadm_arena.errors import ArgumentValueError

__all__ = ["TankArenaEnvV1"]

_GUN_TURNS = tuple(math.radians(d) for d in spec.GUN_TURNS_DEG_V1)
_N_OTHER = len(spec.OTHER_FIELDS_V1)


class TankArenaEnvV1(TankArenaEnv):
    """v0 with the v1 observation and actions (see :mod:`aemadm_arena.envs.tank_arena_v1`)."""

    metadata: ClassVar[dict[str, Any]] = {**TankArenaEnv.metadata, "name": "tank_arena_v1"}

    def __init__(self, *args: Any, hold_fire: Sequence[str] = (), **kwargs: Any) -> None:
        self.hold_fire: frozenset[str] = frozenset()
        super().__init__(*args, **kwargs)
        self._vector_size = spec.vector_size_v1()
        self.set_hold_fire(hold_fire)

    def set_hold_fire(self, agents: Sequence[str]) -> None:
        """The robots the shared gunner of ``paper`` actions never aims or fires for (a ``sitting-duck``); a
        robot with ``full`` actions aims and fires itself, so this changes nothing for it."""
        if isinstance(agents, str):
            raise ArgumentValueError(f"hold_fire must be a list of agent names; got the string {agents!r}")
        unknown = sorted(set(agents) - set(self.possible_agents))
        if unknown:
            raise ArgumentValueError(f"hold_fire names unknown agents {unknown}; the agents are {self.possible_agents}")
        self.hold_fire = frozenset(agents)
        self._holding = [a in self.hold_fire for a in self.possible_agents]

    # -- spaces ---------------------------------------------------------------------------------
    def _build_observation_space(self, index: int) -> spaces.Space[Any]:
        team = self._team_of[index]
        return arena_spaces.observation_space(self.options, team, self.rules, self.action_ticks, version=1)

    def _build_action_space(self, agent: str) -> spaces.Space[Any]:
        if self._paper_act[self._index[agent]]:
            return spaces.Discrete(len(spec.PaperAction))
        return MaskedDiscrete(spec.N_FULL_ACTIONS_V1, lambda: self._current_mask(agent))

    def _mask(self, robot: Robot) -> np.ndarray:
        mask = np.ones(spec.N_FULL_ACTIONS_V1, dtype=bool)
        if not robot.alive and self._keep_dead:
            mask[1:] = False
        elif robot.gun_heat > 0 or robot.energy == 0 or not robot.alive:
            mask.reshape(-1, len(spec.FIRE_POWERS))[:, 1:] = False
        return mask

    # -- actions --------------------------------------------------------------------------------
    def _command(self, robot: Robot, action: int) -> None:
        if self._paper_act[robot.index]:
            body = action + 1
        else:
            rest, fire = divmod(action, len(spec.FIRE_POWERS))
            body, gun = divmod(rest, len(_GUN_TURNS))
            robot.gun_turn_remaining = _GUN_TURNS[gun]
            robot.fire_request = spec.FIRE_POWERS[fire]
        move = _BODY_COMMANDS[body]
        if move is not None:
            robot.distance_remaining, robot.turn_remaining = move

    def _run_gunners(self) -> None:
        """v0's gunner, for the ``paper``-action robots that do not hold fire (a held one's gun stays still)."""
        if not self.hold_fire:
            super()._run_gunners()
            return
        assert self.world is not None
        served = self._paper_act
        for robot in self.world.robots:
            if self._holding[robot.index] and served[robot.index]:
                robot.gun_turn_remaining = robot.fire_request = 0.0
        self._paper_act = [p and not h for p, h in zip(served, self._holding, strict=True)]
        try:
            super()._run_gunners()
        finally:
            self._paper_act = served

    # -- observations ---------------------------------------------------------------------------
    def _observe_vector(self, index: int) -> np.ndarray:
        assert self.world is not None
        rules, robots = self.rules, self.world.robots
        me = robots[index]
        values = self._robot_features(me, me.gun_heading - me.heading)
        others = [r for r in robots if r.index != index]
        distance = {r.index: math.hypot(r.x - me.x, r.y - me.y) for r in others}
        ordered = sorted((r for r in others if r.alive), key=lambda r: (distance[r.index], r.index))
        ordered += [r for r in others if not r.alive]
        for other in ordered:
            dx, dy = other.x - me.x, other.y - me.y
            bearing = math.atan2(dx, dy) - me.heading
            gun_bearing = math.atan2(dx, dy) - me.gun_heading
            relative = other.heading - me.heading
            enemy = float(self._team_of[other.index] != self._team_of[index])
            if not other.alive:
                values += [1.0, enemy] + [0.0] * (_N_OTHER - 2)
                continue
            values += [
                1.0, enemy, 1.0,
                math.sin(bearing), math.cos(bearing), math.sin(gun_bearing), math.cos(gun_bearing),
                distance[other.index] / self._diagonal,
                math.sin(relative), math.cos(relative),
                other.velocity / rules.max_velocity, other.energy / rules.initial_energy,
            ]  # fmt: skip
        values += [0.0] * (_N_OTHER * (spec.MAX_OTHERS_V1 - len(others)))
        return np.array(values, dtype=np.float32)
