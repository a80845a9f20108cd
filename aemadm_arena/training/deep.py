"""Train a Stable-Baselines3 baseline (``ppo``, ``dqn``, ``maskable-ppo``) and keep it as a safe checkpoint.

``train_deep`` trains on

* ``aemadm_arena/TankDuel-v0`` (``blue_0`` against ``opponent``, an entrant: a scripted bot, a registry
  learner or a checkpoint; red plays with the observation and action types it needs, so a vector-observing
  PPO meets a tabular robot that sees paper states, and a scripted bot, which needs none, with the arena's
  defaults (``DEFAULT_TYPES``, the paper's), as it plays in a tournament and in the evaluation suite: the
  policy trains against the bot that scores it),
* ``aemadm_arena/tank_arena-v0``: parameter-shared self-play, one policy for every robot of both teams
  through SuperSuit (``dead_agents="keep"``, which SuperSuit's vector env needs),
* any other Gymnasium id (``aemadm_arena/Migration-v0``, ``aemadm_arena/WMRServo-v0``, ``CartPole-v1``),

with the env's keyword arguments in the entrant syntax: ``aemadm_arena/TankDuel-v0:obs_type=vector``.
The network sees the env's observation (the ``"observation"`` of a masked dict; Discrete observations from
0; with ``features=aim`` the tank arena's vector and its gun-to-enemy angles); ``maskable-ppo`` reads the
env's ``action_masks()``. ``relative_reward=true`` trains TankDuel's learner on a zero-sum reward
(:class:`RelativeReward`). Progress is a tqdm bar; an SB3 ``EvalCallback`` (sb3-contrib's maskable one for
MaskablePPO) scores the policy every ``eval_every`` steps on a copy of the
env (TankDuel against ``opponent`` for self-play). Training runs on one torch thread, so the same seed gives
the same policy whatever the cores or the load (multi-threaded matrix products add up in another order).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from aemadm_arena._validate import integer
from aemadm_arena.agents.base import _is_masked, unmasked
from aemadm_arena.agents.deep import ALGORITHMS, DeepAgent, DeepParams, sb3_class
from aemadm_arena.agents.features import check_features, network_observation, network_space
from aemadm_arena.arena_spec import DEFAULT_TYPES, side_types
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.seeding import derive
from aemadm_arena.tournament.entrants import Entrant, parse_spec, split_spec
from aemadm_arena.training.hyperparameters import HYPERPARAMETERS

__all__ = [
    "DEFAULT_HYPERPARAMETERS",
    "DeepTrainConfig",
    "DeepTrained",
    "PolicyView",
    "RelativeReward",
    "parse_env",
    "train_deep",
]

TANK_DUEL, TANK_ARENA = "aemadm_arena/TankDuel-v0", "aemadm_arena/tank_arena-v0"
DUELS = (TANK_DUEL, "aemadm_arena/TankDuel-v1")  # the learner against --opponent, v0's and v1's
# the reviewed file's values (aemadm_arena.training.hyperparameters), as plain dicts
DEFAULT_HYPERPARAMETERS: dict[str, dict[str, Any]] = {name: dict(values) for name, values in HYPERPARAMETERS.items()}
_AGENT_PARAMS = tuple(f.name for f in fields(DeepParams) if f.name != "hyperparameters")  # the rest are SB3's
# how it is trained, kept with the SB3 hyperparameters in the checkpoint's record but not passed to SB3:
# normalize_reward wraps the training env in SB3's VecNormalize(norm_obs=False, norm_reward=True), as
# rl-baselines3-zoo's ``normalize`` does (rewards scaled by a running std of the discounted return, clipped
# at 10 as SB3 does); relative_reward trains TankDuel's learner on its score gain minus the opponents' mean
# robot's (:class:`RelativeReward`); evaluations and matches see the env's own rewards either way
_TRAINING_PARAMS = ("normalize_reward", "relative_reward")


def parse_env(text: str) -> tuple[str, dict[str, Any]]:
    """``"ID:key=value:..."`` -> ``(ID, kwargs)``, values read as in entrant specs (int, float, bool, text)."""
    if not isinstance(text, str) or not text.strip():
        raise ArgumentValueError(f"--env must be a Gymnasium id such as {TANK_DUEL}; got {text!r}")
    env_id, kwargs = split_spec(text.strip(), f"--env {text!r}", "keyword arguments")
    if env_id != TANK_ARENA and env_id not in gym.registry:
        import difflib

        close = difflib.get_close_matches(env_id, [*gym.registry, TANK_ARENA], n=3, cutoff=0.6)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise ArgumentValueError(f"--env {env_id!r} is not a registered Gymnasium id{hint}")
    return env_id, kwargs


class PolicyView(gym.ObservationWrapper[Any, Any, Any]):
    """What the network sees: a masked dict's ``"observation"``, a Discrete observation shifted to start at 0,
    a vector with the ``features`` of :mod:`aemadm_arena.agents.features` (``"raw"``: as it is).

    ``action_masks()`` (sb3-contrib's convention) is passed through from the env.
    """

    def __init__(self, env: gym.Env[Any, Any], features: str = "raw") -> None:
        super().__init__(env)
        space = env.observation_space
        self.masked = _is_masked(space)
        inner = unmasked(space)
        self.features = check_features(features)
        if isinstance(inner, spaces.Discrete) and self.features == "raw":
            self.start, self.observation_space = int(inner.start), spaces.Discrete(int(inner.n))
        else:
            self.start, self.observation_space = 0, network_space(inner, self.features)

    def observation(self, observation: Any) -> Any:
        if self.masked:
            observation = observation["observation"]
        if self.features != "raw":
            return network_observation(observation, self.features)
        return np.int64(int(observation) - self.start) if self.start else observation

    def action_masks(self) -> np.ndarray:
        return np.asarray(self.env.get_wrapper_attr("action_masks")(), dtype=bool)


class RelativeReward(gym.Wrapper[Any, Any, Any, Any]):
    """A zero-sum training reward for TankDuel: ``blue_0``'s score gain in the step minus the opponents' mean
    robot's (from ``info["opponents_score"]``), the difference whose share the per-robot score ratio measures.

    The env's own reward is ``blue_0``'s gain alone: it pays for a hit but charges nothing for being hit, so
    a policy that trades hits evenly with a better-aiming opponent still collects reward while losing the
    fight.
    """

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        super().__init__(env)
        from aemadm_arena.envs.tank_duel import TankDuelEnv

        duel = env.unwrapped
        if not isinstance(duel, TankDuelEnv):
            raise ArgumentValueError(f"relative_reward is for {TANK_DUEL} (it reads opponents_score); got {duel}")
        self.reds = len(duel.arena.possible_agents) - 1
        self.opponents_before = 0.0

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        observation, info = self.env.reset(**kwargs)
        self.opponents_before = float(info["opponents_score"])
        return observation, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        opponents = float(info["opponents_score"])
        gained, self.opponents_before = opponents - self.opponents_before, opponents
        return observation, float(reward) - gained / self.reds, terminated, truncated, info


@dataclass(frozen=True)
class DeepTrainConfig:
    """One deep training run; ``params`` are the AGENT spec's: network (``net_arch``, ``activation``,
    ``deterministic``, ``features``) and SB3 hyperparameters over :data:`DEFAULT_HYPERPARAMETERS`."""

    algorithm: str
    env: str = TANK_DUEL + ":obs_type=vector"
    opponent: str = "tracker"
    team_sizes: tuple[int, int] | None = None
    steps: int = 20_000
    seed: int = 0
    eval_every: int | None = None  # default: steps // 5
    eval_episodes: int = 5  # 0: no EvalCallback
    params: tuple[tuple[str, Any], ...] = field(default=())
    num_envs: int = 1  # arenas trained on at once: TankDuel batched, any other id through SB3's DummyVecEnv


@dataclass(frozen=True)
class DeepTrained:
    """The trained policy, its evaluations ``(env steps, mean return)`` and the wall-clock seconds."""

    agent: DeepAgent
    evaluations: list[tuple[int, float]]
    wall_s: float
    notes: tuple[str, ...] = ()
    steps: int = 0  # env steps trained (SB3 finishes its last rollout: at least the config's)


def _duel_kwargs(kwargs: dict[str, Any], opponent: Entrant, team_sizes: tuple[int, ...] | None) -> dict[str, Any]:
    """TankDuel's kwargs: red's types from what ``opponent`` needs, its robots built from the entrant."""
    if "opponent" in kwargs or "make_policy" in kwargs:
        raise ArgumentValueError("--env: give the opponent with --opponent, not as an env keyword")
    out = dict(kwargs)
    if team_sizes is not None:
        if "team_sizes" in out:
            raise ArgumentValueError("--team-sizes is given twice (flag and --env keyword)")
        out["team_sizes"] = tuple(team_sizes)
    own = (out.get("obs_type", DEFAULT_TYPES[0]), out.get("action_type", DEFAULT_TYPES[1]))
    for key, value in zip(("obs_type", "action_type"), own, strict=True):
        if not isinstance(value, str):
            raise ArgumentValueError(f"--env {key} must be one type for the learner; got {value!r}")
    # red gets what its entrant needs, else the arena's defaults, as in the tournaments that score the policy
    out["obs_type"], out["action_type"] = side_types(DEFAULT_TYPES, own, opponent.needs())

    def factory(name: str, observation_space: Any, action_space: Any, *, seed: int) -> Any:
        return opponent.build(observation_space, action_space, seed=seed)

    return {**out, "opponent": opponent.label, "make_policy": factory}


def _check_fit(algorithm: str, env: gym.Env[Any, Any]) -> None:
    """Refuse an env the algorithm cannot take, before any training."""
    action_space = env.action_space
    if algorithm in ("dqn", "maskable-ppo") and not isinstance(action_space, spaces.Discrete):
        raise ArgumentValueError(f"{algorithm} needs a Discrete action space; the env's is {action_space}")
    if algorithm == "ppo" and not isinstance(action_space, (spaces.Discrete, spaces.Box)):
        raise ArgumentValueError(f"ppo needs a Discrete or Box action space; the env's is {action_space}")
    has_masks = callable(getattr(env.unwrapped, "action_masks", None))
    if algorithm == "maskable-ppo" and not has_masks:
        raise ArgumentValueError(
            f"maskable-ppo needs an env with action_masks(); {env.spec.id if env.spec else env} has none"
        )
    base = getattr(env.unwrapped, "arena", None)
    masking = base is not None and base.action_type != "paper" and base.masked_actions == "raise"
    if algorithm != "maskable-ppo" and masking:
        raise ArgumentValueError(
            f"{algorithm} cannot honour the full action mask: use maskable-ppo, or leave masked_actions to hold_fire"
        )


def _agent_and_hyperparameters(algorithm: str, params: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    agent_params = {k: params.pop(k) for k in _AGENT_PARAMS if k in params}
    if isinstance(agent_params.get("net_arch"), (str, int)):  # "64x64" in a spec
        text = str(agent_params["net_arch"])
        try:
            agent_params["net_arch"] = [int(w) for w in text.split("x")]
        except ValueError:
            raise ArgumentValueError(
                f"net_arch is written as widths joined by x, such as 64x64; got {text!r}"
            ) from None
    hyper = {**DEFAULT_HYPERPARAMETERS[algorithm], **params}
    import inspect

    accepted = set(inspect.signature(sb3_class(algorithm).__init__).parameters) - {"self", "policy", "env"}
    accepted -= {"policy_kwargs", "seed", "device", "verbose", "tensorboard_log", "_init_setup_model"}
    accepted = {k for k in accepted if not k.endswith(("_class", "_kwargs"))}  # classes: not from a spec
    accepted |= set(_TRAINING_PARAMS)
    unknown = sorted(set(hyper) - accepted)
    if unknown:
        names = ", ".join(map(repr, unknown))
        raise ArgumentValueError(
            f"{algorithm} takes no hyperparameter {names} (it takes: {', '.join(sorted(accepted))})"
        )
    for key, value in hyper.items():
        if key in _TRAINING_PARAMS and not isinstance(value, bool):
            raise ArgumentValueError(f"{key} must be true or false; got {value!r}")
    return agent_params, hyper


def _vector_env(env_id: str, kwargs: dict[str, Any], num_envs: int, features: str, relative: bool) -> Any:
    """``num_envs`` copies to train on: the batched arena where the id has one (TankDuel), else SB3's
    ``DummyVecEnv`` of single envs; in a ``VecMonitor`` either way, so SB3 logs episodes."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    from aemadm_arena.training.vec_env import sb3_vec_env

    entry = gym.spec(env_id).vector_entry_point
    if isinstance(entry, str) and entry.startswith("aemadm_arena."):  # the batched arena (same-step autoreset)
        return VecMonitor(sb3_vec_env(env_id, num_envs, features=features, relative_reward=relative, **kwargs))

    def single() -> gym.Env[Any, Any]:
        env = gym.make(env_id, **kwargs)
        return PolicyView(RelativeReward(env) if relative else env, features)

    return VecMonitor(DummyVecEnv([single] * num_envs))


