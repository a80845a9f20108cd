"""The reference table's checks: which scenarios tell the agents apart."""

import json

from aemadm_arena.evaluation.reference import TABLE_SCHEMA, reference_table_path, separation


def _entry(label, ratios):
    scenarios = [{"name": name, "score_ratio": {"value": v, "low": lo, "high": hi}} for name, (v, lo, hi) in ratios]
    return {"entrant": {"label": label}, "scenarios": scenarios}


def test_a_scenario_separates_when_the_spread_exceeds_the_widest_interval():
    table = {
        "schema": TABLE_SCHEMA,
        "entries": [
            _entry("a", [("open", (0.2, 0.15, 0.25)), ("close", (0.50, 0.30, 0.70))]),
            _entry("b", [("open", (0.6, 0.50, 0.70)), ("close", (0.55, 0.50, 0.60))]),
            _entry("c", [("close", (0.52, 0.51, 0.53))]),  # plays only one of them
        ],
    }
    open_, close = separation(table)
    assert (open_.scenario, open_.agents, open_.best, open_.worst) == ("open", 2, "b", "a")
    assert abs(open_.spread - 0.4) < 1e-12 and abs(open_.widest - 0.2) < 1e-12 and open_.separates
    assert (close.agents, close.best, close.worst) == (3, "b", "a")
    assert abs(close.spread - 0.05) < 1e-12 and abs(close.widest - 0.4) < 1e-12 and not close.separates


def test_every_scenario_of_the_shipped_arena_v0_table_tells_its_agents_apart():
    rows = separation(json.loads(reference_table_path("arena-v0").read_text()))
    assert len(rows) == 10 and all(row.agents >= 14 for row in rows)
    assert [row.scenario for row in rows if not row.separates] == []  # the evaluation page says so


def test_an_agent_left_out_does_not_count_towards_a_scenarios_spread():
    table = {
        "schema": TABLE_SCHEMA,
        "entries": [
            _entry("a", [("s", (0.50, 0.45, 0.55))]),
            _entry("b", [("s", (0.52, 0.47, 0.57))]),
            _entry("duck", [("s", (0.0, 0.0, 0.0))]),
        ],
    }
    assert separation(table)[0].separates  # the duck's zero makes anything look separating
    (alike,) = separation(table, without=("duck",))
    assert (alike.agents, alike.worst) == (2, "a") and not alike.separates


def test_every_scenario_of_the_shipped_arena_v0_table_separates_without_the_sitting_duck():
    rows = separation(json.loads(reference_table_path("arena-v0").read_text()), without=("sitting-duck",))
    assert [row.scenario for row in rows if not row.separates] == []  # the evaluation page says so


def _v1_scores():
    table = json.loads(reference_table_path("arena-v1").read_text())
    scores = {e["entrant"]["label"]: {s["name"]: s["score_ratio"] for s in e["scenarios"]} for e in table["entries"]}
    return table, scores


def test_the_arena_v1_table_claims_the_evaluation_page_makes():
    table, scores = _v1_scores()
    assert "duel-sitting-duck" not in scores["ppo"]  # dropped: it separates nobody in v1
    assert [row.scenario for row in separation(table, without=("sitting-duck",)) if not row.separates] == []
    ranked = sorted(table["entries"], key=lambda e: -e["aggregates"]["iqm"]["value"])
    assert [e["entrant"]["label"] for e in ranked[:2]] == ["walls", "ppo"]
    assert scores["ppo"]["duel-tracker"]["low"] > 0.5  # PPO v1's median policy beats tracker 1 v 1
    assert scores["ppo"]["duel-walls"]["high"] < 0.5 and scores["ppo"]["pair-tracker"]["high"] < 0.5
    assert all(s["high"] < 0.5 for s in scores["dqn"].values())  # DQN v1 loses everywhere


def test_the_arena_v1_table_holds_every_deep_baseline_and_the_page_says_where_each_lands():
    table, scores = _v1_scores()
    deep = ("ppo", "maskable-ppo", "dqn", "ippo", "mappo")
    assert all(set(scores[name]) == set(scores["walls"]) for name in deep)  # every one plays every scenario
    made_by = {e["entrant"]["label"]: e["made_by"] for e in table["entries"]}
    assert all("the median of 10 seeds' last scores" in made_by[name] for name in deep)
    iqm = {e["entrant"]["label"]: e["aggregates"]["iqm"] for e in table["entries"]}
    assert iqm["tracker"]["low"] > iqm["maskable-ppo"]["high"]  # below tracker; above the single tables' IQMs
    assert iqm["maskable-ppo"]["value"] > max(iqm[n]["value"] for n in ("ucb", "vdbe", "ae", "epsilon-greedy"))
    assert scores["maskable-ppo"]["duel-tracker"]["low"] > 0.5  # this policy; its seeds are not shown above
    assert all(scores["ppo"][n]["value"] >= s["value"] for n, s in scores["maskable-ppo"].items())
    for name in ("ippo", "mappo"):  # the multi-agent actors lose everywhere
        assert all(s["high"] < 0.5 for s in scores[name].values())
