"""Every registered agent's parameters, declared: a frozen dataclass per agent, with defaults, types and help.

The registry carries them (:func:`aemadm_arena.agents.parameters`), and what reads an agent's parameters
reads these: an entrant's check (a misspelt parameter is refused with the list of those it takes),
``describe``, ``docs/agents.md`` and the CLI's help. A test keeps each declaration equal to what its agent's
constructor takes.

A learner's parameters are its TD parameters, its exploration strategy's, and (single-table learners) its
reward signal, or (MADM and AE-MADM) the multi-attribute decision's.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from typing import Any, get_args

from aemadm_arena import exploration, madm
from aemadm_arena.agents.features import FEATURES
from aemadm_arena.agents.tabular import REWARD_SIGNALS, RULES, STANDARDIZATIONS

__all__ = ["AGENT_PARAMS", "Declared", "NoParams", "param", "table"]


def param(default: Any, help: str, *, choices: tuple[Any, ...] | None = None) -> Any:
    """A declared parameter: its default, one line of help and, where it is a choice, the choices."""
    return field(default=default, metadata={"help": help, "choices": choices})


class Declared:
    """What every declaration offers: its parameters' defaults and help."""

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        return {f.name: f.default for f in fields(cls) if f.default is not MISSING}  # type: ignore[arg-type]

    @classmethod
    def help(cls) -> dict[str, str]:
        out = {}
        for f in fields(cls):  # type: ignore[arg-type]
            choices = f.metadata.get("choices")
            text = str(f.metadata.get("help", ""))
            out[f.name] = text + (f" ({' | '.join(map(str, choices))})" if choices else "")
        return out

    @classmethod
    def types(cls) -> dict[str, str]:
        return {f.name: str(f.type) for f in fields(cls)}  # type: ignore[arg-type]


@dataclass(frozen=True)
class NoParams(Declared):
    """A scripted bot: it takes no parameters."""


_VARIANTS = get_args(exploration.Variant)

# -- learners ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _TD(Declared):
    alpha: float = param(0.1, "learning rate, in (0, 1]")
    gamma: float = param(0.9, "discount factor, in [0, 1]")
    rule: str = param("q-learning", "the TD target", choices=RULES)
    init_q: float = param(0.0, "every action value's start")


@dataclass(frozen=True)
class _EpsilonGreedy(Declared):
    epsilon: float = param(0.1, "probability of a random action, in [0, 1]")


@dataclass(frozen=True)
class _EpsilonDecreasing(Declared):
    epsilon: float = param(1.0, "the first epsilon, in [0, 1]")
    decay: float = param(0.999, "epsilon's factor per learning step, in (0, 1]")
    min_epsilon: float = param(0.01, "epsilon's floor, in [0, epsilon]")


@dataclass(frozen=True)
class _Softmax(Declared):
    temperature: float = param(1.0, "Boltzmann temperature, > 0")


@dataclass(frozen=True)
class _SoftmaxAnnealing(Declared):
    t_max: float = param(0.1, "the first temperature")
    t_min: float = param(0.01, "the temperature it anneals to")
    eta: float = param(0.9, "annealing factor per step, in (0, 1)")
    variant: str = param("repaired", "the cooling rule: repaired, or as printed (ERRATA)", choices=_VARIANTS)


@dataclass(frozen=True)
class _AE(Declared):
    h_c: float = param(0.02, "AE's threshold on the value change per visit")
    variant: str = param("repaired", "AE's test: repaired, or as printed (ERRATA)", choices=_VARIANTS)
    scope: str = param("state", "the action counts AE's entropy reads", choices=exploration.SCOPES)


@dataclass(frozen=True)
class _VDBE(Declared):
    sigma: float = param(1.0, "VDBE's inverse sensitivity, > 0")


@dataclass(frozen=True)
class _UCB(Declared):
    c: float = param(1.0, "UCB1's exploration weight, >= 0")


@dataclass(frozen=True)
class _OneTable(Declared):
    reward: str = param("env", "what it learns from: the env's reward, or the standardised sub-task sum",
                        choices=REWARD_SIGNALS)  # fmt: skip
    subtasks: tuple[str, ...] | None = param(None, "the sub-tasks (reward='subtasks'; default: the env's, in order)")


@dataclass(frozen=True)
class _MADM(Declared):
    subtasks: tuple[str, ...] | None = param(None, "the sub-tasks, in the decision matrix's order")
    subtask_tables: Any = param(None, "pre-trained tables by sub-task (Algorithm 1), from Python only")
    learn_subtasks: bool = param(True, "keep learning the sub-task tables")
    standardization: str = param("running", "the sub-task rewards' standardisation (Eq 14-17, ERRATA)",
                                 choices=STANDARDIZATIONS)  # fmt: skip
    warmup: int = param(10, "steps before the running standardisation is used")
    sigma_floor: float = param(1e-6, "the smallest standard deviation it divides by")
    variant: str = param("repaired", "VOWA's support function (AE-MADM's AE keeps its repaired test)",
                         choices=get_args(madm.Variant))  # fmt: skip
    power: int = param(1, "the support function's power")
    normalize: str = param("minmax", "how each sub-task's Q-values are put on one scale",
                           choices=madm.NORMALIZATIONS)  # fmt: skip


def _learner(name: str, *parts: type) -> type[Declared]:
    """A learner's declaration: its TD parameters, then its strategy's, then its reward's or MADM's."""
    bases = tuple(reversed((_TD, *parts)))  # dataclass fields come in reverse MRO order: TD first
    return dataclass(frozen=True)(type(name, bases, {"__doc__": f"The {name} learner's parameters."}))


@dataclass(frozen=True)
class _Deep(Declared):
    net_arch: tuple[int, ...] = param((64, 64), "hidden layer sizes")
    activation: str | None = param(None, "hidden activation (default: relu for dqn, tanh otherwise)",
                                   choices=("relu", "tanh"))  # fmt: skip
    deterministic: bool = param(True, "act greedily (False: sample the policy)")
    features: str = param("raw", "what the network reads of the arena's vector (aim: adds gun-to-enemy "
                          "angles; robot-set: v1's blocks, order-free)", choices=FEATURES)  # fmt: skip
    hyperparameters: dict[str, Any] | None = param(None, "the SB3 hyperparameters it was trained with (a record)")


#: every registered agent's declaration, by registry name
AGENT_PARAMS: dict[str, type[Declared]] = {
    "ae-madm": _learner("ae-madm", _AE, _MADM),
    "ae": _learner("ae", _AE, _OneTable),
    "madm": _learner("madm", _EpsilonGreedy, _MADM),
    "epsilon-greedy": _learner("epsilon-greedy", _EpsilonGreedy, _OneTable),
    "epsilon-decreasing": _learner("epsilon-decreasing", _EpsilonDecreasing, _OneTable),
    "softmax": _learner("softmax", _Softmax, _OneTable),
    "softmax-sa": _learner("softmax-sa", _SoftmaxAnnealing, _OneTable),
    "vdbe": _learner("vdbe", _VDBE, _OneTable),
    "ucb": _learner("ucb", _UCB, _OneTable),
    **dict.fromkeys(("ppo", "dqn", "maskable-ppo"), _Deep),
}


def table(declared: type[Declared]) -> list[tuple[str, str, Any, str]]:
    """``(name, type, default, help)`` per parameter, for docs and ``--help``."""
    types, helps = declared.types(), declared.help()
    return [(f.name, types[f.name], f.default, helps[f.name]) for f in fields(declared)]  # type: ignore[arg-type]
