import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import aemadm_arena  # noqa: F401
import aemadm_arena.agents as agents
from aemadm_arena.envs.tank_duel import TankDuelEnv

VARIANTS = [
    {},
    {"team_sizes": (1, 2), "obs_type": "vector"},
    {"team_sizes": (1, 4), "formation": "wedge", "action_type": "full"},
    {"team_sizes": (1, 2), "obs_type": "vector", "action_type": "full", "opponent": "rammer"},
]


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("kwargs", VARIANTS)
def test_gymnasium_and_sb3_checkers(kwargs):
    sb3_check_env = pytest.importorskip("stable_baselines3.common.env_checker", reason="the [sb3] extra").check_env

    env = gym.make("aemadm_arena/TankDuel-v0", **kwargs)
    check_env(env.unwrapped)
    sb3_check_env(env.unwrapped)


def test_an_episode_is_one_round_and_info_has_both_scores():
    env = gym.make("aemadm_arena/TankDuel-v0", opponent="rammer")
    _, info = env.reset(seed=1)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        done = terminated or truncated
    assert total == pytest.approx(info["score"]) and info["opponents_score"] > 0
    with pytest.raises(RuntimeError, match="call reset"):
        env.unwrapped.step(0)


def test_seeded_episodes_repeat():
    def rollout():
        env = gym.make("aemadm_arena/TankDuel-v0", opponent="spinner", obs_type="vector")
        env.action_space.seed(5)
        obs, _ = env.reset(seed=5)
        out = [obs]
        for _ in range(100):
            obs, reward, term, trunc, _ = env.step(env.action_space.sample())
            out.append((obs, reward))
            if term or trunc:
                break
        return out

    a, b = rollout(), rollout()
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(
            np.asarray(x[0] if isinstance(x, tuple) else x), np.asarray(y[0] if isinstance(y, tuple) else y)
        )


def test_policy_objects_and_mappings():
    arena_policy = TankDuelEnv(opponent="tracker", make_policy=agents.make).policies
    assert arena_policy == {}  # built on reset
    env = TankDuelEnv(team_sizes=(1, 2), opponent={"red_0": "walls", "red_1": "rammer"}, make_policy=agents.make)
    env.reset(seed=0)
    assert [p.name for p in env.policies.values()] == ["walls", "rammer"]
    duck = agents.make("sitting-duck", env.arena.observation_space("red_0"), env.arena.action_space("red_0"))
    env = TankDuelEnv(opponent=duck)
    env.reset(seed=0)
    assert env.policies["red_0"] is duck


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"team_sizes": (2, 1)}, ValueError, r"team_sizes must be \(1, red\)"),
        ({"opponent": "tracker", "make_policy": None}, ValueError, "pass make_policy"),
        ({"opponent": 42, "make_policy": agents.make}, TypeError, "must be a name or have act"),
        ({"opponent": {"red_9": "tracker"}, "make_policy": agents.make}, ValueError, "exactly the red agents"),
        ({"make_policy": 3}, TypeError, "make_policy must be a callable"),
    ],
)
def test_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        TankDuelEnv(**kwargs)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_sb3_ppo_trains_on_both_action_types():
    sb3 = pytest.importorskip("stable_baselines3", reason="the [sb3] extra")

    for kwargs, policy in (
        ({"obs_type": "vector"}, "MlpPolicy"),
        ({"obs_type": "vector", "action_type": "full", "masked_actions": "hold_fire"}, "MultiInputPolicy"),
    ):
        env = gym.make("aemadm_arena/TankDuel-v0", opponent="rammer", **kwargs)
        model = sb3.PPO(policy, env, n_steps=128, batch_size=64, n_epochs=1, seed=0, device="cpu")
        model.learn(256)
        obs, _ = env.reset(seed=0)
        action, _ = model.predict(obs, deterministic=True)
        assert env.action_space.contains(int(action))
