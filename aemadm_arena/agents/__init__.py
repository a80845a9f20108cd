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
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib.metadata import EntryPoint, entry_points
from typing import Any

import numpy as np
from gymnasium import spaces

from aemadm_arena.agents.base import Agent, TabularBase, restore_agent, space_from_json
from aemadm_arena.agents.deep import ALGORITHMS, DeepAgent, import_sb3
from aemadm_arena.agents.params import AGENT_PARAMS, Declared, NoParams
from aemadm_arena.agents.scripted import BOTS, ScriptedBot
from aemadm_arena.agents.tabular import MADMAgent, TabularAgent
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = [
    "Agent",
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
    "transfer",
]

Factory = Callable[..., Agent]
_REGISTRY: dict[str, Factory] = {}


@dataclass(frozen=True)
class _Declaration:
    kind: str  # "learner", "scripted bot", "deep policy (frozen)"
    cls: str
    params: type[Declared]
    needs: tuple[str | None, str | None]  # the (obs_type, action_type) it plays in the arena; None: any


_DECLARED: dict[str, _Declaration] = {}


def register(
    name: str,
    factory: Factory,
    *,
    overwrite: bool = False,
    params: type[Declared] | None = None,
    kind: str = "learner",
    needs: tuple[str | None, str | None] = (None, None),
) -> None:
    """Make ``factory(name, observation_space, action_space, *, seed, **params)`` available as ``name``.

    ``params`` declares what it takes (a frozen dataclass on :class:`~aemadm_arena.agents.params.Declared`,
    fields with defaults and help); without it the parameters are found by building one. ``kind`` and
    ``needs`` (the arena's observation and action types it plays with, ``None`` for any) go with it."""
    if not isinstance(name, str) or not name:
        raise ArgumentValueError(f"name must be a non-empty string; got {name!r}")
    if name in _REGISTRY and not overwrite:
        raise ArgumentValueError(f"an agent named {name!r} is already registered (pass overwrite=True to replace it)")
    if params is not None and not (isinstance(params, type) and issubclass(params, Declared)):
        raise ArgumentTypeError(f"params must be a dataclass on aemadm_arena.agents.params.Declared; got {params!r}")
    _REGISTRY[name] = factory
    _DECLARED.pop(name, None)
    if params is not None:
        cls = getattr(factory, "__qualname__", type(factory).__name__)
        _DECLARED[name] = _Declaration(kind, cls, params, needs)


def parameters(name: str) -> type[Declared] | None:
    """The parameters ``name`` declares (a frozen dataclass: defaults, types, help), or None where it declares
    none (an import path, a plugin, or an agent registered without ``params``)."""
    declaration = _DECLARED.get(name)
    return None if declaration is None else declaration.params


def kind(name: str) -> str:
    """What ``name`` is: ``learner``, ``scripted bot``, ``deep policy (frozen)``, ``plugin`` or ``import path``."""
    declaration = _DECLARED.get(name)
    return declaration.kind if declaration is not None else str(describe(name)["kind"])


def needs(name: str) -> tuple[str | None, str | None]:
    """The arena's ``(obs_type, action_type)`` that ``name`` plays with (``None``: whatever the arena has)."""
    declaration = _DECLARED.get(name)
    return (None, None) if declaration is None else declaration.needs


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
        agent = _REGISTRY[name](name, observation_space, action_space, seed=seed, **params)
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
    """What ``name`` is (``learner``, ``scripted bot`` or ``deep policy``) and its parameters with their defaults.

    Learned from an agent built for the tank arena's paper spaces (``Discrete(320)`` states, 4 actions);
    a deep policy's from its signature (no network is built, so this needs no torch).
    """
    if name not in _REGISTRY:
        factory = _outside(name)
        if factory is None:
            raise _unknown(name)
        kind = "plugin" if name in _plugins() else "import path"
        defaults = {}
        try:
            signature = inspect.signature(factory).parameters
            defaults = {k: p.default for k, p in signature.items() if p.default is not inspect.Parameter.empty}
        except (TypeError, ValueError):
            pass
        defaults.pop("seed", None)
        return {"kind": kind, "class": getattr(factory, "__qualname__", type(factory).__name__), "params": defaults}
    declaration = _DECLARED.get(name)
    if declaration is not None:
        params = declaration.params.defaults()
        if declaration.kind.startswith("deep"):
            params["net_arch"] = list(params["net_arch"])
            params["activation"] = "relu" if name == "dqn" else "tanh"
        return {
            "kind": declaration.kind,
            "class": declaration.cls,
            "params": params,
            "help": declaration.params.help(),
            "needs": list(declaration.needs),
        }
    probe = make(name, spaces.Discrete(320), spaces.Discrete(4), seed=0)
    if isinstance(probe, TabularBase):
        return {"kind": "learner", "class": type(probe).__name__, "params": probe._params()}
    return {"kind": "scripted bot", "class": type(probe).__name__, "params": {}}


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


def _preset(cls: Callable[..., Agent], strategy: str, **defaults: Any) -> Factory:
    def factory(
        name: str, observation_space: Any, action_space: Any, *, seed: int | None = None, **params: Any
    ) -> Agent:
        return cls(name, observation_space, action_space, seed=seed, strategy=strategy, **{**defaults, **params})

    factory.__qualname__ = cls.__name__
    return factory


def _deep(name: str, observation_space: Any, action_space: Any, *, seed: int | None = None, **params: Any) -> Agent:
    return DeepAgent(name, observation_space, action_space, seed=seed, **params)


_PAPER = ("paper", "paper")  # a tabular learner sees the paper's Discrete states and plays its 4 actions
register("ae-madm", _preset(MADMAgent, "ae"), params=AGENT_PARAMS["ae-madm"], needs=_PAPER)
register("ae", _preset(TabularAgent, "ae"), params=AGENT_PARAMS["ae"], needs=_PAPER)
register("madm", _preset(MADMAgent, "epsilon-greedy"), params=AGENT_PARAMS["madm"], needs=_PAPER)
for _strategy in ("epsilon-greedy", "epsilon-decreasing", "softmax", "softmax-sa", "vdbe", "ucb"):
    register(_strategy, _preset(TabularAgent, _strategy), params=AGENT_PARAMS[_strategy], needs=_PAPER)
for _bot, _cls in BOTS.items():
    register(_bot, _cls, params=NoParams, kind="scripted bot")
_deep.__qualname__ = "DeepAgent"
for _algorithm in ALGORITHMS:
    register(_algorithm, _deep, params=AGENT_PARAMS[_algorithm], kind="deep policy (frozen)")
