"""Multi-attribute decision-making: OWA, the natural visibility graph, the support function and VOWA.

The paper (Section III, Eq 6-13 and Eq 22-26) scores each action ("scheme") by aggregating its attributes
(the sub-task Q-values and the source Q-value) with an ordered weighted average whose weights come from a
support function summed over the visibility graph of the ordered attributes.

Two variants of the support function ship (``docs/ERRATA.md``, item 4):

``variant="paper"``
    Eq 8 as printed, ``Supp(D_i, D_j) = D_i D_j / |D_i - D_j|^n``, summed over visible pairs (Eq 24) and
    normalised (Eq 25). Guards, only so that the result is finite: a distance of 0 (a tie) is replaced by
    ``1e-12 * max(1, max |D|)``; when the supports sum to 0 the weights are uniform. Weights can then be
    negative or above 1 (mixed signs) and VOWA can leave ``[min, max]``: that is the printed formula.
``variant="repaired"`` (default)
    The values are first range-normalised to ``u in [0, 1]``; the support of a visible pair is
    ``1 / (1 + |u_i - u_j|^n)`` (bounded in ``[1/2, 1]``, symmetric, maximal for equal values); invisible
    pairs give 0; all-equal values give uniform weights. Weights are >= 0 and sum to 1, VOWA is permutation
    invariant, lies in ``[min, max]``, maps constants to themselves and is affine equivariant for ``a > 0``.

Every function aggregates along the last axis and accepts leading batch axes; nothing loops in Python over
actions or states.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._validate import as_float_array, choice, integer
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = [
    "Normalize",
    "Variant",
    "natural_visibility",
    "normalize_decision_matrix",
    "owa",
    "support",
    "vowa",
    "vowa_scores",
    "vowa_scores_tables",
    "vowa_weights",
]

Variant = Literal["paper", "repaired"]
Normalize = Literal["minmax", "none"]
VARIANTS: tuple[Variant, ...] = ("paper", "repaired")
NORMALIZATIONS: tuple[Normalize, ...] = ("minmax", "none")

_MAX_POWER = 8
_PAPER_TIE_DISTANCE = 1e-12
# Relative slack of the repaired visibility test on range-normalised values, so that rounding cannot turn
# an exactly collinear (blocking) point into a visible one after an affine change of the inputs.
REPAIRED_VISIBILITY_TOL = 1e-9


def owa(values: ArrayLike, weights: ArrayLike) -> float:
    """Ordered weighted average (Eq 6): ``sum_i w_i b_(i)`` with ``b`` sorted from large to small.

    >>> round(owa([1.0, 3.0, 2.0], [0.5, 0.3, 0.2]), 12)
    2.3
    """
    b = as_float_array(values, "values", ndim=1)
    w = as_float_array(weights, "weights", ndim=1)
    if w.shape != b.shape:
        raise ArgumentValueError(f"weights must have the same length as values ({b.size}); got {w.size}")
    if np.any(w < 0) or np.any(w > 1):
        raise ArgumentValueError("weights must lie in [0, 1]")
    if not np.isclose(w.sum(), 1.0, rtol=0, atol=1e-9):
        raise ArgumentValueError(f"weights must sum to 1; got {w.sum():.12g}")
    return float(np.sort(b)[::-1] @ w)


@lru_cache(maxsize=64)
def _triples(k: int) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
    """For sequence length ``k``: which (i, j, m) have ``i < m < j``, ``(j - m) / (j - i)`` there, and i < j."""
    i, j, m = np.ogrid[:k, :k, :k]
    between = (i < m) & (m < j)
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(between, (j - m) / np.where(j > i, j - i, 1), 0.0)
    return between, fraction, np.triu(np.ones((k, k), dtype=bool), k=1)


def _visibility(d: NDArray[np.float64], tol: float = 0.0) -> NDArray[np.bool_]:
    """Natural visibility adjacency of ``d`` along its last axis: shape ``(..., k, k)``, symmetric, no loops.

    Nodes ``i < j`` see each other when every ``m`` between them lies strictly below the chord:
    ``d_m < d_j + (d_i - d_j) (j - m) / (j - i)`` (Lacasa et al. 2008; equal or collinear values block).
    """
    between, fraction, pairs = _triples(d.shape[-1])
    di = d[..., :, None, None]
    dj = d[..., None, :, None]
    dm = d[..., None, None, :]
    chord = dj + (di - dj) * fraction
    upper = ~(between & (dm >= chord - tol)).any(axis=-1) & pairs
    return upper | np.swapaxes(upper, -1, -2)


def natural_visibility(values: ArrayLike) -> NDArray[np.bool_]:
    """Boolean adjacency of the natural visibility graph of ``values`` in the order given (Eq 7 / 23).

    The strict inequality is used: an equal or collinear value between two others blocks their link;
    neighbours are always linked; no node links to itself. Leading axes are batch axes.

    >>> natural_visibility([3.0, 1.0, 2.0]).astype(int).tolist()
    [[0, 1, 1], [1, 0, 1], [1, 1, 0]]
    """
    return _visibility(as_float_array(values, "values", min_ndim=1))


def _check_power(n: int) -> int:
    n = integer(n, "n", minimum=1)
    if n > _MAX_POWER:
        raise ArgumentValueError(f"n must be an int in [1, {_MAX_POWER}]; got {n}")
    return n


def _range_normalized(d: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """``(d - min) / (max - min)`` along the last axis (0 where all values are equal), and where they are.

    When ``max - min`` overflows (values near the float limit) ``d`` is first divided by its largest
    magnitude: the result does not depend on scale, so it stays exact and finite.
    """
    low, high = d.min(axis=-1, keepdims=True), d.max(axis=-1, keepdims=True)
    if math.isinf(float(high.max()) - float(low.min())):  # Python floats: overflow gives inf, not a warning
        scale = np.abs(d).max(axis=-1, keepdims=True)
        d = d / np.where(scale > 0, scale, 1.0)
        low, high = d.min(axis=-1, keepdims=True), d.max(axis=-1, keepdims=True)
    span = high - low
    flat = span == 0
    return (d - low) / np.where(flat, 1.0, span), flat


def _paper_pair_support(d: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """Eq 8 for every pair of ``d`` (last axis), a zero distance replaced by the documented guard."""
    scale = _PAPER_TIE_DISTANCE * np.maximum(1.0, np.abs(d).max(axis=-1, keepdims=True))[..., None]
    distance = np.abs(d[..., :, None] - d[..., None, :])
    return d[..., :, None] * d[..., None, :] / np.maximum(distance, scale) ** n


def support(values: ArrayLike, *, variant: Variant = "repaired", n: int = 1) -> NDArray[np.float64]:
    """Support matrix ``S[i, j] = Supp(D_i, D_j)`` of the sequence as given (Eq 8), visible pairs only.

    Entries for pairs that do not see each other, and the diagonal, are 0. ``Sum(D_i)`` of Eq 9 / 24 is
    ``support(values).sum(axis=-1)``.
    """
    d = as_float_array(values, "values", min_ndim=1)
    choice(variant, "variant", VARIANTS)
    return _support(d, variant, _check_power(n))


def _support(d: NDArray[np.float64], variant: Variant, n: int) -> NDArray[np.float64]:
    if variant == "paper":
        return np.where(_visibility(d), _paper_pair_support(d, n), 0.0)
    u, _ = _range_normalized(d)  # visibility is unchanged by the positive affine map to [0, 1]
    pair_support = 1.0 / (1.0 + np.abs(u[..., :, None] - u[..., None, :]) ** n)
    return np.where(_visibility(u, REPAIRED_VISIBILITY_TOL), pair_support, 0.0)


def _sorted_weights(d_sorted: NDArray[np.float64], variant: Variant, n: int) -> NDArray[np.float64]:
    """Eq 24-25 on values already sorted from large to small: one weight per sorted position."""
    if variant == "repaired":
        sums = _support(d_sorted, variant, n).sum(axis=-1)
    else:
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is detected just below and reported
            sums = _support(d_sorted, variant, n).sum(axis=-1)
        if not np.all(np.isfinite(sums)):
            raise ArgumentValueError(
                "values are too large for the paper's support function: D_i D_j / |D_i - D_j|^n overflows"
            )
    total = sums.sum(axis=-1, keepdims=True)
    k = d_sorted.shape[-1]
    degenerate = total == 0  # supports cancelling or all zero (paper)
    if variant == "repaired":
        degenerate = degenerate | (d_sorted[..., :1] == d_sorted[..., -1:])  # all values equal
    return np.where(degenerate, 1.0 / k, sums / np.where(degenerate, 1.0, total))


def _sort_descending(d: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    order = np.argsort(-d, axis=-1, kind="stable")
    return order, np.take_along_axis(d, order, axis=-1)


def vowa_weights(values: ArrayLike, *, variant: Variant = "repaired", n: int = 1) -> NDArray[np.float64]:
    """VOWA weights (Eq 25), aligned with ``values`` as given: ``vowa(x) == vowa_weights(x) @ x``.

    The values are sorted from large to small (ties keep their input order), the visibility graph and
    supports are computed on the sorted sequence, and each weight is moved back to its value's position.
    """
    d = as_float_array(values, "values", min_ndim=1)
    choice(variant, "variant", VARIANTS)
    n = _check_power(n)
    order, d_sorted = _sort_descending(d)
    weights = np.empty_like(d)
    np.put_along_axis(weights, order, _sorted_weights(d_sorted, variant, n), axis=-1)
    return weights


def _vowa(d: NDArray[np.float64], variant: Variant, n: int) -> NDArray[np.float64]:
    d_sorted = -np.sort(-d, axis=-1)
    weighted = (_sorted_weights(d_sorted, variant, n) * d_sorted).sum(axis=-1)
    return np.where(d_sorted[..., 0] == d_sorted[..., -1], d_sorted[..., 0], weighted)  # VOWA(c, ..., c) = c exactly


def vowa(values: ArrayLike, *, variant: Variant = "repaired", n: int = 1) -> float | NDArray[np.float64]:
    """Ordered weighted average with visibility-graph support weights (Eq 10-13, 26).

    A 1-D input gives a float; leading axes are batch axes and give an array.

    >>> round(vowa([4.0, 0.0, 1.0]), 5)
    1.51145
    """
    d = as_float_array(values, "values", min_ndim=1)
    choice(variant, "variant", VARIANTS)
    result = _vowa(d, variant, _check_power(n))
    return float(result) if result.ndim == 0 else result


def normalize_decision_matrix(matrix: ArrayLike, how: Normalize = "minmax") -> NDArray[np.float64]:
    """Normalise each attribute (row, axis -2) across the actions (columns, axis -1).

    ``"minmax"`` maps each row to ``[0, 1]``; a row with all actions equal carries no preference and
    becomes all 0.5. ``"none"`` returns the matrix unchanged (the printed Eq 22).
    """
    q = as_float_array(matrix, "matrix", min_ndim=2)
    choice(how, "normalize", NORMALIZATIONS)
    return _normalize(q, how)


def _normalize(q: NDArray[np.float64], how: Normalize) -> NDArray[np.float64]:
    if how == "none":
        return q
    u, flat = _range_normalized(q)
    return np.where(flat, 0.5, u)


def vowa_scores(
    decision_matrix: ArrayLike,
    *,
    variant: Variant = "repaired",
    n: int = 1,
    normalize: Normalize = "minmax",
) -> NDArray[np.float64]:
    """Score every action of a decision matrix (Eq 22-26) in one call.

    ``decision_matrix`` has shape ``(..., m + 1, n_actions)``: rows are the attributes (the m sub-task
    Q-values, then the source Q-value), columns the actions. Leading axes are batch axes: pass
    ``np.stack(tables, axis=1)`` of shape ``(n_states, m + 1, n_actions)`` to score every state at once.
    Returns ``(..., n_actions)``; the greedy action is the argmax.
    """
    q = as_float_array(decision_matrix, "decision_matrix", min_ndim=2)
    choice(variant, "variant", VARIANTS)
    choice(normalize, "normalize", NORMALIZATIONS)
    return _scores(q, variant, _check_power(n), normalize)


def vowa_scores_tables(
    tables: Sequence[ArrayLike],
    *,
    variant: Variant = "repaired",
    n: int = 1,
    normalize: Normalize = "minmax",
) -> NDArray[np.float64]:
    """Score every action of every state of a set of Q-tables at once.

    ``tables`` are the m sub-task tables then the source table, each ``(n_states, n_actions)``; returns
    ``(n_states, n_actions)``, row ``s`` being :func:`vowa_scores` of state ``s``'s decision matrix.
    """
    if isinstance(tables, np.ndarray) or not isinstance(tables, Sequence) or len(tables) == 0:
        raise ArgumentTypeError("tables must be a non-empty sequence of (n_states, n_actions) arrays")
    arrays = [as_float_array(t, f"tables[{i}]", ndim=2) for i, t in enumerate(tables)]
    if len({a.shape for a in arrays}) != 1:
        raise ArgumentValueError(f"tables must all have one shape; got {[a.shape for a in arrays]}")
    return vowa_scores(np.stack(arrays, axis=1), variant=variant, n=n, normalize=normalize)


def _scores(q: NDArray[np.float64], variant: Variant, n: int, normalize: Normalize) -> NDArray[np.float64]:
    """Unchecked core of :func:`vowa_scores` for callers that validated their arrays once."""
    attributes_last = np.swapaxes(_normalize(q, normalize), -1, -2)
    return _vowa(attributes_last, variant, n)
