"""tank_arena_v1 and TankDuel-v1: PettingZoo's and Gymnasium's checkers, one observation for any team size,
the aimable gun, and robots that hold fire."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test

import aemadm_arena  # noqa: F401
from aemadm_arena import arena_spec as spec
from aemadm_arena.envs import tank_arena_v1
from aemadm_arena.errors import ArgumentValueError

FIELD = {name: len(spec.OWN_FIELDS) + i for i, name in enumerate(spec.OTHER_FIELDS_V1)}
VARIANTS = [
    {"obs_type": obs, "action_type": act, "team_sizes": sizes}
    for obs in spec.ObsType.values()
    for act in spec.ActionType.values()
    for sizes in [(1, 1), (1, 4), (2, 2)]
]


@pytest.mark.parametrize("kwargs", VARIANTS, ids=lambda k: f"{k['obs_type']}-{k['action_type']}-{k['team_sizes']}")
def test_pettingzoos_checkers_pass(kwargs):
    parallel_api_test(tank_arena_v1.parallel_env(max_cycles=40, masked_actions="hold_fire", **kwargs), num_cycles=50)
    api_test(tank_arena_v1.env(max_cycles=40, masked_actions="hold_fire", **kwargs), num_cycles=40)


def test_gymnasiums_checker_passes_on_tank_duel_v1():
    for kwargs in ({}, {"obs_type": "vector", "action_type": "full"}, {"team_sizes": (1, 2), "obs_type": "vector"}):
        check_env(gym.make("aemadm_arena/TankDuel-v1", max_cycles=50, **kwargs).unwrapped, skip_render_check=True)


def test_one_observation_shape_for_every_team_size():
    shapes = {
        tank_arena_v1.parallel_env(team_sizes=sizes, obs_type="vector").observation_space("blue_0").shape
        for sizes in [(1, 1), (1, 2), (1, 4), (2, 2), (8, 8)]
    }
    assert shapes == {(spec.vector_size_v1(),)}
    assert spec.MAX_OTHERS_V1 == 2 * spec.MAX_TEAM - 1


def test_the_blocks_are_the_other_robots_nearest_living_first():
    env = tank_arena_v1.parallel_env(team_sizes=(2, 3), obs_type="vector", formation="random")
    observations, _ = env.reset(seed=4)
    world, me = env.world, env.world.robots[0]
    blocks = observations["blue_0"][len(spec.OWN_FIELDS) :].reshape(spec.MAX_OTHERS_V1, -1)
    others = sorted(world.robots[1:], key=lambda r: math.hypot(r.x - me.x, r.y - me.y))
    for block, robot in zip(blocks, others, strict=False):
        distance = math.hypot(robot.x - me.x, robot.y - me.y) / 1000.0
        assert block[0] == 1.0 and block[1] == float(robot.team != me.team)
        assert block[spec.OTHER_FIELDS_V1.index("distance")] == pytest.approx(distance, abs=1e-6)
    assert not blocks[len(others) :].any()  # the slots past the arena's robots are empty


def test_the_gun_bearing_says_how_far_off_target_the_gun_is():
    env = tank_arena_v1.parallel_env(obs_type="vector", action_type="full")
    env.reset(seed=0)
    blue, red = env.world.robots
    blue.gun_heading = math.atan2(red.x - blue.x, red.y - blue.y) + math.radians(5)
    observation = env._observe(0)["observation"]
    off = math.atan2(observation[FIELD["sin_gun_bearing"]], observation[FIELD["cos_gun_bearing"]])
    assert math.degrees(off) == pytest.approx(-5.0, abs=1e-4)


@pytest.mark.parametrize("turn", range(len(spec.GUN_TURNS_DEG_V1)))
def test_a_full_action_turns_the_gun_by_its_bin(turn):
    env = tank_arena_v1.parallel_env(action_type="full")
    env.reset(seed=0)
    before = env.world.robots[0].gun_heading
    env.step({"blue_0": spec.encode_full_action_v1(0, turn, 0), "red_0": 0})
    moved = (env.world.robots[0].gun_heading - before + math.pi) % (2 * math.pi) - math.pi
    assert math.degrees(moved) == pytest.approx(spec.GUN_TURNS_DEG_V1[turn], abs=1e-9)


def test_sitting_duck_never_fires_in_v1_but_does_in_v0():
    def red_shots(env_id):
        env = gym.make(env_id, opponent="sitting-duck", max_cycles=400)
        env.reset(seed=0)
        shots = 0
        for _ in range(400):
            _, _, terminated, truncated, _ = env.step(0)
            shots += sum(1 for shooter, _ in env.unwrapped.arena.last_events.fired if shooter != 0)
            if terminated or truncated:
                break
        return shots

    assert red_shots("aemadm_arena/TankDuel-v1") == 0
    assert red_shots("aemadm_arena/TankDuel-v0") > 0


def test_hold_fire_refuses_unknown_agents():
    with pytest.raises(ArgumentValueError, match="hold_fire names unknown agents"):
        tank_arena_v1.parallel_env(hold_fire=["red_7"])
    with pytest.raises(ArgumentValueError, match="a list of agent names"):
        tank_arena_v1.parallel_env(hold_fire="red_0")


def test_a_scripted_bot_aims_with_v1s_bins():
    env = gym.make("aemadm_arena/TankDuel-v1", opponent="tracker", obs_type="vector", action_type="full",
                   masked_actions="hold_fire", max_cycles=300)  # fmt: skip
    env.reset(seed=1)
    for _ in range(300):
        _, _, terminated, truncated, info = env.step(
            env.action_space.sample(mask=env.unwrapped.action_masks().astype(np.int8))
        )
        if terminated or truncated:
            break
    assert info["opponents_score"] > 0  # the bot hits with the gun it aims