def _self_play_env(kwargs: dict[str, Any], sizes: tuple[int, ...], num_envs: int = 1) -> tuple[Any, Any, Any]:
    """A SuperSuit vector env with every robot of both teams, and the agent's spaces (blue_0's)."""
    import supersuit as ss

    from aemadm_arena.envs import tank_arena_v0

    if kwargs.get("dead_agents", "keep") != "keep":
        raise ArgumentValueError("self-play through SuperSuit needs dead_agents=keep (a fixed set of agents)")
    env = tank_arena_v0.parallel_env(**{**kwargs, "team_sizes": sizes, "dead_agents": "keep"})
    for key in ("obs_type", "action_type"):
        if not isinstance(getattr(env.unwrapped, key), str):
            raise ArgumentValueError(f"self-play shares one policy: {key} must be one type for both teams")
    obs_space, act_space = env.observation_space("blue_0"), env.action_space("blue_0")
    vec = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(env), num_envs, num_cpus=0,
                                base_class="stable_baselines3")  # fmt: skip
    return _seeded(vec), obs_space, act_space


def _seeded(vec: Any) -> Any:
    """SuperSuit's SB3 wrapper with ``seed()``: SB3 seeds a vector env, then resets it (SuperSuit has no seed)."""
    base = type(vec)

    class Seeded(base):  # type: ignore[misc, valid-type]
        next_seed: int | None = None

        def seed(self, seed: int | None = None) -> list[int | None]:
            self.next_seed = seed
            return [seed] * self.num_envs

        def reset(self, seed: int | None = None, options: Any = None) -> Any:
            seed, self.next_seed = (self.next_seed if seed is None else seed), None
            observations, self.reset_infos = self.venv.reset(seed=seed, options=options)
            return observations

    return Seeded(vec.venv)


