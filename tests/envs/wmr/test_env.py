import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import aemadm_arena  # noqa: F401
from aemadm_arena.envs.wmr.env import N_TABULAR, WMRServoEnv, observation_bins
from aemadm_arena.envs.wmr.model import Camera
from aemadm_arena.envs.wmr.plant import FeatureReading, NominalPlant

IDS = ["aemadm_arena/WMRServo-v0", "aemadm_arena/WMRServoReal-v0"]


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("obs_type", ["tabular", "vector"])
def test_gymnasium_check_env(env_id, obs_type):
    check_env(gym.make(env_id, obs_type=obs_type).unwrapped)


def rollout(env_id, seed, action=4, **kwargs):
    env = gym.make(env_id, **kwargs)
    obs, info = env.reset(seed=seed)
    out = [(obs, info["feature_error_px"])]
    while True:
        obs, reward, terminated, truncated, info = env.step(action)
        out.append((obs, reward, info["feature_error_px"], terminated, truncated))
        if terminated or truncated:
            return out, info


@pytest.mark.parametrize("env_id", IDS)
def test_whole_episodes_are_deterministic_and_converge(env_id):
    (a, info), (b, _) = rollout(env_id, 3), rollout(env_id, 3)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        for u, w in zip(x, y, strict=True):
            np.testing.assert_array_equal(u, w)
    assert info["converged"] and info["reward_components"]["reach_goal"] == 100.0
    assert a[-1][2] < 5.0


def test_reward_components_follow_eq_29_to_31():
    env = WMRServoEnv()
    env.reset(seed=0)
    _, reward, terminated, _, info = env.step(2)
    c = info["reward_components"]
    assert not terminated and c["reach_goal"] == -2.0 and c["keep_features"] == 2.0
    assert c["reach_faster"] == pytest.approx(-100.0 * info["feature_error_px"] / np.hypot(640, 480))
    assert reward == pytest.approx(sum(c.values()))


def test_tabular_bins_hand_example():
    camera = Camera()
    desired = np.array([[200.0, 120.0], [440.0, 120.0], [440.0, 360.0], [200.0, 360.0]])
    shifted = desired + np.array([30.0, 0.0])  # 30 px right: error bin 3 (20-40), border 200 - 30 = 170 -> bin 2
    assert observation_bins(shifted, desired, camera) == (3, 2, 2)
    assert observation_bins(desired, desired, camera) == (0, 2, 1)


class LosingPlant(NominalPlant):
    """A plant whose camera loses the code on the third period: tests the seam and the failure path."""

    def read_features(self):
        reading = super().read_features()
        if self.time > 0.1:
            return FeatureReading(reading.pixels + 1000.0, reading.timestamp, False)
        return reading


def test_losing_the_features_terminates_with_the_eq_30_penalty():
    env = WMRServoEnv(plant=LosingPlant())
    env.reset(seed=0)
    terminated, steps = False, 0
    while not terminated:
        _, _, terminated, _, info = env.step(0)
        steps += 1
    assert steps == 3 and info["lost"] and info["reward_components"]["keep_features"] == -100.0
    assert env.observation_space.contains(env._observe(env.reading, True))


def test_commands_respect_the_plant_limits():
    env = WMRServoEnv(plant="real", v_max=0.1, omega_max=0.2)
    env.reset(seed=0)
    for beta in env.betas:
        v, omega = env.command(env.reading, beta)
        assert abs(v) <= 0.1 and abs(omega) <= 0.2


def test_rgb_array_render(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = gym.make("aemadm_arena/WMRServo-v0", render_mode="rgb_array")
    env.reset(seed=0)
    env.step(1)
    frame = env.render()
    assert frame.shape == (480, 1000, 3) and frame.dtype == np.uint8
    silent = gym.make("aemadm_arena/WMRServo-v0")
    silent.reset(seed=0)
    assert silent.render() is None and silent.unwrapped._renderer is None


def test_start_pose_option():
    env = WMRServoEnv()
    env.reset(seed=0, options={"pose": (1.0, 0.0, 0.0)})
    assert env.plant.pose == (1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="does not see all four corners"):
        env.reset(options={"pose": (1.0, 0.0, 3.0)})


def test_spaces():
    env = WMRServoEnv()
    assert env.observation_space.n == N_TABULAR == 72 and env.action_space.n == 5


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"plant": "robot"}, ValueError, "plant must be 'nominal', 'real' or a Plant"),
        ({"pixel_noise_px": 1.0}, ValueError, "need plant='real'"),
        ({"plant": "real", "noise": 1.0}, TypeError, r"unknown argument\(s\) \['noise'\]"),
        ({"plant": "real", "latency_frames": -1}, ValueError, "latency_frames must be >= 0"),
        ({"gain": 0.0}, ValueError, "gain must be > 0"),
        ({"betas": [0.0, 1.5]}, ValueError, r"betas must lie in \[0, 1\]"),
        ({"betas": []}, ValueError, "betas must not be empty"),
        ({"obs_type": "image"}, ValueError, "obs_type must be one of 'tabular', 'vector'"),
        ({"max_steps": 0}, ValueError, "max_steps must be >= 1"),
        ({"converged_px": -1.0}, ValueError, "converged_px must lie in"),
    ],
)
def test_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        WMRServoEnv(**kwargs)


def test_bad_actions():
    env = WMRServoEnv()
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(0)
    env.reset(seed=0)
    for action in (5, -1, 1.0, True):
        with pytest.raises(ValueError, match=r"action must be an int in \[0, 5\)"):
            env.step(action)


def test_human_render_shows_a_window_and_returns_none(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = WMRServoEnv(render_mode="human")
    env.reset(seed=0)
    env.step(0)
    assert env.render() is None
    env.close()
    assert env._renderer is None
