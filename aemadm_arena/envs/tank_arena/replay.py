"""Replays: recorded rounds of the tank arena as a compact, versioned JSON file (data only).

A replay file (``format`` :data:`FORMAT`, ``version`` :data:`VERSION`) holds the arena's size and rules
the player needs, the robots (agent name, side, entrant) and one entry per recorded round: its match and
round index, its :class:`~aemadm_arena.envs.tank_arena.result.RoundResult` scores, and one frame per env
step (the frame after ``reset`` first). A frame is::

    {"robots": [[x, y, heading, gun_heading, energy, alive, score], ...],   # by robot index
     "bullets": [[x, y, power, owner], ...],
     "events": {"fired": [[robot, power]], "hits": [[shooter, victim, damage]], "rams": [[a, b]],
                "deaths": [robot]}}                                             # only the kinds that happened

Positions and energies are kept to 0.1, angles to 0.001 rad (Robocode's y upwards, angles clockwise from
north), so a 1 v 1 takes about 135 bytes per env step, 25 kB for a round of 190 steps (:func:`round_size`
measures a round). A file is read
with :func:`load_replay`, which checks every field's type and range and refuses anything else with one line:
nothing in a replay is ever executed or evaluated.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NotRequired, TypedDict, cast

from aemadm_arena._files import replacing
from aemadm_arena.errors import ArgumentValueError, MissingFileError

__all__ = [
    "FORMAT",
    "MAX_BYTES",
    "VERSION",
    "Frame",
    "Recorder",
    "Replay",
    "ReplayError",
    "ReplayRound",
    "load_replay",
    "round_size",
    "save_replay",
]

FORMAT = "aemadm-arena/replay"
VERSION = 1
MAX_BYTES = 200_000_000
#: the largest battlefield side a replay may give (Robocode's own limit is 5000 x 5000 pixels): a page draws
#: the arena's grid and canvas from it, so a width of 1e12 would hang the browser
MAX_ARENA_SIDE = 5000.0
#: the largest magnitude of any other number in a replay (positions, energies, scores); far beyond any round
MAX_MAGNITUDE = 1e9
_ROBOT_FIELDS = 7
#: each event's fields: "i" a robot index, "n" a number ("deaths" are bare robot indices)
_EVENT_FIELDS = {"fired": "in", "hits": "iin", "rams": "ii", "deaths": "i"}


class ReplayError(ArgumentValueError):
    """A replay file that is not one, of another version, or malformed; the message says which."""


class Frame(TypedDict):
    """The arena after one env step (see the module docstring): robots and bullets as lists of numbers by
    robot index, and the kinds of events that happened."""

    robots: list[list[float]]
    bullets: list[list[float]]
    events: NotRequired[dict[str, list[Any]]]


class ReplayRound(TypedDict):
    match: str
    round: int
    winner: str | None
    scores: list[float]
    frames: list[Frame]


class ArenaSize(TypedDict):
    width: float
    height: float
    robot_size: float
    initial_energy: float


class ReplayRobot(TypedDict):
    name: str
    side: str
    entrant: str


class Replay(TypedDict):
    """A replay file's content."""

    format: str
    version: int
    arena: ArenaSize
    robots: list[ReplayRobot]
    rounds: list[ReplayRound]


def _rounded_frame(frame: Frame) -> Frame:
    robots = [
        [round(x, 1), round(y, 1), round(h, 3), round(g, 3), round(e, 1), int(alive), round(score, 2)]
        for x, y, h, g, e, alive, score in frame["robots"]
    ]
    bullets = [[round(x, 1), round(y, 1), round(p, 2), int(owner)] for x, y, p, owner in frame["bullets"]]
    events = {
        kind: [[round(v, 2) if isinstance(v, float) else v for v in e] if isinstance(e, list) else e for e in items]
        for kind, items in frame.get("events", {}).items()
    }
    out: Frame = {"robots": robots, "bullets": bullets}
    if events:
        out["events"] = events
    return out


