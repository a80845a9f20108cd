"""One match: one entrant on blue against one on red for R rounds in one arena, learners learning online.

Every match starts from its entrants' initial states and draws all its randomness from
``SeedSequence(tournament_seed, spawn_key=(label key of blue, label key of red, seed index))``: the arena's
seed and one seed per robot. A label's key is the first 8 bytes of its SHA-256, so a match depends on who
plays it, never on where they stand in the entrant list: it is independent of every other match, of the
worker that plays it, of the order it is played in, and of the entrants added to the tournament later.

Entrants from outside the package (an import path or a plugin) are watched: an exception from their
``act``/``learn`` or an action outside the action space or its mask stops the match with an
:class:`~aemadm_arena.tournament.entrants.EntrantError` naming the entrant, the robot and the round.

Time limits (:class:`TimeLimits`), as RoboRumble and cutechess keep them: an outside entrant's ``act`` or
``learn`` may take ``move`` seconds (10 by default; a move that blocks forever is stopped by a timer signal where
the match runs on a process's main thread, as every tournament worker does), and a whole match ``match``
seconds (by default 60 s a round). Passing either stops the match with a :class:`TimeLimitError` naming the
entrant (or the match) and the setting to change; 0 turns a limit off.

Per round and robot it records Robocode's score by category, the damage dealt, whether the robot survived,
whether its team won the round (its team is the last standing; a round cut off at ``max_cycles`` has no
winner), the round length in env steps and, for epsilon-based learners, the mean epsilon used.
"""

from __future__ import annotations

import json
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from typing import Any, NotRequired, Protocol, TypedDict, cast

import numpy as np

from aemadm_arena.arena_spec import ArenaOptions, DeadAgents, MaskedActions, MaskIn, side_types
from aemadm_arena.envs import tank_arena_v0, tank_arena_v1
from aemadm_arena.envs.tank_arena.replay import Recorder, Replay
from aemadm_arena.envs.tank_duel import Policy
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.scoring import score_ratio
from aemadm_arena.seeding import derive_many, label_key
from aemadm_arena.tournament.entrants import Entrant, EntrantError, EntrantPlayError
from aemadm_arena.tournament.records import ArenaRecord
from aemadm_arena.tournament.sprt import SPRT
from aemadm_arena.tournament.store import RoundRow

__all__ = [
    "ArenaConfig",
    "MatchSpec",
    "TimeLimitError",
    "TimeLimits",
    "build_policies",
    "build_roster",
    "fight",
    "play_match",
    "play_rounds",
]


def replace_types(options: ArenaOptions, obs_type: Any, action_type: Any) -> ArenaOptions:
    """``options`` with other observation and action types (checked again)."""
    import dataclasses

    return dataclasses.replace(options, obs_type=obs_type, action_type=action_type)


#: the options a tournament's loop plays with only (it reads every robot's observation dict and mask, and
#: drops a robot when it dies)
_FIXED = {"masked_actions": MaskedActions.RAISE, "dead_agents": DeadAgents.REMOVE, "action_mask_in": MaskIn.BOTH}


