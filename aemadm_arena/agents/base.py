"""The agent interface every entrant meets, and the plumbing shared by the tabular learners."""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any, BinaryIO, ClassVar, Literal, Protocol, TypedDict, runtime_checkable

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._validate import real
from aemadm_arena.checkpoint import MAX_ARRAY_BYTES, CheckpointError, load_checkpoint, save_checkpoint
from aemadm_arena.declared import Declared, NoParams
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.seeding import np_random

__all__ = ["Agent", "Seeded", "TabularBase", "restore_agent", "save_agent", "space_from_json", "space_to_json"]


@runtime_checkable
class Agent(Protocol):
    """What a tournament, a reproduction or a third-party loop needs from a policy.

    ``act`` returns a valid action of the agent's action space; ``learn`` takes one transition (a no-op
    for agents that do not learn); ``save`` writes a checkpoint that :func:`aemadm_arena.agents.load`
    reads back; ``reseed`` restarts the agent's random stream (the package's agents; an outside entrant
    needs only ``act``, and ``learn`` if it learns).
    """

    name: str

    def act(self, observation: Any, action_mask: ArrayLike | None = None) -> Any: ...

    def learn(
        self,
        observation: Any,
        action: Any,
        reward: float,
        next_observation: Any,
        terminated: bool,
        info: dict[str, Any] | None = None,
    ) -> None: ...

    def save(self, path: str | os.PathLike[str] | BinaryIO) -> None: ...

    def reseed(self, seed: int | None) -> None: ...


class Seeded:
    """What every registry agent is made of: its name, its spaces, its declared parameters and one
    ``numpy.random.Generator``, seeded by the caller.

    The one constructor: ``params`` (a declared instance, a mapping the declaration parses, or None for the
    defaults) becomes ``settings``; then a subclass checks the spaces and reads what it needs of them in
    ``_take_spaces``, and builds the rest of its state from ``settings`` in ``_start``, after the seed.
    """

    Params: ClassVar[type[Declared]] = NoParams
    name: str
    seed: int | None
    rng: np.random.Generator

    def __init__(
        self,
        name: str,
        observation_space: spaces.Space[Any],
        action_space: spaces.Space[Any],
        *,
        seed: int | None = None,
        params: Declared | Mapping[str, Any] | None = None,
    ) -> None:
        self.name = name
        self.observation_space = observation_space
        self.action_space = action_space
        self.settings: Any = self._declaration().of(params, owner=repr(name))
        self._take_spaces()
        self.reseed(seed)
        self._start()

    def _declaration(self) -> type[Declared]:
        """The declaration ``params`` is parsed by."""
        return self.Params

    def _take_spaces(self) -> None:
        """Check ``observation_space`` and ``action_space`` (a clear error for one the agent cannot use) and
        keep what the agent reads of them."""

    def _start(self) -> None:
        """Build the agent's state from ``settings``."""

    def _params(self) -> dict[str, Any]:
        """The checkpoint's parameters: the declared instance's record."""
        return self.settings.record()

    def reseed(self, seed: int | None) -> None:
        """Restart the agent's random stream from ``seed`` (an int >= 0, or None for fresh entropy); what it
        has learnt stays. A tournament does this to every copy of a checkpoint it builds, one seed per robot."""
        self.rng = np_random(seed)
        self.seed = seed


def _bound(x: float) -> float | str:
    """A Box bound for strict JSON: infinities as the strings 'inf' / '-inf' (``float()`` reads them)."""
    return x if np.isfinite(x) else ("inf" if x > 0 else "-inf")


class DiscreteJSON(TypedDict):
    type: Literal["Discrete"]
    n: int
    start: int


class BoxJSON(TypedDict):
    type: Literal["Box"]
    shape: list[int]
    dtype: str  # numpy's dtype.str, such as "<f4"
    low: list[float | str]  # flattened; infinities as "inf" / "-inf"
    high: list[float | str]


class DictJSON(TypedDict):
    type: Literal["Dict"]
    spaces: dict[str, SpaceJSON]


#: a space in a checkpoint's metadata (:func:`space_to_json`)
SpaceJSON = DiscreteJSON | BoxJSON | DictJSON


def space_to_json(space: spaces.Space[Any]) -> SpaceJSON:
    """A JSON description of a Discrete, Box or Dict space (checkpoints never pickle spaces)."""
    if isinstance(space, spaces.Discrete):
        return DiscreteJSON(type="Discrete", n=int(space.n), start=int(space.start))
    if isinstance(space, spaces.Box):
        low, high = ([_bound(x) for x in bound.ravel().tolist()] for bound in (space.low, space.high))
        return BoxJSON(type="Box", shape=list(space.shape), dtype=np.dtype(space.dtype).str, low=low, high=high)
    if isinstance(space, spaces.Dict):
        return DictJSON(type="Dict", spaces={k: space_to_json(v) for k, v in space.spaces.items()})
    raise ArgumentTypeError(f"cannot describe {space!r}; Discrete, Box and Dict spaces are supported")


