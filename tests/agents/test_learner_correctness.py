"""Masks in the TD targets, whole-state checkpoints, AE's scope and the epsilon record (issue: learner correctness)."""

import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.agents.deep import ALGORITHMS
from aemadm_arena.agents.scripted import BOTS

N_STATES, N_ACTIONS = 4, 3
MASKED = spaces.Dict({"observation": spaces.Discrete(N_STATES), "action_mask": spaces.MultiBinary(N_ACTIONS)})
PLAIN, ACT = spaces.Discrete(N_STATES), spaces.Discrete(N_ACTIONS)
LEARNERS = [name for name in agents.names() if name not in BOTS and name not in ALGORITHMS]  # tabular


def obs(state, mask):
    return {"observation": state, "action_mask": np.array(mask, dtype=np.int8)}


# -- 1. masks in the TD targets ---------------------------------------------------------------------
def test_q_learning_maxes_over_the_allowed_next_actions_only():
    agent = agents.make("epsilon-greedy", MASKED, ACT, seed=0, alpha=0.5, gamma=0.9)
    agent.q[1] = [5.0, 10.0, -1.0]
    agent.learn(obs(0, [1, 1, 1]), 0, 1.0, obs(1, [1, 0, 1]), False)
    assert agent.q[0, 0] == pytest.approx(0.5 * (1.0 + 0.9 * 5.0))  # 10 is masked out
    agent.learn(obs(2, [1, 1, 1]), 0, 1.0, obs(1, [1, 1, 1]), False)
    assert agent.q[2, 0] == pytest.approx(0.5 * (1.0 + 0.9 * 10.0))  # unmasked: the plain max


def test_q_learning_bootstraps_zero_where_no_next_action_is_allowed():
    agent = agents.make("epsilon-greedy", MASKED, ACT, seed=0, alpha=1.0, gamma=0.9)
    agent.q[1] = [5.0, 10.0, 7.0]
    agent.learn(obs(0, [1, 1, 1]), 2, -2.0, obs(1, [0, 0, 0]), False)
    assert agent.q[0, 2] == -2.0


def test_a_plain_observation_takes_the_next_mask_from_the_step_info():
    agent = agents.make("epsilon-greedy", PLAIN, ACT, seed=0, alpha=1.0, gamma=1.0)
    agent.q[1] = [5.0, 10.0, -1.0]
    agent.learn(0, 0, 0.0, 1, False, {"action_mask": np.array([0, 0, 1], dtype=np.int8)})
    assert agent.q[0, 0] == -1.0
    agent.learn(2, 0, 0.0, 1, False, {})
    assert agent.q[2, 0] == 10.0


@pytest.mark.parametrize("seed", range(10))
def test_sarsa_draws_its_next_action_under_the_next_mask_and_then_takes_it(seed):
    agent = agents.make("epsilon-greedy", MASKED, ACT, seed=seed, alpha=1.0, gamma=1.0, rule="sarsa", epsilon=1.0)
    agent.q[1] = [10.0, -10.0, 3.0]
    next_obs = obs(1, [0, 1, 1])
    agent.learn(obs(0, [1, 1, 1]), 0, 0.0, next_obs, False)
    taken = agent.act(next_obs)
    assert taken in (1, 2)  # allowed now
    assert agent.q[0, 0] == agent.q[1, taken]  # and the very action the update used


def test_sarsa_unmasked_hand_example():
    agent = agents.make("epsilon-greedy", PLAIN, ACT, seed=0, alpha=0.5, gamma=0.9, rule="sarsa", epsilon=0.0)
    agent.q[1] = [1.0, 4.0, 2.0]
    agent.learn(0, 0, 1.0, 1, False)
    assert agent.act(1) == 1
    assert agent.q[0, 0] == pytest.approx(0.5 * (1.0 + 0.9 * 4.0))


