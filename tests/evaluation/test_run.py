"""Evaluating an entrant: fixed seeds, the same numbers on any worker count, bad input refused up front."""

import json

import numpy as np
import pytest

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.evaluation import REFERENCE_POLICIES, SUITES, evaluate, get_suite, reference_table_path
from aemadm_arena.evaluation.report import markdown
from aemadm_arena.evaluation.suite import opponent, reference_path
from aemadm_arena.tournament.entrants import EntrantError

TWO = ["duel-tracker", "pair-tracker"]


@pytest.fixture(scope="module")
def quick():
    return evaluate("epsilon-greedy", quick=True, scenarios=TWO, workers=1)


def test_scores_are_score_ratios_per_run_and_scenario(quick):
    protocol = get_suite("arena-v0").quick
    assert quick.scores.shape == (protocol.runs, 2)
    assert ((quick.scores >= 0) & (quick.scores <= 1)).all()
    data = quick.to_json()
    assert [s["name"] for s in data["scenarios"]] == TWO
    assert data["quick"] and data["protocol"] == protocol.to_dict()
    for j, s in enumerate(data["scenarios"]):
        assert s["runs"] == quick.scores[:, j].tolist()
        assert s["score_ratio"]["value"] == pytest.approx(np.mean(s["runs"]))


def test_same_seed_same_bytes_on_any_worker_count(quick):
    again = evaluate("epsilon-greedy", quick=True, scenarios=TWO, workers=2)
    assert json.dumps(again.to_json(), sort_keys=True) == json.dumps(quick.to_json(), sort_keys=True)


def test_a_scenario_does_not_depend_on_the_others_selected(quick):
    alone = evaluate("epsilon-greedy", quick=True, scenarios=["pair-tracker"], workers=1)
    np.testing.assert_array_equal(alone.scores[:, 0], quick.scores[:, 1])


def test_another_seed_plays_other_rounds(quick):
    other = evaluate("epsilon-greedy", quick=True, scenarios=TWO, seed=1, workers=1)
    assert not np.array_equal(other.scores, quick.scores)


def test_against_itself_is_an_even_chance(quick, tmp_path):
    path = tmp_path / "evaluation.json"
    path.write_text(json.dumps(quick.to_json()))
    again = evaluate("epsilon-greedy", quick=True, scenarios=TWO, workers=1, against=path)
    (row,) = again.to_json()["against"]
    assert row["label"] == "epsilon-greedy"
    assert row["probability_of_improvement"]["value"] == 0.5
    assert "Probability of improvement" in markdown(again.to_json())


def test_against_another_protocol_is_refused_before_playing(quick, tmp_path):
    path = tmp_path / "evaluation.json"
    path.write_text(json.dumps(quick.to_json()))
    with pytest.raises(ArgumentValueError, match="a --quick evaluation compares only with a --quick one"):
        evaluate("epsilon-greedy", scenarios=TWO, against=path)


