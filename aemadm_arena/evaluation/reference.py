"""The reference table (every registered agent evaluated on a suite, shipped in the package) and
``--against``: the probability of improvement over the agents of an earlier evaluation or of that table.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.errors import ArgumentValueError, MissingFileError
from aemadm_arena.evaluation import aggregate
from aemadm_arena.evaluation.records import (
    ComparisonRecord,
    EvaluationRecord,
    IntervalRecord,
    RankedRecord,
    ReferenceTable,
    StandingRecord,
)
from aemadm_arena.evaluation.suite import Protocol, Scenario, Suite

__all__ = [
    "EVALUATION_SCHEMA",
    "TABLE_SCHEMA",
    "comparisons",
    "improvement_matrix",
    "load_against",
    "reference_table",
    "reference_table_path",
    "scenario_names",
    "scores_on",
    "separation",
    "shared",
]

TABLE_SCHEMA = "aemadm-arena/reference-table/1"
EVALUATION_SCHEMA = "aemadm-arena/evaluation/1"


def reference_table_path(suite: str = "arena-v0") -> Path:
    """The shipped reference table of ``suite`` (``data/SUITE-reference.json`` inside the package)."""
    return Path(str(resources.files("aemadm_arena.evaluation") / "data" / f"{suite}-reference.json"))


def _read(path: Path, flag: str) -> EvaluationRecord | ReferenceTable:
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        import difflib

        hint = " (did you mean 'reference', the shipped table?)" if difflib.get_close_matches(
            str(path), ["reference"], n=1, cutoff=0.6) else ""  # fmt: skip
        raise MissingFileError(f"{flag} {str(path)!r} does not exist{hint}") from None
    except OSError as exc:
        raise ArgumentValueError(f"{flag} {str(path)!r}: cannot be read ({exc.strerror or exc})") from None
    except (json.JSONDecodeError, UnicodeDecodeError, RecursionError) as exc:
        raise ArgumentValueError(f"{flag} {str(path)!r}: not an evaluation JSON file ({exc})") from None
    if not isinstance(data, dict) or data.get("schema") not in (EVALUATION_SCHEMA, TABLE_SCHEMA):
        found = data.get("schema") if isinstance(data, dict) else type(data).__name__
        raise ArgumentValueError(
            f"{flag} {str(path)!r}: not an evaluation or reference table (schema {found!r}; "
            f"expected {EVALUATION_SCHEMA!r} or {TABLE_SCHEMA!r})"
        )
    return cast("EvaluationRecord | ReferenceTable", data)  # the schema is checked; each field where it is read


def _entries(data: EvaluationRecord | ReferenceTable) -> list[EvaluationRecord]:
    if data["schema"] == TABLE_SCHEMA:
        return list(cast(ReferenceTable, data).get("entries", []))
    return [cast(EvaluationRecord, data)]


def scores_on(entry: EvaluationRecord, names: Sequence[str], flag: str) -> NDArray[np.float64]:
    """An evaluation's ``(runs, scenarios)`` scores for the scenarios ``names``, in that order."""
    try:
        by_name = {s["name"]: s["runs"] for s in entry["scenarios"]}
        missing = [n for n in names if n not in by_name]
        if missing:
            raise ArgumentValueError(f"{flag}: {entry['entrant']['label']!r} was not evaluated on {missing}")
        return np.array([by_name[n] for n in names], dtype=np.float64).T
    except (KeyError, TypeError, ValueError) as exc:
        if isinstance(exc, ArgumentValueError):
            raise
        raise ArgumentValueError(f"{flag}: a malformed evaluation entry ({type(exc).__name__}: {exc})") from None


def scenario_names(entry: EvaluationRecord) -> list[str]:
    """The scenarios an evaluation played (a deep policy plays only those of the arena it was trained for)."""
    return [s["name"] for s in entry["scenarios"]]


def shared(names: Sequence[str], entry: EvaluationRecord) -> list[str]:
    """The scenarios of ``names`` that ``entry`` also played, in ``names``' order."""
    theirs = set(scenario_names(entry))
    return [n for n in names if n in theirs]


def against_path(against: str | Path, suite: Suite) -> Path:
    """The file ``--against`` names: ``"reference"`` is the table shipped for ``suite``."""
    return reference_table_path(suite.name) if str(against) == "reference" else Path(against)


def load_against(
    against: str | Path, suite: Suite, scenarios: Sequence[Scenario], protocol: Protocol, quick: bool
) -> list[tuple[str, list[str], NDArray[np.float64]]]:
    """The agents of an evaluation file or reference table (``"reference"``: the shipped one) with the
    scenarios of ``scenarios`` each played and its scores on them; refused unless made on the same suite with
    the same protocol."""
    flag = "--against"
    path = against_path(against, suite)
    data = _read(path, flag)
    if data.get("suite") != suite.name:
        raise ArgumentValueError(f"{flag} {str(path)!r}: made on suite {data.get('suite')!r}, not {suite.name!r}")
    if data.get("protocol") != protocol.to_dict():
        kind = "a --quick" if quick else "a full"
        raise ArgumentValueError(
            f"{flag} {str(path)!r}: made with protocol {data.get('protocol')}, this is {kind} evaluation with "
            f"{protocol.to_dict()} (a --quick evaluation compares only with a --quick one)"
        )
    names = [s.name for s in scenarios]
    out = []
    for entry in _entries(data):
        common = shared(names, entry)
        if common:
            out.append((str(entry["entrant"]["label"]), common, scores_on(entry, common, flag)))
    if not out:
        raise ArgumentValueError(f"{flag} {str(path)!r}: no agent in it played any of the scenarios {names}")
    return out


