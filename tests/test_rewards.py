import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aemadm_arena.rewards import RunningScale, RunningStandardizer, source_reward_paper, standardize_across_subtasks

rewards = st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=6)


def test_paper_standardization_hand_example():
    np.testing.assert_allclose(standardize_across_subtasks([3.0, 0.0, -3.0]), [3 / np.sqrt(6), 0.0, -3 / np.sqrt(6)])
    np.testing.assert_array_equal(standardize_across_subtasks([-2.0, -2.0]), [0.0, 0.0])  # sigma 0 guarded


@given(rewards)
def test_paper_source_reward_is_identically_zero(r):
    assert source_reward_paper(r) == pytest.approx(0.0, abs=1e-9)


def test_running_standardizer_matches_numpy_after_warmup():
    data = np.random.default_rng(0).normal([0.0, 5.0, -3.0], [1.0, 10.0, 0.1], size=(200, 3))
    s = RunningStandardizer(3, warmup=0)
    outputs = [s.update(row) for row in data]
    np.testing.assert_allclose(s.mean, data.mean(axis=0))
    np.testing.assert_allclose(s.std, data.std(axis=0))
    np.testing.assert_allclose(outputs[-1], (data[-1] - data.mean(axis=0)) / data.std(axis=0))


def test_running_standardizer_hand_example_and_mean():
    s = RunningStandardizer(2, warmup=1)
    assert s([0.0, 10.0]) == 0.0  # warm-up sample: collected, not emitted
    z = s.update([2.0, 10.0])  # sub-task 0: mean 1, std 1 -> z 1; sub-task 1 constant -> 0 / floor = 0
    np.testing.assert_allclose(z, [1.0, 0.0])
    assert s([2.0, 10.0]) == pytest.approx(np.mean([(2 - 4 / 3) / np.std([0, 2, 2]), 0.0]))


def test_a_sparse_outlier_is_bounded_by_sqrt_n_minus_1():
    s = RunningStandardizer(1, warmup=0)
    for _ in range(99):
        s.update([0.0])
    assert s.update([3.0])[0] == pytest.approx(np.sqrt(99))


def test_running_standardizer_state_round_trip():
    a = RunningStandardizer(2)
    for r in ([1.0, 2.0], [3.0, -1.0]):
        a.update(r)
    b = RunningStandardizer(2)
    b.load_state_dict(a.state_dict())
    np.testing.assert_array_equal(b.m2, a.m2)
    assert int(b.count) == 2


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: RunningStandardizer(0), ValueError, "n_subtasks must be >= 1"),
        (lambda: RunningStandardizer(2, warmup=-1), ValueError, "warmup must be >= 0"),
        (lambda: RunningStandardizer(2, sigma_floor=0.0), ValueError, "sigma_floor must be > 0"),
        (lambda: RunningStandardizer(2).update([1.0]), ValueError, "2 entries"),
        (lambda: RunningStandardizer(1).update([np.nan]), ValueError, "finite"),
        (lambda: standardize_across_subtasks([]), ValueError, "empty"),
    ],
)
def test_bad_input(call, error, message):
    with pytest.raises(error, match=message):
        call()


# -- the scale-only form ----------------------------------------------------------------------------
# magnitudes from 1e-100 (smaller ones can underflow to 0 when divided by a scale of 1e6) to 1e6, and 0
value = st.one_of(st.just(0.0), st.floats(1e-100, 1e6), st.floats(-1e6, -1e-100))
steps = st.lists(st.lists(value, min_size=3, max_size=3), min_size=1, max_size=30)


@given(steps)
def test_running_scale_keeps_signs_and_zeros_and_stays_within_one(data):
    scale = RunningScale(3)
    for row in data:
        u = scale.update(row)
        np.testing.assert_array_equal(np.sign(u), np.sign(row))
        assert np.all(np.abs(u) <= 1.0)


@given(steps, st.lists(st.integers(-20, 20), min_size=3, max_size=3))
def test_running_scale_is_invariant_to_each_subtasks_positive_scale(data, exponents):
    factors = np.exp2(exponents)  # powers of two: exact in floating point
    plain, scaled = RunningScale(3), RunningScale(3)
    for row in data:
        np.testing.assert_array_equal(plain.update(row), scaled.update(np.asarray(row) * factors))


def test_running_scale_hand_example_and_state_round_trip():
    scale = RunningScale(2)
    np.testing.assert_array_equal(scale.update([0.0, -2.0]), [0.0, -1.0])
    np.testing.assert_array_equal(scale.update([3.0, 1.0]), [1.0, 0.5])
    assert scale([-1.5, -4.0]) == pytest.approx((-0.5 - 1.0) / 2)
    other = RunningScale(2)
    other.load_state_dict(scale.state_dict())
    np.testing.assert_array_equal(other.scale, [3.0, 4.0])
    with pytest.raises(ValueError, match="finite and >= 0"):
        other.load_state_dict({"scale": np.array([-1.0, 1.0])})


def test_a_rare_event_is_worth_the_same_however_rare_with_the_scale_form():
    for n in (10, 10_000):
        scale, zscore = RunningScale(1), RunningStandardizer(1, warmup=0)
        for _ in range(n):
            scale.update([0.0])
            zscore.update([0.0])
        assert scale.update([3.0])[0] == 1.0
        assert zscore.update([3.0])[0] == pytest.approx(np.sqrt(n), rel=1e-3)  # the z-score's drift
