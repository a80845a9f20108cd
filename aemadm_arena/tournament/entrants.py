"""Entrants: who plays, from a spec string, a TOML file or a checkpoint, and how each robot's agent is built.

A spec is one of

* a registry name: ``ae-madm``;
* a name with parameters: ``epsilon-greedy:epsilon=0.1:alpha=0.2`` (values parsed as int, float, bool
  (``true``/``false``) or else string); the parameter ``learn=false`` freezes the entrant;
* a checkpoint written by ``agent.save``: ``runs/ae-madm.npz`` (``runs/ae-madm.npz:learn=false`` freezes it);
* an agent from outside the package: an import path ``my_package.agents:MyAgent`` (parameters follow as
  above: ``my_package.agents:MyAgent:depth=3``) or a plugin's name (entry-point group
  ``aemadm_arena.agents``); see :mod:`aemadm_arena.agents`. The module must import in every worker (installed,
  or on ``PYTHONPATH``); the store records the path and parameters, not the code.

Deep policies (``ppo``, ``dqn``, ``maskable-ppo`` and their checkpoints) are always frozen (``learn=false``).

A TOML file (``--entrants-file``) names its entrants::

    [ae-madm-fast]
    agent = "ae-madm"
    alpha = 0.3

    [trained]
    checkpoint = "runs/ae-madm.npz"
    learn = false

An entrant's label is its spec text or its TOML table name; labels must be unique. Every robot an entrant
drives gets its own agent, built from the entrant's initial state (the registry defaults with its
parameters, or the checkpoint's tables and counters); copies never share a table, and each copy's
random stream is seeded from the match seed, so a checkpoint's own stream is replaced.
"""

from __future__ import annotations

import difflib
import hashlib
import io
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import tomllib

import aemadm_arena.agents as agents
from aemadm_arena.checkpoint import CheckpointError, load_checkpoint
from aemadm_arena.errors import ArenaError, ArgumentValueError, PlayError
from aemadm_arena.tournament.records import EntrantRecord

__all__ = [
    "ARENA_ENV_IDS",
    "REFERENCE_POLICIES",
    "Entrant",
    "EntrantError",
    "EntrantPlayError",
    "EntrantRecord",
    "checkpoint_spaces",
    "from_toml",
    "parse_entrants",
    "parse_spec",
    "reference_path",
    "resolve_spec",
]

ARENA_ENV_IDS = (
    "aemadm_arena/tank_arena-v0", "aemadm_arena/TankDuel-v0", "aemadm_arena/tank_arena-v1", "aemadm_arena/TankDuel-v1"
)  # fmt: skip


class EntrantError(ArgumentValueError):
    """An entrant spec or file that cannot be used; the message names the input and what is allowed."""


class EntrantPlayError(EntrantError, PlayError):
    """An entrant failed while it played (it raised, returned an illegal action, or took too long): not a bad
    argument, so the command line shows no usage for it. ``label`` names the entrant (None: a whole match)."""

    def __init__(self, message: str, label: str | None = None) -> None:
        super().__init__(message)
        self.label = label

    def __reduce__(self) -> tuple[Any, ...]:  # a worker process's failure keeps its label on the way back
        return type(self), (str(self), self.label)


