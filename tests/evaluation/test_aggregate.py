"""The suite's aggregates: rliable's point estimates, and batched replicates equal to rliable's functions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from rliable import metrics

from aemadm_arena.evaluation import aggregate
from aemadm_arena.statistics import Bootstrap

matrices = st.tuples(st.integers(1, 6), st.integers(1, 5)).flatmap(
    lambda shape: arrays(np.float64, shape, elements=st.floats(0, 1, allow_nan=False))
)


@settings(max_examples=60, deadline=None)
@given(matrices)
def test_batched_aggregates_equal_rliable_on_each_matrix(x):
    batch = Bootstrap(7).resample_within(x, np.random.default_rng(0))
    for i, name in enumerate(aggregate.AGGREGATES):
        expected = [aggregate._point(m)[i] for m in batch]
        np.testing.assert_allclose(aggregate.BATCHED[name](batch), expected, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(matrices, st.integers(1, 6))
def test_batched_improvement_equals_rliable(x, runs_y):
    y = np.random.default_rng(1).integers(0, 3, size=(runs_y, x.shape[1])) / 2.0  # ties happen
    expected = metrics.probability_of_improvement(x, y)
    assert aggregate.improvement(x[None], y[None])[0] == pytest.approx(expected, abs=1e-12)


def test_hand_computed_aggregates():
    # 4 runs x 2 scenarios; the IQM drops the lowest and highest 2 of the 8 scores
    x = np.array([[0.1, 0.6], [0.2, 0.7], [0.3, 0.8], [0.4, 0.9]])
    result = aggregate.aggregates(x, seed=0)
    assert result["iqm"]["value"] == pytest.approx(np.mean([0.3, 0.4, 0.6, 0.7]))
    assert result["mean"]["value"] == pytest.approx(0.5)
    assert result["median"]["value"] == pytest.approx(0.5)  # median of the scenario means 0.25 and 0.75
    assert result["optimality_gap"]["value"] == pytest.approx(np.mean([0.4, 0.3, 0.2, 0.1, 0, 0, 0, 0]))
    for interval in result.values():
        assert interval["low"] <= interval["value"] <= interval["high"]


def test_probability_of_improvement_by_hand():
    x = np.array([[0.9], [0.8]])
    y = np.array([[0.8], [0.1]])  # pairs: 0.9>0.8, 0.9>0.1, 0.8=0.8 (half), 0.8>0.1
    assert aggregate.probability_of_improvement(x, y, seed=0)["value"] == pytest.approx(3.5 / 4)
    assert aggregate.probability_of_improvement(x, x, seed=0)["value"] == 0.5


def test_same_seed_same_intervals_other_seed_other():
    x = np.random.default_rng(3).random((10, 4))
    assert aggregate.aggregates(x, seed=5) == aggregate.aggregates(x, seed=5)
    assert aggregate.aggregates(x, seed=5) != aggregate.aggregates(x, seed=6)


def test_profile_counts_scores_above_tau():
    x = np.array([[0.2, 0.6], [0.4, 0.8]])
    profile = aggregate.profiles({"x": x}, np.array([0.0, 0.5, 0.8]), seed=0)["x"]
    assert profile["value"] == [1.0, 0.5, 0.0]


@pytest.mark.parametrize("bad", [np.zeros(3), np.zeros((0, 2)), np.array([[np.nan]])])
def test_bad_scores_are_refused(bad):
    with pytest.raises(ValueError, match="scores must be a finite"):
        aggregate.aggregates(bad, seed=0)
