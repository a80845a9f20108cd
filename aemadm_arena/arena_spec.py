"""The tank arena's observation and action layouts: the contract between the env and the policies.

Pure Python, importing nothing of the package, so that the env (``aemadm_arena.envs.tank_arena``) and the
scripted bots (``aemadm_arena.agents.scripted``) can both rely on it without importing each other.

Paper observation (``Discrete(320)``): ``index = (heading_bin * 4 + bearing_bin) * 20 + distance_bin``,
where ``heading_bin`` is the absolute heading in 4 bins of 90 degrees centred on north, east, south, west
(0 = north); ``bearing_bin`` is the bearing of the nearest live enemy relative to the body heading, in 4
bins centred on ahead, right, behind, left (0 = ahead); ``distance_bin`` is its distance in 20 bins of
50 px (the arena's diagonal is 1000 px).

Vector observation (``Box``, float32): the :data:`OWN_FIELDS` of the robot, then :data:`ENEMY_FIELDS` for
each enemy slot (enemies in a fixed order; dead or absent ones are all zeros, ``alive`` 0).
"""

from __future__ import annotations

import math
from enum import IntEnum

from aemadm_arena.errors import ArgumentValueError

FORMATIONS = ("line", "column", "wedge", "box", "random")  # the arena's starting formations

__all__ = [
    "ENEMY_FIELDS",
    "FIRE_POWERS",
    "MAX_DISTANCE",
    "N_FULL_ACTIONS",
    "N_PAPER_STATES",
    "OWN_FIELDS",
    "BodyAction",
    "GunAction",
    "PaperAction",
    "angle_bin",
    "decode_full_action",
    "decode_paper_observation",
    "encode_full_action",
    "encode_paper_observation",
    "vector_size",
]

HEADING_BINS, BEARING_BINS, DISTANCE_BINS = 4, 4, 20
N_PAPER_STATES = HEADING_BINS * BEARING_BINS * DISTANCE_BINS
MAX_DISTANCE = 1000.0
DISTANCE_BIN_WIDTH = MAX_DISTANCE / DISTANCE_BINS


class PaperAction(IntEnum):
    """The paper's four movements (``action_type="paper"``)."""

    FORWARD = 0
    BACKWARD = 1
    TURN_CW = 2
    TURN_CCW = 3


class BodyAction(IntEnum):
    """The body part of a ``"full"`` action."""

    NONE = 0
    FORWARD = 1
    BACKWARD = 2
    TURN_CW = 3
    TURN_CCW = 4


class GunAction(IntEnum):
    """The gun part of a ``"full"`` action: hold, or turn at the gun's full rate."""

    HOLD = 0
    TURN_CW = 1
    TURN_CCW = 2


FIRE_POWERS: tuple[float, ...] = (0.0, 1.0, 2.0, 3.0)  # index 0: do not fire
N_FULL_ACTIONS = len(BodyAction) * len(GunAction) * len(FIRE_POWERS)

OWN_FIELDS: tuple[str, ...] = (
    "x",  # 2 x / width - 1
    "y",  # 2 y / height - 1
    "sin_heading",
    "cos_heading",
    "speed",  # velocity / 8, signed
    "energy",  # energy / 100 (can exceed 1 after hits)
    "gun_heat",  # gun heat / 3
    "sin_gun",  # gun heading relative to the body
    "cos_gun",
)
ENEMY_FIELDS: tuple[str, ...] = (
    "sin_bearing",  # bearing relative to the body heading
    "cos_bearing",
    "distance",  # distance / 1000
    "sin_heading",  # enemy heading relative to ours
    "cos_heading",
    "speed",  # enemy velocity / 8, signed
    "energy",  # enemy energy / 100
    "alive",  # 1 alive, 0 dead or absent
)


def vector_size(n_enemies: int) -> int:
    return len(OWN_FIELDS) + n_enemies * len(ENEMY_FIELDS)


def angle_bin(angle: float, bins: int) -> int:
    """Bin of ``angle`` (radians, any range) among ``bins`` equal sectors, sector 0 centred on 0."""
    width = 2 * math.pi / bins
    return int(((angle + width / 2) % (2 * math.pi)) // width) % bins


_TWO_PI = 2 * math.pi
_HEADING_WIDTH, _BEARING_WIDTH = _TWO_PI / HEADING_BINS, _TWO_PI / BEARING_BINS  # angle_bin's widths


def encode_paper_observation(heading: float, bearing: float, distance: float) -> int:
    """The paper's state index from absolute heading, relative bearing (radians) and distance (px)."""
    d_bin = min(DISTANCE_BINS - 1, int(distance // DISTANCE_BIN_WIDTH))
    # angle_bin(heading, HEADING_BINS) and angle_bin(bearing, BEARING_BINS), inlined: this runs every step
    h_bin = int(((heading + _HEADING_WIDTH / 2) % _TWO_PI) // _HEADING_WIDTH) % HEADING_BINS
    b_bin = int(((bearing + _BEARING_WIDTH / 2) % _TWO_PI) // _BEARING_WIDTH) % BEARING_BINS
    return (h_bin * BEARING_BINS + b_bin) * DISTANCE_BINS + d_bin


def decode_paper_observation(index: int) -> tuple[int, int, int]:
    """``(heading_bin, bearing_bin, distance_bin)`` of a paper state index."""
    if not 0 <= index < N_PAPER_STATES:
        raise ArgumentValueError(f"index must be in [0, {N_PAPER_STATES}); got {index}")
    rest, d_bin = divmod(index, DISTANCE_BINS)
    h_bin, b_bin = divmod(rest, BEARING_BINS)
    return h_bin, b_bin, d_bin


def encode_full_action(body: int, gun: int, fire: int) -> int:
    """Flat index of a ``"full"`` action: body x gun x fire-power index."""
    return (int(body) * len(GunAction) + int(gun)) * len(FIRE_POWERS) + int(fire)


def decode_full_action(action: int) -> tuple[BodyAction, GunAction, int]:
    if not 0 <= action < N_FULL_ACTIONS:
        raise ArgumentValueError(f"action must be in [0, {N_FULL_ACTIONS}); got {action}")
    rest, fire = divmod(int(action), len(FIRE_POWERS))
    body, gun = divmod(rest, len(GunAction))
    return BodyAction(body), GunAction(gun), fire
