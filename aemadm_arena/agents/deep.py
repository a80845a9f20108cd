"""Stable-Baselines3 policies as entrants: ``ppo``, ``dqn`` and ``maskable-ppo``, stored without pickle.

A :class:`DeepAgent` holds an SB3 policy network (``ActorCriticPolicy``, ``DQNPolicy`` or sb3-contrib's
``MaskableActorCriticPolicy``) rebuilt from JSON parameters, its weights kept as plain arrays in the
package's one checkpoint format (``agent.save(path)`` writes an ``.npz``; :func:`aemadm_arena.agents.load`
reads it and runs no code from the file). It is **frozen**: ``learn()`` does nothing, so in a tournament a
deep entrant plays the policy it was trained to (train it with ``aemadm-arena train ppo ...``).

``act`` is greedy by default (the argmax of the logits or Q-values, first index on ties) over the actions
the mask allows; with ``deterministic=False`` a PPO agent samples from its softmax over the allowed actions
with the agent's own ``numpy.random.Generator``. An observation that is PettingZoo's ``{"observation",
"action_mask"}`` dict feeds the network its ``"observation"`` and honours its mask.

SB3's own ``.zip`` files unpickle on load, so nothing here opens one implicitly:
:func:`import_sb3` converts a zip the user trusts, and says so with ``trust=True``.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, BinaryIO, cast

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from aemadm_arena._validate import action_mask as checked_mask
from aemadm_arena.agents.base import Seeded, _is_masked, save_agent, unmasked
from aemadm_arena.agents.features import FEATURES, check_features, network_observation, network_space
from aemadm_arena.declared import Declared, flag, param
from aemadm_arena.errors import (
    ArgumentTypeError,
    ArgumentValueError,
    MissingExtraError,
    MissingFileError,
    NotWritableError,
)

__all__ = ["ALGORITHMS", "DeepAgent", "DeepParams", "from_model", "import_sb3", "sb3_class"]

# registry name -> (module, SB3 algorithm class, policy module, policy class)
ALGORITHMS: dict[str, tuple[str, str, str, str]] = {
    "ppo": ("stable_baselines3", "PPO", "stable_baselines3.common.policies", "ActorCriticPolicy"),
    "dqn": ("stable_baselines3", "DQN", "stable_baselines3.dqn.policies", "DQNPolicy"),
    "maskable-ppo": (
        "sb3_contrib",
        "MaskablePPO",
        "sb3_contrib.common.maskable.policies",
        "MaskableActorCriticPolicy",
    ),
}
ACTIVATIONS = ("tanh", "relu")
MAX_UNITS, MAX_LAYERS = 4096, 8  # a checkpoint cannot ask for a network larger than this
_EXTRA = "pip install 'aemadm-arena[sb3]'"


def _import(module: str, algorithm: str) -> Any:
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(f"agent {algorithm!r} needs Stable-Baselines3 and sb3-contrib: {_EXTRA}") from None


def sb3_class(algorithm: str) -> Any:
    """The SB3 algorithm class of a registry name (``PPO``, ``DQN`` or ``MaskablePPO``)."""
    if algorithm not in ALGORITHMS:
        raise ArgumentValueError(f"unknown deep algorithm {algorithm!r} (known: {', '.join(ALGORITHMS)})")
    module, cls, _, _ = ALGORITHMS[algorithm]
    return getattr(_import(module, algorithm), cls)


def _net_arch(net_arch: Any, name: str = "net_arch") -> tuple[int, ...]:
    if isinstance(net_arch, (str, bytes)) or not isinstance(net_arch, Sequence) or len(net_arch) > MAX_LAYERS:
        raise ArgumentValueError(f"net_arch must be a list of at most {MAX_LAYERS} layer widths; got {net_arch!r}")
    widths = []
    for width in net_arch:
        if isinstance(width, bool) or not isinstance(width, (int, np.integer)) or not 1 <= width <= MAX_UNITS:
            raise ArgumentValueError(f"net_arch widths must be ints in [1, {MAX_UNITS}]; got {net_arch!r}")
        widths.append(int(width))
    return tuple(widths)


def _json_scalars(value: Any, name: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping) or not all(isinstance(k, str) for k in value):
        raise ArgumentTypeError(f"{name} must be a mapping of names to numbers, strings or bools; got {value!r}")
    for key, item in value.items():
        if not isinstance(item, (int, float, str, bool)) or item is None:
            raise ArgumentTypeError(f"{name}[{key!r}] must be a number, string or bool; got {item!r}")
    return dict(value)


@contextmanager
def _torch_seeded(seed: int | None) -> Any:
    """Initialise a network from ``seed`` without touching torch's global random state."""
    import torch

    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(0 if seed is None else int(seed) % 2**63)
        yield


