import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.checkpoint import CheckpointError
from aemadm_arena.madm import vowa_scores

OBS, ACT = spaces.Discrete(4), spaces.Discrete(2)


def test_q_learning_update_hand_example():
    agent = agents.make("epsilon-greedy", OBS, ACT, seed=0, alpha=0.5, gamma=0.9)
    agent.q[1] = [2.0, -1.0]
    agent.learn(0, 1, 1.0, 1, False)
    assert agent.q[0, 1] == pytest.approx(0.5 * (1.0 + 0.9 * 2.0))
    agent.learn(2, 0, 4.0, 1, True)  # terminal: no bootstrap
    assert agent.q[2, 0] == pytest.approx(2.0)


def test_sarsa_bootstraps_on_the_action_it_then_takes():
    agent = agents.make("epsilon-greedy", OBS, ACT, seed=0, alpha=1.0, gamma=1.0, rule="sarsa", epsilon=1.0)
    agent.q[1] = [10.0, -10.0]
    agent.learn(0, 0, 0.0, 1, False)
    next_action = agent.act(1)
    assert agent.q[0, 0] == agent.q[1, next_action]


def test_discrete_start_offsets_are_respected():
    agent = agents.make("ae", spaces.Discrete(3, start=1), spaces.Discrete(2, start=5), seed=0)
    action = agent.act(3)
    assert action in (5, 6)
    agent.learn(3, action, 1.0, 1, True)
    assert agent.q[2, action - 5] != 0.0
    with pytest.raises(ValueError, match="outside Discrete"):
        agent.act(0)


def test_action_mask_is_honoured():
    agent = agents.make("epsilon-greedy", OBS, spaces.Discrete(3), seed=0, epsilon=1.0)
    assert {agent.act(0, action_mask=np.array([0, 0, 1], dtype=np.int8)) for _ in range(30)} == {2}


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda a: a.act(7), ValueError, r"observation 7 is outside Discrete\(4\)"),
        (lambda a: a.act(1.5), TypeError, "observation must be an int"),
        (lambda a: a.learn(0, 2, 0.0, 1, False), ValueError, "action 2 is outside"),
        (lambda a: a.learn(0, 1, float("nan"), 1, False), ValueError, "reward must be finite"),
        (lambda a: a.learn(0, 1, 0.0, 9, False), ValueError, "next_observation 9"),
        (lambda a: a.learn(0, 1, 0.0, 1, 1), TypeError, "terminated must be a bool"),
        (lambda a: a.act(0, action_mask=[0, 0]), ValueError, "allows no action"),
    ],
)
def test_bad_transitions_are_rejected(call, error, message):
    agent = agents.make("ae", OBS, ACT, seed=0)
    with pytest.raises(error, match=message):
        call(agent)
    assert not agent.q.any()  # nothing was learned from a rejected transition


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"alpha": 0.0}, r"alpha must lie in \(0.0, 1.0\]"),
        ({"gamma": 1.5}, r"gamma must lie in \[0.0, 1.0\]"),
        ({"rule": "td"}, "rule must be one of 'q-learning', 'sarsa'"),
        ({"seed": -1}, "seed must be >= 0"),
    ],
)
def test_bad_parameters(params, message):
    with pytest.raises(ValueError, match=message):
        agents.make("ae", OBS, ACT, **params)


# -- MADM / AE-MADM --------------------------------------------------------------------------------
def components(attack=0.0, evade=0.0):
    return {"reward_components": {"attack": attack, "evade": evade}}


def test_madm_infers_subtasks_and_acts_greedily_on_vowa():
    agent = agents.make("madm", OBS, ACT, seed=0, epsilon=0.0)
    agent.learn(0, 0, 0.0, 1, True, components(attack=3.0))
    assert agent.subtasks == ("attack", "evade")
    assert agent.decision_matrix(0).shape == (3, 2)
    scores = vowa_scores(agent.decision_matrix(0))
    assert agent.act(0) == int(np.argmax(scores))


def test_madm_subtask_tables_learn_by_q_learning():
    agent = agents.make("ae-madm", OBS, ACT, seed=0, alpha=0.5, gamma=0.9)
    agent.learn(0, 1, 0.0, 1, True, components(attack=3.0, evade=-3.0))
    np.testing.assert_allclose(agent.subtask_q[:, 0, 1], [1.5, -1.5])


