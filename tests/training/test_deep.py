"""Deep training: every env kind, same seed same policy, bad input refused before any training."""

from __future__ import annotations

import importlib
import sys

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("supersuit")

from aemadm_arena.training.deep import DeepTrainConfig, parse_env, train_deep

DUEL = "aemadm_arena/TankDuel-v0:obs_type=vector:max_cycles=200"


def _same(a, b):
    x, y = a.agent._arrays(), b.agent._arrays()
    return x.keys() == y.keys() and all(np.array_equal(x[k], y[k]) for k in x)


@pytest.mark.parametrize(
    ("algorithm", "env", "opponent"),
    [
        ("ppo", DUEL, "epsilon-decreasing"),  # a tabular red robot: it sees paper states, blue sees vectors
        ("dqn", "aemadm_arena/Migration-v0", "tracker"),
        ("maskable-ppo", DUEL + ":action_type=full", "tracker"),
        ("ppo", "aemadm_arena/tank_arena-v0:obs_type=vector:max_cycles=200", "tracker"),  # self-play
    ],
)
def test_same_seed_same_policy(algorithm, env, opponent):
    n_steps = 64 if "tank_arena" in env else 128  # self-play: 2 robots, so 2 env steps per vector step
    params = (("n_steps", n_steps),) if "ppo" in algorithm else (("learning_starts", 100),)
    config = DeepTrainConfig(
        algorithm, env, opponent=opponent, steps=640, eval_every=320, eval_episodes=1, params=params
    )
    first, second = train_deep(config), train_deep(config)
    assert _same(first, second)
    assert [steps for steps, _ in first.evaluations] == [320, 640]
    other = train_deep(DeepTrainConfig(**{**config.__dict__, "seed": 1}))
    assert not _same(first, other)


def test_the_policy_fits_the_env_it_was_trained_on():
    trained = train_deep(DeepTrainConfig("maskable-ppo", DUEL + ":action_type=full", steps=256, eval_episodes=1,
                                         params=(("n_steps", 128),)))  # fmt: skip
    agent = trained.agent
    assert agent.env_id == "aemadm_arena/TankDuel-v0" and agent.masked
    import gymnasium as gym

    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type="full", max_cycles=50)
    observation, _ = env.reset(seed=0)
    done = False
    while not done:  # the env raises on a masked action: the agent never picks one
        observation, _, terminated, truncated, _ = env.step(agent.act(observation))
        done = terminated or truncated


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (DeepTrainConfig("a2c"), "unknown deep algorithm"),
        (DeepTrainConfig("dqn", "Pendulum-v1"), "dqn needs a Discrete action space"),
        (DeepTrainConfig("maskable-ppo", "aemadm_arena/WMRServo-v0"), "needs an env with action_masks"),
        (
            DeepTrainConfig("ppo", "aemadm_arena/TankDuel-v0:action_type=full:masked_actions=raise"),
            "cannot honour the full action mask",
        ),
        (DeepTrainConfig("maskable-ppo", "aemadm_arena/tank_arena-v0"), "cannot self-play"),
        (DeepTrainConfig("ppo", "aemadm_arena/tank_arena-v0:dead_agents=remove"), "dead_agents=keep"),
        (DeepTrainConfig("ppo", "aemadm_arena/Migration-v0", opponent="rammer"), "take"),
        (DeepTrainConfig("ppo", params=(("learning_rat", 0.1),)), "no hyperparameter 'learning_rat'"),
        (DeepTrainConfig("ppo", params=(("net_arch", "64xx"),)), "widths joined by x"),
        (DeepTrainConfig("ppo", "NoSuchEnv-v9"), "not a registered Gymnasium id"),
        (DeepTrainConfig("ppo", "aemadm_arena/TankDuel-v0:opponent=rammer"), "--opponent"),
        (DeepTrainConfig("ppo", "aemadm_arena/tank_arena-v0", params=(("features", "aim"),)), "not self-play"),
        (DeepTrainConfig("ppo", "CartPole-v1", params=(("features", "aim"),)), "the tank arena's vector"),
        (DeepTrainConfig("ppo", params=(("features", "gun"),)), "features must be one of 'raw', 'aim'"),
        (DeepTrainConfig("dqn", params=(("normalize_reward", "yes"),)), "normalize_reward must be true or false"),
        (
            DeepTrainConfig("dqn", "aemadm_arena/Migration-v0", params=(("normalize_reward", True),)),
            "needs a Box observation",
        ),
        (DeepTrainConfig("ppo", params=(("relative_reward", 1),)), "relative_reward must be true or false"),
        (
            DeepTrainConfig("ppo", "aemadm_arena/tank_arena-v0", params=(("relative_reward", True),)),
            "relative_reward is for aemadm_arena/TankDuel-v0",
        ),
        (DeepTrainConfig("ppo", "CartPole-v1", params=(("relative_reward", True),)), "reads opponents_score"),
    ],
)
def test_bad_configs_are_refused_before_training(config, message):
    with pytest.raises(ValueError, match=message):
        train_deep(config)