@dataclass(frozen=True)
class Entrant:
    """One contestant: a registry agent with parameters, or a checkpoint; ``learn=False`` freezes it."""

    label: str
    agent: str
    params: tuple[tuple[str, Any], ...] = ()
    checkpoint: str | None = None
    learn: bool = True
    checkpoint_bytes: bytes = field(default=b"", repr=False, compare=False)

    @property
    def external(self) -> bool:
        """An agent from outside the package (an import path or a plugin): watched during matches."""
        return self.checkpoint is None and agents.is_outside(self.agent)

    @property
    def checkpoint_sha256(self) -> str | None:
        return hashlib.sha256(self.checkpoint_bytes).hexdigest() if self.checkpoint else None

    @classmethod
    def from_agent(cls, label: str, agent: Any, *, learn: bool = True) -> Entrant:
        """An entrant whose initial state is ``agent``'s current state (its checkpoint, held in memory)."""
        buffer = io.BytesIO()
        agent.save(buffer)
        return cls(label, agent.name, (), f"{agent.name}.npz", learn, buffer.getvalue())

    def describe(self) -> EntrantRecord:
        """What identifies this entrant in a store's configuration (the checkpoint by its content)."""
        return {
            "label": self.label,
            "agent": self.agent,
            "params": dict(self.params),
            "checkpoint_sha256": self.checkpoint_sha256,
            "learn": self.learn,
        }

    def needs(self) -> tuple[str | None, str | None]:
        """The arena's ``(obs_type, action_type)`` this entrant plays with; None where any will do.

        A checkpoint plays with the spaces it was made for; a tabular learner needs ``paper`` observations
        and actions (Discrete states); scripted bots and untrained deep policies take any.
        """
        from gymnasium import spaces

        from aemadm_arena.arena_spec import N_FULL_ACTIONS, N_FULL_ACTIONS_V1

        if self.checkpoint is not None:
            obs, act = checkpoint_spaces(self)
            inner = obs["observation"] if isinstance(obs, spaces.Dict) else obs
            obs_type = "paper" if isinstance(inner, spaces.Discrete) else "vector"
            full = int(getattr(act, "n", 0)) in (N_FULL_ACTIONS, N_FULL_ACTIONS_V1)
            return obs_type, "full" if full else "paper"
        if self.external:
            return None, None
        if agents.parameters(self.agent) is not None:
            return agents.needs(self.agent)
        return ("paper", "paper") if agents.kind(self.agent) == "learner" else (None, None)

    def build(self, observation_space: Any, action_space: Any, *, seed: int) -> Any:
        """A fresh agent for one robot, in this entrant's initial state, its random stream seeded by ``seed``."""
        if self.checkpoint is None:
            return agents.make(self.agent, observation_space, action_space, seed=seed, **dict(self.params))
        agent = agents.load(self.checkpoint_bytes, name=self.checkpoint)
        env_id = getattr(agent, "env_id", None)
        if env_id is not None and env_id not in ARENA_ENV_IDS:
            raise EntrantError(f"entrant {self.label!r}: the checkpoint was made for {env_id!r}, not the tank arena")
        for name, space, given in (
            ("observation_space", agent.observation_space, observation_space),  # type: ignore[attr-defined]
            ("action_space", agent.action_space, action_space),  # type: ignore[attr-defined]
        ):
            if not _fits(given, space):
                made = f" was made for {env_id!r}; its" if env_id is not None else "'s"
                raise EntrantError(
                    f"entrant {self.label!r}: the checkpoint{made} {name} is {describe_space(space)}, "
                    f"the arena's {describe_space(given)}"
                )
        agent.reseed(seed)
        return agent


def check_builds(entrant: Entrant, spaces: tuple[Any, Any], doing: str = "be built") -> None:
    """Build ``entrant`` once for ``spaces`` (observation, action: a robot's in the arena it plays), so that a
    checkpoint made for other spaces (or an outside factory that fails) is refused up front, in one line
    naming the entrant, not in a worker."""
    try:
        entrant.build(*spaces, seed=0)
    except EntrantError as exc:  # say where it was to play
        raise EntrantError(f"{exc}; so it cannot {doing}") from None
    except ArenaError:
        raise
    except Exception as exc:  # an outside agent's factory: say whose, in one line
        raise EntrantError(f"entrant {entrant.label!r} cannot {doing}: {type(exc).__name__}: {exc}") from None


def describe_space(space: Any) -> str:
    """A space on one line, short enough for an error message: a Box by its shape and dtype (its bounds
    would take lines), a Dict by its parts, anything else as gymnasium writes it."""
    from gymnasium import spaces

    if isinstance(space, spaces.Box):
        return f"Box(shape={space.shape}, dtype={space.dtype})"
    if isinstance(space, spaces.Dict):
        return "Dict(" + ", ".join(f"{key}: {describe_space(part)}" for key, part in space.spaces.items()) + ")"
    return " ".join(str(space).split())


def _fits(arena: Any, policy: Any) -> bool:
    """Whether everything the arena's space holds is in the policy's: the same space, or Boxes of one shape
    and dtype whose bounds contain the arena's (the vector observation's energy bound grows with
    ``max_cycles``: a policy trained in longer rounds reads shorter ones), or Dicts whose parts fit."""
    from gymnasium import spaces

    if arena == policy:
        return True
    if isinstance(arena, spaces.Box) and isinstance(policy, spaces.Box):
        return (
            arena.shape == policy.shape
            and arena.dtype == policy.dtype
            and bool((arena.low >= policy.low).all() and (arena.high <= policy.high).all())
        )
    if isinstance(arena, spaces.Dict) and isinstance(policy, spaces.Dict):
        return arena.keys() == policy.keys() and all(_fits(arena[k], policy[k]) for k in arena.spaces)
    return False