def test_pretrained_frozen_subtask_tables_drive_the_choice():
    attack = np.zeros((4, 2))
    attack[:, 1] = 5.0
    agent = agents.make(
        "ae-madm", OBS, ACT, seed=0, subtask_tables={"attack": attack, "evade": attack}, learn_subtasks=False
    )
    agent.strategy.epsilons[:] = 0.0
    assert {agent.act(s) for s in range(4)} == {1}
    agent.learn(0, 1, 0.0, 1, False, components(attack=9.0))
    np.testing.assert_array_equal(agent.subtask_q[0], attack)


def test_paper_standardization_gives_the_source_table_nothing_to_learn():
    agent = agents.make("ae-madm", OBS, ACT, seed=0, standardization="paper")
    for _ in range(20):
        agent.learn(0, 1, 0.0, 1, True, components(attack=3.0, evade=-3.0))
    assert not agent.q.any()
    running = agents.make("ae-madm", OBS, ACT, seed=0, warmup=0)
    for t in range(20):
        running.learn(0, 1, 0.0, 1, True, components(attack=3.0 * (t % 2), evade=-3.0))
    assert running.q.any()


def test_all_scores_match_state_by_state():
    agent = agents.make("ae-madm", OBS, ACT, seed=0)
    rng = np.random.default_rng(3)
    for _ in range(40):
        s, a = int(rng.integers(4)), int(rng.integers(2))
        agent.learn(s, a, 0.0, int(rng.integers(4)), False, components(rng.normal(), rng.normal()))
    batched = agent.all_scores()
    for s in range(4):
        np.testing.assert_allclose(batched[s], vowa_scores(agent.decision_matrix(s)))


def test_madm_reward_component_errors():
    agent = agents.make("madm", OBS, ACT, seed=0, subtasks=["attack", "evade"])
    with pytest.raises(ValueError, match=r"reward_components'\] with keys \['attack', 'evade'\] is required"):
        agent.learn(0, 0, 0.0, 1, False, {})
    with pytest.raises(ValueError, match="must have keys"):
        agent.learn(0, 0, 0.0, 1, False, {"reward_components": {"attack": 1.0}})
    with pytest.raises(ValueError, match=r"reward_components\['evade'\] must be finite"):
        agent.learn(0, 0, 0.0, 1, False, components(evade=float("inf")))
    with pytest.raises(ValueError, match="distinct non-empty"):
        agents.make("madm", OBS, ACT, subtasks=["a", "a"])
    with pytest.raises(ValueError, match=r"must have shape \(4, 2\)"):
        agents.make("madm", OBS, ACT, subtask_tables={"a": np.zeros((3, 2))})
    with pytest.raises(ValueError, match="standardization must be one of"):
        agents.make("madm", OBS, ACT, standardization="zscore")


def test_without_subtasks_madm_learns_from_the_env_reward():
    agent = agents.make("ae-madm", OBS, ACT, seed=0, alpha=0.5)
    agent.learn(0, 1, 2.0, 1, True)
    assert agent.q[0, 1] == pytest.approx(1.0)


def test_checkpoint_of_another_kind_is_refused(tmp_path):
    from aemadm_arena.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "q.npz", {"q": np.zeros((4, 2))}, {"kind": "qtable"})
    with pytest.raises(CheckpointError, match="expected 'agent'"):
        agents.load(tmp_path / "q.npz")


def test_checkpoint_with_tampered_shapes_is_refused(tmp_path):
    agent = agents.make("ae", OBS, ACT, seed=0)
    agent.save(tmp_path / "a.npz")
    other = agents.make("ae", spaces.Discrete(5), ACT, seed=0)
    other.save(tmp_path / "b.npz")
    import json

    with np.load(tmp_path / "a.npz") as a, np.load(tmp_path / "b.npz") as b:
        meta = json.loads(a["__metadata__"].tobytes())
        meta["shapes"]["q"] = {"shape": [5, 2], "dtype": "<f8"}
        meta["shapes"]["strategy__counts"] = {"shape": [5, 2], "dtype": "<i8"}
        meta["shapes"]["strategy__epsilons"] = {"shape": [5], "dtype": "<f8"}
        arrays = {k: b[k] for k in b.files if k != "__metadata__"}
        for key in arrays:
            meta["shapes"][key] = {"shape": list(b[key].shape), "dtype": b[key].dtype.str}
    np.savez(tmp_path / "c.npz", **arrays, __metadata__=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))
    with pytest.raises(CheckpointError, match=r"c\.npz: does not describe a valid 'ae' agent.*shape"):
        agents.load(tmp_path / "c.npz")