def space_from_json(data: Any) -> spaces.Space[Any]:
    """The space :func:`space_to_json` described (a :data:`SpaceJSON` read from a file: anything else is
    refused)."""
    if not isinstance(data, dict):
        raise ArgumentValueError(f"a space is described by a JSON object; got {type(data).__name__}")
    kind = data.get("type")
    if kind == "Discrete":
        return spaces.Discrete(data["n"], start=data["start"])
    if kind == "Box":
        shape, dtype = tuple(data["shape"]), np.dtype(data["dtype"])
        low = np.array([float(x) for x in data["low"]], dtype=dtype).reshape(shape)
        high = np.array([float(x) for x in data["high"]], dtype=dtype).reshape(shape)
        return spaces.Box(low, high, shape, dtype)
    if kind == "Dict":
        return spaces.Dict({k: space_from_json(v) for k, v in data["spaces"].items()})
    raise ArgumentValueError(f"unknown space type {kind!r}")


def _is_masked(space: Any) -> bool:
    return isinstance(space, spaces.Dict) and set(space.spaces) == {"observation", "action_mask"}


def unmasked(space: spaces.Space[Any]) -> spaces.Space[Any]:
    """A masked observation space's ``"observation"`` part (PettingZoo's dict), else the space itself."""
    return space["observation"] if isinstance(space, spaces.Dict) and _is_masked(space) else space


def _discrete(space: Any, name: str) -> spaces.Discrete:
    if not isinstance(space, spaces.Discrete):
        raise ArgumentTypeError(f"tabular agents need a gymnasium.spaces.Discrete {name}; got {space!r}")
    return space


class TabularBase(Seeded):
    """Discrete spaces, the Generator, index checks and checkpoint plumbing.

    Subclasses define ``_arrays()``/``_restore(arrays)`` for their learnable state (``_params()``, the
    checkpoint's parameters, is the declared instance's record unless a subclass adds to it).
    """

    action_space: spaces.Discrete

    def _take_spaces(self) -> None:
        self.masked = _is_masked(self.observation_space)  # PettingZoo's {"observation", "action_mask"} dict
        self.states = _discrete(unmasked(self.observation_space), "observation_space")
        self.action_space = _discrete(self.action_space, "action_space")
        self.n_states = int(self.states.n)
        self.n_actions = int(self.action_space.n)

    def _state(self, observation: Any, name: str = "observation") -> int:
        """Row index of a Discrete observation (or of a masked dict's ``"observation"``), or a clear error."""
        if self.masked:
            if not isinstance(observation, Mapping) or "observation" not in observation:
                raise ArgumentTypeError(
                    f"{name} must be a dict with 'observation' and 'action_mask'; got {observation!r}"
                )
            observation = observation["observation"]
        if isinstance(observation, np.ndarray) and observation.shape == ():
            observation = observation.item()
        if isinstance(observation, bool) or not isinstance(observation, (int, np.integer)):
            raise ArgumentTypeError(f"{name} must be an int of {self.states}; got {observation!r}")
        index = int(observation) - int(self.states.start)
        if not 0 <= index < self.n_states:
            raise ArgumentValueError(f"{name} {observation} is outside {self.states}")
        return index

    def _mask_of(self, observation: Any, action_mask: ArrayLike | None) -> ArrayLike | None:
        """The explicit ``action_mask``, else the one a masked observation carries."""
        if action_mask is None and self.masked and isinstance(observation, Mapping):
            return observation.get("action_mask")
        return action_mask

    def _action(self, action: Any) -> int:
        if isinstance(action, np.ndarray) and action.shape == ():
            action = action.item()
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
            raise ArgumentTypeError(f"action must be an int of {self.action_space}; got {action!r}")
        index = int(action) - int(self.action_space.start)
        if not 0 <= index < self.n_actions:
            raise ArgumentValueError(f"action {action} is outside {self.action_space}")
        return index

    def _to_action(self, index: int) -> int:
        return index + int(self.action_space.start)

    @staticmethod
    def _transition(reward: Any, terminated: Any) -> tuple[float, bool]:
        if not isinstance(terminated, (bool, np.bool_)):
            raise ArgumentTypeError(f"terminated must be a bool; got {type(terminated).__name__}")
        return real(reward, "reward"), bool(terminated)

    # -- checkpoints -------------------------------------------------------------------------------
    def _arrays(self) -> dict[str, NDArray[Any]]:
        raise NotImplementedError

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        raise NotImplementedError

    def save(self, path: str | os.PathLike[str] | BinaryIO) -> None:
        """Write the full learnable state and the Generator's state to ``path`` (``.npz``)."""
        save_agent(path, self, self._params(), self._arrays())


