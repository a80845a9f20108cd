import itertools

import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.agents import Agent
from aemadm_arena.envs import tank_arena_v0

BOTS = [name for name in agents.names() if agents.describe(name)["kind"] == "scripted bot"]
MODES = [{"obs_type": o, "action_type": a} for o, a in itertools.product(("paper", "vector"), ("paper", "full"))]


def test_every_design_bot_is_registered():
    assert {"sitting-duck", "spinner", "walls", "tracker", "rammer"} <= set(BOTS)


def battle(blue, red, rounds=4, seed=0, **kwargs):
    """Both teams' summed scores over some rounds, and the blue policy's positions."""
    env = tank_arena_v0.parallel_env(**kwargs)
    env.reset(seed=seed)
    policies = {
        a: agents.make(blue if a.startswith("blue") else red, env.observation_space(a), env.action_space(a), seed=1)
        for a in env.possible_agents
    }
    totals, positions = {"blue": 0.0, "red": 0.0}, []
    for _ in range(rounds):
        observations, _ = env.reset()
        while env.agents:
            actions = {}
            for agent in env.agents:
                action = policies[agent].act(observations[agent])
                assert env.action_space(agent).contains(action)
                actions[agent] = action
            observations, rewards, _, _, _ = env.step(actions)
            for agent, r in rewards.items():
                totals[agent.split("_")[0]] += r
            positions.append((env.world.robots[0].x, env.world.robots[0].y))
    return totals, np.array(positions)


@pytest.mark.parametrize("mode", MODES, ids=lambda m: f"{m['obs_type']}-{m['action_type']}")
@pytest.mark.parametrize("bot", BOTS)
def test_every_bot_plays_valid_actions_in_every_slot_and_mode(bot, mode):
    for blue, red in ((bot, "tracker"), ("tracker", bot)):
        battle(blue, red, rounds=1, team_sizes=(1, 2), max_cycles=150, **mode)


def test_rammer_and_tracker_beat_a_sitting_duck():
    for bot in ("rammer", "tracker"):
        scores, _ = battle(bot, "sitting-duck", obs_type="vector", action_type="full")
        assert scores["blue"] > 3 * scores["red"]


def test_walls_keeps_to_the_walls():
    _, xy = battle("walls", "sitting-duck", rounds=1, obs_type="vector", max_cycles=600)
    to_wall = np.minimum.reduce([xy[:, 0], 800 - xy[:, 0], xy[:, 1], 600 - xy[:, 1]])
    assert np.median(to_wall[100:]) < 80


def test_sitting_duck_stays_put():
    _, xy = battle("sitting-duck", "sitting-duck", rounds=1, max_cycles=200)
    assert np.ptp(xy, axis=0).max() == 0.0


@pytest.mark.parametrize("bot", BOTS)
def test_bots_meet_the_protocol_and_round_trip(bot, tmp_path):
    env = tank_arena_v0.parallel_env(obs_type="vector", action_type="full")
    policy = agents.make(bot, env.observation_space("blue_0"), env.action_space("blue_0"), seed=3)
    assert isinstance(policy, Agent)
    observations, _ = env.reset(seed=0)
    for _ in range(5):
        policy.act(observations["blue_0"])
    policy.learn(0, 0, 0.0, 0, False, {})  # a no-op
    policy.save(tmp_path / "bot.npz")
    clone = agents.load(tmp_path / "bot.npz")
    assert type(clone) is type(policy) and clone.steps == policy.steps
    assert clone.act(observations["blue_0"]) == policy.act(observations["blue_0"])


def test_bots_refuse_other_action_spaces():
    with pytest.raises(TypeError, match=r"Discrete\(4\), Discrete\(60\) or \(v1\) Discrete\(180\)"):
        agents.make("tracker", spaces.Discrete(320), spaces.Discrete(3))
