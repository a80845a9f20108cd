import math

import numpy as np
import pytest

from aemadm_arena.statistics import (
    EVALUATION,
    EVEN,
    EXPERIMENTS,
    SUMMARIES,
    TOURNAMENT,
    Bootstrap,
    Comparison,
    Interval,
    censor,
    compare_paired,
    compare_to_even,
    compare_unpaired,
    holm,
    median_interval,
)


def test_mann_whitney_hand_example_and_the_median_difference():
    c = compare_unpaired([1, 2, 3], [4, 5, 6], censor_at=100, labels=("A", "B"))
    assert c.p == pytest.approx(0.1)  # exact: 2 of the 20 orderings are this extreme
    assert c.difference == -3.0 and c.low <= -3.0 <= c.high


def test_wilcoxon_hand_example():
    c = compare_paired(np.arange(10) + 1.0, np.zeros(10), censor_at=100, labels=("A", "B"))
    assert c.p == pytest.approx(2 / 1024)
    assert c.difference == 5.5


def test_never_converged_runs_are_censored_at_the_budget_not_dropped():
    np.testing.assert_array_equal(censor([1.0, math.inf], at=50), [1.0, 50.0])
    fast = compare_unpaired([1, 2, 3, 4, 5, 6], [math.inf] * 6, censor_at=1000, labels=("A", "B"))
    assert fast.p < 0.01 and fast.difference < 0
    both_never = compare_paired([math.inf] * 4, [math.inf] * 4, censor_at=1000, labels=("A", "B"))
    assert both_never.p == 1.0 and both_never.difference == 0.0


def test_clustered_pairs_are_tested_per_cluster():
    a = np.array([5.0, 6.0, 7.0, 5.0, 6.0, 7.0])
    c = compare_paired(a, np.zeros(6), censor_at=100, labels=("A", "B"), clusters=[0, 0, 0, 1, 1, 1])
    assert c.n == 2  # two trainings, not six runs
    assert c.p == pytest.approx(0.5)  # exact signed-rank with two positive units
    with pytest.raises(ValueError, match="one id per pair"):
        compare_paired(a, np.zeros(6), censor_at=100, labels=("A", "B"), clusters=[0, 1])


def test_holm_step_down_hand_example():
    cs = [Comparison("a", "b", "t", 5, 0.0, 0.0, 0.0, p) for p in (0.01, 0.04, 0.03)]
    assert [c.p_holm for c in holm(cs)] == pytest.approx([0.03, 0.06, 0.06])


def test_verdict_sentences():
    faster = Comparison("AE", "UCB", "Mann-Whitney U", 30, -12.0, -20.0, -3.0, 0.001, 0.004)
    assert faster.verdict(unit="steps").startswith("AE is FASTER than UCB (Mann-Whitney U, p = 0.001")
    slower = Comparison("AE", "UCB", "Mann-Whitney U", 30, 12.0, 3.0, 20.0, 0.001, 0.004)
    assert "SLOWER" in slower.verdict(unit="steps")
    unclear = Comparison("AE", "UCB", "Mann-Whitney U", 5, -12.0, -30.0, 3.0, 0.01, 0.2)
    assert "no difference shown" in unclear.verdict(unit="steps")
    assert "too few runs to tell" in unclear.verdict(unit="steps", quick=True)


def test_direction_comes_from_the_signed_rank_statistic_not_the_median():
    # median difference +1, but the negative differences carry the larger ranks (4 and 5 against 2, 2, 2)
    c = compare_paired([1.0, 1.0, 1.0, -5.0, -6.0], [0.0] * 5, censor_at=np.inf, labels=("a", "b"))
    assert c.difference == 1.0 and c.direction == -1 and c.a_is_lower
    assert "point opposite ways" in c.evidence("")


def test_unpaired_direction_is_u_against_its_mean():
    c = compare_unpaired([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], censor_at=np.inf, labels=("a", "b"))
    assert c.direction == -1 and c.a_is_lower


def test_median_interval_brackets_the_median_and_is_seeded():
    values = [0.1, 0.2, 0.3, 0.4, 0.9]
    interval = median_interval(values, seed=3)
    assert interval.value == 0.3
    assert interval.low <= 0.3 <= interval.high and interval.low >= 0.1 and interval.high <= 0.9
    assert median_interval(values, seed=3) == interval
    assert median_interval([0.5], seed=0).bounds() == [0.5, 0.5]
    with pytest.raises(ValueError, match="need at least one value"):
        median_interval([])


def test_outward_bounds_are_sample_points_and_linear_ones_interpolate():
    replicates = np.arange(41, dtype=np.float64)  # 2.5% of 40 is 1: both rules agree there
    assert Bootstrap(10, "outward").bounds(replicates) == (1.0, 39.0)
    odd = np.array([0.0, 1.0, 2.0, 3.0])  # the 2.5th percentile falls between the first two points
    low, high = Bootstrap(10).bounds(odd)
    assert low == pytest.approx(0.075) and high == pytest.approx(2.925)
    assert Bootstrap(10, "outward").bounds(odd) == (0.0, 3.0)
    np.testing.assert_array_equal(Bootstrap(10).bounds(odd), np.percentile(odd, [2.5, 97.5]))


def test_resampling_draws_units_with_replacement_in_the_declared_count():
    rng = np.random.default_rng(0)
    units = np.array([[1.0, 10.0], [2.0, 20.0], [3.0, 30.0]])
    drawn = Bootstrap(50).resample(units, rng)
    assert drawn.shape == (50, 3, 2)
    assert np.all(drawn[..., 1] == 10 * drawn[..., 0])  # whole rows move together
    matrix = np.array([[0.0, 100.0], [1.0, 101.0]])
    within = Bootstrap(50).resample_within(matrix, rng)
    assert within.shape == (50, 2, 2)
    assert set(np.unique(within[:, :, 0])) <= {0.0, 1.0} and set(np.unique(within[:, :, 1])) <= {100.0, 101.0}


def test_the_same_seed_gives_the_same_draws_and_a_bad_seed_is_refused():
    b = Bootstrap(20)
    np.testing.assert_array_equal(b.indices(b.generator(7), 5), b.indices(b.generator(7), 5))
    with pytest.raises(ValueError, match="seed must be >= 0"):
        b.generator(-1)


def test_interval_text_and_unknown_bounds():
    assert Interval(0.5, 0.25, 0.75).format(2) == "0.50 [0.25, 0.75]"
    unknown = Interval(0.5, None, None)
    assert unknown.format(2) == "0.50" and not unknown.known
    with pytest.raises(ValueError, match="unknown"):
        unknown.bounds()


def test_presets_declare_each_kind_of_result():
    assert (TOURNAMENT.resamples, TOURNAMENT.rule) == (400, "linear")
    assert (EVALUATION.resamples, EVALUATION.rule) == (2000, "linear")
    assert (EXPERIMENTS.resamples, EXPERIMENTS.rule) == (4000, "outward")
    assert (SUMMARIES.resamples, SUMMARIES.rule) == (2000, "outward")


def test_compare_to_even_tests_score_ratios_against_half():
    above = compare_to_even([0.6] * 10, label="x")
    assert (above.a, above.b, above.n) == ("x", EVEN, 10)
    assert above.difference == pytest.approx(0.1) and above.p == pytest.approx(2 / 2**10)
    assert not compare_to_even([0.4, 0.6] * 5, label="x").significant
