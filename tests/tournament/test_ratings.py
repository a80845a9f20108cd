import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.tournament.ratings import ELO_PER_UNIT, PRIOR_DRAWS, Pairing, fit_ratings


def logit(p):
    return math.log(p / (1 - p))


def test_two_entrants_one_side_each_match_the_closed_form():
    # A (blue) scored 30 of 40 rounds' worth against B (red) over 2 matches: with one virtual draw the fit
    # has p = 30.5 / 41, and no side term can be told apart from the two pools (every entrant on one side).
    fit = fit_ratings(["A", "B"], [Pairing("A", "B", ((20, 16.0), (20, 14.0)))])
    difference = logit((30 + 0.5 * PRIOR_DRAWS) / (40 + PRIOR_DRAWS)) * ELO_PER_UNIT
    assert fit.elo[0] - fit.elo[1] == pytest.approx(difference, rel=1e-8)
    assert fit.elo[0] + fit.elo[1] == pytest.approx(0.0, abs=1e-8)
    assert fit.side_advantage is None and fit.side_interval is None
    low, high = fit.interval[0]
    assert low < fit.elo[0] < high


def test_both_sides_played_give_the_side_term_in_closed_form():
    # A as blue scores 0.6 of its rounds against B; B as blue scores 0.3 against A:
    # logit(pAB) = d + h and logit(pBA) = -d + h.
    fit = fit_ratings(
        ["A", "B"], [Pairing("A", "B", ((10, 6.0), (10, 6.0))), Pairing("B", "A", ((10, 3.0), (10, 3.0)))]
    )
    p_ab, p_ba = (12 + 0.5) / (20 + 1), (6 + 0.5) / (20 + 1)
    d, h = (logit(p_ab) - logit(p_ba)) / 2, (logit(p_ab) + logit(p_ba)) / 2
    assert fit.elo[0] - fit.elo[1] == pytest.approx(d * ELO_PER_UNIT, rel=1e-7)
    assert fit.side_advantage == pytest.approx(h * ELO_PER_UNIT, rel=1e-7)


def test_one_unit_gives_no_interval_never_a_zero_width_one():
    fit = fit_ratings(["A", "B"], [Pairing("A", "B", ((10, 7.0),))])
    assert fit.interval == (None, None)


def test_a_clean_sweep_stays_finite():
    fit = fit_ratings(["A", "B"], [Pairing("A", "B", ((10, 10.0), (10, 10.0)))])
    assert all(np.isfinite(fit.elo)) and fit.elo[0] - fit.elo[1] > 600
    assert fit.interval == (None, None)  # both matches alike: nothing varies to resample, so no interval


@settings(max_examples=30, deadline=None)
@given(
    shares=st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6),
    order=st.permutations(range(6)),
)
def test_the_fit_does_not_depend_on_the_order_of_pairings_or_units(shares, order):
    pairs = [("A", "B"), ("B", "A"), ("A", "C"), ("C", "A"), ("B", "C"), ("C", "B")]
    pairings = [Pairing(b, r, ((10, 10 * s), (5, 5 * (1 - s)))) for (b, r), s in zip(pairs, shares, strict=True)]
    shuffled = [pairings[i] for i in order]
    shuffled = [Pairing(p.blue, p.red, p.units[::-1]) for p in shuffled]
    assert fit_ratings(["C", "A", "B"], shuffled) == fit_ratings(["A", "B", "C"], pairings)
