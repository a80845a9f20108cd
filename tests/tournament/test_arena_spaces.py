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
    ("sizes", "obs", "act"),
    list(itertools.product([(1, 1), (1, 4), (3, 2)], ["paper", "vector"], ["paper", "full"])),
)
def test_the_spaces_are_the_made_arenas(sizes, obs, act):
    arena = ArenaConfig(sizes, "wedge", obs, act, 500)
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
