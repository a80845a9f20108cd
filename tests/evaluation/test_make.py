"""What the reference tables are made of: every registered learner and bot, and the deep policies."""

import json
import shutil
from pathlib import Path

import aemadm_arena.agents as agents
from aemadm_arena.evaluation.make import DEEP_TRAINING, table_entrants

V1_POLICY = Path(__file__).parents[2] / "docs" / "results" / "v1-deep-dqn" / "policies" / "dqn-seed0.npz"


def test_arena_v0_plays_its_three_deep_policies_on_the_duels_only():
    entrants = table_entrants(Path(__file__).parents[2] / "docs" / "results" / "evaluation" / "policies", "arena-v0")
    registered = [n for n in agents.names() if agents.kind(n) in ("learner", "scripted bot")]
    assert [e.label for e, _, _ in entrants] == [*registered, *DEEP_TRAINING]
    deep = entrants[len(registered) :]
    assert all(scenarios and all(s.startswith("duel-") for s in scenarios) for _, _, scenarios in deep)


def test_arena_v1_plays_each_v1_policy_of_the_folder_everywhere_and_says_how_it_was_made(tmp_path):
    shutil.copyfile(V1_POLICY, tmp_path / "dqn.npz")
    (tmp_path / "dqn.json").write_text(json.dumps({"made_by": "studies/v1_deep_baselines.py ..., seed 0"}))
    entrants = table_entrants(tmp_path, "arena-v1")
    label, made_by, scenarios = entrants[-1][0].label, entrants[-1][1], entrants[-1][2]
    assert (label, made_by, scenarios) == ("dqn", "studies/v1_deep_baselines.py ..., seed 0", None)
    assert all(scenarios is None for _, _, scenarios in entrants)
