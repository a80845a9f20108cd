"""A sequential probability ratio test on the Elo difference of one entrant against one opponent.

``--sprt elo0=E0,elo1=E1[,alpha=A,beta=B]`` plays rounds until the test decides between H0 (the entrant is
at most ``elo0`` stronger than its opponent) and H1 (at least ``elo1`` stronger), with error rates ``alpha``
(accepting H1 when H0 holds) and ``beta``, or until ``--rounds`` runs out, as cutechess-cli and fishtest do.

Each round's outcome ``x`` is blue's score share per robot (the ratings' outcome, :mod:`.ratings`), a
number in [0, 1] rather than win/draw/loss. The log-likelihood ratio is the ratings' own binomial
quasi-likelihood, Wald's SPRT for a Bernoulli score applied to fractional scores:

    LLR = sum_rounds  x log(s1 / s0) + (1 - x) log((1 - s1) / (1 - s0)),    s_i = 1 / (1 + 10^(-elo_i / 400)),

with Wald's bounds ``log(beta / (1 - alpha))`` and ``log((1 - beta) / alpha)``. For win/draw/loss outcomes
it is the classic test; a share in [0, 1] with mean ``s`` varies at most as much as a win/loss with that
mean, so the test is conservative (plays more rounds than needed) where shares vary less. fishtest's normal
approximation with an estimated variance was tried first and rejected: two nearly equal rounds give it a
variance near 0 and a decision after two rounds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.tournament.records import SPRTReport

__all__ = ["SPRT", "parse_sprt"]


@dataclass(frozen=True)
class SPRT:
    """The test's hypotheses (Elo) and error rates."""

    elo0: float
    elo1: float
    alpha: float = 0.05
    beta: float = 0.05

    def __post_init__(self) -> None:
        for name in ("elo0", "elo1", "alpha", "beta"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ArgumentValueError(f"--sprt {name} must be a finite number; got {value!r}")
        if not self.elo0 < self.elo1:
            raise ArgumentValueError(f"--sprt needs elo0 < elo1; got elo0={self.elo0}, elo1={self.elo1}")
        for name in ("alpha", "beta"):
            if not 0.0 < getattr(self, name) < 0.5:
                raise ArgumentValueError(f"--sprt {name} must be in (0, 0.5); got {getattr(self, name)}")

    @property
    def bounds(self) -> tuple[float, float]:
        """Wald's (lower, upper) bounds on the log-likelihood ratio."""
        return math.log(self.beta / (1 - self.alpha)), math.log((1 - self.beta) / self.alpha)

    def llr(self, outcomes: Sequence[float]) -> float:
        """The log-likelihood ratio of H1 against H0 after ``outcomes`` (each in [0, 1])."""
        s0, s1 = (1.0 / (1.0 + 10.0 ** (-elo / 400.0)) for elo in (self.elo0, self.elo1))
        total = math.fsum(outcomes)
        return total * math.log(s1 / s0) + (len(outcomes) - total) * math.log((1.0 - s1) / (1.0 - s0))

    def decision(self, outcomes: Sequence[float]) -> str | None:
        """``"H1"``, ``"H0"``, or None while undecided."""
        llr = self.llr(outcomes)
        lower, upper = self.bounds
        return "H1" if llr >= upper else "H0" if llr <= lower else None

    def report(self, outcomes: Sequence[float], entrant: str, opponent: str) -> SPRTReport:
        """The test's state as plain JSON data, with a sentence saying what it decided."""
        llr, decision = self.llr(outcomes), self.decision(outcomes)
        lower, upper = self.bounds
        if decision == "H1":
            verdict = f"H1 accepted: {entrant!r} is at least {self.elo1:g} Elo stronger than {opponent!r}"
        elif decision == "H0":
            verdict = f"H0 accepted: {entrant!r} is at most {self.elo0:g} Elo stronger than {opponent!r}"
        else:
            verdict = f"undecided after {len(outcomes)} rounds: play more (raise --rounds)"
        return {
            "elo0": self.elo0,
            "elo1": self.elo1,
            "alpha": self.alpha,
            "beta": self.beta,
            "llr": llr,
            "lower_bound": lower,
            "upper_bound": upper,
            "rounds": len(outcomes),
            "decision": decision,
            "verdict": verdict,
        }


def parse_sprt(text: str) -> SPRT:
    """``elo0=E0,elo1=E1[,alpha=A,beta=B]`` -> :class:`SPRT`; one line naming the flag when malformed."""
    values: dict[str, float] = {}
    for part in text.split(","):
        key, sep, value = part.strip().partition("=")
        if not sep or key not in ("elo0", "elo1", "alpha", "beta"):
            raise ArgumentValueError(f"--sprt takes elo0=E0,elo1=E1[,alpha=A,beta=B]; got {part.strip()!r}")
        try:
            values[key] = float(value)
        except ValueError:
            raise ArgumentValueError(f"--sprt {key} must be a number; got {value!r}") from None
    missing = [k for k in ("elo0", "elo1") if k not in values]
    if missing:
        raise ArgumentValueError(f"--sprt needs {' and '.join(missing)} (elo0=E0,elo1=E1[,alpha=A,beta=B])")
    return SPRT(**values)
