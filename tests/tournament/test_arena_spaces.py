"""ArenaConfig.spaces gives what the arena it makes would, with no env built (the runner's up-front check)."""

from __future__ import annotations

import itertools

import pytest

from aemadm_arena.tournament import match as match_module
from aemadm_arena.tournament.entrants import parse_spec
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.tournament.runner import TournamentConfig, check_entrants

ENTRANTS = ["tracker", "ae-madm", "epsilon-greedy"]


@pytest.mark.parametrize(
    ("sizes", "obs", "act", "version"),
    list(itertools.product([(1, 1), (1, 4), (3, 2)], ["paper", "vector"], ["paper", "full"], [0, 1])),
)
def test_the_spaces_are_the_made_arenas(sizes, obs, act, version):
    arena = ArenaConfig(
        team_sizes=sizes, formation="wedge", obs_type=obs, action_type=act, max_cycles=500, version=version
    )
    for blue, red in [(None, None), (parse_spec("ae-madm"), parse_spec("tracker"))]:
        env = arena.make(blue, red)
        for agent in env.possible_agents:
            observation, action = arena.spaces(agent, blue, red)
            assert observation == env.observation_space(agent) and action == env.action_space(agent)


def test_checking_the_entrants_builds_no_env(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("an env was built to read spaces")

    monkeypatch.setattr(match_module.ArenaConfig, "make", refuse)
    config = TournamentConfig(tuple(parse_spec(s) for s in ENTRANTS), (parse_spec("rammer"),), rounds=1, seeds=1)
    check_entrants(config)


def test_in_a_v1_arena_sitting_duck_never_fires():
    from aemadm_arena.tournament.match import fight

    arena = ArenaConfig(max_cycles=300, version=1)
    rows, _ = fight(parse_spec("tracker"), parse_spec("sitting-duck"), arena, rounds=2, robot_seeds=[1, 2], env_seed=3)
    duck = [row for row in rows if row.side == "red"]
    assert all(row.bullet_damage == 0 for row in duck)  # v0's shared gunner fires for it; v1 holds its fire


def test_only_versions_0_and_1_exist_and_v0_stores_say_no_version():
    with pytest.raises(ValueError, match="the arena's version must be 0 or 1; got 2"):
        ArenaConfig(version=2)
    assert "version" not in ArenaConfig().to_dict() and ArenaConfig(version=1).to_dict()["version"] == 1
