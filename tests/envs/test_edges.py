"""Envs at their edges: numpy seeds, bool actions, steps after the end, bad AEC actions (one clear error each)."""

import re

import gymnasium as gym
import numpy as np
import pytest

import aemadm_arena  # noqa: F401
from aemadm_arena.envs import ENV_IDS, tank_arena_v0


@pytest.mark.parametrize("env_id", list(ENV_IDS))
def test_every_gymnasium_env_takes_a_numpy_integer_seed(env_id):
    a, _ = gym.make(env_id).reset(seed=np.int64(3))
    b, _ = gym.make(env_id).reset(seed=3)
    np.testing.assert_array_equal(np.asarray(a if not isinstance(a, dict) else a["observation"]),
                                  np.asarray(b if not isinstance(b, dict) else b["observation"]))  # fmt: skip


@pytest.mark.parametrize("make", [tank_arena_v0.parallel_env, tank_arena_v0.env])
def test_the_arena_takes_a_numpy_integer_seed(make):
    make().reset(seed=np.int64(3))
    with pytest.raises(TypeError, match="seed must be an int"):
        make().reset(seed=True)


def test_migration_rejects_a_bool_action():
    env = gym.make("aemadm_arena/Migration-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be 0 \(left\) or 1 \(right\); got True"):
        env.step(True)


@pytest.mark.parametrize("env_id", ["aemadm_arena/WMRServo-v0", "aemadm_arena/WMRServoReal-v0"])
def test_wmr_refuses_steps_after_its_episode_ended(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(4)
        done = terminated or truncated
    with pytest.raises(RuntimeError, match="after the episode ended"):
        env.step(4)
    env.reset(seed=1)
    env.step(4)  # a reset makes it usable again


def test_the_aec_arena_names_the_agent_and_the_value_of_a_bad_action():
    env = tank_arena_v0.env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action for 'blue_0' must be in Discrete\(4\); got 99"):
        env.step(99)


@pytest.mark.parametrize("how", ["deepcopy", "pickle"])
def test_a_copy_keeps_the_mask_aware_sample_and_continues_exactly_like_the_original(how, monkeypatch):
    import copy
    import pickle

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = tank_arena_v0.parallel_env(action_type="full", obs_type="vector", render_mode="rgb_array")
    env.reset(seed=0)
    env.render()  # a renderer holds fonts and surfaces, which cannot be copied
    for _ in range(10):
        env.step({a: env.action_space(a).sample() for a in env.agents})
    twin = copy.deepcopy(env) if how == "deepcopy" else pickle.loads(pickle.dumps(env))
    for _ in range(200):
        mask = twin.action_mask("blue_0")
        assert mask[twin.action_space("blue_0").sample()]  # never a masked action
    rng = np.random.default_rng(0)
    for _ in range(60):
        if not env.agents:
            break
        actions = {a: int(rng.integers(60)) & ~3 for a in env.agents}  # never fire: always allowed
        first, second = env.step(actions), twin.step(actions)
        for a in first[0]:
            np.testing.assert_array_equal(first[0][a]["observation"], second[0][a]["observation"])
        assert first[1] == second[1]
    assert twin.render().shape == env.render().shape


@pytest.mark.parametrize("pose", [(1.5, 0.0), ("a", 0, 0), (float("nan"), 0.0, 0.0), (True, 0.0, 0.0), 3.0])
def test_a_bad_wmr_pose_is_named(pose):
    env = gym.make("aemadm_arena/WMRServo-v0")
    with pytest.raises(
        ValueError, match=r"options\['pose'\] must be three finite numbers .* got " + re.escape(repr(pose))
    ):
        env.reset(seed=0, options={"pose": pose})


def test_a_wmr_pose_that_cannot_see_the_target_is_named():
    env = gym.make("aemadm_arena/WMRServo-v0")
    with pytest.raises(ValueError, match=r"pose \(1\.5, 0\.0, 3\.0\) does not see all four corners"):
        env.reset(seed=0, options={"pose": (1.5, 0.0, 3.0)})


def test_an_unwrapped_tank_duel_says_step_before_reset():
    env = gym.make("aemadm_arena/TankDuel-v0").unwrapped
    with pytest.raises(RuntimeError, match=r"step\(\) called before reset\(\)"):
        env.step(0)
