"""What a deep network reads: the gun-to-enemy angles of ``features="aim"``, checked against the geometry."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from hypothesis import given, settings
from hypothesis import strategies as st

import aemadm_arena  # noqa: F401  (registers the envs)
from aemadm_arena.agents.features import network_observation, network_space
from aemadm_arena.arena_spec import ENEMY_FIELDS, OWN_FIELDS, vector_size
from aemadm_arena.errors import ArgumentValueError

ANGLES = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)


def _vector(gun: float, bearings: list[float | None]) -> np.ndarray:
    """A vector observation with the gun at ``gun`` and enemies at ``bearings`` (None: a dead slot)."""
    own = dict.fromkeys(OWN_FIELDS, 0.0) | {"sin_gun": math.sin(gun), "cos_gun": math.cos(gun)}
    values = list(own.values())
    for bearing in bearings:
        enemy = dict.fromkeys(ENEMY_FIELDS, 0.0)
        if bearing is not None:
            enemy |= {"sin_bearing": math.sin(bearing), "cos_bearing": math.cos(bearing), "alive": 1.0}
        values += list(enemy.values())
    return np.array(values, dtype=np.float32)


def test_aim_adds_the_angle_from_the_gun_to_each_enemy_by_hand():
    # gun straight ahead, enemy to the right (90 deg): 90 deg to turn; gun right, enemy right: none
    ahead = network_observation(_vector(0.0, [math.pi / 2]), "aim")
    aimed = network_observation(_vector(math.pi / 2, [math.pi / 2]), "aim")
    assert ahead[-2:] == pytest.approx([1.0, 0.0], abs=1e-6)
    assert aimed[-2:] == pytest.approx([0.0, 1.0], abs=1e-6)
    assert np.array_equal(ahead[: vector_size(1)], _vector(0.0, [math.pi / 2]))  # the raw vector comes first


@settings(max_examples=60, deadline=None)
@given(gun=ANGLES, bearings=st.lists(st.one_of(st.none(), ANGLES), min_size=1, max_size=4))
def test_aim_is_the_sine_and_cosine_of_bearing_minus_gun(gun, bearings):
    vector = _vector(gun, bearings)
    out = network_observation(vector, "aim")
    assert out.dtype == np.float32 and out.shape == (vector_size(len(bearings)) + 2 * len(bearings),)
    for k, bearing in enumerate(bearings):
        expected = [0.0, 0.0] if bearing is None else [math.sin(bearing - gun), math.cos(bearing - gun)]
        assert out[vector.size + 2 * k : vector.size + 2 * k + 2] == pytest.approx(expected, abs=1e-5)
    assert network_space(spaces.Box(-2, 2, vector.shape, np.float32), "aim").contains(out)


@pytest.mark.parametrize("team_sizes", [(1, 1), (1, 4)])
def test_the_networks_space_holds_what_the_env_gives(team_sizes):
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", team_sizes=team_sizes,
                   make_policy="aemadm_arena.agents:make")  # fmt: skip
    space = network_space(env.observation_space, "aim")
    observation, _ = env.reset(seed=0)
    for step in range(60):
        assert space.contains(network_observation(observation, "aim"))
        observation, _, terminated, truncated, _ = env.step(step % 4)
        if terminated or truncated:
            break


def test_raw_is_the_observation_as_it_is():
    box = spaces.Box(-1, 1, (vector_size(1),), np.float32)
    vector = _vector(0.3, [1.0])
    assert network_space(box, "raw") is box and network_observation(vector, "raw") is vector


def test_bad_features_and_spaces_are_refused_with_what_is_allowed():
    with pytest.raises(ArgumentValueError, match="features must be one of 'raw', 'aim'"):
        network_space(spaces.Box(-1, 1, (17,), np.float32), "gun")
    with pytest.raises(ArgumentValueError, match="features='aim' needs the tank arena's vector observation"):
        network_space(spaces.Discrete(320), "aim")
    with pytest.raises(ArgumentValueError, match="obs_type='vector'"):
        network_space(spaces.Box(-1, 1, (16,), np.float32), "aim")  # 9 own fields + not a whole enemy
