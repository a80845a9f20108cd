"""Ratings fitted to every stored round at once: a Bradley-Terry (Elo) model with a side term.

The model. Each round gives blue's *score share per robot* ``s`` in [0, 1]: blue's mean Robocode score per
robot over the sum of both sides' means (0.5 when nobody scored: a draw). Its expectation is

    E[s] = 1 / (1 + exp(-(theta_blue - theta_red + h)))

with one strength ``theta`` per entrant and one side advantage ``h`` (blue's, on the same scale). The
ratings are the maximum of the binomial log-likelihood ``sum s log p + (1 - s) log(1 - p)`` over all
rounds, found with scipy's trust-region Newton method (exact gradient and Hessian), and printed on the
Elo scale (``400 / ln 10`` per unit of theta, mean 0 over the entrants).

Why this model:

* *Order-free.* The likelihood depends only on each pairing's round count and summed score share, so the
  fit is the same whatever order the rounds were played, stored or read in (openskill, updated one round
  at a time, is not), and the same for every backend and worker count.
* *Scores, not wins.* RoboRumble rates Robocode bots by their percentage score, not by who survived; a
  fractional outcome is what chess's Elo already uses for a draw (0.5). Against a formation of k robots the
  formation survives nearly every round whoever plays it, so win/loss outcomes would carry almost no
  information about the entrants.
* *A side term.* As chess models the first move's advantage (BayesElo, ordo), ``h`` absorbs the arena's
  asymmetry (blue's solo robot against red's formation), so playing in a formation does not inflate a
  rating. It is fitted where the pairings identify it (a round robin: every pair from both sides); with
  ``--opponents`` every entrant plays one side only, ``h`` cannot be told apart from the two pools' means and
  is fixed at 0 (the opponents' ratings then include the formation's advantage: compare entrants with
  entrants).
* *One virtual draw per pairing* (BayesElo's prior, weaker: BayesElo adds two) keeps the ratings finite
  when an entrant scored everything or nothing against someone.

* *What the data identify, and no more.* Ratings are only comparable between entrants linked by a chain of
  played pairings. Each connected group of the comparison graph is rated on its own (mean 0 in each group),
  and an entrant with no match yet has no rating (``None``), where a joint fit would be singular: a store
  read while a run writes, left by a kill, or a ladder whose new entrant has not played yet.

Uncertainty: a bootstrap over matches, stratified by pairing (blue entrant, red entrant), refitted each
time; a pairing of a single match is resampled by its sessions of 10 rounds instead (rounds of one match are
not independent when learners learn, sessions are the paper's own unit). An entrant none of whose pairings
has two units to resample, or whose units are all alike, gets no interval (``None``, printed ``-``), never a
zero-width one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.statistics import TOURNAMENT

__all__ = ["ELO_PER_UNIT", "PRIOR_DRAWS", "RESAMPLES", "Pairing", "RatingFit", "connected_groups", "fit_ratings"]

ELO_PER_UNIT = 400.0 / np.log(10.0)
PRIOR_DRAWS = 1.0
RESAMPLES = TOURNAMENT.resamples


@dataclass(frozen=True)
class Pairing:
    """The rounds of one ordered pairing, grouped in resampling units (matches, or one match's sessions).

    ``units[k] = (rounds, summed score share of blue)`` for unit ``k``.
    """

    blue: str
    red: str
    units: tuple[tuple[int, float], ...]


@dataclass(frozen=True)
class RatingFit:
    """Elo ratings (mean 0 in each group), their 95% bootstrap intervals (None: too few units), each label's
    connected group (0 the largest; None and no rating: no match yet), and blue's side advantage."""

    labels: tuple[str, ...]
    elo: tuple[float | None, ...]
    interval: tuple[tuple[float, float] | None, ...]
    side_advantage: float | None  # Elo; None where it cannot be identified (every entrant on one side)
    side_interval: tuple[float, float] | None
    group: tuple[int | None, ...]


def connected_groups(labels: Sequence[str], pairings: Sequence[Pairing]) -> list[list[str]]:
    """The labels linked by a chain of pairings, each group sorted, largest first (ties: by first label);
    labels in no pairing are in none."""
    parent = {label: label for label in labels}

    def root(label: str) -> str:
        while parent[label] != label:
            parent[label] = parent[parent[label]]
            label = parent[label]
        return label

    for p in pairings:
        parent[root(p.blue)] = root(p.red)
    played = {label for p in pairings for label in (p.blue, p.red)}
    groups: dict[str, list[str]] = {}
    for label in sorted(played):
        groups.setdefault(root(label), []).append(label)
    return sorted(groups.values(), key=lambda g: (-len(g), g[0]))


def _design(blue: NDArray[np.intp], red: NDArray[np.intp], k: int, side: bool) -> Any:
    """Each pairing's row (a sparse matrix): +1 for blue's strength, -1 for red's, +1 for the side term."""
    from scipy import sparse

    m = blue.size
    rows = np.r_[np.arange(m), np.arange(m), np.arange(m) if side else np.arange(0)]
    columns = np.r_[blue, red, np.full(m if side else 0, k)]
    values = np.r_[np.ones(m), -np.ones(m), np.ones(m if side else 0)]
    return sparse.csr_matrix((values, (rows, columns)), shape=(m, k + (1 if side else 0)))


def _side_identified(blue: NDArray[np.intp], red: NDArray[np.intp], k: int) -> bool:
    """Whether the pairings tell the side term apart from the strengths. They do not where strengths can absorb
    it: where each red entrant can be given one more than its blue opponent, pairing by pairing (a tree of
    pairings; every entrant on one side). A round robin's pairing from both sides rules that out."""
    neighbours: list[list[tuple[int, int]]] = [[] for _ in range(k)]
    for b, r in zip(blue.tolist(), red.tolist(), strict=True):
        neighbours[b].append((r, 1))
        neighbours[r].append((b, -1))
    level: list[int | None] = [None] * k
    for root in range(k):
        if level[root] is not None:
            continue
        level[root], todo = 0, [root]
        while todo:
            here = todo.pop()
            for there, rise in neighbours[here]:
                wanted = level[here] + rise  # type: ignore[operator]
                if level[there] is None:
                    level[there] = wanted
                    todo.append(there)
                elif level[there] != wanted:
                    return True
    return False


def _identified(blue: NDArray[np.intp], red: NDArray[np.intp], group: list[int], groups: int) -> tuple[Any, Any]:
    """The design and the gauge (a row per connected group) of what the pairings identify: every strength, and
    the side term where :func:`_side_identified`."""
    k = len(group)
    side = _side_identified(blue, red, k)
    gauge = np.zeros((groups, k + (1 if side else 0)))
    gauge[group, np.arange(k)] = 1.0
    return _design(blue, red, k, side), gauge


def _objective(
    x: NDArray[np.float64], design: Any, gauge: NDArray[np.float64], n: NDArray[np.float64], s: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Negative log-likelihood, its gradient and the pairings' weights ``n p (1 - p)`` (the Hessian is
    ``design^T diag(weights) design + gauge^T gauge``) for a batch of parameter vectors ``x`` (B, P).

    The likelihood is unchanged by a common shift of the strengths of one connected group, so
    ``|gauge x|^2 / 2`` (a row of ``gauge`` per group) pins each group's sum at 0 (its minimum is there, the
    rest of the fit is untouched).
    """
    z = np.asarray(design @ x.T).T
    log_p, log_q = -np.logaddexp(0.0, -z), -np.logaddexp(0.0, z)
    p = np.exp(log_p)
    totals = x @ gauge.T
    value = -np.sum(s * log_p + (n - s) * log_q, axis=-1) + 0.5 * np.sum(totals**2, axis=-1)
    gradient = np.asarray(design.T @ (n * p - s).T).T + totals @ gauge
    return value, gradient, n * p * (1.0 - p)


def _hessian(design: Any, gauge: NDArray[np.float64], weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """``design^T diag(weights) design + gauge^T gauge`` for one weight vector, dense (P, P)."""
    return np.asarray((design.T @ design.multiply(weights[:, None])).todense()) + gauge.T @ gauge


def _fit(
    design: Any, gauge: NDArray[np.float64], n: NDArray[np.float64], s: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The maximum-likelihood parameters, by scipy's trust-region Newton method."""
    from scipy.optimize import minimize

    def one(x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        value, gradient, weights = _objective(x[None, :], design, gauge, n[None, :], s[None, :])
        return value[0], gradient[0], weights[0]

    result = minimize(
        lambda x: one(x)[:2], np.zeros(design.shape[1]), jac=True,
        hess=lambda x: _hessian(design, gauge, one(x)[2]), method="trust-exact", options={"gtol": 1e-10},
    )  # fmt: skip
    return np.asarray(result.x, dtype=np.float64)


def _descend(
    x: NDArray[np.float64], design: Any, gauge: NDArray[np.float64], n: NDArray[np.float64], s: NDArray[np.float64],
    solve: Any, iterations: int,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:  # fmt: skip
    """Steps ``-solve(x, gradient, weights)`` from ``x`` for every replicate (rows of ``n``, ``s``), each halved
    until the replicate's objective does not rise; the result and which replicates converged (a step under
    1e-10). The objective is convex, so any positive-definite ``solve`` descends."""
    value, gradient, weights = _objective(x, design, gauge, n, s)
    converged = np.zeros(x.shape[0], dtype=bool)
    for _ in range(iterations):
        step = solve(gradient, weights)
        scale = np.ones(x.shape[0])
        for _ in range(30):
            trial = x - scale[:, None] * step
            trial_value, trial_gradient, trial_weights = _objective(trial, design, gauge, n, s)
            worse = trial_value > value + 1e-12 * np.abs(value)
            if not worse.any():
                break
            scale[worse] *= 0.5
        x, value, gradient, weights = trial, trial_value, trial_gradient, trial_weights
        converged = np.max(np.abs(scale[:, None] * step), axis=1) < 1e-10
        if converged.all():
            break
    return x, converged


def _refit(
    start: NDArray[np.float64], design: Any, gauge: NDArray[np.float64], n: NDArray[np.float64],
    s: NDArray[np.float64],
) -> NDArray[np.float64]:  # fmt: skip
    """All bootstrap replicates (rows of ``n``, ``s``) at once, from the point estimate ``start``.

    First the chord method: every replicate steps by one Hessian, the one at ``start`` with the replicates'
    mean round counts, factored once (memory and time grow as P^2 and B P^2, not B P^3: a leaderboard of
    1,000 entrants fits in seconds). A replicate that has not converged after 200 steps (its Hessian far
    from the shared one) finishes with Newton's method on its own Hessian.
    """
    from scipy.linalg import cho_factor, cho_solve

    x = np.repeat(start[None, :], n.shape[0], axis=0)
    _, _, weights = _objective(start[None, :], design, gauge, n.mean(axis=0)[None, :], s.mean(axis=0)[None, :])
    factor = cho_factor(_hessian(design, gauge, weights[0]))
    x, converged = _descend(x, design, gauge, n, s, lambda g, _w: cho_solve(factor, g.T).T, 200)

    def newton(gradient: NDArray[np.float64], weights: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.linalg.solve(_hessian(design, gauge, weights[0]), gradient[0])[None, :]

    for b in np.flatnonzero(~converged):
        x[b : b + 1], _ = _descend(x[b : b + 1], design, gauge, n[b : b + 1], s[b : b + 1], newton, 100)
    return x


def fit_ratings(labels: Sequence[str], pairings: Sequence[Pairing], *, seed: int = 0) -> RatingFit:
    """The ratings of ``labels`` from their pairings; the same for any order of ``pairings`` and units."""
    labels = tuple(sorted(labels))
    pairings = sorted((p for p in pairings if p.units), key=lambda p: (p.blue, p.red))
    groups = connected_groups(labels, pairings)
    group_of = {label: g for g, members in enumerate(groups) for label in members}
    group = tuple(group_of.get(label) for label in labels)
    if not pairings:
        return RatingFit(labels, (None,) * len(labels), (None,) * len(labels), None, None, group)
    played = [label for label in labels if label in group_of]
    k = len(played)
    index = {label: i for i, label in enumerate(played)}
    blue = np.array([index[p.blue] for p in pairings], dtype=np.intp)
    red = np.array([index[p.red] for p in pairings], dtype=np.intp)
    design, gauge = _identified(blue, red, [group_of[label] for label in played], len(groups))
    side = design.shape[1] > k
    units = [np.array(sorted(p.units), dtype=np.float64).reshape(-1, 2) for p in pairings]
    n = np.array([u[:, 0].sum() for u in units]) + PRIOR_DRAWS
    s = np.array([u[:, 1].sum() for u in units]) + 0.5 * PRIOR_DRAWS
    point = _fit(design, gauge, n, s)
    rng = TOURNAMENT.generator(seed)
    n_b, s_b = np.empty((RESAMPLES, len(units))), np.empty((RESAMPLES, len(units)))
    for j, u in enumerate(units):
        picked = TOURNAMENT.resample(u, rng)
        n_b[:, j], s_b[:, j] = picked[..., 0].sum(axis=1), picked[..., 1].sum(axis=1)
    replicates = _refit(point, design, gauge, n_b + PRIOR_DRAWS, s_b + 0.5 * PRIOR_DRAWS)
    resampled = np.zeros(k, dtype=bool)
    for j, u in enumerate(units):
        if len(u) >= 2:
            resampled[blue[j]] = resampled[red[j]] = True
    low, high = (bound * ELO_PER_UNIT for bound in TOURNAMENT.bounds(replicates, axis=0))
    resampled &= (high - low)[:k] > 1e-9  # units all alike: a zero-width interval would claim certainty
    elo = {label: float(point[i] * ELO_PER_UNIT) for label, i in index.items()}
    interval = {label: (float(low[i]), float(high[i])) for label, i in index.items() if resampled[i]}
    return RatingFit(
        labels,
        tuple(elo.get(label) for label in labels),
        tuple(interval.get(label) for label in labels),
        float(point[-1] * ELO_PER_UNIT) if side else None,
        (float(low[-1]), float(high[-1])) if side and resampled.any() else None,
        group,
    )
