"""Agents: the :class:`Agent` protocol, the registry (:func:`make`, :func:`load`) and the learners.

==================== ============================================================================
name                 agent
==================== ============================================================================
ae-madm              :class:`MADMAgent` with adaptive exploration (the paper's method, Algorithm 2)
ae                   :class:`TabularAgent` with adaptive exploration (Eq 18-21)
madm                 :class:`MADMAgent` with epsilon-greedy exploration
epsilon-greedy       :class:`TabularAgent`, fixed epsilon
epsilon-decreasing   :class:`TabularAgent`, geometric epsilon schedule
softmax              :class:`TabularAgent`, Boltzmann at a fixed temperature
softmax-sa           :class:`TabularAgent`, Boltzmann with simulated annealing (Eq 4-5)
vdbe                 :class:`TabularAgent`, value-difference based exploration (Tokic 2010)
ucb                  :class:`TabularAgent`, UCB1
sitting-duck         scripted tank bot (:mod:`aemadm_arena.agents.scripted`), never moves; fires only through the
                     shared gunner of paper actions
spinner              scripted tank bot, drives in circles
walls                scripted tank bot, drives along the walls
tracker              scripted tank bot, follows the nearest enemy at 100-150 px
rammer               scripted tank bot, rams the nearest enemy
ppo                  :class:`DeepAgent`, a Stable-Baselines3 PPO policy (frozen; the ``[sb3]`` extra)
dqn                  :class:`DeepAgent`, a Stable-Baselines3 DQN Q-network (frozen)
maskable-ppo         :class:`DeepAgent`, an sb3-contrib MaskablePPO policy (frozen)
==================== ============================================================================

A deep name built with :func:`make` is an untrained network (a random-policy baseline); a trained one comes
from ``aemadm-arena train ppo ...`` as a checkpoint, or from a trusted SB3 zip with :func:`import_sb3`.

Agents from outside the package, without editing it:

* an import path ``package.module:Name``: a class or factory called as
  ``Name(observation_space, action_space, *, seed=None, **params)`` that returns an object with the
  :class:`Agent` protocol's ``act`` (and ``learn``, if it learns);
* a plugin: the same kind of callable, registered under the entry-point group ``aemadm_arena.agents`` by the
  package that ships it, e.g. in its ``pyproject.toml``::

      [project.entry-points."aemadm_arena.agents"]
      my-agent = "my_package.agents:MyAgent"

  Plugins appear in :func:`names` (after the built-in names) and are made like built-in names.

:func:`make` takes all three; :func:`aemadm_arena.testing.check_agent` tells an author what their agent
breaks.
"""

from __future__ import annotations

import difflib
import importlib
import inspect
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib.metadata import EntryPoint, entry_points
from typing import Any

import numpy as np
from gymnasium import spaces

from aemadm_arena.agents.base import Agent, restore_agent, space_from_json
from aemadm_arena.agents.deep import ALGORITHMS, DeepAgent, import_sb3
from aemadm_arena.agents.params import AGENT_PARAMS, ONE_TABLE_STRATEGIES, NoParams
from aemadm_arena.agents.scripted import BOTS, ScriptedBot
from aemadm_arena.agents.tabular import MADMAgent, TabularAgent
from aemadm_arena.arena_spec import ActionType, Choice, ObsType
from aemadm_arena.declared import Declared
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = [
    "Agent",
    "AgentKind",
    "AgentSpec",
    "DeepAgent",
    "MADMAgent",
    "ScriptedBot",
    "TabularAgent",
    "describe",
    "import_path",
    "import_sb3",
    "is_outside",
    "kind",
    "load",
    "make",
    "names",
    "needs",
    "outside_params",
    "parameters",
    "register",
    "space_from_json",
    "spec",
    "transfer",
]

Factory = Callable[..., Agent]
Needs = tuple[ObsType | None, ActionType | None]  # the arena's (obs_type, action_type) it plays; None: any


class AgentKind(Choice):
    """What an agent name is (compares equal to its text)."""

    LEARNER = "learner"
    SCRIPTED = "scripted bot"
    DEEP = "deep policy (frozen)"
    PLUGIN = "plugin"
    IMPORT_PATH = "import path"


