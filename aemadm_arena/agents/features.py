"""What a deep policy's network sees of the tank arena's vector observation: ``"raw"`` or ``"aim"``.

``"raw"``: the observation as it is (:data:`~aemadm_arena.arena_spec.OWN_FIELDS`, then
:data:`~aemadm_arena.arena_spec.ENEMY_FIELDS` per enemy slot).

``"aim"``: the same, then for each enemy slot the sine and cosine of the angle from the gun to that enemy
(its bearing minus the gun's angle, both relative to the body). The observation holds both angles, but
an MLP has to learn their difference as a product of four inputs (``sin(b - g) = sin b cos g - cos b sin g``);
MaskablePPO, which turns its own gun, did not learn it (its 30,000-step policy fires 12.5 degrees off the
enemy where 8.3 would hit: docs/results/evaluation/maskable_ppo_probe.txt; at 150,000 steps it still lost
to ``tracker``). The features are
computed from the observation alone, so the env and its spaces stay as they are. An empty or dead slot
(all zeros) gives zeros.

``"robot-set"`` (tank_arena_v1's vector): the observation as it is, read by a network that does not care
about the other robots' order (:class:`~aemadm_arena.agents.robot_set.RobotSetExtractor`: one encoder shared
by every robot's block, pooled over the present ones), so one policy plays any team size.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from aemadm_arena.arena_spec import ENEMY_FIELDS, OWN_FIELDS, vector_size_v1
from aemadm_arena.errors import ArgumentValueError

__all__ = ["FEATURES", "check_features", "network_observation", "network_space"]

FEATURES = ("raw", "aim", "robot-set")
_OWN, _ENEMY = len(OWN_FIELDS), len(ENEMY_FIELDS)
_SIN_GUN, _COS_GUN = OWN_FIELDS.index("sin_gun"), OWN_FIELDS.index("cos_gun")
_SIN_BEARING, _COS_BEARING = ENEMY_FIELDS.index("sin_bearing"), ENEMY_FIELDS.index("cos_bearing")


def check_features(features: Any) -> str:
    if features not in FEATURES:
        raise ArgumentValueError(f"features must be one of {', '.join(map(repr, FEATURES))}; got {features!r}")
    return str(features)


def _enemy_slots(space: spaces.Space[Any]) -> int:
    """The enemy slots of a tank-arena vector observation space, or a clear error for any other space."""
    shape = getattr(space, "shape", None)
    size = shape[0] if isinstance(space, spaces.Box) and shape is not None and len(shape) == 1 else None
    if size is None or size <= _OWN or (size - _OWN) % _ENEMY:
        raise ArgumentValueError(
            "features='aim' needs the tank arena's vector observation (a 1-d Box of "
            f"{_OWN} + {_ENEMY} x enemies floats, obs_type='vector'); got {space!r}"
        )
    return (size - _OWN) // _ENEMY


def _check_v1(space: spaces.Space[Any]) -> None:
    if not (isinstance(space, spaces.Box) and space.shape == (vector_size_v1(),)):
        raise ArgumentValueError(
            f"features='robot-set' needs tank_arena_v1's vector observation (a Box of {vector_size_v1()}: "
            f"TankDuel-v1 with obs_type='vector'); got {space!r}"
        )


def network_space(space: spaces.Space[Any], features: str) -> spaces.Space[Any]:
    """The space the network reads for observations of ``space`` (the env's, without a mask dict)."""
    if check_features(features) == "raw":
        return space
    if features == "robot-set":  # the observation as it is; the network (RobotSetExtractor) reads its blocks
        _check_v1(space)
        return space
    n = _enemy_slots(space)
    assert isinstance(space, spaces.Box)
    low = np.concatenate([space.low, np.full(2 * n, -1.0, dtype=space.dtype)])
    high = np.concatenate([space.high, np.full(2 * n, 1.0, dtype=space.dtype)])
    return spaces.Box(low, high, dtype=space.dtype)


def network_observation(observation: NDArray[Any], features: str) -> NDArray[Any]:
    """``observation`` (a vector of the env's space) as the network reads it."""
    if features in ("raw", "robot-set"):
        return observation
    enemies = observation[_OWN:].reshape(-1, _ENEMY)
    sin_g, cos_g = observation[_SIN_GUN], observation[_COS_GUN]
    sin_b, cos_b = enemies[:, _SIN_BEARING], enemies[:, _COS_BEARING]
    to_enemy = np.stack([sin_b * cos_g - cos_b * sin_g, cos_b * cos_g + sin_b * sin_g], axis=1)
    # rounding can leave |value| a hair above 1 (the space's bound) for unit inputs
    return np.concatenate([observation, np.clip(to_enemy, -1.0, 1.0).reshape(-1)]).astype(observation.dtype)