def checkpoint_spaces(entrant: Entrant) -> tuple[Any, Any]:
    """The observation and action spaces a checkpoint entrant was made for."""
    _, meta = load_checkpoint(entrant.checkpoint_bytes, kind="agent", name=entrant.checkpoint)
    try:
        return agents.space_from_json(meta["observation_space"]), agents.space_from_json(meta["action_space"])
    except (KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(f"{entrant.checkpoint}: its observation or action space is malformed ({exc})") from None


def _value(text: str) -> Any:
    lowered = text.lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _check_name(name: str, spec: str) -> None:
    if agents.import_path(name):
        try:
            agents.describe(name)  # imports it: a path that does not import fails here, not in a worker
        except ValueError as exc:
            raise EntrantError(f"entrant {spec!r}: {exc}") from None
        return
    if name not in agents.names():
        close = difflib.get_close_matches(name, agents.names(), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise EntrantError(
            f"entrant {spec!r}: unknown agent {name!r}{hint} (known: {', '.join(agents.names())}; "
            "or an import path package.module:Name)"
        )


def _learn(params: dict[str, Any], agent: str, spec: str) -> bool:
    """``learn`` from the parameters: true by default, false (and only false) for what never learns in a match:
    the frozen deep policies and the scripted bots."""
    kind = agents.kind(agent) if agent in agents.names() else None
    never = kind in (agents.AgentKind.DEEP, agents.AgentKind.SCRIPTED)
    learn = params.pop("learn", not never)
    if not isinstance(learn, bool):
        raise EntrantError(f"entrant {spec!r}: learn must be true or false; got {learn!r}")
    if learn and never:
        what = "policies are frozen during matches" if kind is agents.AgentKind.DEEP else "is a scripted bot"
        raise EntrantError(f"entrant {spec!r}: {agent} {what}; learn=true is not possible")
    return learn


def _entrant(label: str, agent: str | None, params: dict[str, Any], checkpoint: str | None, spec: str) -> Entrant:
    if checkpoint is not None:
        if set(params) - {"learn"}:
            raise EntrantError(f"entrant {spec!r}: a checkpoint takes no parameters but learn; got {sorted(params)}")
        path = Path(checkpoint)
        if not path.is_file():
            raise EntrantError(f"entrant {spec!r}: checkpoint file {checkpoint!r} does not exist")
        try:
            _, meta = load_checkpoint(path, kind="agent")
        except (CheckpointError, OSError) as exc:
            raise EntrantError(f"entrant {spec!r}: {exc}") from None
        name = str(meta.get("agent"))
        return Entrant(label, name, (), str(path), _learn(params, name, spec), path.read_bytes())
    if agent is None:
        raise EntrantError(f"entrant {spec!r}: give an agent name or a checkpoint")
    _check_name(agent, spec)
    learn = _learn(params, agent, spec)
    if agents.is_outside(agent):
        return _outside_entrant(label, agent, params, learn, spec)
    declared = agents.parameters(agent)
    if declared is not None:  # names and values checked by the declaration now, not in a worker
        try:
            declared.parse(params, owner=repr(agent))
        except (TypeError, ValueError) as exc:
            raise EntrantError(f"entrant {spec!r}: {exc}") from None
    return Entrant(label, agent, tuple(sorted(params.items())), None, learn)


def _outside_entrant(label: str, agent: str, params: dict[str, Any], learn: bool, spec: str) -> Entrant:
    """An import path or plugin: its parameters checked against its factory's signature; its values are
    checked when it is built for the arena's spaces, before the store is touched."""
    try:
        accepted = agents.outside_params(agent)
    except ValueError as exc:
        raise EntrantError(f"entrant {spec!r}: {exc}") from None
    unknown = sorted(set(params) - set(accepted)) if accepted is not None else []
    if unknown:
        raise EntrantError(
            f"entrant {spec!r}: {agent!r} takes no parameter {', '.join(repr(u) for u in unknown)} "
            f"(it takes: {', '.join(accepted or []) or 'none'})"
        )
    return Entrant(label, agent, tuple(sorted(params.items())), None, learn)


def split_spec(text: str, owner: str, what: str = "parameters") -> tuple[str, dict[str, Any]]:
    """``"head:key=value:..."`` -> ``(head, {key: value})``, values read as int, float, bool or else text;
    ``owner`` and ``what`` name the input in the error (``entrant 'x': parameters are written key=value``)."""
    head, *parts = text.split(":")
    params: dict[str, Any] = {}
    for part in parts:
        key, sep, value = part.partition("=")
        if not sep or not key:
            raise EntrantError(f"{owner}: {what} are written key=value; got {part!r}")
        params[key] = _value(value)
    return head, params


#: the frozen reference policies shipped in ``aemadm_arena/evaluation/data`` (name -> how they were trained)
REFERENCE_POLICIES = {
    "ae-madm": "ae-madm (registry defaults) trained 300 rounds against tracker, seed 0",
    "epsilon-greedy": "epsilon-greedy (registry defaults) trained 300 rounds against tracker, seed 0",
}
REFERENCE_PREFIX = "reference:"


def reference_path(name: str) -> Path:
    """The file of a shipped reference policy (``evaluation/data/reference-NAME.npz`` inside the package)."""
    if name not in REFERENCE_POLICIES:
        raise ArgumentValueError(f"unknown reference policy {name!r} (known: {', '.join(REFERENCE_POLICIES)})")
    return Path(str(resources.files("aemadm_arena") / "evaluation" / "data" / f"reference-{name}.npz"))


def resolve_spec(spec: str) -> Entrant:
    """:func:`parse_spec`, and ``reference:NAME``: a shipped reference policy, frozen (labelled so)."""
    if spec.startswith(REFERENCE_PREFIX):
        name = spec[len(REFERENCE_PREFIX) :]
        path = reference_path(name)
        if not path.is_file():
            raise ArgumentValueError(
                f"reference policy {name!r} is missing ({path}); make it with python -m aemadm_arena.evaluation.make"
            )
        return replace(parse_spec(f"{path}:learn=false"), label=spec)
    return parse_spec(spec)


def parse_spec(spec: str) -> Entrant:
    """One entrant from its spec text (a registry name with ``:key=value`` parameters, or a checkpoint)."""
    if not isinstance(spec, str) or not spec.strip():
        raise EntrantError(f"an entrant spec must be a non-empty string; got {spec!r}")
    text = spec.strip()
    first, _, rest = text.partition(":")
    attribute, _, rest = rest.partition(":")
    if attribute and "=" not in attribute and agents.import_path(f"{first}:{attribute}"):
        _, params = split_spec(f"x:{rest}" if rest else "x", f"entrant {spec!r}")
        return _entrant(text, f"{first}:{attribute}", params, None, spec)
    head, params = split_spec(text, f"entrant {spec!r}")
    is_file = head.endswith(".npz") or "/" in head
    return _entrant(spec.strip(), None if is_file else head, params, head if is_file else None, spec)


def from_toml(path: str | Path) -> list[Entrant]:
    """The named entrants of a TOML file: one table each, with ``agent`` or ``checkpoint`` and parameters."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except OSError as exc:
        raise EntrantError(f"--entrants-file {str(path)!r}: cannot be read ({exc.strerror or exc})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise EntrantError(f"--entrants-file {str(path)!r}: not valid TOML ({exc})") from None
    except RecursionError:
        raise EntrantError(f"--entrants-file {str(path)!r}: nested too deeply to be an entrants file") from None
    entrants = []
    for label, table in data.items():
        if not isinstance(table, dict):
            raise EntrantError(f"--entrants-file {str(path)!r}: [{label}] must be a table of agent and parameters")
        params = dict(table)
        agent, checkpoint = params.pop("agent", None), params.pop("checkpoint", None)
        where = f"--entrants-file {str(path)!r}: [{label}]"
        for key, value in (("agent", agent), ("checkpoint", checkpoint)):
            if value is not None and not isinstance(value, str):
                raise EntrantError(f"{where} {key} must be a string (a registry name or a file); got {value!r}")
        if agent is not None and checkpoint is not None:
            raise EntrantError(f"{where} gives both agent and checkpoint; a checkpoint knows its agent: give one")
        if checkpoint is not None:
            checkpoint = str((path.parent / checkpoint) if not Path(checkpoint).is_absolute() else checkpoint)
        entrants.append(_entrant(label, agent, params, checkpoint, f"{path}[{label}]"))
    if not entrants:
        raise EntrantError(f"--entrants-file {str(path)!r}: holds no entrants")
    return entrants


def parse_entrants(specs: Sequence[str] | str | None, file: str | Path | None = None) -> list[Entrant]:
    """Entrants from comma-separated specs and/or a TOML file, in that order; labels must be unique."""
    texts = specs.split(",") if isinstance(specs, str) else list(specs or [])
    entrants = [parse_spec(text) for text in texts if text.strip()]
    if file is not None:
        entrants += from_toml(file)
    unique_labels(entrants)
    return entrants


def unique_labels(entrants: Sequence[Entrant]) -> None:
    """Raise if two entrants share a label."""
    seen: set[str] = set()
    for entrant in entrants:
        if entrant.label in seen:
            raise EntrantError(f"entrant label {entrant.label!r} is used twice; labels must be unique")
        seen.add(entrant.label)
