"""The compiled MADM path against the numpy reference, bit for bit (issue 12).

The reference is ``MADMAgent`` with ``use_fast_path = False``: the same code as before the fast path.
"""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import aemadm_arena.agents as agents
from aemadm_arena import madm
from aemadm_arena.agents import _madm_fast

pytestmark = pytest.mark.skipif(not _madm_fast.available(), reason="numba is not installed")

# values with many ties (small integers and halves), ordinary floats, and magnitudes that overflow a range
VALUES = st.one_of(
    st.integers(-3, 3).map(float),
    st.sampled_from([0.5, -0.5, 1e-9, -1e-9, 0.0]),
    st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False),
    st.sampled_from([1e308, -1e308, 1.7e308]),
)


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """The same numbers to the last bit, except that a zero may be -0.0 in one and 0.0 in the other (numpy's
    min of -0.0 and 0.0 may return either; the values are equal, so every decision is the same)."""
    if a.shape != b.shape or a.dtype != b.dtype or not np.array_equal(a, b):
        return False
    nonzero = a != 0
    return a[nonzero].tobytes() == b[nonzero].tobytes()


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    m=st.integers(0, _madm_fast.MAX_ATTRIBUTES - 1),
    n_actions=st.integers(1, 6),
    power=st.integers(1, _madm_fast.MAX_POWER),
    minmax=st.booleans(),
    data=st.data(),
)
def test_state_scores_are_the_reference_bit_for_bit(m, n_actions, power, minmax, data):
    n_states = 3
    subtask_q = data.draw(hnp.arrays(np.float64, (m, n_states, n_actions), elements=VALUES))
    q = data.draw(hnp.arrays(np.float64, (n_states, n_actions), elements=VALUES))
    state = data.draw(st.integers(0, n_states - 1))
    fast = _madm_fast.state_scores(subtask_q, q, state, power, minmax)
    matrix = np.concatenate([subtask_q[:, state, :], q[None, state, :]])
    reference = madm._scores(matrix, "repaired", power, "minmax" if minmax else "none")
    if fast is None:  # a range overflowed: the reference path runs
        with np.errstate(over="ignore"):
            assert np.isinf(matrix.max() - matrix.min())
    else:
        assert _same_bits(fast, reference)


STEP = st.tuples(
    st.integers(0, 5),  # state
    st.lists(st.booleans(), min_size=4, max_size=4),  # next state's mask
    st.tuples(*(st.sampled_from([0.0, 3.0, -3.0, -2.0, 0.25, 1e-7]) for _ in range(3))),  # sub-task rewards
    st.booleans(),  # terminated
)


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(["madm", "ae-madm"]),
    standardization=st.sampled_from(["running", "scale"]),
    learn_subtasks=st.booleans(),
    masked=st.booleans(),
    power=st.integers(1, 3),  # 3: the fast agent takes the reference path, the same as the reference
    seed=st.integers(0, 2**31),
    steps=st.lists(STEP, min_size=1, max_size=60),
)
def test_whole_runs_make_the_same_decisions_and_tables(
    name, standardization, learn_subtasks, masked, power, seed, steps
):
    params = {"standardization": standardization, "learn_subtasks": learn_subtasks, "power": power, "warmup": 3}
    fast, reference = (agents.make(name, spaces.Discrete(6), spaces.Discrete(4), seed=seed, **params) for _ in range(2))
    reference.use_fast_path = False
    state = 0
    for next_state, mask, rewards, terminated in steps:
        if not any(mask):
            mask[0] = True
        act_mask = np.array(mask, dtype=np.int8) if masked else None
        actions = [agent.act(state, act_mask) for agent in (fast, reference)]
        assert actions[0] == actions[1]
        info = {"reward_components": dict(zip(("attack", "evade", "avoid_collision"), rewards, strict=True))}
        if masked:
            info["action_mask"] = np.array(mask, dtype=np.int8)
        for agent in (fast, reference):
            agent.learn(state, actions[0], 1.0, next_state, terminated, info)
        state = next_state
    for key, array in reference._arrays().items():
        assert _same_bits(fast._arrays()[key], array), key
    assert fast.rng.bit_generator.state == reference.rng.bit_generator.state


def test_the_fast_path_runs_where_it_applies_and_not_elsewhere():
    agent = agents.make("madm", spaces.Discrete(4), spaces.Discrete(3), seed=0)
    agent.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": 1.0, "b": 0.0}})
    assert agent._fast()
    paper = agents.make("madm", spaces.Discrete(4), spaces.Discrete(3), seed=0, variant="paper")
    paper.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": 1.0, "b": 0.0}})
    assert not paper._fast()
    cubic = agents.make("madm", spaces.Discrete(4), spaces.Discrete(3), seed=0, power=3)
    cubic.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": 1.0, "b": 0.0}})
    assert not cubic._fast()  # a compiled ** 3 need not match numpy's to the last bit
    many = {f"t{i}": 0.0 for i in range(_madm_fast.MAX_ATTRIBUTES)}  # m + 1 = 8 attributes: numpy sums pairwise
    wide = agents.make("madm", spaces.Discrete(4), spaces.Discrete(3), seed=0)
    wide.learn(0, 1, 1.0, 2, False, {"reward_components": many})
    assert not wide._fast()


def test_bad_reward_components_still_get_the_clear_message():
    agent = agents.make("madm", spaces.Discrete(4), spaces.Discrete(3), seed=0)
    agent.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": 1.0}})
    with pytest.raises(ValueError, match="must be finite"):
        agent.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": float("nan")}})
    with pytest.raises(TypeError, match="real number"):
        agent.learn(0, 1, 1.0, 2, False, {"reward_components": {"a": "1"}})
    with pytest.raises(ValueError, match="must have keys"):
        agent.learn(0, 1, 1.0, 2, False, {"reward_components": {"b": 1.0}})