def test_madm_subtask_tables_max_over_the_allowed_next_actions():
    agent = agents.make("madm", MASKED, ACT, seed=0, alpha=1.0, gamma=1.0, subtasks=["attack", "evade"])
    agent.subtask_q[:, 1] = [[5.0, 10.0, -1.0], [0.0, -4.0, 2.0]]
    info = {"reward_components": {"attack": 1.0, "evade": 0.0}}
    agent.learn(obs(0, [1, 1, 1]), 0, 0.0, obs(1, [1, 0, 1]), False, info)
    np.testing.assert_allclose(agent.subtask_q[:, 0, 0], [1.0 + 5.0, 0.0 + 2.0])


# -- 2. checkpoints hold the whole state ------------------------------------------------------------
def _transitions(n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (
            float(rng.normal()),
            int(rng.integers(N_STATES)),
            bool(rng.random() < 0.1),
            {"reward_components": {"attack": float(rng.normal()), "evade": float(rng.choice([0.0, -3.0]))}},
        )


def _play(agent, steps, start, transitions):
    actions, state = [], start
    for reward, nxt, terminated, info in transitions:
        action = agent.act(state)
        agent.learn(state, action, reward, nxt, terminated, info)
        actions.append(action)
        state = nxt
        if len(actions) == steps:
            break
    return actions, state


def _arrays(agent):
    return {k: np.array(v) for k, v in agent._arrays().items()}


@pytest.mark.parametrize("rule", ["q-learning", "sarsa"])
@pytest.mark.parametrize("name", LEARNERS)
def test_save_mid_episode_load_and_continue_equals_the_uninterrupted_run(tmp_path, name, rule):
    make = lambda: agents.make(name, PLAIN, ACT, seed=7, rule=rule)  # noqa: E731
    data = list(_transitions(120, seed=1))
    whole = make()
    whole_actions, _ = _play(whole, len(data), 0, iter(data))

    first = make()
    head, state = _play(first, 60, 0, iter(data[:60]))
    first.save(tmp_path / "mid.npz")
    resumed = agents.load(tmp_path / "mid.npz")
    tail, _ = _play(resumed, 60, state, iter(data[60:]))

    assert head + tail == whole_actions
    for key, value in _arrays(whole).items():
        np.testing.assert_array_equal(_arrays(resumed)[key], value, err_msg=key)


def test_a_tampered_pending_action_is_refused(tmp_path):
    from aemadm_arena.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

    agent = agents.make("epsilon-greedy", PLAIN, ACT, seed=0, rule="sarsa")
    agent.learn(0, 0, 0.0, 1, False)
    agent.save(tmp_path / "a.npz")
    arrays, meta = load_checkpoint(tmp_path / "a.npz", kind="agent")
    arrays["pending"] = np.array([1, 9], dtype=np.int64)
    save_checkpoint(tmp_path / "b.npz", arrays, meta)
    with pytest.raises(CheckpointError, match="pending"):
        agents.load(tmp_path / "b.npz")


# -- 3. AE's scope and the epsilon record -----------------------------------------------------------
def test_ae_global_scope_carries_one_epsilon_to_whatever_state_comes_next():
    per_state = agents.make("ae", PLAIN, spaces.Discrete(2), seed=0, alpha=1.0)
    global_ = agents.make("ae", PLAIN, spaces.Discrete(2), seed=0, alpha=1.0, scope="global")
    for agent in (per_state, global_):
        agent.strategy.observe(0, 0, 1.0, 1.0)
        agent.strategy.observe(0, 1, 1.0, 1.0)  # counts (1, 1): Hbar = 1, so eps = 0
    assert per_state.strategy.epsilon(0) == 0.0 and per_state.strategy.epsilon(3) == 1.0
    assert global_.strategy.epsilon(0) == 0.0 and global_.strategy.epsilon(3) == 0.0
    assert global_.strategy.epsilons.shape == (1,)


def test_ae_scope_is_checked():
    with pytest.raises(ValueError, match="scope must be one of 'state', 'global'"):
        agents.make("ae", PLAIN, ACT, scope="episode")


def test_mean_epsilon_reports_what_was_used_and_resets():
    agent = agents.make("epsilon-greedy", PLAIN, ACT, seed=0, epsilon=0.3)
    assert agent.mean_epsilon() is None
    for _ in range(5):
        agent.act(0)
    assert agent.mean_epsilon() == pytest.approx(0.3)
    assert agent.mean_epsilon() is None
    ae = agents.make("ae", PLAIN, ACT, seed=0)
    ae.act(0)  # an unvisited state: epsilon 1
    assert ae.mean_epsilon() == 1.0
    assert agents.make("softmax", PLAIN, ACT, seed=0).mean_epsilon() is None


def test_madm_warmup_and_sigma_floor_are_checked_in_the_constructor():
    with pytest.raises(ValueError, match="warmup must be >= 0"):
        agents.make("madm", PLAIN, ACT, warmup=-1)
    with pytest.raises(ValueError, match="sigma_floor must be > 0"):
        agents.make("madm", PLAIN, ACT, sigma_floor=0.0)


# -- 4. reward normalisation that keeps the task ----------------------------------------------------
def test_a_constant_cost_stays_a_cost_with_the_scale_form_and_vanishes_with_the_z_score():
    info = {"reward_components": {"attack": -1.0, "evade": -1.0}}
    scale = agents.make("madm", PLAIN, ACT, seed=0, alpha=1.0, gamma=0.0, standardization="scale")
    zscore = agents.make("madm", PLAIN, ACT, seed=0, alpha=1.0, gamma=0.0, warmup=0)  # the default z-score
    for _ in range(30):
        scale.learn(0, 0, 0.0, 1, False, info)
        zscore.learn(0, 0, 0.0, 1, False, info)
    assert scale.q[0, 0] == -1.0
    assert zscore.q[0, 0] == 0.0


# -- direct transfer (Eq 32) -------------------------------------------------------------------------
def test_transfer_copies_the_tables_and_optionally_the_exploration_state():
    info = {"reward_components": {"attack": 1.0, "evade": -3.0}}
    source = agents.make("ae-madm", PLAIN, ACT, seed=0, alpha=0.5, warmup=0)
    for s in range(20):
        source.learn(s % N_STATES, s % N_ACTIONS, 1.0, (s + 1) % N_STATES, False, info)
    with_counts = agents.transfer(source, seed=5)
    without = agents.transfer(source, seed=5, keep_exploration=False)
    for target in (with_counts, without):
        np.testing.assert_array_equal(target.q, source.q)
        np.testing.assert_array_equal(target.subtask_q, source.subtask_q)
        assert target is not source and target.q is not source.q
    np.testing.assert_array_equal(with_counts.strategy.counts, source.strategy.counts)
    assert not without.strategy.counts.any() and (without.strategy.epsilons == 1).all()
    with pytest.raises(TypeError, match="copies tabular agents"):
        agents.transfer(object())


def test_an_entrant_from_an_agent_starts_where_the_agent_is():
    from aemadm_arena.tournament import Entrant

    agent = agents.make("ae", PLAIN, ACT, seed=0)
    agent.q[2] = [1.0, 2.0, 3.0]
    entrant = Entrant.from_agent("trained", agent, learn=False)
    copy = entrant.build(PLAIN, ACT, seed=1)
    np.testing.assert_array_equal(copy.q, agent.q)
    assert entrant.learn is False and entrant.agent == "ae"


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("q", np.nan, "holds NaN or infinite values"),
        ("strategy__counts", -1, "must be >= 0"),
        ("strategy__epsilons", 1.5, r"holds probabilities outside \[0, 1\]"),
    ],
)
def test_checkpoint_values_are_checked_not_only_their_shapes(tmp_path, key, value, message):
    from aemadm_arena.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

    agents.make("ae", PLAIN, ACT, seed=0).save(tmp_path / "a.npz")
    arrays, meta = load_checkpoint(tmp_path / "a.npz", kind="agent")
    arrays[key] = arrays[key].copy()
    arrays[key].flat[0] = value
    save_checkpoint(tmp_path / "bad.npz", arrays, meta)
    with pytest.raises(CheckpointError, match=rf"bad\.npz: array '{key}' {message}"):
        agents.load(tmp_path / "bad.npz")
