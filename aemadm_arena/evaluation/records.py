"""The shapes of the evaluation's JSON files: an evaluation (schema ``aemadm-arena/evaluation/1``) and a
reference table (``aemadm-arena/reference-table/1``), field by field, as the readers and the pages use them."""

from __future__ import annotations

from typing import NotRequired, TypedDict

from aemadm_arena.tournament.entrants import EntrantRecord

__all__ = [
    "ComparisonRecord",
    "EvaluationRecord",
    "Improvement",
    "ImprovementMatrix",
    "IntervalRecord",
    "RankedRecord",
    "ReferenceTable",
    "ScenarioRecord",
    "ScenarioSpec",
    "StandingRecord",
]


class IntervalRecord(TypedDict):
    """A statistic with its 95% interval."""

    value: float
    low: float
    high: float


class Improvement(TypedDict):
    """P(X > Y); its interval where one was resampled."""

    value: float
    low: NotRequired[float]
    high: NotRequired[float]


class ScenarioSpec(TypedDict):
    """A suite's scenario as its files write it."""

    name: str
    description: str
    team_sizes: list[int]
    formation: str
    opponent: str
    teammate: str | None


class ScenarioRecord(ScenarioSpec):
    """A scenario an entrant played: its score ratio per run, their mean with its interval, its win rate."""

    score_ratio: IntervalRecord
    win_rate: float
    runs: list[float]


class ComparisonRecord(TypedDict):
    """``--against``: P(this entrant > that agent) over the scenarios both played."""

    label: str
    scenarios: int
    probability_of_improvement: IntervalRecord


class RankedRecord(TypedDict):
    label: str
    iqm: IntervalRecord


class StandingRecord(TypedDict):
    """Where an entrant lands in a reference table, with the agents just above and below."""

    rank: int
    of: int
    scenarios: int
    iqm: IntervalRecord
    above: RankedRecord | None
    below: RankedRecord | None


class EvaluationRecord(TypedDict):
    """An evaluation file's content."""

    schema: str
    suite: str
    quick: bool
    protocol: dict[str, int]
    seed: int
    entrant: EntrantRecord
    scenarios: list[ScenarioRecord]
    aggregates: dict[str, IntervalRecord]
    against: list[ComparisonRecord]
    standing: StandingRecord | None
    version: str
    made_by: NotRequired[str]  # a reference table's deep policy: the command that trained it


class ImprovementMatrix(TypedDict):
    labels: list[str]
    matrix: list[list[float]]


class ReferenceTable(TypedDict):
    """A reference table's content: evaluations of one suite and protocol, and P(row > column) of each pair."""

    schema: str
    suite: str
    protocol: dict[str, int]
    quick: bool
    made_by: str
    entries: list[EvaluationRecord]
    probability_of_improvement: ImprovementMatrix
