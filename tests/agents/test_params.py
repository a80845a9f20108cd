"""Every registered agent declares its parameters, the declaration checks them, and the agent is built from it."""

from dataclasses import FrozenInstanceError, dataclass, fields

import pytest
from gymnasium import spaces
from hypothesis import given
from hypothesis import strategies as st

import aemadm_arena.agents as agents
from aemadm_arena.agents.params import MADMParams, NoParams, learner_params
from aemadm_arena.arena_spec import ActionType, ObsType
from aemadm_arena.declared import Declared, param
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.exploration import STRATEGIES

OBS, ACT = spaces.Discrete(320), spaces.Discrete(4)
NAMES = agents.names()
LEARNERS = [n for n in NAMES if agents.kind(n) is agents.AgentKind.LEARNER]


@pytest.mark.parametrize("name", NAMES)
def test_every_registered_agent_has_a_spec_with_a_declaration_whose_every_parameter_says_what_it_does(name):
    spec = agents.spec(name)
    assert spec is not None and spec.name == name and isinstance(spec.kind, agents.AgentKind)
    assert spec.params is not None and spec.params is agents.parameters(name)
    assert all(spec.params.help()[f.name] for f in fields(spec.params))
    assert all(t is None or isinstance(t, ObsType | ActionType) for t in spec.needs)


def test_kinds_and_needs_are_enums_that_read_as_their_text():
    assert agents.kind("ae-madm") is agents.AgentKind.LEARNER == "learner"
    assert agents.kind("walls") is agents.AgentKind.SCRIPTED and agents.parameters("walls") is NoParams
    assert agents.kind("ppo") is agents.AgentKind.DEEP == "deep policy (frozen)"
    assert agents.needs("ucb") == ("paper", "paper") and agents.needs("ucb")[0] is ObsType.PAPER
    assert agents.needs("tracker") == (None, None)


@pytest.mark.parametrize("name", LEARNERS)
def test_a_learner_is_built_from_its_declared_instance_and_records_it(name):
    declared = agents.parameters(name)
    agent = agents.make(name, OBS, ACT, seed=0)
    assert isinstance(agent.settings, declared) and agent.settings == declared()
    recorded = agent._params()
    assert {k: v for k, v in declared().record().items() if k in recorded} == recorded
    again = agents.make(name, OBS, ACT, seed=0, **recorded)  # a checkpoint's parameters rebuild the same agent
    assert again._params() == recorded and again.settings == agent.settings


def test_the_strategy_gets_its_declared_values_and_madm_keeps_vowa_s_variant():
    agent = agents.make("ae-madm", OBS, ACT, seed=0, variant="paper", h_c=0.5, alpha=1)
    assert agent.variant == "paper" and agent.strategy.variant == "repaired"  # AE-MADM's AE keeps its repaired test
    assert agent.strategy.h_c == 0.5 and agent.alpha == 1.0 and type(agent.alpha) is float  # normalised
    declared = learner_params("ae", MADMParams)
    assert [f.name for f in fields(declared)][:4] == ["alpha", "gamma", "rule", "init_q"]  # TD's first
    assert agents.parameters("ae-madm") is declared  # one declaration per (strategy, decision)


@pytest.mark.parametrize(
    ("name", "params", "error", "match"),
    [
        ("ucb", {"alpha": 0.0}, ArgumentValueError, r"alpha must lie in \(0.0, 1.0\]; got 0.0"),
        ("ucb", {"c": -1}, ArgumentValueError, r"c must lie in \[0.0, inf\); got -1.0"),
        ("ucb", {"rule": "td"}, ArgumentValueError, r"rule must be one of 'q-learning', 'sarsa'; got 'td'"),
        ("epsilon-decreasing", {"epsilon": 0.1, "min_epsilon": 0.2}, ArgumentValueError, r"min_epsilon \(0.2\)"),
        ("softmax-sa", {"t_min": 1.0}, ArgumentValueError, r"t_min \(1.0\) must be <= t_max \(0.1\)"),
        ("madm", {"power": 0}, ArgumentValueError, r"power must be >= 1; got 0"),
        ("madm", {"learn_subtasks": 1}, ArgumentTypeError, r"learn_subtasks must be a bool; got int"),
        ("madm", {"subtasks": ["a", "a"]}, ArgumentValueError, r"subtasks must be distinct non-empty names"),
        ("epsilon-greedy", {"subtasks": ["a"]}, ArgumentValueError, r"subtasks is a parameter of reward='subtasks'"),
        ("ppo", {"net_arch": [0]}, ArgumentValueError, r"net_arch widths must be ints in \[1, 4096\]"),
        ("ppo", {"features": "pixels"}, ArgumentValueError, r"features must be one of 'raw', 'aim', 'robot-set'"),
        ("dqn", {"deterministic": "yes"}, ArgumentTypeError, r"deterministic must be a bool; got str"),
    ],
)
def test_the_declaration_refuses_bad_values_naming_the_parameter(name, params, error, match):
    with pytest.raises(error, match=match):
        agents.parameters(name).parse(params, owner=repr(name))
    with pytest.raises(error, match=match):  # make() is the same check
        agents.make(name, OBS, ACT, seed=0, **params)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_epsilon_is_accepted_exactly_in_the_unit_interval(epsilon):
    declared = agents.parameters("epsilon-greedy")
    if 0.0 <= epsilon <= 1.0:
        assert declared(epsilon=epsilon).epsilon == epsilon
        assert STRATEGIES["epsilon-greedy"](3, 2, epsilon=epsilon).eps == epsilon  # the strategy's own declaration
    else:
        with pytest.raises(ValueError, match="epsilon"):
            declared(epsilon=epsilon)


def test_a_declaration_is_frozen_and_an_entrant_misspelling_lists_the_declared_names():
    from aemadm_arena.tournament import EntrantError, parse_spec

    declared = agents.parameters("ucb")
    with pytest.raises(FrozenInstanceError):
        declared().c = 2.0
    with pytest.raises(EntrantError, match=r"'ucb' takes no parameter 'cc' \(it takes: alpha, c, gamma, init_q"):
        parse_spec("ucb:cc=2")
    with pytest.raises(EntrantError, match=r"entrant 'ucb:c=-1': c must lie in \[0.0, inf\)"):
        parse_spec("ucb:c=-1")  # values checked by the declaration, no agent built


def test_register_takes_a_declaration_hands_the_factory_the_instance_and_refuses_anything_else():
    @dataclass(frozen=True)
    class Rate(Declared):
        rate: float = param(0.5, "how often", check=lambda v, n: float(v))

    seen = []

    def factory(name, observation_space, action_space, *, seed, params):
        seen.append(params)
        return agents.make("walls", observation_space, action_space, seed=seed)

    agents.register("test-declared", factory, params=Rate, kind="scripted bot", overwrite=True)
    try:
        assert agents.parameters("test-declared") is Rate and agents.describe("test-declared")["params"] == {
            "rate": 0.5
        }
        agents.make("test-declared", OBS, spaces.Discrete(4), seed=0, rate=2)
        assert seen == [Rate(rate=2.0)]
        with pytest.raises(ArgumentTypeError, match="params must be a dataclass"):
            agents.register("test-declared", factory, params=dict, overwrite=True)
        with pytest.raises(ArgumentValueError, match="kind must be one of"):
            agents.register("test-declared", factory, params=Rate, kind="robot", overwrite=True)
    finally:
        agents._REGISTRY.pop("test-declared", None)
