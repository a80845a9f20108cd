import gymnasium as gym
import numpy as np
import pytest

import aemadm_arena  # noqa: F401  (registers the ids)
import aemadm_arena.agents as agents
from aemadm_arena.training import pretrain_subtasks

NAMES = ["reach_goal", "keep_features", "reach_faster"]


def _wmr():
    return gym.make("aemadm_arena/WMRServo-v0")


def test_one_table_per_subtask_each_from_its_own_reward_and_it_feeds_ae_madm():
    env = _wmr()
    learner = ("epsilon-greedy", {"alpha": 0.15, "epsilon": 0.1})
    pretrained = pretrain_subtasks(env, NAMES, seed=0, block=2, max_blocks=2, learner=learner)
    tables = pretrained.tables
    assert list(tables) == NAMES and all(t.shape == (72, 5) for t in tables.values())
    assert tables["reach_faster"].min() < 0 < tables["keep_features"].max()
    assert all(n in (2, 4) for n in pretrained.episodes.values())
    assert set(pretrained.report()) == set(NAMES)
    again = pretrain_subtasks(_wmr, NAMES, seed=0, block=2, max_blocks=2, learner=learner)
    assert all(np.array_equal(tables[k], again.tables[k]) for k in NAMES)
    madm = agents.make("ae-madm", env.observation_space, env.action_space, subtask_tables=tables, learn_subtasks=False)
    assert madm.subtasks == tuple(NAMES)


def test_a_subtask_table_does_not_depend_on_the_others_or_on_the_workers():
    learner = ("epsilon-greedy", {"alpha": 0.15, "epsilon": 0.1})
    both = pretrain_subtasks(_wmr, NAMES, seed=3, block=1, max_blocks=1, learner=learner, workers=2)
    alone = pretrain_subtasks(_wmr, NAMES[:1], seed=3, block=1, max_blocks=1, learner=learner)
    assert np.array_equal(both.tables[NAMES[0]], alone.tables[NAMES[0]])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"subtasks": ["attack"]}, "must hold the sub-task 'attack'"),
        ({"subtasks": ["a", "a"]}, "subtasks must be distinct names"),
        ({"block": 0}, "block must be"),
        ({"tolerance": 0}, "tolerance must be a number > 0"),
        ({"workers": 2}, "workers > 1 needs env to be a picklable function"),
    ],
)
def test_bad_arguments_are_named(kwargs, message):
    kwargs = {"subtasks": NAMES, "block": 1, "max_blocks": 1} | kwargs
    with pytest.raises(ValueError, match=message):
        pretrain_subtasks(_wmr(), seed=0, **kwargs)
