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
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum, IntEnum
from typing import Any, TypeVar, get_args, get_origin, get_type_hints

from aemadm_arena._validate import choice, integer
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = [
    "DEFAULT_TYPES",
    "ENEMY_FIELDS",
    "FIRE_POWERS",
    "FORMATIONS",
    "GUN_TURNS_DEG_V1",
    "MAX_CYCLES",
    "MAX_DISTANCE",
    "MAX_OTHERS_V1",
    "MAX_TEAM",
    "N_FULL_ACTIONS",
    "N_FULL_ACTIONS_V1",
    "N_PAPER_STATES",
    "OTHER_FIELDS_V1",
    "OWN_FIELDS",
    "ActionType",
    "ArenaOptions",
    "BodyAction",
    "Choice",
    "DeadAgents",
    "Formation",
    "GunAction",
    "MaskIn",
    "MaskedActions",
    "ObsType",
    "PaperAction",
    "angle_bin",
    "decode_full_action",
    "decode_full_action_v1",
    "decode_paper_observation",
    "encode_full_action",
    "encode_full_action_v1",
    "encode_paper_observation",
    "option_type",
    "side_types",
    "vector_size",
    "vector_size_v1",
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


# -- v1 (tank_arena_v1, TankDuel-v1): one vector for any team size, an aimable gun --------------------
#: every other robot of the arena has a block, allies and enemies, nearest living first, then the dead by index
OTHER_FIELDS_V1: tuple[str, ...] = (
    "present",  # 1 for a robot in the arena, 0 for an empty slot (the rest of the block is then 0)
    "enemy",  # 1 enemy, 0 ally
    "alive",
    "sin_bearing",  # bearing relative to the body heading
    "cos_bearing",
    "sin_gun_bearing",  # bearing relative to the gun: 0 is on target
    "cos_gun_bearing",
    "distance",  # distance / the arena's diagonal
    "sin_heading",  # its heading relative to ours
    "cos_heading",
    "speed",  # velocity / max velocity, signed
    "energy",  # energy / initial energy
)
MAX_OTHERS_V1 = 2 * 8 - 1  # every other robot of the largest arena (8 v 8)
GUN_TURNS_DEG_V1: tuple[float, ...] = (-20.0, -8.0, -3.0, -1.0, 0.0, 1.0, 3.0, 8.0, 20.0)  # within Robocode's 20
N_FULL_ACTIONS_V1 = 5 * len(GUN_TURNS_DEG_V1) * 4  # body x gun turn x fire power


def vector_size_v1() -> int:
    """The v1 vector observation's length: the own fields, then a block per other robot slot."""
    return len(OWN_FIELDS) + MAX_OTHERS_V1 * len(OTHER_FIELDS_V1)


def encode_full_action_v1(body: int, gun_turn: int, fire: int) -> int:
    """Flat index of a v1 ``"full"`` action: body x gun-turn bin (:data:`GUN_TURNS_DEG_V1`) x fire-power index."""
    return (int(body) * len(GUN_TURNS_DEG_V1) + int(gun_turn)) * 4 + int(fire)


def decode_full_action_v1(action: int) -> tuple[BodyAction, int, int]:
    if not 0 <= action < N_FULL_ACTIONS_V1:
        raise ArgumentValueError(f"action must be in [0, {N_FULL_ACTIONS_V1}); got {action}")
    rest, fire = divmod(int(action), 4)
    body, gun_turn = divmod(rest, len(GUN_TURNS_DEG_V1))
    return BodyAction(body), gun_turn, fire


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


# -- the arena's options ---------------------------------------------------------------------------


class Choice(str, Enum):
    """A string option: compares equal to its value, and prints as it."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)

    @classmethod
    def values(cls) -> tuple[str, ...]:
        return tuple(str(m.value) for m in cls)


class ObsType(Choice):
    PAPER = "paper"
    VECTOR = "vector"


class ActionType(Choice):
    PAPER = "paper"
    FULL = "full"


class Formation(Choice):
    LINE = "line"
    COLUMN = "column"
    WEDGE = "wedge"
    BOX = "box"
    RANDOM = "random"


class DeadAgents(Choice):
    REMOVE = "remove"
    KEEP = "keep"


class MaskedActions(Choice):
    RAISE = "raise"
    HOLD_FIRE = "hold_fire"


class MaskIn(Choice):
    """Where a ``"full"``-action robot's action mask goes: the observation dict, the infos, or both."""

    BOTH = "both"
    OBSERVATION = "observation"
    INFOS = "infos"


FORMATIONS = Formation.values()  # the arena's starting formations
MAX_TEAM = 8  # robots per team at most
MAX_CYCLES = 2000  # env steps per round, by default
#: (obs_type, action_type) of a side whose entrant needs none (a scripted bot): the arena's defaults, in a
#: tournament, the evaluation suite and TankDuel training alike, so a policy meets the bot it is scored against
DEFAULT_TYPES = ("paper", "paper")

_C = TypeVar("_C", bound=Choice)
#: one type for both teams, or a (blue, red) pair
Types = Any


def _choice(kind: type[_C], value: Any, name: str) -> _C:
    return kind(choice(value, name, kind.values()))


def _per_team(kind: type[_C], value: Any, name: str) -> _C | tuple[_C, _C]:
    if isinstance(value, str):
        return _choice(kind, value, name)
    if not isinstance(value, Sequence) or len(value) != 2:
        raise ArgumentValueError(
            f"{name} must be one of {', '.join(kind.values())} or a (blue, red) pair of them; got {value!r}"
        )
    blue, red = (_choice(kind, v, name) for v in value)
    return blue if blue == red else (blue, red)


def team_sizes(value: Any) -> tuple[int, int]:
    """``(blue, red)``, each an int in ``[1, MAX_TEAM]``."""
    wanted = f"team_sizes must be a pair (blue, red) of ints in [1, {MAX_TEAM}]"
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != 2:
        raise ArgumentValueError(f"{wanted}; got {value!r}")
    blue, red = (integer(n, "team_sizes entries", minimum=1) for n in value)
    if blue > MAX_TEAM or red > MAX_TEAM:
        raise ArgumentValueError(f"{wanted}; got {tuple(value)}")
    return blue, red


@dataclass(frozen=True)
class ArenaOptions:
    """The arena's options, checked once: strings become their enums, a per-team type pair whose sides agree
    becomes one type. ``ArenaOptions(**kwargs)`` refuses what the env would; :meth:`kwargs` gives them back
    as the env's keyword arguments."""

    team_sizes: tuple[int, int] = field(default=(1, 1), metadata={"help": f"blue,red, each 1-{MAX_TEAM}"})
    formation: Formation = field(default=Formation.LINE, metadata={"help": "where the robots start"})
    obs_type: ObsType | tuple[ObsType, ObsType] = field(
        default=ObsType.PAPER,
        metadata={"help": "paper: Discrete(320) heading/bearing/distance bins; vector: floats for deep RL"},
    )
    action_type: ActionType | tuple[ActionType, ActionType] = field(
        default=ActionType.PAPER,
        metadata={"help": "paper: 4 moves, scripted gunner; full: body x gun x fire power, masked"},
    )
    friendly_fire: bool = field(default=False, metadata={"help": "bullets hit teammates"})
    max_cycles: int = field(default=MAX_CYCLES, metadata={"help": "env steps per round at most"})
    masked_actions: MaskedActions = field(
        default=MaskedActions.RAISE, metadata={"help": "a masked full action: raise, or hold fire instead"}
    )
    dead_agents: DeadAgents = field(
        default=DeadAgents.REMOVE, metadata={"help": "a dead robot leaves the agents (remove) or stays (keep)"}
    )
    action_mask_in: MaskIn = field(
        default=MaskIn.BOTH, metadata={"help": "where a full-action robot's mask goes: observation, infos or both"}
    )

    def __post_init__(self) -> None:
        fix = object.__setattr__
        fix(self, "team_sizes", team_sizes(self.team_sizes))
        fix(self, "formation", _choice(Formation, self.formation, "formation"))
        fix(self, "obs_type", _per_team(ObsType, self.obs_type, "obs_type"))
        fix(self, "action_type", _per_team(ActionType, self.action_type, "action_type"))
        if not isinstance(self.friendly_fire, bool):
            raise ArgumentTypeError(f"friendly_fire must be a bool; got {type(self.friendly_fire).__name__}")
        fix(self, "max_cycles", integer(self.max_cycles, "max_cycles", minimum=1))
        fix(self, "masked_actions", _choice(MaskedActions, self.masked_actions, "masked_actions"))
        fix(self, "dead_agents", _choice(DeadAgents, self.dead_agents, "dead_agents"))
        fix(self, "action_mask_in", _choice(MaskIn, self.action_mask_in, "action_mask_in"))

    @classmethod
    def of(cls, **values: Any) -> ArenaOptions:
        """The options from plain values (strings, a list of two sizes), checked: what the env's keyword
        arguments and a config file give."""
        return cls(**values)

    def side(self, team: int) -> tuple[ObsType, ActionType]:
        """Team ``team``'s (0 blue, 1 red) observation and action types."""
        obs, act = self.obs_type, self.action_type
        return (obs if isinstance(obs, ObsType) else obs[team]), (act if isinstance(act, ActionType) else act[team])

    def kwargs(self) -> dict[str, Any]:
        """The env's keyword arguments, as plain strings, ints and bools."""

        def plain(value: Any) -> Any:
            return tuple(str(v) for v in value) if isinstance(value, tuple) else str(value)

        return {
            "team_sizes": self.team_sizes,
            "formation": str(self.formation),
            "obs_type": plain(self.obs_type),
            "action_type": plain(self.action_type),
            "friendly_fire": self.friendly_fire,
            "max_cycles": self.max_cycles,
            "masked_actions": str(self.masked_actions),
            "dead_agents": str(self.dead_agents),
            "action_mask_in": str(self.action_mask_in),
        }


def option_type(name: str) -> Any:
    """The type of the :class:`ArenaOptions` field ``name``: its :class:`Choice` enum (``ObsType``, ...;
    the enum of a per-team pair too), else its plain type (``tuple``, ``bool``, ``int``)."""
    hint = get_type_hints(ArenaOptions)[name]
    for candidate in (hint, *get_args(hint)):
        if isinstance(candidate, type) and issubclass(candidate, Choice):
            return candidate
    return get_origin(hint) or hint


def side_types(
    defaults: tuple[Any, Any], blue_needs: tuple[str | None, str | None], red_needs: tuple[str | None, str | None]
) -> tuple[Types, Types]:
    """``(obs_type, action_type)`` for an arena whose sides need ``blue_needs`` and ``red_needs`` (``None``: no
    need, the default serves): one type where both sides play with the same, else a ``(blue, red)`` pair.

    This is the one place that decides it, for the tournament, ``TankDuel`` training and ``watch``."""
    chosen = []
    for k, default in enumerate(defaults):
        pair = tuple(need[k] or _team_default(default, team) for team, need in enumerate((blue_needs, red_needs)))
        chosen.append(pair[0] if pair[0] == pair[1] else pair)
    return chosen[0], chosen[1]


def _team_default(default: Any, team: int) -> Any:
    return default if isinstance(default, str) else default[team]
