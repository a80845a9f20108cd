"""The evaluation suites: fixed, versioned sets of scenarios an entrant is scored on.

A scenario is one arena with fixed opponents (and, where the evaluated agent has a teammate, a fixed
teammate: MeltingPot's focal and background players), played for a fixed number of rounds per run and a
fixed number of runs. In every run the evaluated agent starts from its initial state (a learner learns
online, as in a tournament, unless frozen with ``learn=false``) and is scored by its score ratio per robot
over the run's rounds: its own Robocode score over its own plus the opponents' mean robot's, so 0.5 is an
even fight whatever the formation (:func:`aemadm_arena.scoring.score_ratio`).

A suite's name carries its version: a change of a scenario, of the protocol or of a reference policy is a
new name (``arena-v1``), so that an evaluation file always names what it measured. ``--quick`` plays the
same scenarios with fewer runs and rounds, as a smoke run that says so; its numbers are not comparable with
a full evaluation's.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from functools import cache

from aemadm_arena.arena_spec import ArenaOptions, Formation
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.evaluation.records import ScenarioSpec
from aemadm_arena.tournament.entrants import REFERENCE_POLICIES, Entrant, reference_path, resolve_spec

__all__ = ["REFERENCE_POLICIES", "SUITES", "Protocol", "Scenario", "Suite", "get_suite", "reference_path"]


@cache
def opponent(spec: str) -> Entrant:
    """The entrant of a scenario's opponent or teammate spec: a registry name, or ``reference:NAME`` (a
    shipped reference policy, frozen; :func:`~aemadm_arena.tournament.entrants.resolve_spec`)."""
    return resolve_spec(spec)


@dataclass(frozen=True)
class Protocol:
    """How much is played: ``runs`` independent runs of ``rounds`` rounds per scenario, rounds cut at
    ``max_cycles`` env steps."""

    runs: int
    rounds: int
    max_cycles: int

    def to_dict(self) -> dict[str, int]:
        return {"runs": self.runs, "rounds": self.rounds, "max_cycles": self.max_cycles}


@dataclass(frozen=True)
class Scenario:
    """One arena of a suite: the evaluated agent is ``blue_0``; ``teammate`` drives the other blue robots,
    ``opponent`` every red robot."""

    name: str
    description: str
    opponent: str
    #: its team sizes and formation (the protocol sets the round length)
    arena: ArenaOptions = field(default_factory=ArenaOptions)
    teammate: str | None = None

    @property
    def team_sizes(self) -> tuple[int, int]:
        return self.arena.team_sizes

    @property
    def red(self) -> int:
        return self.arena.team_sizes[1]

    def to_dict(self) -> ScenarioSpec:
        return {
            "name": self.name,
            "description": self.description,
            "team_sizes": list(self.team_sizes),
            "formation": str(self.arena.formation),
            "opponent": self.opponent,
            "teammate": self.teammate,
        }


@dataclass(frozen=True)
class Suite:
    """A named, versioned set of scenarios with its protocol (and the smaller ``--quick`` one)."""

    name: str
    scenarios: tuple[Scenario, ...]
    protocol: Protocol
    quick: Protocol
    version: int = 0  # the arena's: 1 is tank_arena_v1 (one observation for any team size, the aimable gun)

    def scenario_names(self) -> list[str]:
        return [s.name for s in self.scenarios]

    def select(self, names: list[str] | None) -> tuple[Scenario, ...]:
        """The scenarios named (all of them for None), in the suite's order; an unknown name is refused."""
        if names is None:
            return self.scenarios
        known = self.scenario_names()
        for name in names:
            if name not in known:
                close = difflib.get_close_matches(name, known, n=2, cutoff=0.5)
                hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
                raise ArgumentValueError(
                    f"--scenarios: {self.name} has no scenario {name!r}{hint} (it has: {', '.join(known)})"
                )
        if len(set(names)) != len(names) or not names:
            raise ArgumentValueError(f"--scenarios must name distinct scenarios of {self.name}; got {names}")
        return tuple(s for s in self.scenarios if s.name in names)


def _duels(version: int = 0) -> tuple[Scenario, ...]:
    # In tank_arena_v1 the sitting duck never fires, so every agent that scores at all scores 1.0 against it
    # (measured over the 14 other agents of a first arena-v1 table: spread 0.000): it tells nobody apart.
    duck = {"sitting-duck": "a robot that never moves; with the paper's actions the shared gunner fires for it"}
    bots = {
        **(duck if version == 0 else {}),
        "spinner": "drives in circles (Robocode's SpinBot)",
        "walls": "drives along the walls (Robocode's Walls)",
        "tracker": "closes to 100-150 px of its enemy and holds there (Robocode's Tracker)",
        "rammer": "drives straight at its enemy to ram it",
    }
    scripted = tuple(Scenario(f"duel-{bot}", f"1 v 1 against {bot}: {text}", bot) for bot, text in bots.items())
    references = tuple(
        Scenario(f"duel-reference-{name}", f"1 v 1 against the frozen reference policy: {text}", f"reference:{name}")
        for name, text in REFERENCE_POLICIES.items()
    )
    return scripted + references


def _wedge(red: int) -> ArenaOptions:
    return ArenaOptions(team_sizes=(1, red), formation=Formation.WEDGE)


def _scenarios(version: int) -> tuple[Scenario, ...]:
    return (
        *_duels(version),
        Scenario("wedge2-tracker", "1 v 2 against a wedge of two trackers", "tracker", _wedge(2)),
        Scenario("wedge4-tracker", "1 v 4 against a wedge of four trackers", "tracker", _wedge(4)),
        Scenario(
            "pair-tracker",
            "2 v 2: the evaluated agent beside a tracker teammate, against two trackers (only its own robot scores)",
            "tracker",
            ArenaOptions(team_sizes=(2, 2)),
            teammate="tracker",
        ),
    )


ARENA_V0 = Suite(
    name="arena-v0",
    scenarios=_scenarios(0),
    protocol=Protocol(runs=10, rounds=10, max_cycles=1000),
    quick=Protocol(runs=2, rounds=2, max_cycles=300),
)
#: arena-v0's scenarios in tank_arena_v1, where v1 policies (ippo, mappo, TankDuel-v1 checkpoints) play, less
#: duel-sitting-duck (the duck never fires there, so it separates no agents)
ARENA_V1 = Suite(name="arena-v1", scenarios=_scenarios(1), protocol=ARENA_V0.protocol, quick=ARENA_V0.quick, version=1)

SUITES = {suite.name: suite for suite in (ARENA_V0, ARENA_V1)}


def get_suite(name: str) -> Suite:
    """The suite called ``name``; an unknown one is refused with the known names."""
    if name not in SUITES:
        raise ArgumentValueError(f"--suite: unknown suite {name!r} (known: {', '.join(SUITES)})")
    return SUITES[name]