@pytest.mark.parametrize(
    ("content", "message"),
    [("not json", "not an evaluation JSON file"), ('{"schema": "x"}', "not an evaluation or reference table")],
)
def test_against_a_file_that_is_not_one_is_refused(tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(ArgumentValueError, match=message):
        evaluate("tracker", quick=True, against=path)


def test_against_another_suite_version_is_refused(quick, tmp_path):
    path = tmp_path / "evaluation.json"
    path.write_text(json.dumps({**quick.to_json(), "suite": "arena-v9"}))
    with pytest.raises(ArgumentValueError, match="made on suite 'arena-v9', not 'arena-v0'"):
        evaluate("tracker", quick=True, scenarios=TWO, against=path)


def test_unknown_suite_and_scenario_are_refused_with_the_known_names():
    with pytest.raises(ArgumentValueError, match=r"unknown suite 'arena-v9' \(known: arena-v0, arena-v1\)"):
        evaluate("tracker", "arena-v9")
    with pytest.raises(ArgumentValueError, match="did you mean 'duel-tracker'"):
        evaluate("tracker", scenarios=["duel-trakcer"])


def test_a_policy_for_other_spaces_is_refused_before_playing(tmp_path):
    import gymnasium as gym

    import aemadm_arena.agents as agents

    env = gym.make("aemadm_arena/Migration-v0")
    path = tmp_path / "migration.npz"
    agents.make("epsilon-greedy", env.observation_space, env.action_space, seed=0).save(path)
    with pytest.raises(EntrantError, match="observation_space is Discrete"):
        evaluate(str(path), quick=True, scenarios=["duel-tracker"])


def test_the_reference_policies_ship_and_load_frozen():
    for name in REFERENCE_POLICIES:
        assert reference_path(name).is_file()
        entrant = opponent(f"reference:{name}")
        assert entrant.learn is False and entrant.label == f"reference:{name}"
        assert entrant.needs() == ("paper", "paper")


def test_suite_names_are_unique_and_documented():
    from pathlib import Path

    page = (Path(__file__).parents[2] / "docs" / "evaluation.md").read_text()
    for suite in SUITES.values():
        names = suite.scenario_names()
        assert len(set(names)) == len(names)
        assert suite.name in page
        for name in names:
            assert f"`{name}`" in page


def test_against_a_table_compares_over_the_scenarios_each_agent_played(quick, tmp_path):
    from aemadm_arena.evaluation.reference import reference_table

    data = quick.to_json()
    partial = {**data, "entrant": {**data["entrant"], "label": "duels-only"}, "scenarios": data["scenarios"][:1]}
    table = reference_table([data, partial], suite="arena-v0", made_by="test")
    path = tmp_path / "table.json"
    path.write_text(json.dumps(table))
    rows = evaluate("epsilon-greedy", quick=True, scenarios=TWO, workers=1, against=path).to_json()["against"]
    assert [(r["label"], r["scenarios"]) for r in rows] == [("epsilon-greedy", 2), ("duels-only", 1)]
    assert table["probability_of_improvement"]["matrix"] == [[0.5, 0.5], [0.5, 0.5]]


def test_the_reference_table_ships_with_every_registered_agent():
    import aemadm_arena.agents as agents

    table = json.loads(reference_table_path("arena-v0").read_text())
    labels = [e["entrant"]["label"] for e in table["entries"]]
    assert set(agents.names()) <= set(labels)
    assert table["protocol"] == get_suite("arena-v0").protocol.to_dict()
    assert len(table["probability_of_improvement"]["matrix"]) == len(labels)
    duels = {s.name for s in get_suite("arena-v0").scenarios if s.team_sizes == (1, 1)}
    for entry in table["entries"]:
        played = {s["name"] for s in entry["scenarios"]}
        assert played == set(get_suite("arena-v0").scenario_names()) or played == duels


def test_the_shipped_table_is_what_the_code_plays_now():
    """One scenario of one bot, rerun at the table's protocol: the shipped numbers are this code's."""
    table = json.loads(reference_table_path("arena-v0").read_text())
    entry = next(e for e in table["entries"] if e["entrant"]["label"] == "spinner")
    shipped = next(s for s in entry["scenarios"] if s["name"] == "duel-sitting-duck")
    rerun = evaluate("spinner", scenarios=["duel-sitting-duck"], workers=1)
    assert rerun.scores[:, 0].tolist() == shipped["runs"]


def test_against_a_table_says_where_the_agent_lands_by_the_tables_own_column(quick, tmp_path):
    from aemadm_arena.evaluation.reference import reference_table

    data = quick.to_json()
    strong = {**data, "entrant": {**data["entrant"], "label": "strong"},
              "scenarios": [{**s, "runs": [0.9] * len(s["runs"])} for s in data["scenarios"]]}  # fmt: skip
    weak = {**data, "entrant": {**data["entrant"], "label": "weak"},
            "scenarios": [{**s, "runs": [0.1] * len(s["runs"])} for s in data["scenarios"]]}  # fmt: skip
    path = tmp_path / "table.json"
    path.write_text(json.dumps(reference_table([strong, weak], suite="arena-v0", made_by="test")))
    again = evaluate("epsilon-greedy", quick=True, scenarios=TWO, workers=1, against=path).to_json()
    standing = again["standing"]
    assert (standing["rank"], standing["of"], standing["scenarios"]) == (2, 3, 1)  # duel-tracker is the 1 v 1
    assert standing["above"]["label"] == "strong" and standing["below"]["label"] == "weak"
    text = markdown(again)
    assert "**Where it lands:** rank 2 of 3 in the reference table" in text and "above it: strong" in text
    assert "scenarios both played" in text
    assert "1.00 (every resample gives it: no spread for an interval)" in text  # P(better than weak) is certain
