"""SB3 trains on the batched TankDuel through SB3VecEnv, and train_deep's num_envs uses it."""

from __future__ import annotations

import numpy as np
import pytest

import aemadm_arena  # noqa: F401
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.training.deep import DeepTrainConfig, train_deep
from aemadm_arena.training.vec_env import SB3VecEnv, sb3_vec_env


def test_the_vec_env_speaks_sb3s_protocol():
    env = sb3_vec_env("aemadm_arena/TankDuel-v0", 4, obs_type="vector", action_type="full", max_cycles=20)
    env.seed(3)
    first = env.reset()
    assert first.shape == (4, 17) and env.observation_space.shape == (17,)
    masks = np.stack(env.env_method("action_masks"))
    assert masks.shape == (4, 60) and masks.dtype == bool
    ended = 0
    for _ in range(25):
        actions = np.array([np.flatnonzero(m)[0] for m in np.stack(env.env_method("action_masks"))])
        _, _, dones, infos = env.step(actions)
        for i in np.flatnonzero(dones):
            assert infos[i]["terminal_observation"].shape == (17,) and "TimeLimit.truncated" in infos[i]
            ended += 1
    assert ended >= 4
    env.seed(3)
    assert np.array_equal(env.reset(), first)  # seed() then reset() seeds arena i with seed + i


def test_it_refuses_a_next_step_vector_env():
    import gymnasium as gym

    with pytest.raises(ArgumentValueError, match="SameStep"):
        SB3VecEnv(gym.make_vec("aemadm_arena/TankDuel-v0", num_envs=2))


@pytest.mark.parametrize("env", ["aemadm_arena/TankDuel-v0:obs_type=vector", "CartPole-v1"])
def test_train_deep_trains_on_num_envs_copies(env):
    config = DeepTrainConfig("ppo", env=env, steps=256, num_envs=4, eval_episodes=0,
                             params=(("batch_size", 64), ("n_steps", 64)))  # fmt: skip
    trained = train_deep(config)
    assert trained.steps == 256


def test_train_deep_trains_on_tank_duel_v1_batched_and_its_checkpoint_stays_out_of_v0_arenas(tmp_path):
    from aemadm_arena.tournament.entrants import EntrantError, parse_spec
    from aemadm_arena.tournament.match import ArenaConfig

    config = DeepTrainConfig("ppo", env="aemadm_arena/TankDuel-v1:obs_type=vector:action_type=full",
                             opponent="walls", team_sizes=(1, 2), steps=128, num_envs=2, eval_episodes=0,
                             params=(("batch_size", 64), ("n_steps", 64)))  # fmt: skip
    trained = train_deep(config)
    assert trained.agent.env_id == "aemadm_arena/TankDuel-v1" and trained.agent.action_space.n == 180
    path = tmp_path / "v1.npz"
    trained.agent.save(path)
    entrant = parse_spec(str(path))
    with pytest.raises(EntrantError, match="made for 'aemadm_arena/TankDuel-v1'; its observation_space is"):
        entrant.build(*ArenaConfig(obs_type="vector", action_type="full").spaces("blue_0", entrant), seed=0)
