import json

import pytest

from aemadm_arena.arena_spec import (
    ActionType,
    ArenaOptions,
    DeadAgents,
    Formation,
    MaskedActions,
    ObsType,
    side_types,
)
from aemadm_arena.envs import tank_arena_v0


def test_strings_become_enums_that_still_read_and_print_as_the_strings():
    options = ArenaOptions(formation="wedge", obs_type=("paper", "paper"), action_type=("paper", "full"))
    assert options.formation is Formation.WEDGE and options.formation == "wedge"
    assert options.obs_type is ObsType.PAPER  # a pair that agrees is one type
    assert options.action_type == (ActionType.PAPER, ActionType.FULL)
    assert f"{options.formation}" == str(options.formation) == "wedge" and json.dumps(options.formation) == '"wedge"'
    assert options.side(1) == (ObsType.PAPER, ActionType.FULL)
    assert options.masked_actions is MaskedActions.RAISE and options.dead_agents is DeadAgents.REMOVE


def test_kwargs_are_plain_and_make_the_env_with_the_same_options():
    options = ArenaOptions(team_sizes=(1, 2), formation="box", dead_agents="keep", action_type=("full", "paper"))
    kwargs = options.kwargs()
    assert all(type(v) in (tuple, str, int, bool) for v in kwargs.values())
    env = tank_arena_v0.parallel_env(**kwargs)
    assert env.options == options and env.dead_agents == "keep" and env.action_type == ("full", "paper")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"formation": "circle"}, "formation must be one of 'line', 'column', 'wedge', 'box', 'random'"),
        ({"obs_type": "pixels"}, "obs_type must be one of 'paper', 'vector'"),
        ({"obs_type": ("paper",)}, "obs_type must be one of paper, vector or a \\(blue, red\\) pair"),
        ({"team_sizes": (1, 9)}, "team_sizes must be a pair \\(blue, red\\) of ints in \\[1, 8\\]"),
        ({"dead_agents": "bury"}, "dead_agents must be one of 'remove', 'keep'"),
        ({"max_cycles": 0}, "max_cycles"),
    ],
)
def test_bad_options_are_refused_the_way_the_env_refuses_them(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ArenaOptions(**kwargs)
    with pytest.raises(ValueError, match=message):
        tank_arena_v0.parallel_env(**kwargs)


def test_one_function_decides_each_sides_types():
    assert side_types(("paper", "paper"), (None, None), (None, None)) == ("paper", "paper")
    assert side_types(("paper", "paper"), (None, None), ("vector", "full")) == (("paper", "vector"), ("paper", "full"))
    assert side_types(("vector", "full"), ("paper", "paper"), (None, None)) == (("paper", "vector"), ("paper", "full"))
    assert side_types((("paper", "vector"), "full"), (None, None), (None, None)) == (("paper", "vector"), "full")