@dataclass(frozen=True)
class ArenaConfig(ArenaOptions):
    """The arena every match of a tournament is played in: the env's :class:`~aemadm_arena.arena_spec.ArenaOptions`
    (checked, as enums) and its ``version`` (1: ``tank_arena_v1``, one observation for any team size, the
    aimable gun)."""

    version: int = 0

    @classmethod
    def of_options(cls, options: ArenaOptions, *, version: int = 0) -> ArenaConfig:
        """The arena of ``options`` in tank_arena ``version``."""
        return cls(**{f.name: getattr(options, f.name) for f in fields(ArenaOptions)}, version=version)

    def __post_init__(self) -> None:
        super().__post_init__()  # refused here, as the env would refuse it, not in the first match
        if self.version not in (0, 1):
            raise ArgumentValueError(f"the arena's version must be 0 or 1; got {self.version!r}")
        for name, fixed in _FIXED.items():
            if getattr(self, name) is not fixed:
                raise ArgumentValueError(f"{name}: a tournament plays with {fixed}; got {getattr(self, name)}")

    def make(self, blue: Entrant | None = None, red: Entrant | None = None) -> Any:
        """The arena; a side whose entrant needs other observation or action types gets them (a checkpoint
        plays with the spaces it was made for, a tabular learner with ``paper`` ones)."""
        obs_type, action_type = self.types(blue, red)
        module = tank_arena_v1 if self.version == 1 else tank_arena_v0
        return module.parallel_env(**replace_types(self, obs_type, action_type).kwargs())

    def spaces(self, agent: str, blue: Entrant | None = None, red: Entrant | None = None) -> tuple[Any, Any]:
        """``agent``'s observation and action spaces in the arena :meth:`make` would build, from the options
        alone (:mod:`aemadm_arena.envs.tank_arena.spaces`): no env is built."""
        from aemadm_arena.envs.tank_arena import spaces

        obs_type, action_type = self.types(blue, red)
        options = replace_types(self, obs_type, action_type)
        team = 0 if agent.startswith("blue") else 1
        return (spaces.observation_space(options, team, version=self.version),
                spaces.action_space(options, team, version=self.version))  # fmt: skip

    def types(self, blue: Entrant | None, red: Entrant | None) -> tuple[Any, Any]:
        """``(obs_type, action_type)`` for the env: one type, or a ``(blue, red)`` pair where the sides differ."""
        blue_needs, red_needs = (e.needs() if e is not None else (None, None) for e in (blue, red))
        return side_types((self.obs_type, self.action_type), blue_needs, red_needs)

    def to_dict(self) -> ArenaRecord:
        """The arena as a store's configuration says it: plain values, ``friendly_fire`` only where it is on
        and v0's without ``version``, as stores made before either say it, so they resume."""
        plain = self.kwargs()
        out: ArenaRecord = {
            "team_sizes": list(self.team_sizes),
            "formation": plain["formation"],
            "obs_type": plain["obs_type"],
            "action_type": plain["action_type"],
            "max_cycles": plain["max_cycles"],
        }
        if self.friendly_fire:
            out["friendly_fire"] = True
        if self.version:
            out["version"] = self.version
        return out


#: set when a ``KeyboardInterrupt`` was raised where it could not stop the run: inside a C callback
#: (pymunk's space queries through cffi), which prints and drops it; the match loop stops at its next step
INTERRUPTED = threading.Event()


@contextmanager
def noting_interrupts() -> Iterator[None]:
    """While a run plays: a Ctrl-C that lands in a C callback (which only reports it, through
    ``sys.unraisablehook``) is noted in :data:`INTERRUPTED` instead, silently, for the loop to stop at."""
    previous = sys.unraisablehook

    def hook(unraisable: Any) -> None:
        if isinstance(unraisable.exc_value, KeyboardInterrupt):
            INTERRUPTED.set()
            return
        previous(unraisable)

    INTERRUPTED.clear()
    sys.unraisablehook = hook
    try:
        yield
    finally:
        sys.unraisablehook = previous
        INTERRUPTED.clear()


class TimeLimitError(EntrantPlayError):
    """An entrant's move, or a whole match, took longer than its time limit."""


@dataclass(frozen=True)
class TimeLimits:
    """Seconds an outside entrant's ``act`` or ``learn`` may take (``move``) and a whole match (``match``;
    None: 60 s a round); 0 turns a limit off. Limits never change what is played, only whether it finishes."""

    move: float = 10.0
    match: float | None = None

    PER_ROUND = 60.0

    def __post_init__(self) -> None:
        for name in ("move", "match"):
            value = getattr(self, name)
            if value is not None and (isinstance(value, bool) or not isinstance(value, int | float) or value < 0):
                raise EntrantError(f"the {name} time limit must be a number of seconds >= 0; got {value!r}")

    def match_seconds(self, rounds: int) -> float | None:
        """The match limit for a match of ``rounds`` rounds; None: no limit."""
        seconds = self.PER_ROUND * rounds if self.match is None else float(self.match)
        return seconds or None


