"""Every registered agent's parameters, declared: a frozen dataclass per agent, with defaults, types, help
and the checks its values pass (:mod:`aemadm_arena.declared`).

The declaration is the agent's input: :func:`aemadm_arena.agents.make` parses the given values into one
(refusing a name it does not declare, with the list of those it does, and any value out of range) and the
agent is built from that instance, so an entrant's parameters are checked without building an agent, and a
checkpoint's parameters are the instance's record. ``describe``, ``docs/agents.md`` and the CLI's help read
the declarations too.

A learner's parameters are its TD parameters, its exploration strategy's (declared by the strategy,
:mod:`aemadm_arena.exploration`), and (single-table learners) its reward signal, or (MADM and AE-MADM) the
multi-attribute decision's.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Literal, get_args

from aemadm_arena import exploration, madm
from aemadm_arena.agents.deep import DeepParams
from aemadm_arena.declared import Declared, NoParams, at_least, between, finite, flag, names, param, whole
from aemadm_arena.errors import ArgumentValueError

__all__ = ["AGENT_PARAMS", "MADMParams", "NoParams", "OneTableParams", "TDParams", "learner_params", "table"]

Rule = Literal["q-learning", "sarsa"]
RULES: tuple[Rule, ...] = ("q-learning", "sarsa")
STANDARDIZATIONS = ("scale", "running", "paper")
RewardSignal = Literal["env", "subtasks"]
REWARD_SIGNALS: tuple[RewardSignal, ...] = ("env", "subtasks")


# -- learners ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TDParams(Declared):
    alpha: float = param(0.1, "learning rate, in (0, 1]", check=between(0.0, 1.0, low_open=True))
    gamma: float = param(0.9, "discount factor, in [0, 1]", check=between(0.0, 1.0))
    rule: str = param("q-learning", "the TD target", choices=RULES)
    init_q: float = param(0.0, "every action value's start", check=finite)


@dataclass(frozen=True)
class OneTableParams(Declared):
    reward: str = param("env", "what it learns from: the env's reward, or the standardised sub-task sum",
                        choices=REWARD_SIGNALS)  # fmt: skip
    subtasks: tuple[str, ...] | None = param(None, "the sub-tasks (reward='subtasks'; default: the env's, in order)",
                                             check=names)  # fmt: skip

    def _relations(self) -> None:
        if self.subtasks is not None and self.reward != "subtasks":
            raise ArgumentValueError("subtasks is a parameter of reward='subtasks'; got reward='env'")


@dataclass(frozen=True)
class MADMParams(Declared):
    subtasks: tuple[str, ...] | None = param(None, "the sub-tasks, in the decision matrix's order", check=names)
    subtask_tables: Any = param(None, "pre-trained tables by sub-task (Algorithm 1), from Python only",
                                recorded=False)  # fmt: skip
    learn_subtasks: bool = param(True, "keep learning the sub-task tables", check=flag)
    standardization: str = param("running", "the sub-task rewards' standardisation (Eq 14-17, ERRATA)",
                                 choices=STANDARDIZATIONS)  # fmt: skip
    warmup: int = param(10, "steps before the running standardisation is used", check=whole(0))
    sigma_floor: float = param(1e-6, "the smallest standard deviation it divides by", check=at_least(0.0, open=True))
    variant: str = param("repaired", "VOWA's support function (AE-MADM's AE keeps its repaired test)",
                         choices=get_args(madm.Variant))  # fmt: skip
    power: int = param(1, "the support function's power", check=whole(1))
    normalize: str = param("minmax", "how each sub-task's Q-values are put on one scale",
                           choices=madm.NORMALIZATIONS)  # fmt: skip

    def _relations(self) -> None:
        madm.vowa([0.0], n=self.power)  # its upper bound
        if self.subtask_tables is not None and not hasattr(self.subtask_tables, "items"):
            raise ArgumentValueError(
                f"subtask_tables must map sub-task names to tables; got {type(self.subtask_tables).__name__}"
            )


_LEARNERS: dict[tuple[str, str], type[Declared]] = {}


def learner_params(strategy: str, decision: type[Declared]) -> type[Declared]:
    """A learner's declaration: TD's parameters, then the strategy's, then ``decision``'s
    (:class:`OneTableParams` or :class:`MADMParams`). Where the strategy and the decision declare a name
    both (AE's and VOWA's ``variant``), the decision's is the learner's and the strategy keeps its default."""
    parts = (TDParams, exploration.STRATEGIES[strategy].Params, decision)
    bases = tuple(reversed(parts))  # dataclass fields come in reverse MRO order: TD first
    key = (strategy, decision.__name__)
    if key not in _LEARNERS:  # made once, so that every agent of a kind shares one declaration
        madm_ = decision is MADMParams
        title = f"The {strategy} {'MADM' if madm_ else 'one-table'} learner's parameters."
        name = "".join(word.title() for word in strategy.split("-")) + ("MADM" if madm_ else "") + "LearnerParams"
        _LEARNERS[key] = dataclass(frozen=True)(type(name, bases, {"__doc__": title, "__module__": __name__}))
    return _LEARNERS[key]


def strategy_values(settings: Declared, strategy: str, decision: type[Declared]) -> dict[str, Any]:
    """What of a learner's ``settings`` goes to its strategy: the strategy's names that the decision does
    not own."""
    owned = {f.name for f in fields(decision)}
    return {k: v for k, v in settings.part(exploration.STRATEGIES[strategy].Params).items() if k not in owned}


ONE_TABLE_STRATEGIES = ("epsilon-greedy", "epsilon-decreasing", "softmax", "softmax-sa", "vdbe", "ucb")
#: every registered agent's declaration, by registry name
AGENT_PARAMS: dict[str, type[Declared]] = {
    "ae-madm": learner_params("ae", MADMParams),
    "ae": learner_params("ae", OneTableParams),
    "madm": learner_params("epsilon-greedy", MADMParams),
    **{s: learner_params(s, OneTableParams) for s in ONE_TABLE_STRATEGIES},
    **dict.fromkeys(("ppo", "dqn", "maskable-ppo"), DeepParams),
}


def table(declared: type[Declared]) -> list[tuple[str, str, Any, str]]:
    """``(name, type, default, help)`` per parameter, for docs and ``--help``."""
    types, helps = declared.types(), declared.help()
    return [(f.name, types[f.name], f.default, helps[f.name]) for f in fields(declared)]