def test_aim_features_train_a_policy_that_plays_the_raw_observation(tmp_path):
    import gymnasium as gym

    import aemadm_arena.agents as agents

    config = DeepTrainConfig("maskable-ppo", DUEL + ":action_type=full", steps=256, eval_episodes=1,
                             params=(("n_steps", 128), ("features", "aim")))  # fmt: skip
    first, second = train_deep(config), train_deep(config)
    assert _same(first, second) and first.agent.features == "aim"
    assert first.agent.policy_observation_space.shape == (19,)  # 9 own + 8 enemy fields + 2 aim
    first.agent.save(tmp_path / "aim.npz")
    loaded = agents.load(tmp_path / "aim.npz")
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type="full", max_cycles=50)
    observation, _ = env.reset(seed=0)
    done = False
    while not done:
        action = first.agent.act(observation)
        assert loaded.act(observation) == action
        observation, _, terminated, truncated, _ = env.step(action)
        done = terminated or truncated


@pytest.mark.parametrize("env", [DUEL, "aemadm_arena/tank_arena-v0:obs_type=vector:max_cycles=200"])
def test_normalize_reward_trains_on_scaled_rewards_and_is_scored_on_the_envs_own(env):
    def run(normalize, learning_rate):
        params = (("learning_starts", 100), ("learning_rate", learning_rate), ("normalize_reward", normalize))
        return train_deep(DeepTrainConfig("dqn", env, steps=400, eval_every=200, eval_episodes=1, params=params))

    frozen_plain, frozen_normalized = run(False, 0.0), run(True, 0.0)  # lr 0: the same network either way
    assert _same(frozen_plain, frozen_normalized)
    scores = [np.array(run.evaluations) for run in (frozen_plain, frozen_normalized)]
    assert np.allclose(*scores, rtol=1e-6)  # so the scores are the env's own rewards (float32 in VecNormalize)
    first, again, plain = run(True, 1e-3), run(True, 1e-3), run(False, 1e-3)
    assert _same(first, again) and not _same(first, plain)  # trained on other (scaled) rewards
    assert first.agent.hyperparameters["normalize_reward"] is True  # the checkpoint's record says so


def test_relative_reward_is_the_score_difference_per_robot_and_leaves_the_env_reward_alone():
    import gymnasium as gym

    from aemadm_arena.training.deep import RelativeReward

    for sizes in ((1, 1), (1, 2)):
        plain = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", team_sizes=sizes, max_cycles=300)
        relative = RelativeReward(gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", team_sizes=sizes,
                                           max_cycles=300))  # fmt: skip
        plain.reset(seed=5)
        relative.reset(seed=5)
        total, own, done, k = 0.0, 0.0, False, 0
        while not done:
            action = k % 4
            _, reward, *_, plain_info = plain.step(action)
            _, shaped, terminated, truncated, info = relative.step(action)
            assert info == plain_info  # the same round underneath
            total, own, done, k = total + shaped, own + reward, terminated or truncated, k + 1
        # summed over the round: own score minus the opponents' mean robot's; the env's reward: own score
        assert total == pytest.approx(info["score"] - info["opponents_score"] / sizes[1])
        assert own == pytest.approx(info["score"])
        assert info["opponents_score"] > 0  # the opponents scored, so the shaping did something
    with pytest.raises(ValueError, match="reads opponents_score"):
        RelativeReward(gym.make("CartPole-v1"))