def comparisons(evaluation: Any, previous: list[tuple[str, list[str], NDArray[np.float64]]]) -> list[ComparisonRecord]:
    """P(this entrant > each earlier agent) over the scenarios both played, with its 95% interval."""
    from aemadm_arena.seeding import derive, label_key

    columns = [s.name for s in evaluation.scenarios]
    return [
        {
            "label": label,
            "scenarios": len(common),
            "probability_of_improvement": aggregate.probability_of_improvement(
                evaluation.scores[:, [columns.index(n) for n in common]],
                scores,
                seed=derive(evaluation.seed, (label_key(label),)),
            ),
        }
        for label, common, scores in previous
    ]


def improvement_matrix(entries: Sequence[EvaluationRecord]) -> list[list[float]]:
    """P(row > column) for every pair of the entries over the scenarios both played (point estimates)."""

    def p(x: EvaluationRecord, y: EvaluationRecord) -> float:
        common = shared(scenario_names(x), y)
        a, b = scores_on(x, common, "reference table"), scores_on(y, common, "reference table")
        return aggregate.probability_of_improvement(a, b, seed=0, interval=False)["value"]

    return [[p(x, y) for y in entries] for x in entries]


def reference_table(entries: Sequence[EvaluationRecord], *, suite: str, made_by: str) -> ReferenceTable:
    """The reference table of evaluations made on one suite with one protocol."""
    if not entries:
        raise ArgumentValueError("a reference table needs at least one evaluation")
    protocols = {json.dumps(e["protocol"], sort_keys=True) for e in entries}
    suites = {e["suite"] for e in entries}
    if len(protocols) != 1 or suites != {suite}:
        raise ArgumentValueError(f"a reference table holds evaluations of one suite and protocol; got {suites}")
    return {
        "schema": TABLE_SCHEMA,
        "suite": suite,
        "protocol": entries[0]["protocol"],
        "quick": entries[0]["quick"],
        "made_by": made_by,
        "entries": list(entries),
        "probability_of_improvement": {
            "labels": [e["entrant"]["label"] for e in entries],
            "matrix": improvement_matrix(entries),
        },
    }


def duel_names(table: ReferenceTable) -> list[str]:
    """The 1 v 1 scenarios: the ones every entry of the table played (deep policies play only these)."""
    return [s["name"] for s in table["entries"][0]["scenarios"] if s["team_sizes"] == [1, 1]]


def duel_aggregates(table: ReferenceTable) -> dict[str, dict[str, IntervalRecord]]:
    """Every entry's aggregates over the 1 v 1 scenarios (seed 0): the comparison every entry can enter."""
    names = duel_names(table)
    return {
        e["entrant"]["label"]: aggregate.aggregates(scores_on(e, names, "reference table"), seed=0)
        for e in table["entries"]
    }


@dataclass(frozen=True)
class Separation:
    """Whether one scenario of a table tells its agents apart: the spread between the best and the worst
    agent's mean score ratio there must exceed the widest of their 95% intervals."""

    scenario: str
    agents: int
    best: str
    worst: str
    spread: float
    widest: float

    @property
    def separates(self) -> bool:
        return self.spread > self.widest


def separation(table: EvaluationRecord | ReferenceTable, *, without: Sequence[str] = ()) -> list[Separation]:
    """Every scenario of ``table``, in its order, over the agents that played it (less those ``without``)."""
    played: dict[str, list[tuple[str, IntervalRecord]]] = {}
    for entry in _entries(table):
        if entry["entrant"]["label"] in without:
            continue
        for scenario in entry["scenarios"]:
            played.setdefault(scenario["name"], []).append((entry["entrant"]["label"], scenario["score_ratio"]))
    result = []
    for name, rows in played.items():
        best = max(rows, key=lambda row: row[1]["value"])
        worst = min(rows, key=lambda row: row[1]["value"])
        widest = max(ratio["high"] - ratio["low"] for _, ratio in rows)
        spread = best[1]["value"] - worst[1]["value"]
        result.append(Separation(name, len(rows), best[0], worst[0], spread, widest))
    return result


def standing(evaluation: Any, against: str | Path, suite: Suite) -> StandingRecord | None:
    """Where ``evaluation``'s agent lands in the reference table ``against``, ranked by the table's own column
    (the IQM over its 1 v 1 scenarios, seed 0), with the agents just above and below; None where ``against`` is
    not a table or the evaluation did not play every one of those scenarios."""
    path = against_path(against, suite)
    data = _read(path, "--against")
    if data["schema"] != TABLE_SCHEMA:
        return None
    table = cast(ReferenceTable, data)
    names, played = duel_names(table), [s.name for s in evaluation.scenarios]
    if not set(names) <= set(played):
        return None
    iqm = aggregate.aggregates(evaluation.scores[:, [played.index(n) for n in names]], seed=0)["iqm"]
    rows: list[RankedRecord] = [{"label": label, "iqm": agg["iqm"]} for label, agg in duel_aggregates(table).items()]
    others = sorted((row for row in rows if row["label"] != evaluation.label), key=lambda row: -row["iqm"]["value"])
    above = [row for row in others if row["iqm"]["value"] > iqm["value"]]
    below = others[len(above) :]
    return {
        "rank": len(above) + 1,
        "of": len(others) + 1,
        "scenarios": len(names),
        "iqm": iqm,
        "above": above[-1] if above else None,
        "below": below[0] if below else None,
    }