def test_tabular_agents_take_pettingzoo_masked_observations():
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(action_type="full")
    observations, _ = env.reset(seed=0)
    learners = {a: agents.make("ae-madm", env.observation_space(a), env.action_space(a), seed=1) for a in env.agents}
    for _ in range(60):
        actions = {a: learners[a].act(observations[a]) for a in env.agents}  # the mask comes from the dict
        next_observations, rewards, terms, _, infos = env.step(actions)
        for a in actions:
            learners[a].learn(observations[a], actions[a], rewards[a], next_observations[a], terms[a], infos[a])
        observations = next_observations
    assert learners["blue_0"].subtasks == ("attack", "evade", "avoid_collision")
    with pytest.raises(TypeError, match="dict with 'observation' and 'action_mask'"):
        learners["blue_0"].act(3)


def _components(rng):
    return {"attack": float(rng.normal(3, 2)), "evade": float(rng.normal(-1, 1)), "avoid_collision": 0.0}


@pytest.mark.parametrize("name", ["ae", "epsilon-greedy", "softmax-sa", "ucb", "vdbe", "epsilon-decreasing"])
def test_subtask_reward_is_the_signal_madms_source_table_learns_from(name):
    single = agents.make(name, OBS, ACT, seed=0, reward="subtasks")
    madm = agents.make("madm", OBS, ACT, seed=0)
    rng = np.random.default_rng(1)
    for _ in range(40):
        s, a, s2 = (int(x) for x in rng.integers(0, [4, 2, 4]))
        info = {"reward_components": _components(rng)}
        single.learn(s, a, 123.0, s2, False, info)  # the env's reward is ignored
        madm.learn(s, a, 123.0, s2, False, info)
    np.testing.assert_array_equal(single.q, madm.q)
    assert single.subtasks == ("attack", "evade", "avoid_collision")


def test_subtask_reward_warms_up_then_standardizes_by_hand():
    agent = agents.make("epsilon-greedy", OBS, ACT, seed=0, alpha=1.0, gamma=0.0, reward="subtasks")
    for k in range(10):  # warm-up: z = 0
        agent.learn(0, 0, 5.0, 1, False, {"reward_components": {"a": float(k), "b": 1.0}})
    assert agent.q[0, 0] == 0.0
    agent.learn(0, 1, 0.0, 1, False, {"reward_components": {"a": 10.0, "b": 1.0}})
    a = np.arange(11.0)
    z_a = (10.0 - a.mean()) / a.std()
    assert agent.q[0, 1] == pytest.approx((z_a + 0.0) / 2)  # b is constant: 0 / sigma_floor = 0


def test_subtask_reward_errors_and_checkpoint(tmp_path):
    with pytest.raises(ValueError, match="reward must be one of"):
        agents.make("ae", OBS, ACT, seed=0, reward="score")
    with pytest.raises(ValueError, match="subtasks is a parameter of reward='subtasks'"):
        agents.make("ae", OBS, ACT, seed=0, subtasks=["a"])
    agent = agents.make("ae", OBS, ACT, seed=0, reward="subtasks")
    with pytest.raises(ValueError, match="reward_components"):
        agent.learn(0, 0, 1.0, 1, False, {})
    rng = np.random.default_rng(2)
    for _ in range(15):
        agent.learn(0, 1, 0.0, 2, False, {"reward_components": _components(rng)})
    path = tmp_path / "ae.npz"
    agent.save(path)
    loaded = agents.load(path)
    assert loaded.reward == "subtasks" and loaded.subtasks == agent.subtasks
    info = {"reward_components": _components(rng)}
    agent.learn(1, 0, 0.0, 2, False, info)
    loaded.learn(1, 0, 0.0, 2, False, info)
    np.testing.assert_array_equal(agent.q, loaded.q)
