import itertools

import numpy as np
import pytest

import aemadm_arena.agents as agents
from aemadm_arena.testing import AgentCheckError, check_agent

_counter = itertools.count()


class Forward:
    def __init__(self, observation_space, action_space, *, seed=None):
        self.action_space = action_space

    def act(self, observation, action_mask=None):
        return 0


class Unseeded(Forward):
    def act(self, observation, action_mask=None):
        return next(_counter) % 4  # a stream shared by every instance: the same seed, other actions


class Outside(Forward):
    def act(self, observation, action_mask=None):
        return 4


class IgnoresTheMask(Forward):
    def act(self, observation, action_mask=None):
        return self.action_space.n - 1  # fires at full power, hot gun or not


class BadSave(Forward):
    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.rng = np.random.default_rng(kw.get("seed"))

    def act(self, observation, action_mask=None):
        return int(self.rng.integers(0, 4))

    def save(self, path):
        pass

    @classmethod
    def load(cls, path):
        return cls(None, None, seed=12345)


def test_a_sound_agent_and_the_built_in_learners_pass_every_check():
    assert check_agent(Forward) == ["build", "actions in the action space and mask", "learn: none (a frozen agent)",
                                    "determinism"]  # fmt: skip
    assert check_agent("ae-madm") == ["build", "actions in the action space and mask", "learn", "determinism",
                                      "save/load"]  # fmt: skip
    assert "determinism" in check_agent("tracker", obs_type="vector", action_type="full", team_sizes=(1, 2))


@pytest.mark.parametrize(
    ("factory", "kw", "message"),
    [
        (Unseeded, {}, "determinism: the same seed gave other actions"),
        (Outside, {}, r"play: \(blue_0, round 0\) returned 4, not an action of Discrete\(4\)"),
        (IgnoresTheMask, {"action_type": "full"}, "which the action mask forbids"),
        (BadSave, {}, "save/load: the loaded agent acts differently"),
        (lambda *a, **k: object(), {}, "without an act"),
        (lambda *a, **k: Forward(*a, colour="red", **k), {}, "build: the factory raised TypeError"),
    ],
)
def test_each_broken_rule_is_named(factory, kw, message):
    with pytest.raises(AgentCheckError, match=message):
        check_agent(factory, **kw)


def test_every_spec_an_entrant_takes_is_checked(tmp_path):
    from gymnasium import spaces

    import aemadm_arena.agents as agents

    assert "determinism" in check_agent("epsilon-greedy:epsilon=0.1:alpha=0.2")
    assert "determinism" in check_agent("epsilon-greedy:epsilon=0.1", params={"alpha": 0.2})
    agents.make("ae", spaces.Discrete(320), spaces.Discrete(4), seed=0).save(tmp_path / "ae.npz")
    assert "save/load" in check_agent(str(tmp_path / "ae.npz"))
    with pytest.raises(ValueError, match=r"'epsilon' is set in the spec 'epsilon-greedy:epsilon=0\.1' too"):
        check_agent("epsilon-greedy:epsilon=0.1", params={"epsilon": 0.2})
    with pytest.raises(ValueError, match="unknown agent 'nope'"):
        check_agent("nope:x=1")


@pytest.mark.parametrize("name", agents.names())
def test_every_registered_agent_passes_every_check(name):
    """The registry drives this test: an agent registered tomorrow is checked tomorrow, on the types it needs."""
    if agents.kind(name).startswith("deep"):
        pytest.importorskip("stable_baselines3")
    passed = check_agent(name, obs_type="vector" if agents.kind(name).startswith("deep") else None)
    assert passed[:2] == ["build", "actions in the action space and mask"] and "determinism" in passed
