"""Same seed, same trajectory as before the speed work (issue 12): whole episodes against recorded digests."""

from __future__ import annotations

import json

import pytest
from _support import trajectories

RECORDED = json.loads(trajectories.PATH.read_text())


@pytest.mark.parametrize("name", sorted(trajectories.CASES))
def test_the_trajectory_is_the_recorded_one(name):
    got = trajectories.run_case(name)
    assert got["steps"] == RECORDED[name]["steps"]
    assert got["final_scores"] == RECORDED[name]["final_scores"]
    assert got["sha256"] == RECORDED[name]["sha256"]


@pytest.mark.parametrize("name", sorted(trajectories.MATCHES))
def test_a_learning_match_is_the_recorded_one(name):
    assert trajectories.run_match(name) == RECORDED[name]