class Recorder:
    """Records rounds: call :meth:`start` after ``reset`` (with the env and each robot's entrant), :meth:`step`
    after every ``step`` and :meth:`finish` when the round is over; it only reads the env. Its rounds are
    named ``match`` (a tournament's match key)."""

    def __init__(self, match: str = "") -> None:
        self.match = match
        self.header: dict[str, object] = {}  # a Replay's fields but its rounds
        self.rounds: list[ReplayRound] = []
        self._frames: list[Frame] | None = None
        self.env: Any = None

    def start(self, env: Any, entrants: Sequence[str]) -> None:
        if self.env is None:
            self.env, rules = env, env.rules
            self.header = {
                "format": FORMAT,
                "version": VERSION,
                "arena": {
                    "width": rules.arena_width,
                    "height": rules.arena_height,
                    "robot_size": rules.robot_size,
                    "initial_energy": rules.initial_energy,
                },
                "robots": [
                    {"name": name, "side": name.split("_")[0], "entrant": str(entrant)}
                    for name, entrant in zip(env.possible_agents, entrants, strict=True)
                ],
            }
        self._frames = [_rounded_frame(env.frame())]

    def step(self) -> None:
        if self._frames is not None:
            self._frames.append(_rounded_frame(self.env.frame()))

    def finish(self, round_index: int) -> None:
        if self._frames is None:
            return
        result = self.env.round_result()
        self.rounds.append(
            {
                "match": self.match,
                "round": round_index,
                "winner": result.winner,
                "scores": [round(r.total, 6) for r in result.robots],
                "frames": self._frames,
            }
        )
        self._frames = None

    def replay(self) -> Replay:
        """Everything recorded, as a replay file's content."""
        return cast(Replay, {**self.header, "rounds": self.rounds})


def save_replay(path: str | os.PathLike[str], replays: Sequence[Replay]) -> Path:
    """Write one or more recorders' replays (same arena and robots) as one file, atomically."""
    if not replays:
        raise ArgumentValueError("save_replay needs at least one replay")
    first = replays[0]
    data = {**first, "rounds": [r for replay in replays for r in replay["rounds"]]}
    check_replay(data, str(path))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with replacing(path) as temporary, temporary.open("w") as handle:
        json.dump(data, handle, separators=(",", ":"), allow_nan=False)
    return path


def round_size(replay_round: ReplayRound) -> int:
    """The bytes one round takes in a replay file."""
    return len(json.dumps(replay_round, separators=(",", ":")))


def load_replay(path: str | os.PathLike[str]) -> Replay:
    """A replay file's content, checked field by field; anything else is a :class:`ReplayError`."""
    name = str(path)
    try:
        size = os.path.getsize(path)
    except FileNotFoundError:
        raise MissingFileError(f"replay {name!r} does not exist") from None
    if size > MAX_BYTES:
        raise ReplayError(f"replay {name!r}: {size} bytes, more than a replay file holds ({MAX_BYTES})")
    try:
        data = json.loads(Path(path).read_bytes())
    except (ValueError, RecursionError) as exc:  # not JSON, not UTF-8, or an integer of over 4300 digits
        raise ReplayError(f"replay {name!r}: not a replay file (not JSON: {str(exc)[:120]})") from None
    check_replay(data, name)
    return data


