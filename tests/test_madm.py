import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.madm import (
    natural_visibility,
    normalize_decision_matrix,
    owa,
    support,
    vowa,
    vowa_scores,
    vowa_scores_tables,
    vowa_weights,
)

finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)
sequences = st.lists(finite, min_size=1, max_size=7)


def brute_force_visibility(values):
    """Lacasa et al. (2008), written as a plain double loop from the definition."""
    n = len(values)
    adj = np.zeros((n, n), dtype=bool)
    for i, j in itertools.combinations(range(n), 2):
        adj[i, j] = adj[j, i] = all(
            values[k] < values[j] + (values[i] - values[j]) * (j - k) / (j - i) for k in range(i + 1, j)
        )
    return adj


# -- OWA (Eq 6) ------------------------------------------------------------------------------------
def test_owa_sorts_descending_before_weighting():
    assert owa([1.0, 3.0, 2.0], [0.5, 0.3, 0.2]) == pytest.approx(3 * 0.5 + 2 * 0.3 + 1 * 0.2)


@pytest.mark.parametrize(
    ("values", "weights", "message"),
    [
        ([1.0, 2.0], [0.5, 0.6], "sum to 1"),
        ([1.0, 2.0], [1.0], "same length"),
        ([1.0, 2.0], [1.5, -0.5], r"\[0, 1\]"),
        ([1.0, np.nan], [0.5, 0.5], "finite"),
        ([], [], "empty"),
    ],
)
def test_owa_rejects_bad_input(values, weights, message):
    with pytest.raises(ValueError, match=message):
        owa(values, weights)


# -- visibility (Eq 7 / 23) ------------------------------------------------------------------------
def test_visibility_hand_examples():
    assert natural_visibility([3.0, 1.0, 2.0]).sum() == 6  # a valley: everyone sees everyone
    collinear = natural_visibility([1.0, 2.0, 3.0])
    assert not collinear[0, 2] and collinear[0, 1] and collinear[1, 2]  # strict: collinear blocks
    assert not natural_visibility([1.0, 1.0, 1.0])[0, 2]  # an equal value blocks
    peak = natural_visibility([1.0, 5.0, 1.0])
    assert not peak[0, 2]


@given(sequences)
def test_visibility_matches_the_definition(values):
    adj = natural_visibility(values)
    np.testing.assert_array_equal(adj, brute_force_visibility(values))
    assert np.array_equal(adj, adj.T) and not adj.diagonal().any()
    assert all(adj[i, i + 1] for i in range(len(values) - 1))


def test_visibility_is_batched_over_leading_axes():
    rows = np.array([[3.0, 1.0, 2.0], [1.0, 2.0, 3.0]])
    adj = natural_visibility(rows)
    assert adj.shape == (2, 3, 3)
    np.testing.assert_array_equal(adj[1], brute_force_visibility(rows[1]))


# -- support and weights (Eq 8, 24, 25) -------------------------------------------------------------
def test_repaired_support_hand_example():
    # sorted [4, 1, 0] -> u = [1, 0.25, 0]; all pairs visible; supp = 1 / (1 + |u_i - u_j|)
    expected = np.array([[0, 4 / 7, 1 / 2], [4 / 7, 0, 4 / 5], [1 / 2, 4 / 5, 0]])
    np.testing.assert_allclose(support([4.0, 1.0, 0.0]), expected)


def test_repaired_vowa_hand_example():
    sums = np.array([4 / 7 + 1 / 2, 4 / 7 + 4 / 5, 1 / 2 + 4 / 5])
    expected = (sums @ [4.0, 1.0, 0.0]) / sums.sum()
    assert vowa([4.0, 0.0, 1.0]) == pytest.approx(expected)
    np.testing.assert_allclose(vowa_weights([4.0, 0.0, 1.0]), sums[[0, 2, 1]] / sums.sum())


def test_paper_support_hand_example():
    # sorted [4, 1, 0]: (0,1) gives 4*1/3, pairs with the 0 give 0
    np.testing.assert_allclose(support([4.0, 1.0, 0.0], variant="paper"), [[0, 4 / 3, 0], [4 / 3, 0, 0], [0, 0, 0]])
    assert vowa([4.0, 0.0, 1.0], variant="paper") == pytest.approx(2.5)


def test_paper_variant_leaves_the_range_with_mixed_signs():
    # sorted [1, 0.5, -2]: (0,2) is blocked; sums [1, 0.6, -0.4] -> weights [5/6, 1/2, -1/3]
    np.testing.assert_allclose(vowa_weights([1.0, 0.5, -2.0], variant="paper"), [5 / 6, 1 / 2, -1 / 3])
    assert vowa([1.0, 0.5, -2.0], variant="paper") == pytest.approx(1.75)  # above the maximum, 1
    assert -2.0 <= vowa([1.0, 0.5, -2.0]) <= 1.0  # the repaired default stays inside


def test_paper_variant_guards_ties_and_zeros():
    assert vowa([0.0, 0.0, 0.0], variant="paper") == 0.0  # supports sum to 0 -> uniform weights
    np.testing.assert_allclose(vowa_weights([2.0, 2.0], variant="paper"), [0.5, 0.5])  # 0 distance guarded
    assert np.isfinite(vowa([1e3, 1e3, -1e3], variant="paper", n=8))


@given(sequences)
def test_repaired_weights_are_convex(values):
    w = vowa_weights(values)
    assert np.all(w >= 0)
    assert w.sum() == pytest.approx(1.0)


