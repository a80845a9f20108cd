"""Every derived seed depends only on the caller's seed and the key naming what it is for."""

import hashlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aemadm_arena.seeding import derive, derive_many, label_key, np_random, opponent_seed, words


def test_derive_is_seed_sequence_with_the_key_as_spawn_key_halved_to_63_bits():
    state = np.random.SeedSequence(7, spawn_key=(3, 1)).generate_state(2, np.uint64)
    assert derive_many(7, 2, (3, 1)) == [int(state[0]) >> 1, int(state[1]) >> 1]
    assert derive(7, (3, 1)) == derive_many(7, 2, (3, 1))[0]


@given(st.integers(0, 2**63), st.lists(st.integers(0, 2**32), max_size=4), st.integers(1, 8))
def test_derived_seeds_are_non_negative_63_bit_and_a_prefix_of_more(seed, key, n):
    many = derive_many(seed, n + 1, key)
    assert all(0 <= x < 2**63 for x in many) and derive_many(seed, n, key) == many[:n]


def test_another_key_or_seed_gives_other_seeds():
    assert derive(1, (4, 0)) == derive(1, (4, 0)) != derive(1, (4, 1)) != derive(2, (4, 1))


def test_words_are_the_seed_sequences_32_bit_state():
    assert words(5, 3) == [int(x) for x in np.random.SeedSequence(5).generate_state(3)]
    assert all(0 <= w < 2**32 for w in words(5, 3))


def test_a_label_key_is_the_first_8_bytes_of_its_sha256():
    assert label_key("tracker") == int.from_bytes(hashlib.sha256(b"tracker").digest()[:8], "big")
    assert label_key("tracker") != label_key("walls")


def test_tank_duel_v0_seeds_its_opponents_by_offset():
    assert [opponent_seed(10, k) for k in range(3)] == [10, 11, 12]


def test_np_random_takes_a_seed_a_sequence_or_a_generator_and_refuses_negative_seeds():
    rng = np.random.default_rng(3)
    assert np_random(rng) is rng
    assert np_random(3).integers(1 << 30) == np.random.default_rng(3).integers(1 << 30)
    sequence = np.random.SeedSequence(9)
    assert np_random(sequence).integers(1 << 30) == np.random.default_rng(np.random.SeedSequence(9)).integers(1 << 30)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        np_random(-1)
    with pytest.raises(TypeError, match="seed must be an int"):
        derive(1.5)
