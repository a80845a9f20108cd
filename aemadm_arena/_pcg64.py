"""numpy's ``PCG64`` and the draws of its ``Generator`` the package makes, compiled, over one row of state
per arena: ``shuffle``, ``random()`` and ``integers(n)``.

The batched arena (:mod:`aemadm_arena.envs.tank_arena.batched`) and the batched frozen learners
(:mod:`aemadm_arena.agents._tabular_batched`) must draw exactly what each single env's or agent's own
``Generator`` draws, so that arena ``i`` of a batch stays equal to a single one. A row holds a ``PCG64``
state as numpy keeps it (``bit_generator.state``): the 128-bit state and increment as (high, low) 64-bit
words, and the buffered 32-bit half of the last 64-bit draw. :func:`to_row` and :func:`to_generator` move a
state between a row and a ``Generator``, so a reset (Python, rare) and the ticks (compiled, every step)
share one stream.

numpy's definitions followed here: ``pcg64.h`` (the XSL-RR output of a 128-bit LCG), ``next_uint32``
(buffered halves), ``next_double`` (53 bits), ``random_interval`` (masked rejection),
``Generator.shuffle`` (Fisher-Yates from the last index down) and ``Generator.integers`` (Lemire's
multiply-shift with rejection on 32 bits, no draw for one value). ``tests/test_pcg64.py`` holds them equal
to numpy's draws.
"""

from __future__ import annotations

import numpy as np

from aemadm_arena._jit import kernel

__all__ = ["ROW", "integers", "next_double", "shuffle", "to_generator", "to_row"]

ROW = 6  # state high, state low, increment high, increment low, has_uint32, uinteger
_MASK64 = (1 << 64) - 1
_MULT_HIGH = np.uint64(0x2360ED051FC65DA4)
_MULT_LOW = np.uint64(0x4385DF649FCCF645)
_M32 = np.uint64(0xFFFFFFFF)
_S32 = np.uint64(32)
_S58 = np.uint64(58)
_S63 = np.uint64(63)
_S64 = np.uint64(64)


def to_row(generator: np.random.Generator, row: np.ndarray) -> None:
    """Write ``generator``'s PCG64 state into ``row`` (uint64, length :data:`ROW`)."""
    state = generator.bit_generator.state
    if state["bit_generator"] != "PCG64":
        raise TypeError(f"the batched arena draws as numpy's PCG64; got a {state['bit_generator']} generator")
    value, inc = state["state"]["state"], state["state"]["inc"]
    row[:] = (value >> 64, value & _MASK64, inc >> 64, inc & _MASK64, state["has_uint32"], state["uinteger"])


def to_generator(row: np.ndarray, generator: np.random.Generator) -> None:
    """Give ``generator`` the PCG64 state in ``row``."""
    high, low, inc_high, inc_low, has_uint32, uinteger = (int(v) for v in row)
    generator.bit_generator.state = {
        "bit_generator": "PCG64",
        "state": {"state": (high << 64) | low, "inc": (inc_high << 64) | inc_low},
        "has_uint32": has_uint32,
        "uinteger": uinteger,
    }


@kernel(inline="always")
def _mul_64x64(a: np.uint64, b: np.uint64) -> tuple[np.uint64, np.uint64]:
    """The 128-bit product of two 64-bit words, as (high, low)."""
    a_lo, a_hi = a & _M32, a >> _S32
    b_lo, b_hi = b & _M32, b >> _S32
    lo_lo = a_lo * b_lo
    hi_lo = a_hi * b_lo
    lo_hi = a_lo * b_hi
    hi_hi = a_hi * b_hi
    cross = (lo_lo >> _S32) + (hi_lo & _M32) + lo_hi
    high = hi_hi + (hi_lo >> _S32) + (cross >> _S32)
    low = (cross << _S32) | (lo_lo & _M32)
    return high, low


@kernel()
def next_uint64(row: np.ndarray) -> np.uint64:
    """Advance the LCG (state * multiplier + increment, mod 2**128) and return XSL-RR of the new state."""
    high, low = row[0], row[1]
    product_high, product_low = _mul_64x64(low, _MULT_LOW)
    product_high += high * _MULT_LOW + low * _MULT_HIGH
    new_low = product_low + row[3]
    carry = np.uint64(1) if new_low < product_low else np.uint64(0)
    new_high = product_high + row[2] + carry
    row[0], row[1] = new_high, new_low
    rot = new_high >> _S58
    x = new_high ^ new_low
    return (x >> rot) | (x << ((_S64 - rot) & _S63))


@kernel()
def next_uint32(row: np.ndarray) -> np.uint64:
    if row[4] != 0:
        row[4] = np.uint64(0)
        return row[5]
    value = next_uint64(row)
    row[4] = np.uint64(1)
    row[5] = value >> _S32
    return value & _M32


@kernel()
def random_interval(row: np.ndarray, maximum: np.uint64) -> np.uint64:
    """A uniform int in [0, maximum] (maximum < 2**32 here: a shuffle of a few items)."""
    if maximum == 0:
        return np.uint64(0)
    mask = maximum
    for shift in (1, 2, 4, 8, 16, 32):
        mask |= mask >> np.uint64(shift)
    value = next_uint32(row) & mask
    while value > maximum:
        value = next_uint32(row) & mask
    return value


@kernel()
def shuffle(row: np.ndarray, order: np.ndarray, n: int) -> None:
    """``order[:n] = rng.permutation(n)`` drawn as ``Generator.shuffle(list(range(n)))``; under two items,
    no draw (as the pymunk world's ``_order``)."""
    for i in range(n):
        order[i] = i
    for i in range(n - 1, 0, -1):
        j = int(random_interval(row, np.uint64(i)))
        order[i], order[j] = order[j], order[i]


@kernel()
def next_double(row: np.ndarray) -> float:
    """``Generator.random()``: the top 53 bits of a 64-bit draw, over 2**53 (the buffered half is untouched)."""
    return float(next_uint64(row) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@kernel()
def integers(row: np.ndarray, n: int) -> int:
    """``Generator.integers(n)`` for ``1 <= n <= 2**32``: no draw for ``n == 1``; else numpy's
    ``buffered_bounded_lemire_uint32`` (the high word of a 32-bit draw times ``n``, redrawn while the low
    word falls under ``2**32 mod n``)."""
    if n == 1:
        return 0
    if n == 4294967296:
        return int(next_uint32(row))
    span = np.uint64(n)
    m = next_uint32(row) * span
    leftover = m & _M32
    if leftover < span:
        threshold = (_M32 - (span - np.uint64(1))) % span
        while leftover < threshold:
            m = next_uint32(row) * span
            leftover = m & _M32
    return int(m >> _S32)
