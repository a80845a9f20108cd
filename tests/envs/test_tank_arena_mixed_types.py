"""A (blue, red) pair of observation or action types: a deep policy meets a tabular one in one arena."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium import spaces
from pettingzoo.test import parallel_api_test

from aemadm_arena.envs import tank_arena_v0


@pytest.mark.parametrize(
    ("obs_type", "action_type"),
    [(("vector", "paper"), "paper"), ("paper", ("full", "paper")), (("paper", "vector"), ("paper", "full"))],
)
def test_mixed_types_pass_the_pettingzoo_api_test(obs_type, action_type):
    parallel_api_test(tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type=obs_type, action_type=action_type))


def test_each_team_gets_its_own_spaces_masks_and_gunner():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type=("vector", "paper"), action_type=("full", "paper"))
    assert isinstance(env.observation_space("blue_0"), spaces.Dict)
    assert env.observation_space("red_1") == spaces.Discrete(320)
    assert env.action_space("blue_0").n == 60 and env.action_space("red_0").n == 4
    observations, infos = env.reset(seed=3)
    assert "action_mask" in infos["blue_0"] and "action_mask" not in infos["red_0"]
    assert isinstance(observations["red_0"], np.integer)
    world, index = env.unwrapped.world, env.unwrapped._index
    heat = {name: world.robots[index[name]].gun_heat for name in ("blue_0", "red_0")}
    fired = dict.fromkeys(heat, 0)
    while env.agents and env.cycles < 300:
        env.step(dict.fromkeys(env.agents, 0))  # blue does nothing (full action 0); red's gunner aims and fires
        for name in fired:
            now = world.robots[index[name]].gun_heat
            fired[name] += now > heat[name]  # a shot heats the gun
            heat[name] = now
    assert fired["blue_0"] == 0 and fired["red_0"] > 0


def test_one_type_given_twice_is_the_plain_env():
    assert tank_arena_v0.parallel_env(obs_type=("vector", "vector")).unwrapped.obs_type == "vector"


@pytest.mark.parametrize("value", [("vector",), ("vector", "paper", "paper"), ("vector", "pixels"), 3])
def test_bad_pairs_are_refused(value):
    with pytest.raises((ValueError, TypeError), match="obs_type"):
        tank_arena_v0.parallel_env(obs_type=value)
