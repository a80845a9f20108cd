"""Every registered agent declares its parameters, and the declaration is what its constructor takes."""

import inspect
from dataclasses import FrozenInstanceError, fields

import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.agents.deep import DeepAgent
from aemadm_arena.agents.tabular import MADMAgent, TabularAgent
from aemadm_arena.exploration import STRATEGIES

OBS, ACT = spaces.Discrete(320), spaces.Discrete(4)
NAMES = agents.names()
LEARNERS = [n for n in NAMES if agents.kind(n) == "learner"]


def _constructor_takes(name):
    """What the agent's constructors accept, read from their signatures (as the entrant check once did)."""
    skip = {"self", "name", "observation_space", "action_space", "seed", "strategy", "n_states", "n_actions"}
    kind = agents.kind(name)
    if kind == "scripted bot":
        return set()
    if kind.startswith("deep"):
        return set(inspect.signature(DeepAgent.__init__).parameters) - skip
    probe = agents.make(name, OBS, ACT, seed=0)
    keys = set(inspect.signature(type(probe).__init__).parameters) | set(
        inspect.signature(TabularAgent.__mro__[1].__init__).parameters
    )
    keys |= {"alpha", "gamma", "rule", "init_q"} | set(
        inspect.signature(STRATEGIES[probe.strategy.name].__init__).parameters
    )
    return keys - skip - {"td_and_strategy_params", "strategy_params"}


@pytest.mark.parametrize("name", NAMES)
def test_every_registered_agent_declares_exactly_what_it_takes(name):
    declared = agents.parameters(name)
    assert declared is not None
    assert set(declared.defaults()) == _constructor_takes(name)
    assert all(declared.help()[f.name] for f in fields(declared))  # every parameter says what it does


@pytest.mark.parametrize("name", LEARNERS)
def test_the_declared_defaults_are_the_agents_own(name):
    declared = agents.parameters(name).defaults()
    built = agents.make(name, OBS, ACT, seed=0)._params()
    assert {k: v for k, v in declared.items() if k in built} == built
    explicit = {k: v for k, v in declared.items() if k not in ("subtask_tables",)}
    again = agents.make(name, OBS, ACT, seed=0, **explicit)  # every declared default is accepted as given
    assert type(again) in (TabularAgent, MADMAgent)


def test_a_declaration_is_frozen_and_an_entrant_misspelling_lists_the_declared_names():
    from aemadm_arena.tournament import EntrantError, parse_spec

    declared = agents.parameters("ucb")
    with pytest.raises(FrozenInstanceError):
        declared().c = 2.0
    with pytest.raises(EntrantError, match=r"'ucb' takes no parameter 'cc' \(it takes: alpha, c, gamma, init_q"):
        parse_spec("ucb:cc=2")


def test_register_takes_a_declaration_and_refuses_anything_else():
    from dataclasses import dataclass

    from aemadm_arena.agents.params import Declared, param
    from aemadm_arena.errors import ArgumentTypeError

    @dataclass(frozen=True)
    class Rate(Declared):
        rate: float = param(0.5, "how often")

    agents.register("test-declared", agents._REGISTRY["walls"], params=Rate, kind="scripted bot", overwrite=True)
    try:
        assert agents.parameters("test-declared") is Rate and agents.describe("test-declared")["params"] == {
            "rate": 0.5
        }
        with pytest.raises(ArgumentTypeError, match="params must be a dataclass"):
            agents.register("test-declared", agents._REGISTRY["walls"], params=dict, overwrite=True)
    finally:
        agents._REGISTRY.pop("test-declared", None)
        agents._DECLARED.pop("test-declared", None)
