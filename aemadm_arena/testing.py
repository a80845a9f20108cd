"""Checks for agents written outside this package, in the spirit of PettingZoo's ``api_test``.

```python
from aemadm_arena.testing import check_agent

check_agent("my_package.agents:MyAgent")          # an import path, a plugin's name or a registry name
check_agent("epsilon-greedy:epsilon=0.1")          # any entrant spec a tournament takes, parameters too
check_agent("runs/ae.npz")                         # a checkpoint (it plays with the spaces it was made for)
check_agent(MyAgent, obs_type="vector", action_type="full", params={"depth": 3})
```

From the command line: ``aemadm-arena check SPEC [--obs-type T] [--action-type T]``.

:func:`check_agent` builds the agent for the tank arena's spaces, plays short rounds against
``sitting-duck`` and checks what a tournament relies on:

* it is built by ``factory(observation_space, action_space, *, seed=..., **params)`` and has ``act``;
* every action is in the action space and, with ``full`` actions, allowed by the action mask;
* ``learn`` (if it has one) takes every transition;
* the same seed gives the same actions over whole rounds;
* a checkpoint (if it has ``save``) loads back (``type(agent).load(path)`` if the class has one, else
  :func:`aemadm_arena.agents.load`) and then acts as the saved agent does.

It returns the names of the checks that passed and raises :class:`AgentCheckError` listing every one
that failed, each in one line.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena.envs import tank_arena_v0
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.tournament.entrants import Entrant, EntrantError, parse_spec
from aemadm_arena.tournament.match import _Watched, play_rounds

__all__ = ["AgentCheckError", "check_agent"]


class AgentCheckError(AssertionError):
    """What an agent breaks: one line per failed check."""


class _Recorder:
    """Passes calls through to the agent and keeps every observation and action."""

    def __init__(self, agent: Any) -> None:
        self.agent, self.seen = agent, []  # type: ignore[var-annotated]

    def act(self, observation: Any, action_mask: Any = None) -> Any:
        action = self.agent.act(observation)
        self.seen.append((observation, action))
        return action

    def learn(self, *transition: Any) -> None:
        self.agent.learn(*transition)


def _entrant(spec: str, params: Mapping[str, Any]) -> Entrant:
    """The entrant of ``spec`` (what a tournament's ``--entrants`` takes), with ``params`` added to its own."""
    entrant = parse_spec(spec)
    clash = sorted(set(params) & {k for k, _ in entrant.params})
    if clash:
        raise ArgumentValueError(f"params: {clash[0]!r} is set in the spec {spec!r} too; give it once")
    if params and entrant.checkpoint is not None:
        raise ArgumentValueError(f"params: a checkpoint ({spec!r}) takes no parameters")
    merged = tuple(sorted({**dict(entrant.params), **params}.items()))
    return replace(entrant, params=merged)


def _builder(agent: Entrant | Callable[..., Any], params: Mapping[str, Any]) -> Callable[[Any, Any, int], Any]:
    if isinstance(agent, Entrant):
        return lambda obs, act, seed: agent.build(obs, act, seed=seed)
    if not callable(agent):
        raise ArgumentTypeError(
            f"agent must be a name, an import path or a callable factory; got {type(agent).__name__}"
        )
    return lambda obs, act, seed: agent(obs, act, seed=seed, **params)


def _play(env: Any, blue: Any, rounds: int, seed: int) -> _Recorder:
    recorder = _Recorder(blue)
    policies: dict[str, Any] = {"blue_0": _Watched(recorder, "checked agent", "blue_0", env.action_space("blue_0"))}
    for other in env.possible_agents[1:]:  # everyone else sits still
        policies[other] = agents.make("sitting-duck", env.observation_space(other), env.action_space(other), seed=seed)
    learning = {a: a == "blue_0" and callable(getattr(blue, "learn", None)) for a in policies}
    play_rounds(env, policies, learning, dict.fromkeys(policies, "checked"), rounds=rounds, env_seed=seed)
    return recorder


def _reload(agent: Any, folder: str) -> Any:
    path = Path(folder) / "agent.npz"
    agent.save(path)
    loader = getattr(type(agent), "load", None)
    return loader(path) if callable(loader) else agents.load(path)


def check_agent(
    agent: str | Callable[..., Any],
    *,
    obs_type: str | None = None,
    action_type: str | None = None,
    team_sizes: tuple[int, int] = (1, 1),
    params: Mapping[str, Any] | None = None,
    rounds: int = 2,
    max_cycles: int = 300,
    seed: int = 0,
) -> list[str]:
    """Check ``agent`` (an entrant spec: a name with ``:key=value`` parameters, an import path, a plugin's name
    or a checkpoint; or a factory) in the arena; the checks passed, or AgentCheckError.

    ``obs_type`` and ``action_type`` default to the types the agent needs (a checkpoint's own, a tabular
    learner's ``paper``), else ``paper``."""
    if isinstance(agent, str):
        entrant = _entrant(agent, dict(params or {}))
        build = _builder(entrant, {})
        needed_obs, needed_act = entrant.needs()
        obs_type, action_type = obs_type or needed_obs, action_type or needed_act
    else:
        build = _builder(agent, dict(params or {}))
    obs_type, action_type = obs_type or "paper", action_type or "paper"
    env = tank_arena_v0.parallel_env(
        team_sizes=team_sizes, obs_type=obs_type, action_type=action_type, max_cycles=max_cycles
    )
    obs_space, act_space = env.observation_space("blue_0"), env.action_space("blue_0")
    passed: list[str] = []
    try:
        first = build(obs_space, act_space, seed)
    except Exception as exc:
        raise AgentCheckError(f"build: the factory raised {type(exc).__name__}: {exc}") from None
    if not callable(getattr(first, "act", None)):
        raise AgentCheckError(f"build: the factory returned a {type(first).__name__} without an act() method")
    passed.append("build")
    failures: list[str] = []
    try:
        played = _play(env, first, rounds, seed)
        learns = callable(getattr(first, "learn", None))
        passed += ["actions in the action space and mask", "learn" if learns else "learn: none (a frozen agent)"]
    except EntrantError as exc:
        raise AgentCheckError("play: " + str(exc).replace("entrant 'checked agent' ", "")) from None
    again = _play(env, build(obs_space, act_space, seed), rounds, seed)
    same = len(again.seen) == len(played.seen) and all(
        _equal(a, b) for (_, a), (_, b) in zip(again.seen, played.seen, strict=True)
    )
    (passed if same else failures).append("determinism" if same else "determinism: the same seed gave other actions")
    if callable(getattr(first, "save", None)):
        failures += _check_reload(first, [obs for obs, _ in played.seen[:200]], passed)
    env.close()
    if failures:
        raise AgentCheckError("; ".join(failures))
    return passed


def _check_reload(agent: Any, observations: list[Any], passed: list[str]) -> list[str]:
    try:
        with tempfile.TemporaryDirectory() as folder:
            loaded = _reload(agent, folder)
    except Exception as exc:
        return [f"save/load: {type(exc).__name__}: {exc}"]
    if all(_equal(agent.act(obs), loaded.act(obs)) for obs in observations):
        passed.append("save/load")
        return []
    return ["save/load: the loaded agent acts differently from the saved one"]


def _equal(a: Any, b: Any) -> bool:
    return bool(np.array_equal(np.asarray(a), np.asarray(b)))
