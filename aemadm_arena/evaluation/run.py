"""Evaluate one entrant on a suite: every scenario's runs, scored, aggregated, compared.

Run ``r`` of scenario ``s`` draws all its randomness from ``SeedSequence(seed, spawn_key=(label key of s,
r))`` (the arena's seed, then one per robot): it depends on neither the worker that plays it, nor the
other scenarios selected, nor the order, so the same seed gives the same numbers on any worker count.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import aemadm_arena
from aemadm_arena.evaluation import aggregate
from aemadm_arena.evaluation.records import ComparisonRecord, EvaluationRecord, StandingRecord
from aemadm_arena.evaluation.reference import EVALUATION_SCHEMA, comparisons, load_against, standing
from aemadm_arena.evaluation.suite import Protocol, Scenario, Suite, get_suite, opponent
from aemadm_arena.jobs import run_jobs
from aemadm_arena.scoring import score_ratio
from aemadm_arena.seeding import derive, derive_many, label_key
from aemadm_arena.tournament.entrants import Entrant, EntrantRecord, check_builds, parse_spec
from aemadm_arena.tournament.match import ArenaConfig, build_roster, play_rounds

__all__ = ["SCHEMA", "Evaluation", "RunJob", "evaluate", "play_run"]

SCHEMA = EVALUATION_SCHEMA


@dataclass(frozen=True)
class RunJob:
    """One run of one scenario."""

    scenario: str
    run: int


def _arena(scenario: Scenario, protocol: Protocol, version: int = 0) -> ArenaConfig:
    return ArenaConfig.of_options(replace(scenario.arena, max_cycles=protocol.max_cycles), version=version)


def _roster(env: Any, focal: Entrant, scenario: Scenario) -> dict[str, Entrant]:
    """blue_0 is the evaluated agent, the other blue robots its teammate, every red robot the opponent."""
    red = opponent(scenario.opponent)
    mate = opponent(scenario.teammate) if scenario.teammate else red
    return {
        robot: focal if robot == "blue_0" else mate if robot.startswith("blue") else red
        for robot in env.possible_agents
    }


def play_run(entrant: Entrant, suite: Suite, protocol: Protocol, seed: int, job: RunJob) -> NDArray[np.float64]:
    """One run: per round, the evaluated robot's score, the opponents' mean robot's score and whether its side
    won (a ``(rounds, 3)`` array)."""
    (scenario,) = suite.select([job.scenario])
    arena = _arena(scenario, protocol, suite.version)
    env = arena.make(entrant, opponent(scenario.opponent))
    env_seed, *robot_seeds = derive_many(seed, 1 + sum(scenario.team_sizes), (label_key(scenario.name), job.run))
    policies, learning, entrant_of = build_roster(env, _roster(env, entrant, scenario), robot_seeds)
    rows = play_rounds(env, policies, learning, entrant_of, rounds=protocol.rounds, env_seed=env_seed)
    env.close()
    per_round = np.zeros((protocol.rounds, 3))
    for row in rows:
        if row.robot == "blue_0":
            per_round[row.round, 0] = row.total
            per_round[row.round, 2] = row.won
        elif row.side == "red":
            per_round[row.round, 1] += row.total / scenario.red
    return per_round


def check_fits(entrant: Entrant, suite: Suite, scenarios: tuple[Scenario, ...], protocol: Protocol) -> None:
    """Build the evaluated agent once for every scenario's spaces, so that a policy made for other spaces
    (or an agent that fails to build) is refused before anything is played."""
    for scenario in scenarios:
        spaces = _arena(scenario, protocol, suite.version).spaces("blue_0", entrant, opponent(scenario.opponent))
        check_builds(entrant, spaces, f"play {suite.name}/{scenario.name}")


@dataclass(frozen=True)
class Evaluation:
    """An entrant's scores on a suite: ``scores[run, scenario]`` is its per-robot score ratio in that run,
    ``wins`` the fraction of that run's rounds its side won."""

    entrant: EntrantRecord
    suite: str
    scenarios: tuple[Scenario, ...]
    protocol: Protocol
    seed: int
    quick: bool
    scores: NDArray[np.float64] = field(repr=False)
    wins: NDArray[np.float64] = field(repr=False)
    against: tuple[ComparisonRecord, ...] = ()
    standing: StandingRecord | None = None  # where it lands in a reference table it was compared with

    @property
    def label(self) -> str:
        return str(self.entrant["label"])

    def to_json(self) -> EvaluationRecord:
        """The evaluation file's content (schema :data:`SCHEMA`): the same seed gives the same bytes."""
        stats_seed = derive(self.seed, (label_key("statistics"),))
        intervals = aggregate.per_scenario(self.scores, seed=stats_seed)
        return {
            "schema": SCHEMA,
            "suite": self.suite,
            "quick": self.quick,
            "protocol": self.protocol.to_dict(),
            "seed": self.seed,
            "entrant": self.entrant,
            "scenarios": [
                {
                    **s.to_dict(),
                    "score_ratio": interval,
                    "win_rate": float(self.wins[:, j].mean()),
                    "runs": [float(v) for v in self.scores[:, j]],
                }
                for j, (s, interval) in enumerate(zip(self.scenarios, intervals, strict=True))
            ],
            "aggregates": aggregate.aggregates(self.scores, seed=stats_seed),
            "against": list(self.against),
            "standing": self.standing,
            "version": aemadm_arena.__version__,
        }


def evaluate(
    spec: str | Entrant,
    suite: str = "arena-v0",
    *,
    seed: int = 0,
    quick: bool = False,
    scenarios: list[str] | None = None,
    workers: int | None = None,
    against: str | Path | None = None,
) -> Evaluation:
    """Play ``spec`` (an entrant spec or :class:`Entrant`) on ``suite``'s scenarios and score it.

    ``quick`` plays the suite's smoke protocol; ``scenarios`` selects some by name; ``against`` (an
    evaluation file, a reference table, or ``"reference"`` for the shipped one) adds the probability of
    improvement over each agent in it. Everything is checked before a round is played.
    """
    the_suite = get_suite(suite)
    entrant = parse_spec(spec) if isinstance(spec, str) else spec
    chosen = the_suite.select(scenarios)
    protocol = the_suite.quick if quick else the_suite.protocol
    previous = load_against(against, the_suite, chosen, protocol, quick) if against is not None else None
    check_fits(entrant, the_suite, chosen, protocol)
    jobs = [RunJob(s.name, r) for s in chosen for r in range(protocol.runs)]
    results = dict(run_jobs(partial(play_run, entrant, the_suite, protocol, seed), jobs, workers=workers, desc="runs"))
    per_round = np.array([[results[RunJob(s.name, r)] for s in chosen] for r in range(protocol.runs)])
    scores = score_ratio(per_round[..., 0].sum(axis=-1), per_round[..., 1].sum(axis=-1))
    evaluation = Evaluation(
        entrant.describe(), the_suite.name, chosen, protocol, seed, quick, scores, per_round[..., 2].mean(axis=-1)
    )
    if previous is not None:
        evaluation = replace(
            evaluation,
            against=tuple(comparisons(evaluation, previous)),
            standing=standing(evaluation, against, the_suite) if against is not None else None,
        )
    return evaluation