@dataclass(frozen=True)
class DeepParams(Declared):
    net_arch: tuple[int, ...] = param((64, 64), "hidden layer sizes", check=_net_arch)
    activation: str | None = param(None, "hidden activation (default: relu for dqn, tanh otherwise)",
                                   choices=ACTIVATIONS)  # fmt: skip
    deterministic: bool = param(True, "act greedily (False: sample the policy)", check=flag)
    features: str = param("raw", "what the network reads of the arena's vector (aim: adds gun-to-enemy "
                          "angles; robot-set: v1's blocks, order-free)", choices=FEATURES)  # fmt: skip
    hyperparameters: dict[str, Any] | None = param(None, "the SB3 hyperparameters it was trained with (a record)",
                                                   check=_json_scalars)  # fmt: skip


class DeepAgent(Seeded):
    """An SB3 policy network as a frozen :class:`~aemadm_arena.agents.Agent` (see the module docstring).

    Parameters: ``net_arch`` (hidden layer widths, default ``[64, 64]``, for both heads of PPO),
    ``activation`` (``"tanh"``, SB3's PPO default, or ``"relu"``, DQN's), ``deterministic`` (greedy
    ``act``, default True), ``features`` (what the network reads of the tank arena's vector observation:
    ``"raw"``, the default, or ``"aim"``, which adds the gun-to-enemy angles; see
    :mod:`aemadm_arena.agents.features`) and ``hyperparameters`` (how it was trained: kept in its
    checkpoint, not used to act).
    """

    Params = DeepParams

    def _take_spaces(self) -> None:
        name, action_space = self.name, self.action_space
        if name not in ALGORITHMS:
            raise ArgumentValueError(f"unknown deep algorithm {name!r} (known: {', '.join(ALGORITHMS)})")
        self.masked = _is_masked(self.observation_space)
        inner = unmasked(self.observation_space)
        if not isinstance(inner, (spaces.Box, spaces.Discrete)):
            raise ArgumentTypeError(f"{name} takes a Box or Discrete observation_space; got {inner!r}")
        self.features = self.settings.features
        # SB3 one-hot encodes Discrete(n) as 0..n-1: the network sees observation - start
        if isinstance(inner, spaces.Discrete) and self.features == "raw":
            self.policy_observation_space: spaces.Space[Any] = spaces.Discrete(int(inner.n))
        else:
            self.policy_observation_space = network_space(inner, self.features)
        if not isinstance(action_space, spaces.Discrete) and not (
            name == "ppo" and isinstance(action_space, spaces.Box)
        ):
            allowed = "a Discrete or Box" if name == "ppo" else "a Discrete"
            raise ArgumentTypeError(f"{name} takes {allowed} action_space; got {action_space!r}")

    def _start(self) -> None:
        params = self.settings
        self.net_arch = list(params.net_arch)
        self.activation = params.activation or ("relu" if self.name == "dqn" else "tanh")
        self.deterministic = params.deterministic
        self.hyperparameters = dict(params.hyperparameters or {})
        self.env_id: str | None = None
        self.policy = self._build_policy()

    # -- the network -----------------------------------------------------------------------------
    def policy_kwargs(self) -> dict[str, Any]:
        """``policy_kwargs`` for the SB3 algorithm that trains this network."""
        import torch.nn as nn

        activation_fn = {"tanh": nn.Tanh, "relu": nn.ReLU}[self.activation]
        arch: Any = list(self.net_arch) if self.name == "dqn" else {"pi": self.net_arch, "vf": self.net_arch}
        kwargs: dict[str, Any] = {"net_arch": arch, "activation_fn": activation_fn}
        if self.features == "robot-set":
            from aemadm_arena.agents.robot_set import extractor_kwargs

            kwargs |= extractor_kwargs()
        return kwargs

    def _build_policy(self) -> Any:
        _, _, module, cls = ALGORITHMS[self.name]
        policy_cls = getattr(_import(module, self.name), cls)
        action_space = self.action_space
        if isinstance(action_space, spaces.Discrete):
            action_space = spaces.Discrete(int(action_space.n))
        with _torch_seeded(self.seed):
            policy = policy_cls(self.policy_observation_space, action_space, lambda _: 0.0, **self.policy_kwargs())
        policy.set_training_mode(False)
        return policy

    def _arrays(self) -> dict[str, NDArray[Any]]:
        return {_array_name(k): v.detach().cpu().numpy().copy() for k, v in self.policy.state_dict().items()}

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        import torch

        expected = {_array_name(k): (k, v) for k, v in self.policy.state_dict().items()}
        missing, unexpected = sorted(set(expected) - set(arrays)), sorted(set(arrays) - set(expected))
        if missing or unexpected:
            raise ArgumentValueError(
                f"the weights do not fit a {self.name} network of net_arch {self.net_arch} "
                f"(missing {missing[:3]}, unexpected {unexpected[:3]})"
            )
        state = {}
        for name, (key, tensor) in expected.items():
            array = arrays[name]
            if tuple(array.shape) != tuple(tensor.shape) or array.dtype != np.float32:
                raise ArgumentValueError(
                    f"weight {key!r} must be float32 of shape {tuple(tensor.shape)}; got {array.dtype} {array.shape}"
                )
            state[key] = torch.from_numpy(np.ascontiguousarray(array))
        self.policy.load_state_dict(state)

    def load_weights_from(self, policy: Any) -> None:
        """Copy the weights of an SB3 policy of the same architecture (a trained model's ``.policy``)."""
        self._restore({_array_name(k): v.detach().cpu().numpy() for k, v in policy.state_dict().items()})

    def load_actor_from(self, policy: Any) -> None:
        """Copy the actor of an SB3 actor-critic policy whose critic differs (MAPPO's centralised one): every
        weight of this network's actor (``mlp_extractor.policy_net``, ``action_net``) must be in ``policy``
        with its name and shape; this network's critic keeps its weights."""
        given = {k: v.detach().cpu().numpy() for k, v in policy.state_dict().items()}
        arrays = self._arrays()
        for key, tensor in self.policy.state_dict().items():
            if not key.startswith(("mlp_extractor.policy_net.", "action_net.")):
                continue
            if key not in given or given[key].shape != tuple(tensor.shape):
                raise ArgumentValueError(f"the policy has no actor weight {key!r} of shape {tuple(tensor.shape)}")
            arrays[_array_name(key)] = given[key].copy()
        self._restore(arrays)

    # -- the Agent protocol ----------------------------------------------------------------------
    def act(self, observation: Any, action_mask: ArrayLike | None = None) -> Any:
        """The policy's action for ``observation`` among those ``action_mask`` (or the observation's) allows."""
        import torch

        if self.masked:
            if not isinstance(observation, Mapping) or "observation" not in observation:
                raise ArgumentTypeError(
                    f"observation must be a dict with 'observation' and 'action_mask'; got {observation!r}"
                )
            if action_mask is None:
                action_mask = observation.get("action_mask")
            observation = observation["observation"]
        x = self._network_input(observation)
        with torch.no_grad():
            tensor, _ = self.policy.obs_to_tensor(x)
            if isinstance(self.action_space, spaces.Box):
                if action_mask is not None:
                    raise ArgumentValueError("action_mask is for Discrete action spaces; this agent's is a Box")
                action, _ = self.policy.predict(x, deterministic=self.deterministic)
                return action
            scores = self._scores(tensor)
        actions = cast(spaces.Discrete, self.action_space)  # a Box returned above
        n = int(actions.n)
        mask = checked_mask(action_mask, n)
        if mask is not None:
            scores = np.where(mask, scores, -np.inf)
        if self.deterministic or self.name == "dqn":
            index = int(np.argmax(scores))
        else:
            p = np.exp(scores - scores.max())
            index = int(self.rng.choice(n, p=p / p.sum()))
        return int(actions.start) + index

    def batch(self, num_envs: int) -> BatchedDeepPolicy | None:
        """This frozen policy for ``num_envs`` arenas, acting for all of them in one forward pass; None
        where it draws its actions (a stochastic policy keeps its one generator: it acts arena by arena)."""
        deterministic = self.deterministic or self.name == "dqn"
        if not deterministic or not isinstance(self.action_space, spaces.Discrete):
            return None
        return BatchedDeepPolicy(self, num_envs)

    def _network_input(self, observation: Any) -> Any:
        space = self.policy_observation_space
        if isinstance(space, spaces.Discrete):
            given: Any = unmasked(self.observation_space)
            if isinstance(observation, np.ndarray) and observation.shape == ():
                observation = observation.item()
            if isinstance(observation, bool) or not isinstance(observation, (int, np.integer)):
                raise ArgumentTypeError(f"observation must be an int of {given}; got {observation!r}")
            if not given.contains(np.int64(observation)):
                raise ArgumentValueError(f"observation {observation} is outside {given}")
            return np.int64(int(observation) - int(given.start))
        given = unmasked(self.observation_space)
        array = np.asarray(observation, dtype=space.dtype)
        if array.shape != given.shape:
            raise ArgumentValueError(f"observation must have shape {given.shape}; got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ArgumentValueError("observation holds NaN or infinite values")
        return network_observation(array, self.features)

    def _scores(self, tensor: Any) -> NDArray[np.float64]:
        if self.name == "dqn":
            return self.policy.q_net(tensor)[0].numpy().astype(np.float64)
        return self.policy.get_distribution(tensor).distribution.logits[0].numpy().astype(np.float64)

    def learn(self, *args: Any, **kwargs: Any) -> None:
        """Frozen: a deep entrant does not learn during matches (train it with ``aemadm-arena train``)."""

    def _params(self) -> dict[str, Any]:
        """The checkpoint's parameters: the declared instance's record, the activation resolved."""
        params = {**self.settings.record(), "activation": self.activation, "hyperparameters": self.hyperparameters}
        if self.features == "raw":  # a raw checkpoint is as before
            del params["features"]
        return params

    def save(self, path: str | os.PathLike[str] | BinaryIO) -> None:
        """Write the weights as arrays and the rest as JSON metadata (atomic; no pickle)."""
        module = ALGORITHMS[self.name][0]
        save_agent(
            path,
            self,
            self._params(),
            self._arrays(),
            extra={"algorithm": ALGORITHMS[self.name][1], "versions": _versions(module)},
        )


def _array_name(key: str) -> str:
    return "net__" + key.replace(".", "__")


def _versions(module: str) -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    import stable_baselines3
    import torch

    try:
        package = version("aemadm-arena")
    except PackageNotFoundError:  # a source tree on sys.path, not installed
        package = "unknown"
    versions = {"aemadm_arena": package, "stable_baselines3": stable_baselines3.__version__}
    versions["torch"] = torch.__version__
    if module == "sb3_contrib":
        import sb3_contrib

        versions["sb3_contrib"] = sb3_contrib.__version__
    return versions


def _algorithm_of(model: Any) -> str:
    for name, (_, cls, _, _) in ALGORITHMS.items():
        if type(model).__name__ == cls:
            return name
    raise ArgumentTypeError(
        f"cannot convert a {type(model).__name__}; supported: {', '.join(c for _, c, _, _ in ALGORITHMS.values())}"
    )


def from_model(
    model: Any,
    *,
    observation_space: spaces.Space[Any] | None = None,
    seed: int | None = None,
    env_id: str | None = None,
    hyperparameters: Mapping[str, Any] | None = None,
    features: str = "raw",
) -> DeepAgent:
    """A :class:`DeepAgent` with the weights of a trained SB3 ``model`` (PPO, DQN or MaskablePPO).

    ``observation_space`` is what the agent will be given (default: the model's); it may be the masked
    ``{"observation", "action_mask"}`` dict around the model's own space. ``features="aim"``: the model
    was trained on :func:`~aemadm_arena.agents.features.network_observation` of that space.
    """
    name = _algorithm_of(model)
    kwargs = dict(model.policy_kwargs or {})
    arch = kwargs.pop("net_arch", None)
    activation_fn = kwargs.pop("activation_fn", None)
    if kwargs:
        raise ArgumentValueError(
            f"cannot convert a policy with policy_kwargs {sorted(kwargs)}; only net_arch and activation_fn"
        )
    if isinstance(arch, Mapping):
        if list(arch.get("pi", [])) != list(arch.get("vf", [])):
            raise ArgumentValueError(f"cannot convert a policy whose pi and vf nets differ: {arch}")
        arch = arch.get("pi")
    activation = {None: None, "Tanh": "tanh", "ReLU": "relu"}.get(getattr(activation_fn, "__name__", None), "?")
    if activation == "?":
        raise ArgumentValueError(f"cannot convert activation_fn {activation_fn!r}; only Tanh and ReLU")
    if check_features(features) != "raw" and observation_space is None:
        raise ArgumentValueError(f"features={features!r}: pass observation_space, the env's (the model's is wider)")
    space = model.observation_space if observation_space is None else observation_space
    inner = unmasked(space)
    if isinstance(inner, spaces.Discrete) and features == "raw":
        inner = spaces.Discrete(int(inner.n))  # models see Discrete observations from 0 (see DeepAgent)
    else:
        inner = network_space(inner, features)
    if inner != model.observation_space:
        raise ArgumentValueError(f"observation_space {space} does not fit the model's {model.observation_space}")
    default_arch = [64, 64]
    agent = DeepAgent(
        name,
        space,
        model.action_space,
        seed=seed,
        params={
            "net_arch": default_arch if arch is None else arch,
            "activation": activation,
            "features": features,
            "hyperparameters": hyperparameters,
        },
    )
    agent.load_weights_from(model.policy)
    agent.env_id = env_id
    return agent


def import_sb3(
    zip_path: str | os.PathLike[str],
    *,
    trust: bool = False,
    algorithm: str | None = None,
    observation_space: spaces.Space[Any] | None = None,
    env_id: str | None = None,
) -> DeepAgent:
    """Convert an SB3 ``.zip`` into a :class:`DeepAgent` (save it with ``agent.save("policy.npz")``).

    SB3 zips unpickle when loaded and can run arbitrary code: pass ``trust=True`` only for a file you
    trust. ``algorithm`` (``ppo``, ``dqn``, ``maskable-ppo``) is found by trying each when not given.
    """
    if trust is not True:
        raise NotWritableError(
            f"{os.fspath(zip_path)!r}: SB3 zips unpickle on load and can run code; pass trust=True for a file you trust"
        )
    if not os.path.isfile(zip_path):
        raise MissingFileError(f"{os.fspath(zip_path)!r} does not exist")
    candidates = [algorithm] if algorithm is not None else list(ALGORITHMS)
    errors = []
    for name in candidates:
        try:
            model = sb3_class(name).load(zip_path, device="cpu")
        except ImportError:
            if algorithm is not None:
                raise
            continue
        except Exception as exc:  # SB3 raises many kinds for a zip of another algorithm
            errors.append(f"{name}: {type(exc).__name__}")
            continue
        return from_model(model, observation_space=observation_space, env_id=env_id)
    raise ArgumentValueError(f"{os.fspath(zip_path)!r} is not a {' / '.join(candidates)} zip ({'; '.join(errors)})")


class BatchedDeepPolicy:
    """A deterministic :class:`DeepAgent` for a batch of arenas: one forward pass over the arenas that act.

    The argmax is the agent's (masked actions excluded); a batched matrix product may round a score
    differently from a one-row one, so two actions whose scores tie within rounding can swap.
    """

    def __init__(self, agent: DeepAgent, num_envs: int) -> None:
        self.agent, self.num_envs = agent, num_envs

    def reset(self, arenas: NDArray[np.bool_], seeds: Sequence[int | None] | None = None) -> None:
        """A frozen greedy network keeps no state between steps and draws nothing."""

    def act(self, observations: Any, acting: NDArray[np.bool_]) -> NDArray[np.int64]:
        import torch

        agent, out = self.agent, np.zeros(self.num_envs, dtype=np.int64)
        rows = np.flatnonzero(acting)
        if not rows.size:
            return out
        masks = None
        if isinstance(observations, Mapping):
            masks, observations = np.asarray(observations["action_mask"])[rows] != 0, observations["observation"]
        picked = np.asarray(observations)[rows]
        space = agent.policy_observation_space
        if isinstance(space, spaces.Discrete):
            given: Any = unmasked(agent.observation_space)
            x: Any = picked.astype(np.int64) - int(given.start)
        else:
            x = np.stack([network_observation(row.astype(space.dtype), agent.features) for row in picked])
        with torch.no_grad():
            tensor, _ = agent.policy.obs_to_tensor(x)
            if agent.name == "dqn":
                scores = agent.policy.q_net(tensor).numpy().astype(np.float64)
            else:
                scores = agent.policy.get_distribution(tensor).distribution.logits.numpy().astype(np.float64)
        if masks is not None:
            scores = np.where(masks, scores, -np.inf)
        out[rows] = int(cast(spaces.Discrete, agent.action_space).start) + np.argmax(scores, axis=1)
        return out