def _number(value: Any, what: str, limit: float = MAX_MAGNITUDE) -> float:
    """``value`` as a float, if it is a number within ``[-limit, limit]``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ReplayError(f"{what} must be a number; got {repr(value)[:80]}")
    if (isinstance(value, float) and not math.isfinite(value)) or abs(value) > limit:
        shown = repr(value) if len(repr(value)) <= 40 else f"a {len(str(abs(value)))}-digit number"
        raise ReplayError(f"{what} must be a finite number within +-{limit:g}; got {shown}")
    return float(value)


def _index(value: Any, n: int, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < n:
        raise ReplayError(f"{what} must be a robot index 0..{n - 1}; got {value!r}"[:200])
    return value


def _list(value: Any, what: str, length: int | None = None) -> list[Any]:
    if not isinstance(value, list) or (length is not None and len(value) != length):
        size = f" of {length}" if length is not None else ""
        raise ReplayError(f"{what} must be a list{size}; got {value!r}"[:200])
    return value


def check_replay(data: Any, name: str) -> None:
    """Raise :class:`ReplayError` unless ``data`` is a replay of this version, every field well-typed."""
    where = f"replay {name!r}"
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ReplayError(f"{where}: not a replay file (no format {FORMAT!r})")
    if data.get("version") != VERSION:
        found = data.get("version")
        raise ReplayError(f"{where}: replay version {found!r}; this aemadm-arena reads version {VERSION}")
    arena = data.get("arena")
    if not isinstance(arena, dict) or set(arena) != {"width", "height", "robot_size", "initial_energy"}:
        raise ReplayError(f"{where}: arena must give width, height, robot_size and initial_energy")
    for key, value in arena.items():
        limit = MAX_ARENA_SIDE if key in ("width", "height", "robot_size") else MAX_MAGNITUDE
        if _number(value, f"{where}: arena {key}", limit) <= 0:
            raise ReplayError(f"{where}: arena {key} must be positive")
    robots = _list(data.get("robots"), f"{where}: robots")
    if not robots:
        raise ReplayError(f"{where}: robots must not be empty")
    for robot in robots:
        if not isinstance(robot, dict) or set(robot) != {"name", "side", "entrant"}:
            raise ReplayError(f"{where}: each robot must give name, side and entrant")
        if robot["side"] not in ("blue", "red") or not all(isinstance(robot[k], str) for k in ("name", "entrant")):
            raise ReplayError(f"{where}: a robot's side is blue or red, its name and entrant text")
    n = len(robots)
    rounds = _list(data.get("rounds"), f"{where}: rounds")
    if not rounds:
        raise ReplayError(f"{where}: rounds must not be empty (a replay holds at least one recorded round)")
    for i, replay_round in enumerate(rounds):
        _check_round(replay_round, n, f"{where} round entry {i}")
    extra = set(data) - {"format", "version", "arena", "robots", "rounds"}
    if extra:
        raise ReplayError(f"{where}: unexpected fields {sorted(extra)}")


def _check_round(replay_round: Any, n: int, where: str) -> None:
    keys = {"match", "round", "winner", "scores", "frames"}
    if not isinstance(replay_round, dict) or set(replay_round) != keys:
        raise ReplayError(f"{where}: a round gives exactly {sorted(keys)}")
    if not isinstance(replay_round["match"], str) or isinstance(replay_round["round"], bool):
        raise ReplayError(f"{where}: match must be text, round an integer")
    if not isinstance(replay_round["round"], int) or replay_round["winner"] not in (None, "blue", "red"):
        raise ReplayError(f"{where}: round must be an integer, winner blue, red or null")
    for score in _list(replay_round["scores"], f"{where}: scores", n):
        _number(score, f"{where}: a score")
    frames = _list(replay_round["frames"], f"{where}: frames")
    if not frames:
        raise ReplayError(f"{where}: frames must not be empty")
    for t, frame in enumerate(frames):
        _check_frame(frame, n, f"{where} frame {t}")


def _check_frame(frame: Any, n: int, where: str) -> None:
    if not isinstance(frame, dict) or not {"robots", "bullets"} <= set(frame) <= {"robots", "bullets", "events"}:
        raise ReplayError(f"{where}: a frame gives robots, bullets and (optionally) events")
    for robot in _list(frame["robots"], f"{where}: robots", n):
        for value in _list(robot, f"{where}: a robot", _ROBOT_FIELDS):
            _number(value, f"{where}: a robot's value")
    for bullet in _list(frame["bullets"], f"{where}: bullets"):
        x, y, power, owner = _list(bullet, f"{where}: a bullet", 4)
        for value in (x, y, power):
            _number(value, f"{where}: a bullet's value")
        _index(owner, n, f"{where}: a bullet's owner")
    events = frame.get("events", {})
    if not isinstance(events, dict) or not set(events) <= set(_EVENT_FIELDS):
        raise ReplayError(f"{where}: events are some of {sorted(_EVENT_FIELDS)}")
    for kind, items in events.items():
        fields = _EVENT_FIELDS[kind]
        for item in _list(items, f"{where}: {kind}"):
            values = [item] if kind == "deaths" else _list(item, f"{where}: a {kind} event", len(fields))
            for field, value in zip(fields, values, strict=True):
                if field == "i":
                    _index(value, n, f"{where}: a {kind} event's robot")
                else:
                    _number(value, f"{where}: a {kind} event's value")