@given(sequences, st.randoms(use_true_random=False))
def test_repaired_vowa_is_permutation_invariant(values, random):
    shuffled = list(values)
    random.shuffle(shuffled)
    assert vowa(shuffled) == pytest.approx(vowa(values), rel=1e-12, abs=1e-9)


@given(sequences)
def test_repaired_vowa_lies_between_min_and_max(values):
    assert min(values) - 1e-9 <= vowa(values) <= max(values) + 1e-9


@given(finite, st.integers(1, 7))
def test_repaired_vowa_of_a_constant_is_the_constant(c, k):
    assert vowa([c] * k) == c
    np.testing.assert_array_equal(vowa_weights([c] * k), np.full(k, 1 / k))  # uniform weights


@settings(max_examples=200)
@given(sequences, st.floats(1e-2, 1e2), st.floats(-1e3, 1e3))
def test_repaired_vowa_is_affine_equivariant(values, a, b):
    x = np.array(values)
    span = np.ptp(x) if x.size > 1 else 0.0
    if 0 < span < 1e-6 * max(1.0, np.abs(x).max()):
        return  # rounding of a x + b would merge the values
    assert vowa(a * x + b) == pytest.approx(a * vowa(x) + b, rel=1e-9, abs=1e-6 * a * max(1.0, np.abs(x).max()))


def test_extreme_finite_values_neither_overflow_nor_give_nan():
    x = [1e308, -1e308, 0.0, 5e307]
    result = vowa(x)
    assert np.isfinite(result) and -1e308 <= result <= 1e308
    assert np.all(np.isfinite(vowa_scores(np.array([x, x]).T)))
    spread = vowa_scores([[1e308, -1e308, 0.0], [1.0, 2.0, 3.0]])
    assert np.all(np.isfinite(spread))
    np.testing.assert_allclose(normalize_decision_matrix([[1e308, -1e308, 0.0]]), [[1.0, 0.0, 0.5]])
    with pytest.raises(ValueError, match="too large for the paper's support"):
        vowa(x, variant="paper")


def test_power_n_changes_the_repaired_weights():
    assert not np.allclose(vowa_weights([4.0, 1.0, 0.0], n=1), vowa_weights([4.0, 1.0, 0.0], n=3))


# -- decision matrices (Eq 22-26) ------------------------------------------------------------------
def test_minmax_normalization_per_attribute_row():
    m = normalize_decision_matrix([[0.0, 5.0, 10.0], [2.0, 2.0, 2.0]])
    np.testing.assert_allclose(m, [[0.0, 0.5, 1.0], [0.5, 0.5, 0.5]])
    np.testing.assert_array_equal(normalize_decision_matrix([[1.0, 3.0]], "none"), [[1.0, 3.0]])


def test_scores_are_vowa_of_each_column():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(4, 5))
    columns = normalize_decision_matrix(q).T
    np.testing.assert_allclose(vowa_scores(q), [vowa(c) for c in columns])
    np.testing.assert_allclose(
        vowa_scores(q, normalize="none", variant="paper"), [vowa(c, variant="paper") for c in q.T]
    )


def test_batched_scores_match_state_by_state():
    rng = np.random.default_rng(1)
    tables = rng.normal(size=(4, 320, 4))  # 3 sub-task tables + the source table
    batched = vowa_scores(tables.transpose(1, 0, 2))
    assert batched.shape == (320, 4)
    for state in (0, 17, 319):
        np.testing.assert_allclose(batched[state], vowa_scores(tables[:, state, :]))


def test_scores_of_a_set_of_tables():
    rng = np.random.default_rng(2)
    tables = [rng.normal(size=(320, 4)) for _ in range(4)]
    np.testing.assert_allclose(vowa_scores_tables(tables), vowa_scores(np.stack(tables, axis=1)))
    with pytest.raises(ValueError, match="one shape"):
        vowa_scores_tables([np.zeros((3, 2)), np.zeros((4, 2))])
    with pytest.raises(TypeError, match="non-empty sequence"):
        vowa_scores_tables([])


# -- bad input -------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: vowa([]), ValueError, "values must not be empty"),
        (lambda: vowa([1.0, np.inf]), ValueError, "values must be finite"),
        (lambda: vowa([[]]), ValueError, "empty"),
        (lambda: vowa(["a", "b"]), TypeError, "real numbers"),
        (lambda: vowa([True, False]), TypeError, "real numbers"),
        (lambda: vowa([1.0], variant="wrong"), ValueError, "variant must be one of 'paper', 'repaired'"),
        (lambda: vowa([1.0], n=0), ValueError, "n must be >= 1"),
        (lambda: vowa([1.0], n=9), ValueError, r"n must be an int in \[1, 8\]"),
        (lambda: vowa([1.0], n=1.5), TypeError, "n must be an int"),
        (lambda: vowa_scores([1.0, 2.0]), ValueError, "at least 2 dimension"),
        (lambda: vowa_scores([[1.0]], normalize="zscore"), ValueError, "normalize must be one of"),
        (lambda: natural_visibility(5.0), ValueError, "at least 1 dimension"),
    ],
)
def test_bad_input_is_rejected_with_a_clear_message(call, error, message):
    with pytest.raises(error, match=message):
        call()


@settings(max_examples=300)
@given(st.lists(st.floats(-1e300, 1e300), min_size=1, max_size=7))
def test_repaired_vowa_is_a_convex_combination_for_any_finite_magnitude(values):
    w = vowa_weights(values)
    assert np.all(w >= 0) and w.sum() == pytest.approx(1.0)
    low, high = min(values), max(values)
    slack = 1e-12 * max(abs(low), abs(high))
    assert low - slack <= vowa(values) <= high + slack