@dataclass(frozen=True)
class AgentSpec:
    """A registered agent: its name, its factory, the declaration of what it takes, its kind and the arena's
    observation and action types it plays with.

    ``factory(name, observation_space, action_space, *, seed, params)`` is handed the declared instance that
    :func:`make` parsed; without a declaration (``params=None``: an agent registered without one) it is
    called with the keyword parameters as given."""

    name: str
    factory: Factory
    params: type[Declared] | None = None
    kind: AgentKind = AgentKind.LEARNER
    needs: Needs = (None, None)

    @property
    def cls(self) -> str:
        return str(getattr(self.factory, "__qualname__", type(self.factory).__name__))

    def build(self, observation_space: Any, action_space: Any, seed: int | None, given: Mapping[str, Any]) -> Agent:
        if self.params is None:
            return self.factory(self.name, observation_space, action_space, seed=seed, **given)
        declared = self.params.parse(given, owner=repr(self.name))
        return self.factory(self.name, observation_space, action_space, seed=seed, params=declared)


_REGISTRY: dict[str, AgentSpec] = {}


def register(
    name: str,
    factory: Factory,
    *,
    overwrite: bool = False,
    params: type[Declared] | None = None,
    kind: AgentKind | str = AgentKind.LEARNER,
    needs: tuple[ObsType | str | None, ActionType | str | None] = (None, None),
) -> None:
    """Make ``factory`` available as ``name`` (an :class:`AgentSpec`).

    ``params`` declares what it takes (a frozen dataclass on :class:`~aemadm_arena.declared.Declared`,
    fields with defaults, help and checks); the factory is then called as
    ``factory(name, observation_space, action_space, *, seed, params=instance)``. Without it the factory
    gets the keyword parameters as given. ``kind`` (an :class:`AgentKind`) and ``needs`` (the arena's
    observation and action types it plays with, ``None`` for any) go with it."""
    if not isinstance(name, str) or not name:
        raise ArgumentValueError(f"name must be a non-empty string; got {name!r}")
    if name in _REGISTRY and not overwrite:
        raise ArgumentValueError(f"an agent named {name!r} is already registered (pass overwrite=True to replace it)")
    if params is not None and not (isinstance(params, type) and issubclass(params, Declared)):
        raise ArgumentTypeError(f"params must be a dataclass on aemadm_arena.declared.Declared; got {params!r}")
    if kind not in AgentKind.values():
        raise ArgumentValueError(f"kind must be one of {', '.join(map(repr, AgentKind.values()))}; got {kind!r}")
    obs_type, action_type = needs
    typed = (None if obs_type is None else ObsType(obs_type), None if action_type is None else ActionType(action_type))
    _REGISTRY[name] = AgentSpec(name, factory, params, AgentKind(kind), typed)


def spec(name: str) -> AgentSpec | None:
    """The :class:`AgentSpec` registered as ``name`` (None: a plugin's or an import path)."""
    return _REGISTRY.get(name)


def parameters(name: str) -> type[Declared] | None:
    """The parameters ``name`` declares (a frozen dataclass: defaults, types, help, checks), or None where it
    declares none (an import path, a plugin, or an agent registered without ``params``)."""
    registered = _REGISTRY.get(name)
    return None if registered is None else registered.params


def kind(name: str) -> AgentKind:
    """What ``name`` is: a learner, a scripted bot, a frozen deep policy, a plugin or an import path."""
    registered = _REGISTRY.get(name)
    if registered is not None:
        return registered.kind
    if _outside(name) is None:
        raise _unknown(name)
    return AgentKind.PLUGIN if name in _plugins() else AgentKind.IMPORT_PATH


def needs(name: str) -> Needs:
    """The arena's ``(obs_type, action_type)`` that ``name`` plays with (``None``: whatever the arena has)."""
    registered = _REGISTRY.get(name)
    return (None, None) if registered is None else registered.needs


PLUGIN_GROUP = "aemadm_arena.agents"
_IMPORT_PATH = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_.]*$")


def names() -> list[str]:
    """Registered agent names, in registration order, then the plugins' (entry-point group
    ``aemadm_arena.agents``) in name order."""
    return [*_REGISTRY, *(name for name in sorted(_plugins()) if name not in _REGISTRY)]


@cache
def _plugins() -> dict[str, EntryPoint]:
    return {ep.name: ep for ep in entry_points(group=PLUGIN_GROUP)}


