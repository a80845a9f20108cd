import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.agents import Agent

DESIGN = ["ae-madm", "ae", "madm", "epsilon-greedy", "epsilon-decreasing", "softmax", "softmax-sa", "vdbe", "ucb"]
#: every registered learner gets the protocol tests below without being listed
TABULAR = [name for name in agents.names() if agents.describe(name)["kind"] == "learner"]
OBS, ACT = spaces.Discrete(6), spaces.Discrete(3)
COMPONENTS = {"attack": 1.0, "evade": -3.0, "avoid_collision": 0.0}


def test_every_design_name_is_registered():
    assert set(DESIGN) <= set(TABULAR)


def play(agent, steps=60, seed=0):
    """A fixed random transition stream; returns the actions taken."""
    rng = np.random.default_rng(seed)
    actions, obs = [], 0
    for _ in range(steps):
        action = agent.act(obs)
        actions.append(action)
        nxt = int(rng.integers(6))
        agent.learn(obs, action, float(rng.normal()), nxt, bool(rng.random() < 0.1), {"reward_components": COMPONENTS})
        obs = nxt
    return actions


@pytest.mark.parametrize("name", TABULAR)
def test_make_meets_the_protocol_and_acts_in_the_space(name):
    agent = agents.make(name, OBS, ACT, seed=1)
    assert isinstance(agent, Agent) and agent.name == name
    assert all(ACT.contains(a) for a in play(agent))


@pytest.mark.parametrize("name", TABULAR)
def test_same_seed_same_actions_and_tables(name):
    a, b = agents.make(name, OBS, ACT, seed=5), agents.make(name, OBS, ACT, seed=5)
    assert play(a) == play(b)
    np.testing.assert_array_equal(a.q, b.q)


@pytest.mark.parametrize("name", TABULAR)
def test_save_load_round_trip_continues_identically(name, tmp_path):
    agent = agents.make(name, OBS, ACT, seed=2, alpha=0.2)
    play(agent, seed=1)
    agent.save(tmp_path / "agent.npz")
    clone = agents.load(tmp_path / "agent.npz")
    assert type(clone) is type(agent) and clone.name == name and clone.alpha == 0.2
    np.testing.assert_array_equal(clone.q, agent.q)
    assert play(clone, seed=2) == play(agent, seed=2)
    np.testing.assert_array_equal(clone.q, agent.q)


def test_checkpoint_metadata_names_the_env_and_the_seed(tmp_path):
    from aemadm_arena.checkpoint import load_checkpoint

    agent = agents.make("ae-madm", OBS, ACT, seed=9, env_id="aemadm_arena/TankDuel-v0")
    agent.save(tmp_path / "a.npz")
    _, meta = load_checkpoint(tmp_path / "a.npz", kind="agent")
    assert meta["env_id"] == "aemadm_arena/TankDuel-v0" and meta["seed"] == 9 and meta["agent"] == "ae-madm"
    assert meta["params"]["alpha"] == 0.1 and "strategy__counts" in meta["shapes"]
    assert agents.load(tmp_path / "a.npz").env_id == "aemadm_arena/TankDuel-v0"


def test_checkpoint_of_an_unregistered_agent_names_the_file_and_close_names(tmp_path):
    import json

    agents.make("ae", OBS, ACT, seed=0).save(tmp_path / "a.npz")
    with np.load(tmp_path / "a.npz") as npz:
        arrays = {k: npz[k] for k in npz.files}
    meta = json.loads(arrays.pop("__metadata__").tobytes())
    meta["agent"] = "ae-mdam"
    np.savez(tmp_path / "b.npz", **arrays, __metadata__=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))
    with pytest.raises(ValueError, match=r"b\.npz: does not describe a valid 'ae-mdam' agent.*did you mean 'ae-madm'"):
        agents.load(tmp_path / "b.npz")


def test_unknown_name_suggests_close_ones():
    with pytest.raises(ValueError, match="unknown agent name 'ae-mdam'; did you mean 'ae-madm'"):
        agents.make("ae-mdam", OBS, ACT)


def test_register_refuses_duplicates():
    with pytest.raises(ValueError, match="already registered"):
        agents.register("ae", lambda *a, **k: None)


def test_tabular_agents_need_discrete_spaces():
    with pytest.raises(TypeError, match="Discrete observation_space"):
        agents.make("ae", spaces.Box(0, 1, (2,)), ACT)
    with pytest.raises(TypeError, match="Discrete action_space"):
        agents.make("ae", OBS, spaces.Box(0, 1, (2,)))


def test_unknown_parameter_is_named():
    with pytest.raises(TypeError, match="epsilon"):
        agents.make("softmax", OBS, ACT, epsilon=0.2)
