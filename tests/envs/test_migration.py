import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env

import aemadm_arena  # noqa: F401  (registers the ids)
from aemadm_arena.envs import ENV_IDS
from aemadm_arena.envs.migration import MigrationEnv


@pytest.mark.parametrize("layers", [2, 4, 10])
def test_gymnasium_check_env(layers):
    env = gym.make("aemadm_arena/Migration-v0", layers=layers)
    check_env(env.unwrapped, skip_render_check=False)
    assert env.observation_space == gym.spaces.Discrete(2**layers - 1, start=1)


def test_registered():
    assert "aemadm_arena/Migration-v0" in ENV_IDS and "aemadm_arena/Migration-v0" in gym.registry


def test_only_the_rightmost_leaf_pays_and_every_leaf_terminates():
    env = MigrationEnv(4)
    for leaf in range(8, 16):
        obs, _ = env.reset(seed=0)
        path = [int(b) for b in bin(leaf)[3:]]  # the moves from the root to that leaf
        total = 0.0
        for t, move in enumerate(path):
            obs, reward, terminated, truncated, info = env.step(move)
            total += reward
            assert terminated == (t == len(path) - 1) and not truncated
        assert obs == leaf and info["layer"] == 4
        assert total == (1000.0 if leaf == 15 else 0.0)


def test_heap_order_children():
    env = MigrationEnv(3)
    env.reset()
    assert env.step(0)[0] == 2
    assert env.step(1)[0] == 5


def test_whole_episodes_are_deterministic():
    def rollout(seed):
        env = gym.make("aemadm_arena/Migration-v0", layers=6)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for _ in range(50):
            obs, r, term, _trunc, _ = env.step(env.action_space.sample())
            trace.append((obs, r, term))
            if term:
                trace.append(env.reset()[0])
        return trace

    assert rollout(3) == rollout(3)


def test_ansi_render_draws_the_tree_and_the_path():
    env = MigrationEnv(4, render_mode="ansi")
    env.reset()
    for move in (1, 1, 1):
        env.step(move)
    picture = env.render()
    assert "[15]" in picture and "7" in picture and picture.count("\n") == 4
    deep = MigrationEnv(8, render_mode="ansi")
    deep.reset()
    deep.step(1)
    assert deep.render() == "1 -> 3\n"
    assert MigrationEnv(4).render() is None


def test_step_after_termination_and_bad_actions():
    env = MigrationEnv(2)
    env.reset()
    with pytest.raises(ValueError, match=r"action must be 0 \(left\) or 1 \(right\)"):
        env.step(2)
    env.step(1)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"layers": 1}, ValueError, "layers must be >= 2"),
        ({"layers": 31}, ValueError, r"layers must be an int in \[2, 30\]"),
        ({"layers": 4.0}, TypeError, "layers must be an int"),
        ({"render_mode": "rgb_array"}, ValueError, "render_mode must be one of 'ansi'"),
    ],
)
def test_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        MigrationEnv(**kwargs)
