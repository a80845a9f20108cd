"""Every seed the package derives, and how (Gymnasium's ``utils/seeding.py`` is the model).

A caller gives one int seed; everything random below it is derived here, from numpy's ``SeedSequence``, so
a derived seed depends only on the caller's seed and a key naming what it is for, never on the worker, the
order of play or the other jobs:

* :func:`derive` / :func:`derive_many`: seeds for the parts of one job (``SeedSequence(seed,
  spawn_key=key)``): a reproduction's job key, a match's (blue's label key, red's, seed index), the arena's
  seed and one per robot;
* :func:`words`: ``n`` 32-bit words of ``SeedSequence(seed)``: one seed per training episode, or per
  sub-task learner of Algorithm 1;
* :func:`label_key`: a label as an int for a spawn key;
* :func:`np_random`: the one ``numpy.random.Generator`` of an object, from its seed.

``TankDuel-v0`` seeds its k-th opponent ``arena seed + k`` (:func:`opponent_seed`): that derivation is part
of the v0 env's trajectories (and of every committed result trained in it), so it stays until the env's
next version.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence

import numpy as np

from aemadm_arena._validate import integer

__all__ = ["derive", "derive_many", "label_key", "np_random", "opponent_seed", "words"]


def derive_many(seed: int, n: int, key: Sequence[int] = ()) -> list[int]:
    """``n`` non-negative 63-bit ints of ``SeedSequence(seed, spawn_key=key)``."""
    state = np.random.SeedSequence(integer(seed, "seed", minimum=0), spawn_key=tuple(key)).generate_state(n, np.uint64)
    return [int(x >> np.uint64(1)) for x in state]


def derive(seed: int, key: Sequence[int] = ()) -> int:
    """One non-negative 63-bit int of ``SeedSequence(seed, spawn_key=key)`` (the first of :func:`derive_many`)."""
    return derive_many(seed, 1, key)[0]


def words(seed: int, n: int) -> list[int]:
    """``n`` 32-bit words of ``SeedSequence(seed)``: one seed per episode (or per sub-task learner)."""
    return [int(x) for x in np.random.SeedSequence(integer(seed, "seed", minimum=0)).generate_state(n)]


def label_key(label: str) -> int:
    """A label as a 64-bit int for a spawn key: the first 8 bytes of its SHA-256."""
    return int.from_bytes(hashlib.sha256(label.encode("utf-8")).digest()[:8], "big")


def opponent_seed(arena_seed: int, index: int) -> int:
    """``TankDuel-v0``'s seed for its ``index``-th opponent: ``arena_seed + index`` (kept for v0's trajectories)."""
    return arena_seed + index


def np_random(seed: int | np.random.SeedSequence | np.random.Generator | None) -> np.random.Generator:
    """A Generator from an int seed (``>= 0``), a SeedSequence, a Generator (returned as is) or None (entropy)."""
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None or isinstance(seed, np.random.SeedSequence):
        return np.random.default_rng(seed)
    return np.random.default_rng(integer(seed, "seed", minimum=0))