Snapshot = Callable[[int, DeepAgent], None]


def _progress(
    total: int, agent: DeepAgent, snapshots: list[int], on_snapshot: Snapshot | None, paused: list[float]
) -> Any:
    """An SB3 callback: a tqdm bar, and ``on_snapshot(steps, policy so far)`` once ``steps`` is reached for
    each of ``snapshots`` (the time it takes is added to ``paused``, so it is not counted as training)."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm import tqdm

    pending = sorted(snapshots)

    class Progress(BaseCallback):
        def _on_training_start(self) -> None:
            self.bar = tqdm(total=total, desc=f"train {agent.name}", unit="step", disable=None, leave=False)

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            while pending and self.num_timesteps >= pending[0] and on_snapshot is not None:
                start = time.perf_counter()
                copy = DeepAgent(agent.name, agent.observation_space, agent.action_space, seed=agent.seed,
                                 params=agent.settings)  # fmt: skip
                copy.load_weights_from(self.model.policy)
                copy.env_id = agent.env_id
                on_snapshot(pending.pop(0), copy)
                paused.append(time.perf_counter() - start)
            return True

        def _on_training_end(self) -> None:
            self.bar.close()

    return Progress()


def train_deep(
    config: DeepTrainConfig, *, snapshots: list[int] | None = None, on_snapshot: Snapshot | None = None
) -> DeepTrained:
    """Train ``config.algorithm`` on ``config.env`` for ``config.steps`` env steps; see the module docstring.

    ``on_snapshot(steps, agent)`` is called with the policy so far once training reaches each of
    ``snapshots``; ``wall_s`` leaves out the time spent in it and in the evaluations.
    """
    if config.algorithm not in ALGORITHMS:
        raise ArgumentValueError(f"unknown deep algorithm {config.algorithm!r} (known: {', '.join(ALGORITHMS)})")
    num_envs = integer(config.num_envs, "num_envs", minimum=1)
    env_id, kwargs = parse_env(config.env)
    notes = _hold_fire(config.algorithm, env_id, kwargs)
    opponent = parse_spec(config.opponent)
    agent_params, hyper = _agent_and_hyperparameters(config.algorithm, dict(config.params))
    arena_env = env_id in (*DUELS, TANK_ARENA)
    if not arena_env and (config.team_sizes is not None or config.opponent != "tracker"):
        raise ArgumentValueError(f"--team-sizes and --opponent are for the tank arena; {env_id} takes neither")
    features = check_features(agent_params.get("features", "raw"))
    if hyper.get("relative_reward") and env_id not in DUELS:
        raise ArgumentValueError(f"relative_reward is for {TANK_DUEL} (it reads opponents_score); not {env_id}")
    if env_id == TANK_ARENA:
        if features != "raw":
            raise ArgumentValueError(f"features={features!r} is for TankDuel and other Gymnasium envs, not self-play")
        if config.algorithm == "maskable-ppo":
            raise ArgumentValueError(
                "maskable-ppo cannot self-play through SuperSuit (its vector env has no action_masks())"
            )
        sizes = tuple(config.team_sizes or kwargs.get("team_sizes", (1, 1)))  # the arena checks them
        others = {k: v for k, v in kwargs.items() if k != "team_sizes"}
        train_env, obs_space, act_space = _self_play_env(others, sizes, num_envs)
        eval_kwargs = {k: v for k, v in others.items() if k != "dead_agents"}
        eval_id, eval_kwargs = TANK_DUEL, _duel_kwargs(eval_kwargs, opponent, sizes)
    else:
        if env_id in DUELS:
            kwargs = _duel_kwargs(kwargs, opponent, config.team_sizes)
        raw = gym.make(env_id, **kwargs)
        _check_fit(config.algorithm, raw)
        obs_space, act_space = raw.observation_space, raw.action_space
        relative = bool(hyper.get("relative_reward"))
        train_env = _vector_env(env_id, kwargs, num_envs, features, relative) if num_envs > 1 else None
        if train_env is None:
            train_env = PolicyView(RelativeReward(raw) if relative else raw, features)
        else:
            raw.close()
        eval_id, eval_kwargs = env_id, kwargs
        if config.algorithm == "dqn" and hyper.get("normalize_reward") and isinstance(obs_space, spaces.Discrete):
            raise ArgumentValueError(
                "dqn:normalize_reward=true needs a Box observation: SB3's DQN cannot normalize the rewards of an "
                f"env with {obs_space} observations (its replay buffer indexes them as vectors)"
            )
    agent = DeepAgent(config.algorithm, obs_space, act_space, seed=config.seed,
                      params={**agent_params, "hyperparameters": hyper})  # fmt: skip
    agent.env_id = env_id
    with _one_thread():
        return _learn(config, agent, train_env, hyper, eval_id, eval_kwargs, notes, on_snapshot, snapshots)


@contextmanager
def _one_thread() -> Any:
    """Train on one torch thread with torch's deterministic algorithms: multi-threaded matrix products add up
    in an order that depends on the thread count, so the same seed would give another policy on a machine
    with other cores (or load). (What stays bit-identical across machines: ``docs/training.md``.)"""
    import torch

    threads, deterministic = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    try:
        yield
    finally:
        torch.set_num_threads(threads)
        torch.use_deterministic_algorithms(deterministic)


def _learn(
    config: DeepTrainConfig,
    agent: DeepAgent,
    train_env: Any,
    hyper: dict[str, Any],
    eval_id: str,
    eval_kwargs: dict[str, Any],
    notes: tuple[str, ...],
    on_snapshot: Snapshot | None,
    snapshots: list[int] | None,
) -> DeepTrained:
    start = time.perf_counter()
    sb3_hyper = {k: v for k, v in hyper.items() if k not in _TRAINING_PARAMS}
    if hyper.get("normalize_reward"):
        train_env = _normalized(train_env, gamma=float(hyper.get("gamma", 0.99)))
    model = sb3_class(config.algorithm)(
        "MlpPolicy", train_env, seed=config.seed, device="cpu", policy_kwargs=agent.policy_kwargs(), verbose=0,
        **sb3_hyper,
    )  # fmt: skip
    evaluations: list[tuple[int, float]] = []
    paused: list[float] = []
    callbacks = [_progress(config.steps, agent, list(snapshots or []), on_snapshot, paused)]
    if config.eval_episodes:
        normalized = train_env if hyper.get("normalize_reward") else None
        callbacks.append(
            _evaluation(config, eval_id, eval_kwargs, evaluations, model.n_envs, paused, agent.features, normalized)
        )
    with warnings.catch_warnings():  # self-play trains on SuperSuit's vector env and evaluates on TankDuel
        warnings.filterwarnings("ignore", "Training and eval env are not of the same type")
        model.learn(total_timesteps=config.steps, callback=callbacks)
    wall_s = time.perf_counter() - start - sum(paused)
    agent.load_weights_from(model.policy)
    train_env.close()
    return DeepTrained(agent, evaluations, wall_s, notes, int(model.num_timesteps))


def _normalized(env: Any, *, gamma: float = 0.99, like: Any = None) -> Any:
    """SB3's ``VecNormalize`` of rewards only; ``like`` (the training env): a pass-through for the eval env,
    wrapped as deep as the training env (SB3's ``EvalCallback`` syncs their wrappers level by level)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecEnvWrapper, VecMonitor, VecNormalize

    vec = env if isinstance(env, VecEnv) else DummyVecEnv([lambda: env])
    with warnings.catch_warnings():  # SuperSuit's vector env has no render_mode; the eval env has a Monitor
        warnings.filterwarnings("ignore", "The `render_mode` attribute is not defined")
        warnings.filterwarnings("ignore", "The environment is already wrapped with a `Monitor`")
        if like is None:
            return VecNormalize(vec, norm_obs=False, norm_reward=True, gamma=gamma)
        inner = like.venv
        while isinstance(inner, VecEnvWrapper):  # self-play: SuperSuit's wrapper below the training VecNormalize
            vec, inner = VecMonitor(vec), inner.venv
        return VecNormalize(vec, training=False, norm_obs=False, norm_reward=False)


def _hold_fire(algorithm: str, env_id: str, kwargs: dict[str, Any]) -> tuple[str, ...]:
    """PPO and DQN ignore masks: on the arena's full actions they train with ``masked_actions="hold_fire"``
    (a masked shot is not fired; the env says so in ``info["masked_action"]``) unless told otherwise."""
    full = kwargs.get("action_type", "paper") == "full"
    if algorithm == "maskable-ppo" or env_id not in (*DUELS, TANK_ARENA) or not full or "masked_actions" in kwargs:
        return ()
    kwargs["masked_actions"] = "hold_fire"
    return (f"{algorithm} does not read action masks: training with masked_actions=hold_fire (a shot the mask "
            "forbids is not fired); in matches the policy picks among the allowed actions",)  # fmt: skip


def _evaluation(
    config: DeepTrainConfig,
    env_id: str,
    kwargs: dict[str, Any],
    evaluations: list[tuple[int, float]],
    n_envs: int,
    paused: list[float],
    features: str = "raw",
    training_env: Any = None,
) -> Any:
    """SB3's EvalCallback (the maskable one for MaskablePPO) on a fresh copy of the env, seeded; every
    ``eval_every`` env steps (SB3 counts vector steps: one per ``n_envs`` env steps); it scores the env's
    own rewards (``training_env``: the reward-normalized one it must mirror)."""
    from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
    from stable_baselines3.common.monitor import Monitor

    callback: Any = EvalCallback
    if config.algorithm == "maskable-ppo":
        from sb3_contrib.common.maskable.callbacks import MaskableEvalCallback

        callback = MaskableEvalCallback
    every = max(1, (config.eval_every or max(1, config.steps // 5)) // n_envs)
    eval_env: Any = Monitor(PolicyView(gym.make(env_id, **kwargs), features))
    eval_env.reset(seed=derive(config.seed, (1,)))
    if training_env is not None:
        eval_env = _normalized(eval_env, like=training_env)

    class Record(BaseCallback):
        def _on_step(self) -> bool:
            parent: Any = self.parent
            evaluations.append((int(parent.num_timesteps), float(parent.last_mean_reward)))
            return True

    class FinalEvaluation(callback):
        """Also score the policy at the end of training, unless the last periodic evaluation was there;
        the time evaluating is not training time."""

        def _on_step(self) -> bool:
            start = time.perf_counter()
            try:
                return bool(super()._on_step())
            finally:
                if self.n_calls % self.eval_freq == 0:
                    paused.append(time.perf_counter() - start)

        def _on_training_end(self) -> None:
            if not evaluations or evaluations[-1][0] != self.num_timesteps:
                self.n_calls = self.eval_freq  # the next _on_step evaluates
                self._on_step()

    return FinalEvaluation(
        eval_env,
        callback_after_eval=Record(),
        n_eval_episodes=config.eval_episodes,
        eval_freq=every,
        deterministic=True,
        verbose=0,
    )