@dataclass(frozen=True)
class MatchSpec:
    """What a worker needs to play one match; ``key`` orders matches, ``spawn_key`` seeds them."""

    seed_index: int
    blue: Entrant
    red: Entrant
    arena: ArenaConfig
    rounds: int
    tournament_seed: int
    sprt: SPRT | None = None
    record: int = 0  # rounds to record as a replay (changes nothing played)
    limits: TimeLimits = field(default_factory=TimeLimits)  # changes nothing played either

    @property
    def key(self) -> tuple[str, str, int]:
        return self.blue.label, self.red.label, self.seed_index

    @property
    def key_text(self) -> str:
        """The store's match key: ``["blue label", "red label", seed index]`` as JSON."""
        return json.dumps(list(self.key), ensure_ascii=False)

    @property
    def spawn_key(self) -> tuple[int, int, int]:
        return label_key(self.blue.label), label_key(self.red.label), self.seed_index


class LearningPolicy(Policy, Protocol):
    """A robot's agent that learns in the match (an outside entrant may not: who learns is asked with
    ``callable(getattr(policy, "learn", None))``)."""

    def learn(
        self, observation: Any, action: Any, reward: float, next_observation: Any, terminated: bool, info: Any
    ) -> None: ...


def build_policies(
    env: Any, blue: Entrant, red: Entrant, robot_seeds: list[int], move_limit: float = TimeLimits.move
) -> tuple[dict[str, Policy], dict[str, bool], dict[str, str]]:
    """One agent per robot (its entrant's initial state, its own seed); who learns; each robot's entrant."""
    roster = {agent: blue if agent.startswith("blue") else red for agent in env.possible_agents}
    return build_roster(env, roster, robot_seeds, move_limit)


def build_roster(
    env: Any, roster: dict[str, Entrant], robot_seeds: list[int], move_limit: float = TimeLimits.move
) -> tuple[dict[str, Policy], dict[str, bool], dict[str, str]]:
    """As :func:`build_policies`, with each robot's entrant given (``roster``: robot -> entrant), so that
    one side may mix entrants (an evaluated agent beside a scripted teammate); an outside entrant's moves
    may take ``move_limit`` seconds each (0: no limit)."""
    policies: dict[str, Policy] = {}
    learning: dict[str, bool] = {}
    entrant_of: dict[str, str] = {}
    for agent, seed in zip(env.possible_agents, robot_seeds, strict=True):
        entrant = roster[agent]
        policy = entrant.build(env.observation_space(agent), env.action_space(agent), seed=seed)
        learning[agent] = entrant.learn and callable(getattr(policy, "learn", None))  # asked before the wrapper
        if entrant.external:
            policy = _Watched(policy, entrant.label, agent, env.action_space(agent), move_limit)
        policies[agent] = policy
        entrant_of[agent] = entrant.label
    hold_fire = getattr(env, "set_hold_fire", None)  # v1: a robot whose agent never shoots holds fire
    if callable(hold_fire):
        hold_fire([agent for agent, policy in policies.items() if getattr(policy, "shoots", True) is False])
    return policies, learning, entrant_of


