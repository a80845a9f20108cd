import gymnasium as gym
import pytest

import aemadm_arena  # noqa: F401  (registers the ids)
import aemadm_arena.agents as agents
from aemadm_arena.training import run_episode, subtask_reward, transitions


class _Recorder:
    """An agent that plays action 0 and records what it was asked to learn."""

    def __init__(self):
        self.learnt = []

    def act(self, observation, action_mask=None):
        return 0

    def learn(self, *transition):
        self.learnt.append(transition)


def test_transitions_learn_before_yielding_and_run_episodes_back_to_back():
    env = gym.make("aemadm_arena/Migration-v0", layers=4)
    agent = _Recorder()
    steps = list(transitions(env, agent, [None, None]))
    assert len(steps) == 6 and [s.done for s in steps] == [False, False, True] * 2  # 3 steps to a leaf
    assert [t[2] for t in agent.learnt] == [s.reward for s in steps]
    assert steps[0].next_observation == steps[1].observation


def test_a_frozen_agent_learns_nothing_and_an_episode_reports_its_total():
    env = gym.make("aemadm_arena/WMRServo-v0")
    learner = agents.make("epsilon-greedy", env.observation_space, env.action_space, seed=0)
    before = learner.q.copy()
    episode = run_episode(env, learner, 4, learn=False)
    assert (learner.q == before).all() and episode.steps >= 1 and "converged" in episode.info
    again = run_episode(env, learner, 4, reward=subtask_reward("reach_goal"), learn=False)
    assert again.steps == episode.steps  # same seed, same frozen policy, same episode


def test_a_missing_subtask_reward_is_named():
    with pytest.raises(ValueError, match="must hold the sub-task 'attack'"):
        subtask_reward("attack")(0.0, {"reward_components": {"evade": 1.0}})