def test_relative_reward_trains_on_other_rewards_and_is_scored_on_the_envs_own():
    def run(relative, learning_rate):
        params = (("n_steps", 128), ("learning_rate", learning_rate), ("relative_reward", relative))
        return train_deep(DeepTrainConfig("ppo", DUEL, steps=256, eval_every=128, eval_episodes=1, params=params))

    frozen_plain, frozen_relative = run(False, 0.0), run(True, 0.0)
    assert _same(frozen_plain, frozen_relative)
    assert frozen_plain.evaluations == frozen_relative.evaluations  # scored on the env's own rewards
    trained, plain = run(True, 1e-3), run(False, 1e-3)
    assert not _same(trained, plain)  # the gradient saw the shaped rewards
    assert trained.agent.hyperparameters["relative_reward"] is True  # the checkpoint's record says so


def test_parse_env_reads_kwargs_like_entrant_specs():
    assert parse_env("aemadm_arena/TankDuel-v0:action_type=full:max_cycles=50:friendly_fire=true") == (
        "aemadm_arena/TankDuel-v0",
        {"action_type": "full", "max_cycles": 50, "friendly_fire": True},
    )
    with pytest.raises(ValueError, match="key=value"):
        parse_env("aemadm_arena/TankDuel-v0:full")


def test_ppo_on_full_actions_trains_with_hold_fire_and_says_so():
    config = DeepTrainConfig("ppo", "aemadm_arena/TankDuel-v0:obs_type=vector:action_type=full:max_cycles=100",
                             steps=256, eval_episodes=0, params=(("n_steps", 128),))  # fmt: skip
    trained = train_deep(config)
    assert trained.notes and "hold_fire" in trained.notes[0]
    assert trained.agent.masked and trained.agent.action_space.n == 60


def test_the_policy_does_not_depend_on_torchs_thread_count():
    import torch

    config = DeepTrainConfig("ppo", DUEL, steps=256, eval_episodes=0, params=(("n_steps", 128), ("batch_size", 128)))
    before = torch.get_num_threads()
    try:
        torch.set_num_threads(2)
        two = train_deep(config)
        torch.set_num_threads(1)
        one = train_deep(config)
    finally:
        torch.set_num_threads(before)
    assert _same(one, two) and torch.get_num_threads() == before


OPPONENT = '''
SEEN = []


class Witness:
    """A red robot that notes the spaces it is built with, and always drives ahead."""

    def __init__(self, observation_space, action_space, *, seed=None):
        SEEN.append((observation_space, action_space))

    def act(self, observation, action_mask=None):
        return 0
'''


@pytest.mark.parametrize(
    ("env", "trains_in"),
    [
        (DUEL + ":action_type=full", None),  # MaskablePPO's own arena
        ("aemadm_arena/tank_arena-v0:obs_type=vector:max_cycles=200", "self-play"),  # its TankDuel evaluations
    ],
)
def test_a_bot_that_needs_no_types_meets_the_learner_as_it_would_in_a_tournament(env, trains_in, tmp_path,
                                                                                  monkeypatch):  # fmt: skip
    from gymnasium import spaces

    from aemadm_arena.arena_spec import DEFAULT_TYPES, N_PAPER_STATES
    from aemadm_arena.tournament.entrants import parse_spec
    from aemadm_arena.tournament.match import ArenaConfig

    (tmp_path / "witness.py").write_text(OPPONENT)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "witness", raising=False)  # each case its own, forgotten after it
    witness = importlib.import_module("witness")
    monkeypatch.setitem(sys.modules, "witness", witness)

    algorithm = "ppo" if trains_in else "maskable-ppo"
    n_steps = 64 if trains_in else 128
    train_deep(DeepTrainConfig(algorithm, env, opponent="witness:Witness", steps=n_steps, eval_every=n_steps,
                               eval_episodes=1, params=(("n_steps", n_steps),)))  # fmt: skip
    assert witness.SEEN and all(
        obs == spaces.Discrete(N_PAPER_STATES) and act == spaces.Discrete(4) for obs, act in witness.SEEN
    )
    assert (ArenaConfig.obs_type, ArenaConfig.action_type) == DEFAULT_TYPES  # what a tournament gives them
    assert parse_spec("tracker").needs() == (None, None)  # so the scripted tracker trains as it is scored