def play_rounds(
    env: Any,
    policies: dict[str, Policy],
    learning: dict[str, bool],
    entrant_of: dict[str, str],
    *,
    rounds: int,
    env_seed: int,
    on_round: Any = None,
    until: Callable[[list[RoundRow]], bool] | None = None,
    recorder: Recorder | None = None,
    record: int = 0,
    match_limit: float | None = None,
) -> list[RoundRow]:
    """Play ``rounds`` rounds (fewer if ``until(rows)`` says stop after a round), learners learning online
    after every step; one row per round and robot. ``recorder`` records the first ``record`` rounds (it only
    reads the env: nothing played changes). Past ``match_limit`` seconds a :class:`TimeLimitError` stops it."""
    rows: list[RoundRow] = []
    deadline = None if match_limit is None else time.monotonic() + match_limit
    for round_index in range(rounds):
        for policy in policies.values():
            if isinstance(policy, _Watched):
                policy.round = round_index
        observations, _ = env.reset(seed=env_seed if round_index == 0 else None)
        recording = recorder if round_index < record else None
        if recording is not None:
            recording.start(env, [entrant_of[a] for a in env.possible_agents])
        while env.agents:
            live = list(env.agents)
            actions = {a: policies[a].act(observations[a]) for a in live}
            following, rewards, terminations, _, infos = env.step(actions)
            for a in live:
                if learning[a]:  # a player that learns has learn (build_roster asked)
                    learner = cast(LearningPolicy, policies[a])
                    learner.learn(observations[a], actions[a], rewards[a], following[a], terminations[a], infos[a])
            observations = following
            if recording is not None:
                recording.step()
            if INTERRUPTED.is_set():  # a Ctrl-C that a C callback swallowed (see noting_interrupts)
                raise KeyboardInterrupt
            if deadline is not None and time.monotonic() > deadline:
                players = " vs ".join(dict.fromkeys(entrant_of.values()))
                raise TimeLimitError(
                    f"match {players} passed its time limit of {match_limit:g} s in round {round_index}; "
                    "raise it with --match-time-limit SECONDS (0: none)"
                )
        if recording is not None:
            recording.finish(round_index)
        rows += _round_rows(env, round_index, policies, entrant_of)
        if on_round is not None:
            on_round()
        if until is not None and until(rows):
            break
    return rows


class _TimeUp(BaseException):
    """Raised by the timer inside a move that ran too long; a BaseException, so the agent's own
    ``except Exception`` cannot swallow it."""


@contextmanager
def _move_timer(seconds: float) -> Iterator[None]:
    """Raise :class:`_TimeUp` in the running code after ``seconds`` (0: never). Timer signals reach only a
    process's main thread; elsewhere (a thread of the user's) the move is not timed."""
    if not seconds or threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def expire(_signum: int, _frame: Any) -> None:
        raise _TimeUp

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class _Watched:
    """An outside entrant's agent: its failures, illegal actions and moves past the time limit become one line
    naming it."""

    def __init__(
        self, agent: Any, label: str, robot: str, action_space: Any, move_limit: float = TimeLimits.move
    ) -> None:
        self.agent, self.label, self.robot, self.action_space = agent, label, robot, action_space
        self.move_limit = move_limit
        self.round = 0

    def _fail(self, what: str) -> EntrantPlayError:
        return EntrantPlayError(f"entrant {self.label!r} ({self.robot}, round {self.round}) {what}", self.label)

    def _too_slow(self, method: str) -> TimeLimitError:
        return TimeLimitError(
            f"entrant {self.label!r} ({self.robot}, round {self.round}) took longer than the move time limit "
            f"({self.move_limit:g} s) in {method}; raise it with --move-time-limit SECONDS (0: none)",
            self.label,
        )

    def act(self, observation: Any, action_mask: Any = None) -> Any:
        try:
            with _move_timer(self.move_limit):
                action = (
                    self.agent.act(observation) if action_mask is None else self.agent.act(observation, action_mask)
                )
        except _TimeUp:
            raise self._too_slow("act") from None
        except Exception as exc:
            raise self._fail(f"raised {type(exc).__name__} in act: {exc}") from None
        try:
            legal = bool(self.action_space.contains(action))
        except Exception:
            legal = False
        if not legal:
            raise self._fail(f"returned {action!r}, not an action of {self.action_space}")
        mask = observation.get("action_mask") if isinstance(observation, dict) else action_mask
        if mask is not None and not np.asarray(mask)[int(action)]:
            raise self._fail(f"returned action {int(action)}, which the action mask forbids")
        return action

    def learn(self, *transition: Any) -> None:
        try:
            with _move_timer(self.move_limit):
                self.agent.learn(*transition)
        except _TimeUp:
            raise self._too_slow("learn") from None
        except Exception as exc:
            raise self._fail(f"raised {type(exc).__name__} in learn: {exc}") from None

    def __getattr__(self, name: str) -> Any:
        return getattr(self.__dict__["agent"], name)