def is_outside(name: str) -> bool:
    """Whether ``name`` is a plugin's or an import path rather than one this package registered."""
    return name not in _REGISTRY


def import_path(name: str) -> bool:
    """Whether ``name`` reads as an import path ``package.module:Name``."""
    return isinstance(name, str) and bool(_IMPORT_PATH.match(name))


def _import(name: str) -> Callable[..., Any]:
    module_name, _, attribute = name.partition(":")
    try:
        target: Any = importlib.import_module(module_name)
    except Exception as exc:
        raise ArgumentValueError(
            f"agent {name!r}: module {module_name!r} does not import ({type(exc).__name__}: {exc})"
        ) from None
    for part in attribute.split("."):
        if not hasattr(target, part):
            raise ArgumentValueError(f"agent {name!r}: module {module_name!r} has no {attribute!r}")
        target = getattr(target, part)
    if not callable(target):
        raise ArgumentValueError(f"agent {name!r}: {attribute!r} is not a class or function")
    return target


def _outside(name: str) -> Callable[..., Any] | None:
    """The factory of a plugin name or an import path; None for any other name."""
    if name in _plugins() and name not in _REGISTRY:
        entry = _plugins()[name]
        try:
            factory = entry.load()
        except Exception as exc:
            raise ArgumentValueError(
                f"agent {name!r}: the plugin {entry.value!r} does not load ({type(exc).__name__}: {exc})"
            ) from None
        if not callable(factory):
            raise ArgumentValueError(f"agent {name!r}: the plugin {entry.value!r} is not a class or function")
        return factory
    if import_path(name):
        return _import(name)
    return None


def _unknown(name: object) -> ValueError:
    close = difflib.get_close_matches(str(name), names(), n=3, cutoff=0.5)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    return ValueError(
        f"unknown agent name {name!r}{hint} (known: {', '.join(names())}; or an import path package.module:Name)"
    )


def make(
    name: str,
    observation_space: spaces.Space[Any],
    action_space: spaces.Space[Any],
    *,
    seed: int | None = None,
    env_id: str | None = None,
    **params: Any,
) -> Agent:
    """Build the agent registered as ``name`` for the given spaces, seeded by ``seed``.

    ``env_id``, if given, is kept as ``agent.env_id`` and written into the agent's checkpoints.
    """
    if env_id is not None and not isinstance(env_id, str):
        raise ArgumentTypeError(f"env_id must be a string or None; got {type(env_id).__name__}")
    if name in _REGISTRY:
        agent = _REGISTRY[name].build(observation_space, action_space, seed, params)
        agent.env_id = env_id  # type: ignore[attr-defined]
        return agent
    factory = _outside(name)
    if factory is None:
        raise _unknown(name)
    agent = factory(observation_space, action_space, seed=seed, **params)
    for method in ("act",):
        if not callable(getattr(agent, method, None)):
            raise ArgumentTypeError(
                f"agent {name!r}: the factory returned a {type(agent).__name__} without an act() method"
            )
    return agent


def outside_params(name: str) -> list[str] | None:
    """The keyword parameters a plugin's or an import path's factory takes (None: any, it has ``**params``)."""
    factory = _outside(name)
    if factory is None:
        raise _unknown(name)
    try:
        signature = inspect.signature(factory)
    except (TypeError, ValueError):
        return None
    parameters = list(signature.parameters.values())
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters):
        return None
    positional = [p for p in parameters if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)][:2]
    return sorted(
        p.name for p in parameters if p not in positional and p.name != "seed" and p.kind is not p.VAR_POSITIONAL
    )


def describe(name: str) -> dict[str, Any]:
    """What ``name`` is (its :class:`AgentKind`), its class, and its parameters with their defaults: from its
    declaration (no agent is built, so a deep policy's needs no torch), else from its factory's signature."""
    registered = _REGISTRY.get(name)
    if registered is None or registered.params is None:
        factory = registered.factory if registered is not None else _outside(name)
        if factory is None:
            raise _unknown(name)
        return {"kind": kind(name), "class": getattr(factory, "__qualname__", type(factory).__name__),
                "params": _signature_defaults(factory)}  # fmt: skip
    params = registered.params.defaults()
    if registered.kind is AgentKind.DEEP:
        params["net_arch"] = list(params["net_arch"])
        params["activation"] = "relu" if name == "dqn" else "tanh"
    return {
        "kind": registered.kind,
        "class": registered.cls,
        "params": params,
        "help": registered.params.help(),
        "needs": list(registered.needs),
    }


