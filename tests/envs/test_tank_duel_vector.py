"""gymnasium.make_vec("aemadm_arena/TankDuel-v0") is the batched arena, equal to SyncVectorEnv of single
TankDuel envs over whole rounds: observations, rewards, ends and infos, in both autoreset modes."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import aemadm_arena  # noqa: F401  (registers the ids)
from aemadm_arena.envs.tank_duel_vector import TankDuelVectorEnv
from aemadm_arena.errors import ArgumentValueError


def _flat(tree, prefix=""):
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


def _same(a, b):
    if isinstance(a, np.ndarray) and a.dtype == object:
        return all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return all(_same(a[k], b[k]) for k in a)
    return np.array_equal(np.asarray(a), np.asarray(b))


def _play_both(kwargs, mode, steps, num_envs=3, env_id="aemadm_arena/TankDuel-v0"):
    sync = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": mode}, **kwargs)  # fmt: skip
    batched = gym.make_vec(env_id, num_envs=num_envs, autoreset_mode=mode, **kwargs)
    assert isinstance(batched.unwrapped, TankDuelVectorEnv)
    assert batched.metadata["autoreset_mode"] is mode
    outs = [sync.reset(seed=7), batched.reset(seed=7)]
    rng, ends = np.random.default_rng(0), 0
    for step in range(steps):
        for part, (a, b) in enumerate(zip(*outs, strict=True)):
            a, b = (_flat(a), _flat(b)) if isinstance(a, dict) else ({"": a}, {"": b})
            assert set(a) == set(b), f"step {step}: keys {set(a) ^ set(b)}"
            for key in a:
                assert _same(a[key], b[key]), f"step {step}, part {part}, {key}: {a[key]} != {b[key]}"
        masks = batched.unwrapped.action_masks()
        actions = np.array([rng.choice(np.flatnonzero(m)) for m in masks])
        outs = [sync.step(actions), batched.step(actions)]
        ends += int((outs[1][2] | outs[1][3]).sum())
    return ends


@pytest.mark.parametrize(
    ("kwargs", "mode"),
    [
        ({"max_cycles": 150}, AutoresetMode.NEXT_STEP),
        ({"obs_type": "vector", "action_type": "full", "opponent": "walls", "max_cycles": 200},
         AutoresetMode.SAME_STEP),
        ({"team_sizes": (1, 2), "obs_type": ("vector", "paper"), "action_type": ("full", "paper"),
          "opponent": "spinner", "max_cycles": 120}, AutoresetMode.NEXT_STEP),
        ({"opponent": "ae-madm", "max_cycles": 100}, AutoresetMode.NEXT_STEP),  # a tabular learner, batched
        ({"opponent": "epsilon-greedy", "action_type": "full", "max_cycles": 100},
         AutoresetMode.NEXT_STEP),  # masked actions: no batch(), arena by arena
    ],
    ids=["tracker-paper", "walls-full-samestep", "spinner-1v2-mixed", "tabular-batched", "tabular-per-arena"],
)  # fmt: skip
def test_make_vec_is_sync_vector_env_of_tank_duel_step_for_step(kwargs, mode):
    assert _play_both(kwargs, mode, steps=320) >= 3  # rounds ended, and the arenas went on after them


def test_every_tabular_strategy_plays_batched_as_it_plays_alone():
    from aemadm_arena.agents._tabular_batched import BatchedTabular

    for name in ("epsilon-greedy", "epsilon-decreasing", "softmax", "softmax-sa", "ae", "vdbe", "ucb", "madm"):
        envs = gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=2, opponent=name)
        envs.reset(seed=0)
        assert isinstance(envs.unwrapped._batched["red_0"], BatchedTabular), name
        _play_both({"opponent": name, "max_cycles": 40}, AutoresetMode.NEXT_STEP, steps=45, num_envs=2)


def test_every_scripted_bot_plays_batched_as_it_plays_alone():
    for bot in ("sitting-duck", "spinner", "walls", "tracker", "rammer"):
        for types in ({}, {"obs_type": "vector", "action_type": "full"}):
            _play_both({"opponent": bot, "max_cycles": 60, **types}, AutoresetMode.NEXT_STEP, steps=70, num_envs=2)


def test_every_scripted_bot_plays_v1_batched_as_it_plays_alone():
    from aemadm_arena.agents._scripted_batched import BatchedBot

    for bot in ("sitting-duck", "spinner", "walls", "tracker", "rammer"):
        for action_type in ("full", "paper"):  # v1's layout, with its 9 gun-turn bins or the paper's moves
            types = {"obs_type": "vector", "action_type": action_type, "team_sizes": (1, 2)}
            envs = gym.make_vec("aemadm_arena/TankDuel-v1", num_envs=2, opponent=bot, **types)
            envs.reset(seed=0)
            assert isinstance(envs.unwrapped._batched["red_0"], BatchedBot), (bot, action_type)
            _play_both({"opponent": bot, "max_cycles": 60, **types}, AutoresetMode.NEXT_STEP, steps=70, num_envs=2,
                       env_id="aemadm_arena/TankDuel-v1")  # fmt: skip


def test_bad_arguments_are_refused_in_one_line():
    with pytest.raises(ArgumentValueError, match="num_envs"):
        gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=0)
    with pytest.raises(ArgumentValueError, match="autoreset_mode must be one of"):
        gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=2, autoreset_mode="Disabled")
    with pytest.raises(ArgumentValueError, match="team_sizes must be"):
        gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=2, team_sizes=(2, 1))
    envs = gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=2)
    envs.reset(seed=0)
    with pytest.raises(ArgumentValueError, match=r"arena 1: action for 'blue_0' must be an int in \[0, 4\)"):
        envs.step(np.array([0, 9]))


@pytest.mark.parametrize("algorithm", ["ppo", "dqn"])
def test_a_deterministic_deep_opponent_acts_batched_as_it_acts_alone(algorithm):
    from aemadm_arena.agents.deep import BatchedDeepPolicy, DeepAgent
    from aemadm_arena.envs.tank_duel import TankDuelEnv

    single = TankDuelEnv(opponent="tracker", make_policy="aemadm_arena.agents:make", obs_type="vector")
    space_obs, space_act = single.arena.observation_space("red_0"), single.arena.action_space("red_0")
    policy = DeepAgent(algorithm, space_obs, space_act, seed=1, params={"deterministic": True})
    batched = policy.batch(2)
    assert isinstance(batched, BatchedDeepPolicy)
    _play_both({"opponent": policy, "obs_type": "vector", "max_cycles": 60}, AutoresetMode.NEXT_STEP, steps=80,
               num_envs=2)  # fmt: skip
    observations = np.random.default_rng(0).uniform(-1, 1, (300, *space_obs.shape)).astype(np.float32)
    alone = [policy.act(row) for row in observations]
    together = policy.batch(300).act(observations, np.ones(300, dtype=bool))
    assert together.tolist() == alone


@pytest.mark.parametrize(
    "kwargs",
    [
        {"obs_type": "vector", "action_type": "full", "masked_actions": "hold_fire", "max_cycles": 80},
        {"team_sizes": (1, 2), "obs_type": "vector", "opponent": "sitting-duck", "max_cycles": 80},
        {"team_sizes": (1, 4), "obs_type": ("vector", "paper"), "action_type": ("full", "paper"), "max_cycles": 60},
    ],
    ids=["full-tracker", "1v2-sitting-duck", "1v4-mixed"],
)
def test_make_vec_of_tank_duel_v1_is_its_sync_vector_env(kwargs):
    from aemadm_arena.envs.tank_duel_vector import TankDuelVectorEnvV1

    envs = gym.make_vec("aemadm_arena/TankDuel-v1", num_envs=2, **kwargs)
    assert isinstance(envs.unwrapped, TankDuelVectorEnvV1)
    assert _play_both_v1(kwargs) >= 2


def _play_both_v1(kwargs):
    sync = gym.make_vec("aemadm_arena/TankDuel-v1", num_envs=2, vectorization_mode="sync", **kwargs)
    batched = gym.make_vec("aemadm_arena/TankDuel-v1", num_envs=2, **kwargs)
    outs = [sync.reset(seed=3), batched.reset(seed=3)]
    rng, ends = np.random.default_rng(1), 0
    for step in range(100):
        for part, (a, b) in enumerate(zip(*outs, strict=True)):
            a, b = (_flat(a), _flat(b)) if isinstance(a, dict) else ({"": a}, {"": b})
            for key in a:
                assert _same(a[key], b[key]), f"step {step}, part {part}, {key}"
        masks = batched.unwrapped.action_masks()
        actions = np.array([rng.choice(np.flatnonzero(m)) for m in masks])
        outs = [sync.step(actions), batched.step(actions)]
        ends += int((outs[1][2] | outs[1][3]).sum())
    return ends