def fight(
    blue: Entrant,
    red: Entrant,
    arena: ArenaConfig,
    *,
    rounds: int,
    env_seed: int,
    robot_seeds: list[int],
    on_round: Any = None,
    until: Callable[[list[RoundRow]], bool] | None = None,
    recorder: Recorder | None = None,
    record: int = 0,
    limits: TimeLimits | None = None,
) -> tuple[list[RoundRow], dict[str, Policy]]:
    """``blue`` against ``red`` for ``rounds`` rounds in a fresh arena: the round rows and every robot's agent;
    ``recorder`` records the first ``record`` rounds. ``limits``: the time limits (default: a move's only,
    as the reproductions play; a tournament's matches have both)."""
    limits = limits if limits is not None else TimeLimits(match=0)
    env = arena.make(blue, red)
    policies, learning, entrant_of = build_policies(env, blue, red, robot_seeds, limits.move)
    rows = play_rounds(
        env,
        policies,
        learning,
        entrant_of,
        rounds=rounds,
        env_seed=env_seed,
        on_round=on_round,
        until=until,
        recorder=recorder,
        record=record,
        match_limit=limits.match_seconds(rounds),
    )
    env.close()
    return rows, policies


class MatchResult(TypedDict):
    """A played match: its key, one row per round and robot, its wall time, and its replay when the spec
    records rounds."""

    key: str
    rows: list[RoundRow]
    wall_s: float
    replay: NotRequired[Replay]


def play_match(spec: MatchSpec) -> MatchResult:
    """Play the match (see :class:`MatchResult`)."""
    start = time.perf_counter()
    env_seed, *robot_seeds = derive_many(spec.tournament_seed, 1 + sum(spec.arena.team_sizes), spec.spawn_key)
    until = None if spec.sprt is None else _sprt_decided(spec.sprt)
    recorder = Recorder(spec.key_text) if spec.record else None
    rows, _ = fight(
        spec.blue,
        spec.red,
        spec.arena,
        rounds=spec.rounds,
        env_seed=env_seed,
        robot_seeds=robot_seeds,
        until=until,
        recorder=recorder,
        record=spec.record,
        limits=spec.limits,
    )
    result: MatchResult = {"key": spec.key_text, "rows": rows, "wall_s": time.perf_counter() - start}
    if recorder is not None:
        result["replay"] = recorder.replay()
    return result


def round_shares(rows: list[RoundRow]) -> list[float]:
    """Blue's score share per robot in each round of ``rows`` (the ratings' and the SPRT's outcome)."""
    own: dict[int, list[float]] = {}
    for row in rows:
        sums = own.setdefault(row.round, [0.0, 0.0, 0.0, 0.0])
        side = 0 if row.side == "blue" else 1
        sums[side] += row.total
        sums[2 + side] += 1
    return [float(score_ratio(b / nb, r / nr)) for b, r, nb, nr in (own[k] for k in sorted(own))]


def _sprt_decided(test: SPRT) -> Callable[[list[RoundRow]], bool]:
    return lambda rows: test.decision(round_shares(rows)) is not None


def _round_rows(env: Any, round_index: int, policies: dict[str, Policy], entrant_of: dict[str, str]) -> list[RoundRow]:
    agents = env.possible_agents
    return RoundRow.of(
        env.round_result(), round_index, [entrant_of[a] for a in agents], [_mean_epsilon(policies[a]) for a in agents]
    )


def _mean_epsilon(policy: Any) -> float | None:
    mean_epsilon = getattr(policy, "mean_epsilon", None)
    epsilon = mean_epsilon() if callable(mean_epsilon) else None
    return None if epsilon is None else float(epsilon)
