"""Exploration strategies for tabular agents: one small class each behind one interface.

Every strategy picks an action for a state from that state's action values (Q-values, or VOWA scores for
the MADM agents), honours an optional action mask, and draws randomness only from the Generator it is
handed. Strategies that adapt (schedules, per-state counts, per-state epsilons) are told about each
learning step through :meth:`Exploration.observe`. Epsilon is always the probability of a uniformly random
action (``docs/ERRATA.md``, item 6). Greedy ties are broken uniformly at random.

==================== =========================================================================
name                 rule
==================== =========================================================================
epsilon-greedy       fixed ``epsilon``
epsilon-decreasing   ``eps_t = max(min_epsilon, epsilon * decay**t)``, t = learning steps so far
softmax              Boltzmann at a fixed ``temperature`` (Eq 4)
softmax-sa           Boltzmann with the annealed temperature of Eq 5 (``variant`` paper/repaired)
ae                   the paper's entropy-based adaptive epsilon, per state or global (Eq 18-21, Alg. 2)
vdbe                 value-difference based exploration (Tokic 2010)
ucb                  UCB1 on the Q-table, untried actions first
==================== =========================================================================
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._validate import action_mask as check_mask
from aemadm_arena._validate import choice, integer, restored
from aemadm_arena.declared import Declared, at_least, between, param
from aemadm_arena.errors import ArgumentValueError

__all__ = [
    "STRATEGIES",
    "UCB1",
    "VDBE",
    "AdaptiveExploration",
    "AdaptiveExplorationParams",
    "EpsilonDecreasing",
    "EpsilonDecreasingParams",
    "EpsilonGreedy",
    "EpsilonGreedyParams",
    "Exploration",
    "Softmax",
    "SoftmaxAnnealing",
    "SoftmaxAnnealingParams",
    "SoftmaxParams",
    "UCB1Params",
    "VDBEParams",
    "greedy_action",
    "make_strategy",
    "normalized_entropy",
]

Variant = Literal["paper", "repaired"]
_VARIANTS: tuple[Variant, ...] = ("paper", "repaired")
Scope = Literal["state", "global"]
SCOPES: tuple[Scope, ...] = ("state", "global")
_TINY_TEMPERATURE = 1e-12


def greedy_action(values: NDArray[np.float64], rng: np.random.Generator, mask: NDArray[np.bool_] | None) -> int:
    """Index of the largest allowed value, ties broken uniformly at random."""
    allowed = values.tolist() if mask is None else [v if ok else -math.inf for v, ok in zip(values, mask, strict=True)]
    best = max(allowed)
    ties = [i for i, v in enumerate(allowed) if v == best]
    return ties[0] if len(ties) == 1 else ties[int(rng.integers(len(ties)))]


def random_action(n_actions: int, rng: np.random.Generator, mask: NDArray[np.bool_] | None) -> int:
    """A uniformly random allowed action."""
    if mask is None:
        return int(rng.integers(n_actions))
    allowed = np.flatnonzero(mask)
    return int(allowed[rng.integers(allowed.size)])


def boltzmann_action(
    values: NDArray[np.float64], temperature: float, rng: np.random.Generator, mask: NDArray[np.bool_] | None
) -> int:
    """Sample ``P(a) ~ exp(Q(a) / T)`` over the allowed actions (Eq 4), computed stably.

    Where ``Q / T`` overflows (a tiny temperature), the best allowed value is subtracted before dividing, so
    the best actions get weight 1 and the rest 0 (greedy, ties at random) instead of ``inf - inf``.
    """
    with np.errstate(over="ignore"):
        z = values / temperature
    if mask is not None:
        z = np.where(mask, z, -np.inf)
    top = z.max()
    if np.isfinite(top):
        weights = np.exp(z - top)
    else:
        allowed = values if mask is None else np.where(mask, values, -np.inf)
        with np.errstate(invalid="ignore", over="ignore"):
            shifted = (allowed - allowed.max()) / temperature
        weights = np.exp(np.where(np.isnan(shifted), -np.inf, shifted))
    cumulative = np.cumsum(weights)
    return min(int(np.searchsorted(cumulative, rng.random() * cumulative[-1], side="right")), values.size - 1)


def normalized_entropy(counts: ArrayLike) -> float:
    """``Hbar = -sum p log p / log N_A`` of the action counts of one state (Eq 19-20), ``0 log 0 = 0``.

    With a single action the entropy is defined as 1 (nothing is left to explore). Computed with the C
    library's log (``math.log``), adding from the first action to the last: numpy's ``np.log`` differs in
    the last bit between CPUs (its AVX-512 loop is not the C library's), and AE's epsilon should not.
    """
    c = np.asarray(counts, dtype=np.float64)
    total = float(c.sum())
    if c.size < 2:
        return 1.0
    if total <= 0:
        return 0.0
    return _count_entropy(c.tolist(), total, math.log(c.size))


def _count_entropy(counts: Sequence[float], total: float, log_n: float) -> float:
    """``-sum p log p / log_n`` over the positive ``counts`` (``total`` their positive sum), in Python floats."""
    acc = 0.0
    for c in counts:
        if c > 0:
            p = c / total
            acc += p * math.log(p)
    return -acc / log_n


class Exploration(ABC):
    """Shared interface: ``select`` an action, ``observe`` each learning step, expose learnable state."""

    name: ClassVar[str]
    Params: ClassVar[type[Declared]]  # what it takes: its declaration checks and records the values

    def __init__(self, n_states: int, n_actions: int, **params: Any) -> None:
        self.n_states = integer(n_states, "n_states", minimum=1)
        self.n_actions = integer(n_actions, "n_actions", minimum=1)
        self.settings = self.Params.parse(params, owner=f"strategy {self.name!r}")  # checked by its declaration
        self._start()

    def _start(self) -> None:  # noqa: B027
        """Take the settings' values and allocate the learnable state."""

    @abstractmethod
    def select(
        self, state: int, values: NDArray[np.float64], rng: np.random.Generator, action_mask: ArrayLike | None = None
    ) -> int:
        """An action for ``state`` given that state's action ``values`` (shape ``(n_actions,)``)."""

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:  # noqa: B027
        """Called after each learning step; ``q_change = alpha * td_error`` is the change made to Q."""

    def params(self) -> dict[str, Any]:
        """Constructor parameters (JSON-able), for checkpoints and reports."""
        return self.settings.record()

    def state_dict(self) -> dict[str, NDArray[Any]]:
        """Learnable state as arrays (saved in checkpoints)."""
        return {}

    def load_state_dict(self, state: dict[str, NDArray[Any]]) -> None:
        """Restore :meth:`state_dict`; shapes, dtypes and (:meth:`check_state`) values are checked."""
        for key, current in self.state_dict().items():
            setattr(self, key, restored(state, key, current, self.name))
        self.check_state()

    def check_state(self) -> None:  # noqa: B027
        """Raise ValueError if the state cannot have come from this strategy's own updates."""

    def _mask(self, action_mask: ArrayLike | None) -> NDArray[np.bool_] | None:
        return None if action_mask is None else check_mask(action_mask, self.n_actions)

    def mean_epsilon(self, *, reset: bool = True) -> float | None:
        """Mean probability of a random action over the selections since the last reset (None: no epsilon)."""
        return None


class _EpsilonBased(Exploration):
    """With probability ``epsilon(state)`` a random allowed action, else the greedy one.

    The epsilons used are summed (``epsilon_used = [sum, count]``) so an agent can report how much it explored.
    """

    def __init__(self, n_states: int, n_actions: int, **params: Any) -> None:
        self.epsilon_used = np.zeros(2)
        super().__init__(n_states, n_actions, **params)

    @abstractmethod
    def epsilon(self, state: int) -> float:
        """Probability of a random action in ``state`` now."""

    def select(
        self, state: int, values: NDArray[np.float64], rng: np.random.Generator, action_mask: ArrayLike | None = None
    ) -> int:
        mask = self._mask(action_mask)
        eps = self.epsilon(state)
        self.epsilon_used += (eps, 1.0)
        if rng.random() < eps:
            return random_action(self.n_actions, rng, mask)
        return greedy_action(values, rng, mask)

    def mean_epsilon(self, *, reset: bool = True) -> float | None:
        total, count = self.epsilon_used.tolist()
        if reset:
            self.epsilon_used = np.zeros(2)
        return total / count if count else None

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {"epsilon_used": self.epsilon_used}


@dataclass(frozen=True)
class EpsilonGreedyParams(Declared):
    epsilon: float = param(0.1, "probability of a random action, in [0, 1]", check=between(0.0, 1.0))


class EpsilonGreedy(_EpsilonBased):
    """Fixed probability ``epsilon`` of a random action."""

    name = "epsilon-greedy"
    Params = EpsilonGreedyParams

    def _start(self) -> None:
        settings = cast(EpsilonGreedyParams, self.settings)
        self.eps = settings.epsilon

    def epsilon(self, state: int) -> float:
        return self.eps


@dataclass(frozen=True)
class EpsilonDecreasingParams(Declared):
    epsilon: float = param(1.0, "the first epsilon, in [0, 1]", check=between(0.0, 1.0))
    decay: float = param(0.999, "epsilon's factor per learning step, in (0, 1]", check=between(0.0, 1.0, low_open=True))
    min_epsilon: float = param(0.01, "epsilon's floor, in [0, epsilon]", check=between(0.0, 1.0))

    def _relations(self) -> None:
        if self.min_epsilon > self.epsilon:
            raise ArgumentValueError(f"min_epsilon ({self.min_epsilon}) must be <= epsilon ({self.epsilon})")


class EpsilonDecreasing(_EpsilonBased):
    """``eps_t = max(min_epsilon, epsilon * decay**t)`` where t counts learning steps."""

    name = "epsilon-decreasing"
    Params = EpsilonDecreasingParams

    def _start(self) -> None:
        settings = cast(EpsilonDecreasingParams, self.settings)
        self.eps0, self.decay, self.min_epsilon = settings.epsilon, settings.decay, settings.min_epsilon
        self.steps = np.zeros((), dtype=np.int64)

    def epsilon(self, state: int) -> float:
        return max(self.min_epsilon, self.eps0 * self.decay ** int(self.steps))

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:
        self.steps += 1

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {**super().state_dict(), "steps": self.steps}


@dataclass(frozen=True)
class SoftmaxParams(Declared):
    temperature: float = param(1.0, "Boltzmann temperature, > 0", check=at_least(0.0, open=True))


class Softmax(Exploration):
    """Boltzmann selection at a fixed temperature (Eq 4)."""

    name = "softmax"
    Params = SoftmaxParams

    def _start(self) -> None:
        settings = cast(SoftmaxParams, self.settings)
        self.temperature = settings.temperature

    def select(
        self, state: int, values: NDArray[np.float64], rng: np.random.Generator, action_mask: ArrayLike | None = None
    ) -> int:
        return boltzmann_action(values, self.temperature, rng, self._mask(action_mask))


@dataclass(frozen=True)
class SoftmaxAnnealingParams(Declared):
    t_max: float = param(0.1, "the first temperature, > 0", check=at_least(0.0, open=True))
    t_min: float = param(0.01, "the temperature it anneals to, in (0, t_max]", check=at_least(0.0, open=True))
    eta: float = param(0.9, "annealing factor per step, in [0, 1]", check=between(0.0, 1.0))
    variant: str = param("repaired", "the cooling rule: repaired, or as printed (ERRATA)", choices=_VARIANTS)

    def _relations(self) -> None:
        if self.t_min > self.t_max:
            raise ArgumentValueError(f"t_min ({self.t_min}) must be <= t_max ({self.t_max})")


class SoftmaxAnnealing(Exploration):
    """Boltzmann selection with simulated annealing of the temperature after every learning step (Eq 5).

    ``variant="repaired"`` (default): ``T <- eta (T - t_min) + t_min``, decaying from ``t_max`` to ``t_min``.
    ``variant="paper"``: ``T <- eta (T - t_max) + t_min`` as printed; with the paper's numbers it is
    0.1, 0.01, -0.071, ... and settles at ``(t_min - eta t_max) / (1 - eta) < 0``, which makes Boltzmann
    prefer the worst action. The only guard: ``|T|`` below 1e-12 is held at +-1e-12 so no division by 0.
    """

    name = "softmax-sa"
    Params = SoftmaxAnnealingParams

    def _start(self) -> None:
        settings = cast(SoftmaxAnnealingParams, self.settings)
        self.t_max, self.t_min, self.eta = settings.t_max, settings.t_min, settings.eta
        self.variant = cast(Variant, settings.variant)
        self.temperature = np.array(self.t_max)

    def select(
        self, state: int, values: NDArray[np.float64], rng: np.random.Generator, action_mask: ArrayLike | None = None
    ) -> int:
        t = float(self.temperature)
        if abs(t) < _TINY_TEMPERATURE:
            t = math.copysign(_TINY_TEMPERATURE, t)
        return boltzmann_action(values, t, rng, self._mask(action_mask))

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:
        anchor = self.t_max if self.variant == "paper" else self.t_min
        self.temperature = np.array(self.eta * (float(self.temperature) - anchor) + self.t_min)

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {"temperature": self.temperature}

    def check_state(self) -> None:
        """The temperature moves from ``t_max`` toward the fixed point of its recursion and never past it:
        ``t_min`` (repaired) or ``(t_min - eta t_max) / (1 - eta)`` (paper, below 0 with the paper's numbers)."""
        t = float(self.temperature)
        floor = self.t_min if self.variant == "repaired" or self.eta == 1.0 else (
            (self.t_min - self.eta * self.t_max) / (1.0 - self.eta))  # fmt: skip
        low, high = min(floor, self.t_max), max(floor, self.t_max)
        slack = 1e-9 * max(1.0, abs(low), abs(high))
        if not (math.isfinite(t) and low - slack <= t <= high + slack):
            raise ArgumentValueError(f"{self.name} state 'temperature' must be in [{low:g}, {high:g}]; got {t!r}")


@dataclass(frozen=True)
class AdaptiveExplorationParams(Declared):
    h_c: float = param(0.02, "AE's threshold on the value change per visit, > 0", check=at_least(0.0, open=True))
    variant: str = param("repaired", "AE's test: repaired, or as printed (ERRATA)", choices=_VARIANTS)
    scope: str = param("state", "the action counts AE's entropy reads", choices=SCOPES)


class AdaptiveExploration(_EpsilonBased):
    """The paper's adaptive exploration (AE): epsilon from the entropy of the action counts (Eq 18-21).

    After each learning step in state s with TD error ``dQ`` (Eq 18), the count ``N(a, s)`` grows, the
    normalised entropy ``Hbar(s)`` of the counts is computed (Eq 19-20) and

    * ``variant="repaired"`` (default): ``x = |dQ| / max(1, sum_a N(a, s))``; ``eps = 1 - Hbar`` if
      ``x >= h_c``, else ``eps = (1 - Hbar) (1 - exp(-x))``;
    * ``variant="paper"``: the printed test ``-|dQ| / sum_a N(a, s) >= h_c`` never holds for ``h_c > 0``,
      so ``eps = (1 - Hbar) (1 - exp(-|dQ| / sum_a N(a, s)))`` always.

    ``scope`` says where the new epsilon is kept:

    * ``"state"`` (default): one epsilon per state, used the next time that state is visited; unvisited
      states have ``eps = 1`` (Algorithm 2, line 11, read per state).
    * ``"global"``: Algorithm 2 as printed, one scalar computed at ``s_t`` and used at ``s_{t+1}``, whatever
      that state is; it starts at 1.

    ``h_c`` is an absolute threshold in the units of the TD error, so what it does depends on the reward
    scale: on rewards of order 1 and counts in the tens, ``x`` falls below 0.02 quickly and epsilon follows
    ``1 - exp(-x)`` toward 0 (``docs/ERRATA.md``, item 2). The reproductions record the epsilon used.

    History: since the release after 0.1.0 the entropy is computed with the C library's log in Python floats
    (:func:`normalized_entropy`) instead of numpy's ``np.log`` on an array, which made AE-MADM's act +
    learn 2x slower than MADM's and whose AVX-512 loop differs from the C library's in the last bit of
    about one log in 300. An epsilon may move by one bit; the tiny reproductions' results and digests
    (``tests/experiments/recorded.py``) and the quick runs' reports are unchanged byte for byte.
    """

    name = "ae"
    Params = AdaptiveExplorationParams

    def _start(self) -> None:
        settings = cast(AdaptiveExplorationParams, self.settings)
        self.h_c, self.variant, self.scope = settings.h_c, settings.variant, settings.scope
        self.counts = np.zeros((self.n_states, self.n_actions), dtype=np.int64)
        self.epsilons = np.ones(self.n_states if self.scope == "state" else 1, dtype=np.float64)
        self._log_n = math.log(self.n_actions)

    def epsilon(self, state: int) -> float:
        return float(self.epsilons[state if self.scope == "state" else 0])

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:
        self.counts[state, action] += 1
        row = self.counts[state].tolist()  # Python ints: the sum is exact and positive (a count was just added)
        total = sum(row)
        explore = 0.0 if self.n_actions < 2 else 1.0 - _count_entropy(row, total, self._log_n)
        x = abs(td_error) / max(1, total)
        slot = state if self.scope == "state" else 0
        if self.variant == "repaired" and x >= self.h_c:
            self.epsilons[slot] = explore
        else:
            self.epsilons[slot] = explore * (1.0 - math.exp(-x))

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {**super().state_dict(), "counts": self.counts, "epsilons": self.epsilons}


@dataclass(frozen=True)
class VDBEParams(Declared):
    sigma: float = param(1.0, "VDBE's inverse sensitivity, > 0", check=at_least(0.0, open=True))


class VDBE(_EpsilonBased):
    """Value-difference based exploration (Tokic 2010), a per-state epsilon driven by the size of Q changes.

    ``f = (1 - exp(-|q_change| / sigma)) / (1 + exp(-|q_change| / sigma))`` and
    ``eps(s) <- d f + (1 - d) eps(s)`` with ``d = 1 / n_actions``; every ``eps(s)`` starts at 1.
    """

    name = "vdbe"
    Params = VDBEParams

    def _start(self) -> None:
        settings = cast(VDBEParams, self.settings)
        self.sigma = settings.sigma
        self.epsilons = np.ones(self.n_states, dtype=np.float64)

    def epsilon(self, state: int) -> float:
        return float(self.epsilons[state])

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:
        e = math.exp(-abs(q_change) / self.sigma)
        d = 1.0 / self.n_actions
        self.epsilons[state] = d * (1.0 - e) / (1.0 + e) + (1.0 - d) * self.epsilons[state]

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {**super().state_dict(), "epsilons": self.epsilons}


@dataclass(frozen=True)
class UCB1Params(Declared):
    c: float = param(1.0, "UCB1's exploration weight, >= 0", check=at_least(0.0))


class UCB1(Exploration):
    """``argmax_a Q(s, a) + c sqrt(2 ln N(s) / N(s, a))``; untried allowed actions first, at random."""

    name = "ucb"
    Params = UCB1Params

    def _start(self) -> None:
        settings = cast(UCB1Params, self.settings)
        self.c = settings.c
        self.counts = np.zeros((self.n_states, self.n_actions), dtype=np.int64)

    def select(
        self, state: int, values: NDArray[np.float64], rng: np.random.Generator, action_mask: ArrayLike | None = None
    ) -> int:
        mask = self._mask(action_mask)
        counts = self.counts[state]
        untried = counts == 0 if mask is None else (counts == 0) & mask
        if untried.any():
            return random_action(self.n_actions, rng, untried)
        # every allowed action has been tried here; masked-out ones may not have been, and are never picked
        bonus = self.c * np.sqrt(2.0 * math.log(counts.sum()) / np.maximum(counts, 1))
        return greedy_action(values + bonus, rng, mask)

    def observe(self, state: int, action: int, td_error: float, q_change: float) -> None:
        self.counts[state, action] += 1

    def state_dict(self) -> dict[str, NDArray[Any]]:
        return {"counts": self.counts}


STRATEGIES: dict[str, type[Exploration]] = {
    cls.name: cls
    for cls in (EpsilonGreedy, EpsilonDecreasing, Softmax, SoftmaxAnnealing, AdaptiveExploration, VDBE, UCB1)
}


def make_strategy(name: str, n_states: int, n_actions: int, **params: Any) -> Exploration:
    """Build the strategy registered as ``name`` with its keyword ``params``."""
    choice(name, "strategy", tuple(STRATEGIES))
    return STRATEGIES[name](n_states, n_actions, **params)
