"""Scripted tank bots after Robocode's sample robots, usable in any slot and with either action type.

They read the tank arena's observations through :mod:`aemadm_arena.arena_spec` (never the env itself):
with ``obs_type="vector"`` they see exact bearings, distances and their own pose; with the paper's
``Discrete(320)`` they see only the bins and steer by them. With ``action_type="paper"`` they choose the
movement and the env's shared gunner shoots for them (for every robot: ``sitting-duck`` included); with
``"full"`` they also aim (when the observation gives the gun's angle) and fire through the action mask.

=============== ==========================================================================================
name            behaviour
=============== ==========================================================================================
sitting-duck    never moves (with paper actions, which have no "stay", it turns back and forth in place);
                never aims or fires itself: with paper actions the env's shared gunner fires for it, as for
                every robot (a stationary turret), with full actions it holds fire (a target that never
                shoots back)
spinner         drives in circles (SpinBot)
walls           drives along the walls (Walls); with paper observations, a square path by step counts
tracker         turns to the nearest enemy, keeps 100-150 px away (Tracker)
rammer          turns to the nearest enemy and drives into it (RamFire)
=============== ==========================================================================================
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, BinaryIO, ClassVar

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from aemadm_arena import arena_spec as spec
from aemadm_arena.agents.base import Seeded, save_agent
from aemadm_arena.errors import ArgumentTypeError

__all__ = ["BOTS", "ScriptedBot"]

Body = spec.BodyAction
_QUARTER = math.pi / 2
_WALL_MARGIN = 60.0  # px: Walls turns when the wall ahead is this close
_ARENA = (800.0, 600.0)  # the arena the vector observation's x, y are scaled by (Rules' defaults)


@dataclass(frozen=True)
class View:
    """What a bot knows this step, from either observation type."""

    heading: float  # absolute (exact, or the bin's centre)
    bearing: float  # nearest live enemy, relative to the body (exact, or the bin's centre)
    distance: float  # px (exact, or the bin's centre)
    position: tuple[float, float] | None  # px, vector observations only
    gun: float | None  # gun relative to the body, vector observations only


def _view(observation: Any) -> View:
    if isinstance(observation, dict):
        observation = observation["observation"]
    array = np.asarray(observation)
    if array.ndim == 0:
        h_bin, b_bin, d_bin = spec.decode_paper_observation(int(array))
        return View(h_bin * _QUARTER, b_bin * _QUARTER, (d_bin + 0.5) * spec.DISTANCE_BIN_WIDTH, None, None)
    own = dict(zip(spec.OWN_FIELDS, array[: len(spec.OWN_FIELDS)].tolist(), strict=True))
    heading = math.atan2(own["sin_heading"], own["cos_heading"])
    if array.shape == (spec.vector_size_v1(),):
        return _view_v1(array, own, heading)
    enemies = array[len(spec.OWN_FIELDS) :].reshape(-1, len(spec.ENEMY_FIELDS))
    alive = enemies[:, spec.ENEMY_FIELDS.index("alive")] > 0
    position = ((own["x"] + 1) / 2 * _ARENA[0], (own["y"] + 1) / 2 * _ARENA[1])
    gun = math.atan2(own["sin_gun"], own["cos_gun"])
    if not alive.any():
        return View(heading, 0.0, spec.MAX_DISTANCE, position, gun)
    distances = np.where(alive, enemies[:, spec.ENEMY_FIELDS.index("distance")], np.inf)
    k = int(np.argmin(distances))
    sin_b, cos_b = (
        enemies[k, spec.ENEMY_FIELDS.index("sin_bearing")],
        enemies[k, spec.ENEMY_FIELDS.index("cos_bearing")],
    )
    return View(heading, math.atan2(sin_b, cos_b), float(distances[k]) * spec.MAX_DISTANCE, position, gun)


def _view_v1(array: NDArray[Any], own: dict[str, float], heading: float) -> View:
    """v1's vector (:data:`~aemadm_arena.arena_spec.OTHER_FIELDS_V1`): the first living enemy block is the
    nearest."""
    position = ((own["x"] + 1) / 2 * _ARENA[0], (own["y"] + 1) / 2 * _ARENA[1])
    gun = math.atan2(own["sin_gun"], own["cos_gun"])
    field = spec.OTHER_FIELDS_V1.index
    for block in array[len(spec.OWN_FIELDS) :].reshape(-1, len(spec.OTHER_FIELDS_V1)):
        if block[field("enemy")] > 0 and block[field("alive")] > 0:
            bearing = math.atan2(block[field("sin_bearing")], block[field("cos_bearing")])
            return View(heading, bearing, float(block[field("distance")]) * spec.MAX_DISTANCE, position, gun)
    return View(heading, 0.0, spec.MAX_DISTANCE, position, gun)


def _relative(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _steer(error: float, tolerance: float = math.radians(15)) -> Body | None:
    """Turn towards ``error`` (radians, clockwise positive), or None when within ``tolerance``."""
    if abs(error) <= tolerance:
        return None
    return Body.TURN_CW if error > 0 else Body.TURN_CCW


class ScriptedBot(Seeded):
    """Base of the bots: parses observations, chooses a body movement, aims and fires where it can."""

    shoots: ClassVar[bool] = True

    def _take_spaces(self) -> None:
        sizes = (len(spec.PaperAction), spec.N_FULL_ACTIONS, spec.N_FULL_ACTIONS_V1)
        action_space = self.action_space
        if not isinstance(action_space, spaces.Discrete) or int(action_space.n) not in sizes:
            raise ArgumentTypeError(
                f"scripted bots need the tank arena's Discrete({sizes[0]}), Discrete({sizes[1]}) or (v1) "
                f"Discrete({sizes[2]}) action_space; got {action_space!r}"
            )
        self.full_actions = int(action_space.n) in sizes[1:]
        self.aims_v1 = int(action_space.n) == spec.N_FULL_ACTIONS_V1  # v1's gun turns by any of its bins

    def _start(self) -> None:
        self.steps = 0

    def body(self, view: View) -> Body:
        """The movement for this step."""
        raise NotImplementedError

    def act(self, observation: Any, action_mask: ArrayLike | None = None) -> int:
        view = _view(observation)
        body = self.body(view)
        self.steps += 1
        if not self.full_actions:
            return self._paper(body)
        if action_mask is None and isinstance(observation, dict):
            action_mask = observation["action_mask"]
        return self._full(body, view, None if action_mask is None else np.asarray(action_mask, dtype=bool))

    def _paper(self, body: Body) -> int:
        if body == Body.NONE:  # paper actions cannot stand still: turn back and forth in place
            body = Body.TURN_CW if self.steps % 2 else Body.TURN_CCW
        return int(body) - 1

    def _full(self, body: Body, view: View, mask: NDArray[np.bool_] | None) -> int:
        gun, fire = spec.GunAction.HOLD, 0
        error = view.bearing - view.gun if view.gun is not None else view.bearing
        error = _relative(error)
        if view.gun is not None and abs(error) > math.radians(2):
            gun = spec.GunAction.TURN_CW if error > 0 else spec.GunAction.TURN_CCW
        on_target = abs(error) <= math.atan2(18.0, max(view.distance, 1.0)) or (view.gun is None and abs(error) < 0.1)
        if self.shoots and on_target:
            fire = 3 if view.distance < 200 else 2 if view.distance < 400 else 1
        if self.aims_v1:  # the gun turn bin nearest the error (v1: by any of -20 ... 20 degrees)
            wanted = max(-20.0, min(20.0, math.degrees(error))) if view.gun is not None else 0.0
            turn = int(np.argmin([abs(d - wanted) for d in spec.GUN_TURNS_DEG_V1]))
            action = spec.encode_full_action_v1(body, turn, fire)
            return action if mask is None or mask[action] else spec.encode_full_action_v1(body, turn, 0)
        action = spec.encode_full_action(body, gun, fire)
        if mask is not None and not mask[action]:
            action = spec.encode_full_action(body, gun, 0)
        return action

    def batch(self, num_envs: int) -> Any:
        """This bot in each of ``num_envs`` arenas, acting for all of them in one compiled call
        (:class:`~aemadm_arena.agents._scripted_batched.BatchedBot`)."""
        from aemadm_arena.agents._scripted_batched import BatchedBot

        space = self.observation_space
        inner = space["observation"] if isinstance(space, spaces.Dict) else space
        v1_obs = getattr(inner, "shape", None) == (spec.vector_size_v1(),)
        return BatchedBot(self.name, num_envs, isinstance(inner, spaces.Discrete), self.full_actions,
                          v1_observations=v1_obs, v1_actions=self.aims_v1)  # fmt: skip

    def learn(self, *args: Any, **kwargs: Any) -> None:
        """Scripted bots do not learn."""

    def save(self, path: str | os.PathLike[str] | BinaryIO) -> None:
        save_agent(path, self, self._params(), {"steps": np.array(self.steps)})

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        self.steps = int(arrays["steps"])


class SittingDuck(ScriptedBot):
    shoots = False

    def body(self, view: View) -> Body:
        return Body.NONE


class Spinner(ScriptedBot):
    def body(self, view: View) -> Body:
        return Body.FORWARD if self.steps % 2 == 0 else Body.TURN_CW


class Walls(ScriptedBot):
    """Face a wall, drive to it, turn a quarter clockwise, repeat."""

    _leg_steps: ClassVar[int] = 60

    def _start(self) -> None:
        super()._start()
        self.target: float | None = None

    def save(self, path: str | os.PathLike[str] | BinaryIO) -> None:
        """The leg it drives is part of its state: a checkpoint keeps it (empty before its first step)."""
        target = np.array([] if self.target is None else [self.target], dtype=np.float64)
        save_agent(path, self, self._params(), {"steps": np.array(self.steps), "target": target})

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        super()._restore(arrays)
        target = arrays.get("target", np.array([], dtype=np.float64))  # a checkpoint from before it was kept
        if target.dtype != np.float64 or target.shape not in ((0,), (1,)):
            raise ValueError(f"walls' target must be zero or one float64; got {target.dtype} {target.shape}")
        self.target = float(target[0]) if target.size else None

    def body(self, view: View) -> Body:
        if self.target is None:
            self.target = round(view.heading / _QUARTER) * _QUARTER
        turn = _steer(_relative(self.target - view.heading), math.radians(3 if view.position else 44))
        if turn is not None:
            return turn
        if view.position is None:  # paper observations: legs of a fixed number of steps
            if self.steps % self._leg_steps == self._leg_steps - 1:
                self.target += _QUARTER
            return Body.FORWARD
        x, y = view.position
        ahead = {0: _ARENA[1] - y, 1: _ARENA[0] - x, 2: y, 3: x}[round(self.target / _QUARTER) % 4]
        if ahead < _WALL_MARGIN:
            self.target += _QUARTER
            return Body.TURN_CW
        return Body.FORWARD


class Tracker(ScriptedBot):
    """Turn towards the nearest enemy and hold a distance of 100 to 150 px."""

    def body(self, view: View) -> Body:
        turn = _steer(_relative(view.bearing), math.radians(20))
        if turn is not None:
            return turn
        if view.distance > 150:
            return Body.FORWARD
        return Body.BACKWARD if view.distance < 100 else Body.NONE


class Rammer(ScriptedBot):
    """Turn towards the nearest enemy and drive into it."""

    def body(self, view: View) -> Body:
        return _steer(_relative(view.bearing), math.radians(20)) or Body.FORWARD


BOTS: dict[str, type[ScriptedBot]] = {
    "sitting-duck": SittingDuck,
    "spinner": Spinner,
    "walls": Walls,
    "tracker": Tracker,
    "rammer": Rammer,
}
