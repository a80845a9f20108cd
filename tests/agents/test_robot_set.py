"""features="robot-set": an order-free network over tank_arena_v1's blocks, one policy for any team size."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from aemadm_arena import arena_spec as spec
from aemadm_arena.agents import load
from aemadm_arena.agents.deep import DeepAgent
from aemadm_arena.agents.robot_set import RobotSetExtractor
from aemadm_arena.envs import tank_arena_v1
from aemadm_arena.errors import ArgumentValueError


def _space():
    return tank_arena_v1.parallel_env(obs_type="vector").observation_space("blue_0")


def test_permuting_the_other_robots_blocks_leaves_the_features():
    torch.manual_seed(0)
    extractor = RobotSetExtractor(_space())
    rng = np.random.default_rng(0)
    observation = rng.uniform(-1, 1, spec.vector_size_v1()).astype(np.float32)
    blocks = observation[len(spec.OWN_FIELDS) :].reshape(spec.MAX_OTHERS_V1, -1)
    blocks[:, 0] = (np.arange(spec.MAX_OTHERS_V1) < 5).astype(np.float32)  # five robots, ten empty slots
    blocks[5:, 1:] = 0.0
    permuted = observation.copy()
    order = np.r_[rng.permutation(5), np.arange(5, spec.MAX_OTHERS_V1)]
    permuted[len(spec.OWN_FIELDS) :] = blocks[order].reshape(-1)
    with torch.no_grad():
        a, b = extractor(torch.as_tensor(observation[None])), extractor(torch.as_tensor(permuted[None]))
    assert torch.allclose(a, b, atol=1e-6)
    changed = observation.copy()
    changed[len(spec.OWN_FIELDS) + 3] += 0.5  # a present robot's bearing moves: the features do
    with torch.no_grad():
        assert not torch.allclose(a, extractor(torch.as_tensor(changed[None])), atol=1e-6)


def test_one_policy_plays_every_team_size_and_survives_a_checkpoint(tmp_path):
    env = tank_arena_v1.parallel_env(obs_type="vector", action_type="full")
    agent = DeepAgent("ppo", env.observation_space("blue_0"), env.action_space("blue_0"), seed=3,
                      params={"features": "robot-set"})  # fmt: skip
    path = tmp_path / "rs.npz"
    agent.save(path)
    again = load(path)
    for sizes in [(1, 1), (1, 2), (1, 4), (2, 2)]:
        arena = tank_arena_v1.parallel_env(team_sizes=sizes, obs_type="vector", action_type="full")
        observations, _ = arena.reset(seed=1)
        for name in arena.agents:
            assert agent.act(observations[name]) == again.act(observations[name])


def test_robot_set_needs_v1s_vector():
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(obs_type="vector")
    with pytest.raises(ArgumentValueError, match="features='robot-set' needs tank_arena_v1's vector"):
        DeepAgent("ppo", env.observation_space("blue_0"), env.action_space("blue_0"),
                  params={"features": "robot-set"})  # fmt: skip
