"""Every Gymnasium id the package registers, read from the registry: the checker and whole-episode determinism."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import aemadm_arena  # noqa: F401  (registers the ids)
from aemadm_arena.envs import ENV_IDS

REGISTERED = sorted(env_id for env_id in gym.registry if env_id.startswith("aemadm_arena/"))
#: keeps an episode of the tank duel short; every other id runs with its defaults
SHORT = {"aemadm_arena/TankDuel-v0": {"max_cycles": 120}}


def test_the_registry_holds_exactly_the_packages_table():
    assert sorted(ENV_IDS) == REGISTERED


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("env_id", REGISTERED)
def test_gymnasium_check_env(env_id):
    check_env(gym.make(env_id, **SHORT.get(env_id, {})).unwrapped)


def _episode(env_id, seed):
    env = gym.make(env_id, **SHORT.get(env_id, {}))
    env.action_space.seed(seed)
    observation, _ = env.reset(seed=seed)
    trace = [np.asarray(observation if not isinstance(observation, dict) else observation["observation"])]
    done = False
    while not done:
        observation, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        trace += [np.asarray(observation if not isinstance(observation, dict) else observation["observation"]),
                  np.asarray(reward)]  # fmt: skip
        done = terminated or truncated
    return trace


@pytest.mark.parametrize("env_id", REGISTERED)
def test_a_whole_episode_is_the_same_for_the_same_seed(env_id):
    first, again = _episode(env_id, 7), _episode(env_id, 7)
    assert len(first) == len(again) and all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
