"""The compiled PCG64 draws equal numpy's Generator draw for draw, whatever the order they are mixed in."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena import _pcg64


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**63), draws=st.lists(st.sampled_from(["random", 1, 2, 3, 4, 7, 60, 320, 2**31 + 5]),
                                                    min_size=1, max_size=40))  # fmt: skip
def test_random_and_integers_are_numpys(seed, draws):
    generator = np.random.default_rng(seed)
    row = np.zeros(_pcg64.ROW, dtype=np.uint64)
    _pcg64.to_row(np.random.default_rng(seed), row)
    for draw in draws:
        if draw == "random":
            assert _pcg64.next_double(row) == generator.random()
        else:
            assert _pcg64.integers(row, draw) == int(generator.integers(draw))
    again = np.random.default_rng(0)
    _pcg64.to_generator(row, again)
    assert again.random() == generator.random()  # the row carries the whole state, buffered half included


def test_integers_of_one_draws_nothing():
    row = np.zeros(_pcg64.ROW, dtype=np.uint64)
    _pcg64.to_row(np.random.default_rng(5), row)
    before = row.copy()
    assert _pcg64.integers(row, 1) == 0
    assert np.array_equal(row, before)
