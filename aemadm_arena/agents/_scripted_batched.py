"""The scripted bots for a whole batch of arenas in one compiled call, step for step as the per-arena bots.

:class:`BatchedBot` is what ``ScriptedBot.batch(num_envs)`` returns: the bot of every arena of a batch,
its state (``steps``, and the leg ``walls`` drives) one row per arena. Its kernel follows
:mod:`.scripted` operation for operation (``_view`` from the float32 observation, v0's or v1's layout, the
bodies, ``_paper`` and ``_full``, v1's gun-turn bins included), so arena ``i`` plays exactly as a
``ScriptedBot`` would there
(``tests/envs/test_tank_duel_vector.py`` plays every bot both ways).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from aemadm_arena import arena_spec as spec

__all__ = ["BatchedBot"]

KINDS = ("sitting-duck", "spinner", "walls", "tracker", "rammer")
_QUARTER = math.pi / 2
_NONE, _FORWARD, _BACKWARD, _CW, _CCW = 0, 1, 2, 3, 4
_RADIANS = np.array([math.radians(3), math.radians(44), math.radians(20), math.radians(2)])


@njit(cache=True, inline="always")
def _relative(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


@njit(cache=True, inline="always")
def _steer(error: float, tolerance: float) -> int:
    if abs(error) <= tolerance:
        return -1
    return _CW if error > 0 else _CCW


_V1 = {name: spec.OTHER_FIELDS_V1.index(name) for name in ("enemy", "alive", "sin_bearing", "cos_bearing", "distance")}
_ENEMY, _ALIVE, _SIN_B, _COS_B, _DIST = (_V1[k] for k in ("enemy", "alive", "sin_bearing", "cos_bearing", "distance"))
_PER_OTHER_V1 = len(spec.OTHER_FIELDS_V1)
_GUN_TURNS_V1 = np.array(spec.GUN_TURNS_DEG_V1)


@njit(cache=True, inline="always")
def _nearest_v1(obs: np.ndarray) -> tuple[float, float]:
    """v1's vector: the first living enemy block is the nearest (bearing, distance), else (0, 1000)."""
    for e in range((obs.size - 9) // _PER_OTHER_V1):
        at = 9 + _PER_OTHER_V1 * e
        if obs[at + _ENEMY] > 0 and obs[at + _ALIVE] > 0:
            bearing = math.atan2(np.float64(obs[at + _SIN_B]), np.float64(obs[at + _COS_B]))
            return bearing, np.float64(obs[at + _DIST]) * 1000.0
    return 0.0, 1000.0


@njit(cache=True, inline="always")
def _gun_bin_v1(error: float, gun_known: bool, gun_turns: np.ndarray) -> int:
    """The v1 gun-turn bin nearest the error in degrees, clipped to +-20 (the first of equals)."""
    wanted = max(-20.0, min(20.0, math.degrees(error))) if gun_known else 0.0
    best, best_d = 0, abs(gun_turns[0] - wanted)
    for j in range(1, gun_turns.size):
        d = abs(gun_turns[j] - wanted)
        if d < best_d:
            best, best_d = j, d
    return best


@njit(cache=True)
def _act(kind, paper_obs, full_act, v1_obs, v1_act, paper, vector, mask, has_mask, acting, steps, target, radians,
         gun_turns, out):  # fmt: skip
    quarter, n_enemies = _QUARTER, (vector.shape[1] - 9) // 8
    for n in range(acting.size):
        if not acting[n]:
            continue
        gun_known = not paper_obs
        if paper_obs:
            rest, d_bin = divmod(paper[n], 20)
            h_bin, b_bin = divmod(rest, 4)
            heading, bearing, distance = h_bin * quarter, b_bin * quarter, (d_bin + 0.5) * 50.0
            x = y = gun = 0.0
        else:
            obs = vector[n]
            heading = math.atan2(np.float64(obs[2]), np.float64(obs[3]))
            x, y = (np.float64(obs[0]) + 1) / 2 * 800.0, (np.float64(obs[1]) + 1) / 2 * 600.0
            gun = math.atan2(np.float64(obs[7]), np.float64(obs[8]))
            if v1_obs:
                bearing, distance = _nearest_v1(obs)
            else:
                best, best_d = -1, np.float32(np.inf)
                for e in range(n_enemies):
                    at = 9 + 8 * e
                    if obs[at + 7] > 0 and (best < 0 or obs[at + 2] < best_d):
                        best, best_d = e, obs[at + 2]
                if best < 0:
                    bearing, distance = 0.0, 1000.0
                else:
                    at = 9 + 8 * best
                    bearing = math.atan2(np.float64(obs[at]), np.float64(obs[at + 1]))
                    distance = np.float64(best_d) * 1000.0
        body = _body(kind, n, heading, bearing, distance, x, y, gun_known, steps, target, radians)
        steps[n] += 1
        if not full_act:
            if body == _NONE:
                body = _CW if steps[n] % 2 else _CCW
            out[n] = body - 1
            continue
        gun_action, fire = 0, 0
        error = _relative(bearing - gun if gun_known else bearing)
        if gun_known and abs(error) > radians[3]:
            gun_action = 1 if error > 0 else 2
        on_target = abs(error) <= math.atan2(18.0, max(distance, 1.0)) or (not gun_known and abs(error) < 0.1)
        if kind != 0 and on_target:
            fire = 3 if distance < 200 else 2 if distance < 400 else 1
        if v1_act:
            gun_action = _gun_bin_v1(error, gun_known, gun_turns)
        turns = gun_turns.size if v1_act else 3
        action = (body * turns + gun_action) * 4 + fire
        if has_mask and not mask[n, action]:
            action = (body * turns + gun_action) * 4
        out[n] = action


@njit(cache=True, inline="always")
def _body(kind, n, heading, bearing, distance, x, y, position_known, steps, target, radians) -> int:
    quarter = _QUARTER
    if kind == 0:
        return _NONE
    if kind == 1:
        return _FORWARD if steps[n] % 2 == 0 else _CW
    if kind == 2:
        if math.isnan(target[n]):
            target[n] = round(heading / quarter) * quarter
        turn = _steer(_relative(target[n] - heading), radians[0] if position_known else radians[1])
        if turn >= 0:
            return turn
        if not position_known:
            if steps[n] % 60 == 59:
                target[n] += quarter
            return _FORWARD
        side = round(target[n] / quarter) % 4
        ahead = 600.0 - y if side == 0 else 800.0 - x if side == 1 else y if side == 2 else x
        if ahead < 60.0:
            target[n] += quarter
            return _CW
        return _FORWARD
    turn = _steer(_relative(bearing), radians[2])
    if turn >= 0:
        return turn
    if kind == 4:
        return _FORWARD
    if distance > 150:
        return _FORWARD
    return _BACKWARD if distance < 100 else _NONE


class BatchedBot:
    """One scripted bot in each of ``num_envs`` arenas (see the module docstring)."""

    def __init__(
        self,
        name: str,
        num_envs: int,
        paper_observations: bool,
        full_actions: bool,
        *,
        v1_observations: bool = False,
        v1_actions: bool = False,
    ) -> None:
        self.name, self.num_envs = name, num_envs
        self._kind = KINDS.index(name)
        self._paper_obs, self._full = paper_observations, full_actions
        self._v1_obs, self._v1_act = v1_observations, v1_actions
        self.shoots = self._kind != 0  # sitting-duck never fires (TankDuel-v1 holds its paper gunner's fire)
        self.steps = np.zeros(num_envs, dtype=np.int64)
        self.target = np.full(num_envs, np.nan)  # walls' leg heading; NaN before its first step

    def reset(self, arenas: NDArray[np.bool_], seeds: Sequence[int | None] | None = None) -> None:
        """A new bot in each of ``arenas`` (what a seeded ``reset`` of ``TankDuel`` builds; a bot draws
        nothing, so ``seeds``, each arena's, are not used)."""
        self.steps[arenas] = 0
        self.target[arenas] = np.nan

    def act(self, observations: Any, acting: NDArray[np.bool_]) -> NDArray[np.int64]:
        """The action of every arena with ``acting`` (others 0), from a batch of observations."""
        mask = np.zeros((1, 1), dtype=np.int8)
        if isinstance(observations, dict):
            mask, observations = observations["action_mask"], observations["observation"]
        has_mask = mask.shape[0] == self.num_envs
        paper = observations if self._paper_obs else np.zeros(1, dtype=np.int64)
        vector = observations if not self._paper_obs else np.zeros((1, spec.vector_size(1)), dtype=np.float32)
        out = np.zeros(self.num_envs, dtype=np.int64)
        _act(self._kind, self._paper_obs, self._full, self._v1_obs, self._v1_act, paper, vector, mask, has_mask,
             acting, self.steps, self.target, _RADIANS, _GUN_TURNS_V1, out)  # fmt: skip
        return out