def _signature_defaults(factory: Callable[..., Any]) -> dict[str, Any]:
    try:
        signature = inspect.signature(factory).parameters
    except (TypeError, ValueError):
        return {}
    defaults = {k: p.default for k, p in signature.items() if p.default is not inspect.Parameter.empty}
    defaults.pop("seed", None)
    return defaults


def load(source: str | os.PathLike[str] | bytes, *, name: str | None = None) -> Agent:
    """Read an agent saved with ``agent.save(path)``, from the path or the file's bytes: same parameters,
    tables, counters and RNG state. ``name`` is what errors call the file (default: the path)."""
    return restore_agent(source, make, name=name)  # an unregistered name fails in make(), with the close names


def transfer(source: Agent, *, seed: int | None = None, keep_exploration: bool = True) -> Agent:
    """Direct transfer (Eq 32): a new agent of ``source``'s kind and parameters that starts from its tables.

    The state and action spaces must be the same in both tasks (the tank arena's paper observation is, for
    any formation). Copied: the source Q-table, the sub-task tables and the reward standardizer (MADM
    agents); with ``keep_exploration`` also the exploration strategy's state (AE's counts and epsilons,
    schedules), else it starts afresh as in a new task. Never copied: the random stream (seeded by
    ``seed``) and a SARSA action pending from the source task.
    """
    if not isinstance(source, TabularAgent | MADMAgent):
        raise ArgumentTypeError(f"transfer copies tabular agents' tables; got {type(source).__name__}")
    target = make(source.name, source.observation_space, source.action_space, seed=seed, **source._params())
    arrays = source._arrays()
    if not keep_exploration:
        fresh = target._arrays()  # type: ignore[attr-defined]
        arrays = {k: (fresh[k] if k.startswith("strategy__") else v) for k, v in arrays.items()}
    arrays["pending"] = np.array([-1, -1], dtype=np.int64)
    target._restore(arrays)  # type: ignore[attr-defined]
    target.env_id = getattr(source, "env_id", None)  # type: ignore[attr-defined]
    return target


def _preset(cls: type[TabularAgent | MADMAgent], strategy: str) -> Factory:
    def factory(name: str, observation_space: Any, action_space: Any, *, seed: int | None, params: Declared) -> Agent:
        return cls(name, observation_space, action_space, seed=seed, strategy=strategy, params=params)

    factory.__qualname__ = cls.__name__
    return factory


def _bot(cls: type[ScriptedBot]) -> Factory:
    def factory(name: str, observation_space: Any, action_space: Any, *, seed: int | None, params: Declared) -> Agent:
        return cls(name, observation_space, action_space, seed=seed, params=params)

    factory.__qualname__ = cls.__qualname__
    return factory


def _deep(name: str, observation_space: Any, action_space: Any, *, seed: int | None, params: Any) -> Agent:
    return DeepAgent(name, observation_space, action_space, seed=seed, params=params)


_PAPER = (ObsType.PAPER, ActionType.PAPER)  # a tabular learner sees the paper's Discrete states, plays its 4 actions
register("ae-madm", _preset(MADMAgent, "ae"), params=AGENT_PARAMS["ae-madm"], needs=_PAPER)
register("ae", _preset(TabularAgent, "ae"), params=AGENT_PARAMS["ae"], needs=_PAPER)
register("madm", _preset(MADMAgent, "epsilon-greedy"), params=AGENT_PARAMS["madm"], needs=_PAPER)
for _strategy in ONE_TABLE_STRATEGIES:
    register(_strategy, _preset(TabularAgent, _strategy), params=AGENT_PARAMS[_strategy], needs=_PAPER)
for _name, _cls in BOTS.items():
    register(_name, _bot(_cls), params=NoParams, kind=AgentKind.SCRIPTED)
_deep.__qualname__ = "DeepAgent"
for _algorithm in ALGORITHMS:
    register(_algorithm, _deep, params=AGENT_PARAMS[_algorithm], kind=AgentKind.DEEP)
