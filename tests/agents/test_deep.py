"""Deep policies as agents: the safe checkpoint, masks, SB3 zips only when trusted, hostile files refused."""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest
from gymnasium import spaces
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")

import aemadm_arena.agents as agents
from aemadm_arena.agents.deep import DeepAgent, from_model
from aemadm_arena.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

BOX = spaces.Box(-1.0, 1.0, (6,), np.float32)
MASKED = spaces.Dict({"observation": BOX, "action_mask": spaces.Box(0, 1, (5,), np.int8)})
OBSERVATIONS = np.random.default_rng(0).uniform(-1, 1, (50, 6)).astype(np.float32)


@pytest.mark.parametrize("name", ["ppo", "dqn", "maskable-ppo"])
def test_save_and_load_give_the_same_policy(tmp_path, name):
    agent = agents.make(name, BOX, spaces.Discrete(5), seed=3, net_arch=[16, 8])
    agent.save(tmp_path / "a.npz")
    loaded = agents.load(tmp_path / "a.npz")
    assert isinstance(loaded, DeepAgent) and loaded.name == name and loaded.net_arch == [16, 8]
    assert [loaded.act(x) for x in OBSERVATIONS] == [agent.act(x) for x in OBSERVATIONS]
    _, meta = load_checkpoint(tmp_path / "a.npz", kind="agent")
    assert meta["algorithm"] in ("PPO", "DQN", "MaskablePPO") and "torch" in meta["versions"]


def test_same_seed_same_network_and_seeds_differ():
    a, b, c = (agents.make("ppo", BOX, spaces.Discrete(5), seed=s) for s in (1, 1, 2))
    first, second, third = (x._arrays() for x in (a, b, c))
    assert all(np.array_equal(first[k], second[k]) for k in first)
    assert not all(np.array_equal(first[k], third[k]) for k in first)


@settings(max_examples=40, deadline=None)
@given(mask=st.lists(st.booleans(), min_size=5, max_size=5).filter(any), row=st.integers(0, 49))
def test_act_honours_the_mask_and_takes_the_best_allowed(mask, row):
    for name in ("ppo", "dqn", "maskable-ppo"):
        agent = agents.make(name, MASKED, spaces.Discrete(5), seed=0)
        observation = {"observation": OBSERVATIONS[row], "action_mask": np.array(mask, dtype=np.int8)}
        action = agent.act(observation)
        assert mask[action]
        import torch

        with torch.no_grad():
            scores = agent._scores(agent.policy.obs_to_tensor(OBSERVATIONS[row])[0])
        assert scores[action] == max(s for s, m in zip(scores, mask, strict=True) if m)


def test_stochastic_acting_draws_from_the_agents_own_generator():
    def draw():
        agent = agents.make("ppo", BOX, spaces.Discrete(5), seed=0, deterministic=False)
        return [agent.act(OBSERVATIONS[0]) for _ in range(50)]

    draws = [draw(), draw()]
    assert draws[0] == draws[1] and len(set(draws[0])) > 1


def test_discrete_observations_with_a_start_are_shifted_for_the_network():
    agent = agents.make("dqn", spaces.Discrete(15, start=1), spaces.Discrete(2), seed=0)
    assert agent.act(15) in (0, 1)
    with pytest.raises(ValueError, match="outside"):
        agent.act(0)


def test_bad_observations_and_masks_are_refused():
    agent = agents.make("ppo", BOX, spaces.Discrete(5), seed=0)
    with pytest.raises(ValueError, match="shape"):
        agent.act(np.zeros(4))
    with pytest.raises(ValueError, match="NaN"):
        agent.act(np.full(6, np.nan))
    with pytest.raises(ValueError, match="allows no action"):
        agent.act(OBSERVATIONS[0], np.zeros(5, dtype=np.int8))
    with pytest.raises(TypeError, match="Discrete action_space"):
        agents.make("dqn", BOX, spaces.Box(-1, 1, (2,)), seed=0)
    with pytest.raises(ValueError, match="net_arch"):
        agents.make("ppo", BOX, spaces.Discrete(5), net_arch=[10**6])


def test_learn_is_a_no_op_frozen():
    agent = agents.make("ppo", BOX, spaces.Discrete(5), seed=0)
    before = agent._arrays()
    agent.learn(OBSERVATIONS[0], 1, 1.0, OBSERVATIONS[1], False, {})
    assert all(np.array_equal(before[k], agent._arrays()[k]) for k in before)


# -- hostile and malformed files ------------------------------------------------------------------
def _rewrite(path, out, *, meta_change=None, arrays_change=None):
    arrays, meta = load_checkpoint(path, kind="agent")
    meta = {k: v for k, v in meta.items() if k not in ("schema_version", "shapes")}
    if meta_change:
        meta_change(meta)
    if arrays_change:
        arrays_change(arrays)
    save_checkpoint(out, arrays, meta)
    return out