def save_agent(
    path: str | os.PathLike[str] | BinaryIO,
    agent: Any,
    params: dict[str, Any],
    arrays: dict[str, NDArray[Any]],
    *,
    extra: dict[str, Any] | None = None,
) -> None:
    """The checkpoint of any registry agent: name, parameters, seed, spaces, Generator state and arrays
    (``extra``: more JSON metadata, for people reading the file; never read back)."""
    metadata = {
        "kind": "agent",
        "agent": agent.name,
        "params": params,
        "seed": agent.seed,
        "env_id": getattr(agent, "env_id", None),
        "observation_space": space_to_json(agent.observation_space),
        "action_space": space_to_json(agent.action_space),
        "rng_state": agent.rng.bit_generator.state,
        **(extra or {}),
    }
    save_checkpoint(path, arrays, metadata)


def _check_values(path: str | os.PathLike[str], arrays: dict[str, NDArray[Any]]) -> None:
    """Values, not only shapes: finite numbers, counts >= 0, probabilities in [0, 1], scales >= 0."""
    for key, value in arrays.items():
        name = key.rsplit("__", 1)[-1]
        if value.dtype.kind not in "biuf":
            continue  # not numbers: the agent's restore refuses the dtype, naming the one it needs
        if value.dtype.kind == "f" and not np.all(np.isfinite(value)):
            raise CheckpointError(f"{path}: array {key!r} holds NaN or infinite values")
        if name in ("counts", "steps", "count", "m2", "scale", "epsilon_used") and np.any(value < 0):
            raise CheckpointError(f"{path}: array {key!r} must be >= 0")
        if name == "epsilons" and np.any((value < 0) | (value > 1)):
            raise CheckpointError(f"{path}: array {key!r} holds probabilities outside [0, 1]")


def restore_agent(source: str | os.PathLike[str] | bytes, factory: Any, *, name: str | None = None) -> Any:
    """Rebuild an agent with ``factory(name, obs_space, act_space, seed=..., **params)`` and restore its state
    (from a path or a checkpoint's bytes; ``name`` is what errors call it)."""
    arrays, meta = load_checkpoint(source, kind="agent", name=name)
    path = name if name is not None else ("checkpoint" if isinstance(source, bytes) else os.fspath(source))
    _check_values(path, arrays)
    try:
        obs_space = space_from_json(meta["observation_space"])
        act_space = space_from_json(meta["action_space"])
        _check_table_size(obs_space, act_space)
        if not isinstance(meta["params"], dict):
            raise ArgumentTypeError(f"params must be a JSON object; got {type(meta['params']).__name__}")
        agent = factory(meta["agent"], obs_space, act_space, seed=meta["seed"], **meta["params"])
        agent._restore(arrays)
        agent.rng.bit_generator.state = _rng_state(meta["rng_state"], agent.rng)
        agent.env_id = meta.get("env_id")
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise CheckpointError(f"{path}: does not describe a valid {meta.get('agent')!r} agent ({exc})") from None
    return agent


def _check_table_size(obs_space: spaces.Space[Any], act_space: spaces.Space[Any]) -> None:
    """Refuse spaces whose action-value table could not have been saved, before the agent allocates it."""
    if isinstance(obs_space, spaces.Discrete) and isinstance(act_space, spaces.Discrete):
        size = int(obs_space.n) * int(act_space.n) * 8
        if size > MAX_ARRAY_BYTES:
            raise ArgumentValueError(
                f"spaces Discrete({obs_space.n}) x Discrete({act_space.n}) need a table of {size / 2**20:.0f} MiB, "
                f"more than a checkpoint holds ({MAX_ARRAY_BYTES // 2**20} MiB)"
            )


def _rng_state(state: Any, rng: np.random.Generator) -> dict[str, Any]:
    """A Generator state as this agent's own bit generator writes it; PCG64's state words in range, the
    increment odd (as every seeded PCG64's is), the state not 0."""
    kind = type(rng.bit_generator).__name__
    if not isinstance(state, dict) or state.get("bit_generator") != kind:
        raise ArgumentValueError(f"rng_state must be a {kind} state; got {str(state)[:80]}")
    if kind == "PCG64":
        words = state.get("state")
        if not isinstance(words, dict):
            raise ArgumentValueError("rng_state['state'] must hold 'state' and 'inc'")
        value, inc = words.get("state"), words.get("inc")
        for label, x in (("state", value), ("inc", inc)):
            if isinstance(x, bool) or not isinstance(x, int) or not 0 <= x < 2**128:
                raise ArgumentValueError(f"rng_state {label} must be an int in [0, 2**128); got {x!r}")
        if value == 0 or inc % 2 == 0:  # type: ignore[operator]
            raise ArgumentValueError("rng_state is not one a seeded PCG64 reaches (state 0 or an even increment)")
        if state.get("has_uint32") not in (0, 1) or not isinstance(state.get("uinteger"), int):
            raise ArgumentValueError("rng_state 'has_uint32' must be 0 or 1 and 'uinteger' an int")
    return state
