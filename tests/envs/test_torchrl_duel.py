"""TorchRL's own checker and rollouts on the batched TankDuel's EnvBase."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

pytest.importorskip("torchrl")

from torchrl.envs.utils import check_env_specs

from aemadm_arena.envs.torchrl_duel import TankDuelTorchRL
from aemadm_arena.errors import ArgumentValueError


@pytest.mark.parametrize("kwargs", [{}, {"action_type": "full", "masked_actions": "hold_fire"}], ids=["paper", "full"])
def test_torchrls_checker_passes_and_rollouts_reset_the_arenas_that_ended(kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = TankDuelTorchRL(6, obs_type="vector", max_cycles=25, **kwargs)
        check_env_specs(env)
        env.set_seed(3)
        rollout = env.rollout(60, break_when_any_done=False)
    assert tuple(rollout.shape) == (6, 60)
    assert int(rollout["next", "done"].sum()) >= 12  # every arena ended at least twice, and went on
    if kwargs:
        assert rollout["action_mask"].dtype.is_floating_point is False


def test_the_same_seed_gives_the_same_rollout():
    def play():
        env = TankDuelTorchRL(4, obs_type="vector", max_cycles=40)
        env.set_seed(5)
        td = env.reset()
        observations = [td["observation"].numpy().copy()]
        for t in range(50):
            td["action"] = td["observation"].new_tensor(np.full(4, t % 4), dtype=None).long()
            td = env.step(td)["next"]
            observations.append(td["observation"].numpy().copy())
        return np.stack(observations)

    assert np.array_equal(play(), play())


def test_paper_observations_are_refused():
    with pytest.raises(ArgumentValueError, match="obs_type='vector'"):
        TankDuelTorchRL(2)