@pytest.mark.parametrize(
    ("meta_change", "arrays_change", "message"),
    [
        (lambda m: m["params"].update(net_arch=[4096] * 9), None, "net_arch"),
        (lambda m: m["params"].update(activation="os.system"), None, "activation"),
        (lambda m: m["params"].update(policy_class="evil.Class"), None, "policy_class"),
        (lambda m: m.update(agent="dqn"), None, "do not fit"),  # a PPO file claiming to be DQN
        (lambda m: m["params"].update(net_arch=[32, 32]), None, "shape"),
        (None, lambda a: a.update({next(iter(a)): np.zeros(3, np.float32)}), "float32 of shape"),
        (None, lambda a: a.update({next(iter(a)): a[next(iter(a))].astype(np.float64)}), "float32"),
        (None, lambda a: a.pop(next(iter(a))), "missing"),
        (lambda m: m.update(observation_space={"type": "Evil"}), None, "space type"),
    ],
)
def test_tampered_files_raise_checkpoint_error(tmp_path, meta_change, arrays_change, message):
    agents.make("ppo", BOX, spaces.Discrete(5), seed=0, net_arch=[16, 16]).save(tmp_path / "a.npz")
    bad = _rewrite(tmp_path / "a.npz", tmp_path / "bad.npz", meta_change=meta_change, arrays_change=arrays_change)
    with pytest.raises(CheckpointError, match=message):
        agents.load(bad)


def test_a_pickled_array_is_refused_without_unpickling(tmp_path):
    agents.make("ppo", BOX, spaces.Discrete(5), seed=0).save(tmp_path / "a.npz")
    arrays, meta = load_checkpoint(tmp_path / "a.npz", kind="agent")
    evil = tmp_path / "evil.npz"
    key = next(iter(arrays))
    with zipfile.ZipFile(evil, "w") as archive:
        for name, array in arrays.items():
            with archive.open(f"{name}.npy", "w") as fh:
                np.lib.format.write_array(fh, np.array([object()]) if name == key else array, allow_pickle=True)
        with archive.open("__metadata__.npy", "w") as fh:
            np.lib.format.write_array(fh, np.frombuffer(json.dumps(meta).encode(), np.uint8))
    with pytest.raises(CheckpointError):
        agents.load(evil)


# -- SB3 zips ---------------------------------------------------------------------------------------
def test_import_sb3_needs_trust_and_keeps_the_policy(tmp_path):
    import gymnasium as gym
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", gym.make("CartPole-v1"), n_steps=64, batch_size=64, seed=0, device="cpu")
    model.learn(128)
    model.save(tmp_path / "cartpole.zip")
    with pytest.raises(PermissionError, match="trust=True"):
        agents.import_sb3(tmp_path / "cartpole.zip")
    agent = agents.import_sb3(tmp_path / "cartpole.zip", trust=True)
    assert agent.name == "ppo"
    states = np.random.default_rng(1).uniform(-0.2, 0.2, (30, 4)).astype(np.float32)
    assert [agent.act(s) for s in states] == [int(model.predict(s, deterministic=True)[0]) for s in states]
    agent.save(tmp_path / "cartpole.npz")
    assert agents.load(tmp_path / "cartpole.npz").act(states[0]) == agent.act(states[0])


def test_from_model_refuses_what_it_cannot_rebuild():
    import gymnasium as gym
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", gym.make("CartPole-v1"), policy_kwargs={"net_arch": {"pi": [8], "vf": [16]}})
    with pytest.raises(ValueError, match="pi and vf"):
        from_model(model)


def test_features_are_kept_in_the_checkpoint_and_raw_ones_write_as_before(tmp_path):
    from aemadm_arena.arena_spec import vector_size

    vector = spaces.Box(-2.0, 2.0, (vector_size(2),), np.float32)
    aim = agents.make("dqn", vector, spaces.Discrete(4), seed=0, features="aim")
    raw = agents.make("dqn", vector, spaces.Discrete(4), seed=0)
    assert aim.policy_observation_space.shape == (vector_size(2) + 4,) and aim._params()["features"] == "aim"
    assert "features" not in raw._params()  # a checkpoint without features reads as raw
    aim.save(tmp_path / "aim.npz")
    loaded = agents.load(tmp_path / "aim.npz")
    observations = np.random.default_rng(1).uniform(-1, 1, (20, vector_size(2))).astype(np.float32)
    assert loaded.features == "aim" and [loaded.act(x) for x in observations] == [aim.act(x) for x in observations]
    with pytest.raises(ValueError, match="observation must have shape"):
        aim.act(observations[0, :-1])
    with pytest.raises(ValueError, match="features must be one of"):
        agents.make("dqn", vector, spaces.Discrete(4), features="gun")
