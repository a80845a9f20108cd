"""Multi-agent PPO on the batched arena: parameter-shared IPPO, and MAPPO with a centralised critic.

```python
from aemadm_arena.training.marl import MarlTrainConfig, train_marl
trained = train_marl(MarlTrainConfig("mappo", team_sizes=(2, 2), steps=200_000))
trained.agent.save("mappo.npz")   # a ppo checkpoint of tank_arena_v1: it plays any team size
```

Every blue robot that learns is one slot of an SB3 ``VecEnv`` (:class:`TeamVecEnv`), so one PPO policy
acts for all of them: parameter sharing, as BenchMARL's and EPyMARL's IPPO. ``mappo`` gives the critic
the arena's state as well (:meth:`~aemadm_arena.envs.tank_arena.batched.BatchedTankArena.state`: every
robot's position, heading, speed, energy, heat and gun): a slot's observation is its own v1 vector followed
by the state, and the actor reads only the first part (:class:`CentralisedCriticPolicy`). Either way the
saved agent is the actor alone, a ``ppo`` :class:`~aemadm_arena.agents.DeepAgent` on ``tank_arena_v1``'s
observation and full actions.

The arenas are ``tank_arena_v1`` with vector observations and full actions for blue,
``masked_actions="hold_fire"`` (PPO reads no mask) and ``dead_agents="keep"`` (a dead robot sees zeros
until the round ends), so every slot's episode is its arena's round. They are split among a pool
(:class:`PoolConfig`), since a pure mirror match collapses:

* ``self_share`` of the arenas play **past selves**: snapshots of the policy taken every
  ``snapshot_every`` steps, the newest ``keep``, one drawn per arena and round;
* the rest is split evenly among the **scripted bots** and the **frozen tabular learners** (the shipped
  reference policies), each on its own batched arena, so red plays with the types its member needs (a
  tabular learner sees paper states; a bot that does not shoot holds fire).

With ``teammate="self"`` every blue robot learns; with an entrant spec (``tracker``) ``blue_0`` learns and
the other blue robots are played by it. Rewards are each robot's own score gain (the env's reward), or with
``reward="relative"`` that minus the red robots' mean gain in the step (zero-sum: being hit costs).
Training runs on one torch thread and every draw comes from the seed, so a seed gives one policy.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, cast

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import MlpExtractor
from torch import nn

from aemadm_arena import arena_spec as spec
from aemadm_arena._validate import choice, integer, real
from aemadm_arena.agents.deep import DeepAgent
from aemadm_arena.envs.tank_arena.batched import BatchedObservation, BatchedTankArena, arena_row
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.scoring import score_ratio
from aemadm_arena.seeding import derive
from aemadm_arena.training.vec_env import SlotsVecEnv

__all__ = [
    "MARL_ALGORITHMS",
    "CentralisedCriticPolicy",
    "MarlTrainConfig",
    "MarlTrained",
    "PoolConfig",
    "TeamVecEnv",
    "actor_spaces",
    "tracker_ratio",
    "train_marl",
]

MARL_ALGORITHMS = ("ippo", "mappo")
REWARDS = ("own", "relative")
SELF = "self"
ENV_ID = "aemadm_arena/tank_arena-v1"
#: blue's arena options while learning (red's types come from each pool member's needs)
LEARNER_TYPES = ("vector", "full")


@dataclass(frozen=True)
class PoolConfig:
    """Who plays red: past selves on ``self_share`` of the arenas, the rest split among ``bots`` and
    ``learners`` (frozen; ``reference:NAME`` is a shipped reference policy)."""

    self_share: float = 0.5
    keep: int = 5
    snapshot_every: int = 50_000  # SB3 timesteps (robot-steps of the learners) between snapshots
    bots: tuple[str, ...] = ("tracker", "walls", "spinner", "rammer")
    learners: tuple[str, ...] = ("reference:ae-madm", "reference:epsilon-greedy")

    def __post_init__(self) -> None:
        share = real(self.self_share, "pool self_share")
        if not 0.0 <= share <= 1.0:
            raise ArgumentValueError(f"pool self_share must be in [0, 1]; got {share}")
        integer(self.keep, "pool keep", minimum=1)
        integer(self.snapshot_every, "pool snapshot_every", minimum=1)
        if share < 1.0 and not (self.bots or self.learners):
            raise ArgumentValueError("a pool with self_share below 1 needs bots or learners to play the rest")
        if share == 0.0 and not (self.bots or self.learners):
            raise ArgumentValueError("the pool is empty: give self_share > 0, bots or learners")

    def others(self) -> tuple[str, ...]:
        return (*self.bots, *self.learners)


@dataclass(frozen=True)
class MarlTrainConfig:
    """One multi-agent training run; ``params``: the network (``net_arch``, ``activation``) and PPO's
    hyperparameters over :data:`~aemadm_arena.training.hyperparameters.MARL_HYPERPARAMETERS`."""

    algorithm: str
    team_sizes: tuple[int, int] = (2, 2)
    teammate: str = SELF
    steps: int = 200_000  # SB3 timesteps: one per learning robot per arena step
    num_envs: int = 64  # arenas
    seed: int = 0
    pool: PoolConfig = field(default_factory=PoolConfig)
    params: tuple[tuple[str, Any], ...] = ()
    eval_rounds: int = 32  # rounds of the final policy against tracker, 1 v 1 (0: none)
    max_cycles: int = spec.MAX_CYCLES  # of the training rounds (the saved actor's spaces are the default arena's)
    reward: str = "own"  # "own": each robot's score gain; "relative": minus the red robots' mean gain (zero-sum)

    def __post_init__(self) -> None:
        if self.algorithm not in MARL_ALGORITHMS:
            raise ArgumentValueError(f"algorithm must be one of {', '.join(MARL_ALGORITHMS)}; got {self.algorithm!r}")
        object.__setattr__(self, "team_sizes", spec.team_sizes(self.team_sizes))
        integer(self.steps, "steps", minimum=1)
        integer(self.num_envs, "num_envs", minimum=1)
        integer(self.seed, "seed", minimum=0)
        integer(self.eval_rounds, "eval_rounds", minimum=0)
        integer(self.max_cycles, "max_cycles", minimum=1)
        choice(self.reward, "reward", REWARDS)
        if sum(self.team_sizes) - 1 > spec.MAX_OTHERS_V1:
            raise ArgumentValueError(
                f"team_sizes {self.team_sizes}: tank_arena_v1 observes at most {spec.MAX_OTHERS_V1} other robots"
            )
        if self.teammate != SELF and self.team_sizes[0] < 2:
            raise ArgumentValueError(f"teammate={self.teammate!r} needs two or more blue robots; got {self.team_sizes}")

    def learners(self) -> int:
        """Learning robots per arena."""
        return self.team_sizes[0] if self.teammate == SELF else 1


@dataclass(frozen=True)
class MarlTrained:
    """The actor, the final policy's score ratio per robot against ``tracker`` 1 v 1 (None: not evaluated),
    the pool's members and the wall-clock seconds of training."""

    agent: DeepAgent
    tracker_ratio: float | None
    members: tuple[str, ...]
    wall_s: float
    steps: int


# -- who plays the robots that do not learn ---------------------------------------------------------------
class RoundEnds(NamedTuple):
    """The rounds a step of an arena group ended: the learners' last observations and the arenas' states
    (``(n, ...)``, read at ``rows``), the blue robots' score ratio in each, and which arenas they were."""

    terminal: np.ndarray
    state: np.ndarray
    ratios: np.ndarray
    rows: np.ndarray


class _Seat:
    """One robot that does not learn, in every arena of a group, played by one entrant: in one call where
    the entrant batches (the scripted bots, the frozen tabular learners), else by one policy per arena,
    rebuilt each round; either way each arena's round has its own seed."""

    def __init__(self, entrant: Any, arena: BatchedTankArena, agent: str, seed: int) -> None:
        self.entrant, self.agent, self.seed, self.n = entrant, agent, seed, arena.num_envs
        self.spaces = arena.observation_space(agent), arena.action_space(agent)
        first = entrant.build(*self.spaces, seed=derive(seed, (0,)))
        batch = getattr(first, "batch", None)
        self.batched = batch(self.n) if callable(batch) else None
        self.policies: list[Any] = [first] * self.n if self.batched is None else []
        self.shoots = getattr(first, "shoots", True) is not False
        self.rounds = np.zeros(self.n, dtype=np.int64)

    def new_round(self, arenas: np.ndarray) -> None:
        seeds: list[int | None] = [None] * self.n
        for i in np.flatnonzero(arenas).tolist():
            self.rounds[i] += 1
            seeds[i] = derive(self.seed, (i, int(self.rounds[i])))
        if self.batched is not None:
            self.batched.reset(arenas, seeds)
            return
        for i in np.flatnonzero(arenas).tolist():
            self.policies[i] = self.entrant.build(*self.spaces, seed=seeds[i])

    def act(self, observations: Any, acting: np.ndarray) -> np.ndarray:
        if self.batched is not None:
            return np.asarray(self.batched.act(observations, acting), dtype=np.int64)
        out = np.zeros(self.n, dtype=np.int64)
        for i in np.flatnonzero(acting).tolist():
            obs = arena_row(observations, i)
            out[i] = int(self.policies[i].act(obs, obs["action_mask"] if isinstance(obs, dict) else None))
        return out


class _PastSelves:
    """Red robots played by snapshots of the learner: each arena draws one of the newest ``keep`` per round."""

    def __init__(self, n: int, keep: int, rng: np.random.Generator) -> None:
        self.n, self.keep, self.rng = n, keep, rng
        self.members: dict[int, Any] = {}  # id -> batched policy, while in the pool or still playing
        self.pool: list[int] = []
        self.assigned = np.full(n, -1, dtype=np.int64)
        self._next = 0

    def add(self, agent: DeepAgent) -> None:
        batched = agent.batch(self.n)
        assert batched is not None, "past selves are deterministic"
        self.members[self._next] = batched
        self.pool = [*self.pool, self._next][-self.keep :]
        self._next += 1
        live = set(self.pool) | set(self.assigned.tolist())
        self.members = {k: v for k, v in self.members.items() if k in live}

    def new_round(self, arenas: np.ndarray) -> None:
        if not self.pool:
            raise RuntimeError("the past selves have no policy yet: give one with TeamVecEnv.add_self() first")
        rows = np.flatnonzero(arenas)
        self.assigned[rows] = np.asarray(self.pool)[self.rng.integers(len(self.pool), size=rows.size)]

    def act(self, observations: Any, acting: np.ndarray) -> np.ndarray:
        out = np.zeros(self.n, dtype=np.int64)
        for member in np.unique(self.assigned[acting]).tolist():
            rows = acting & (self.assigned == member)
            out[rows] = self.members[member].act(observations, rows)[rows]
        return out


class _Group:
    """One batched arena of the pool: blue's learners, blue's other robots (a teammate), red's robots
    (one pool member, or past selves)."""

    def __init__(self, label: str, n: int, config: MarlTrainConfig, red: Any, index: int) -> None:
        self.label, self.n, self.index = label, n, index
        blue, red_needs = LEARNER_TYPES, (LEARNER_TYPES if red is None else red.needs())
        red_types = tuple(need or default for need, default in zip(red_needs, spec.DEFAULT_TYPES, strict=True))
        options = spec.ArenaOptions.of(
            team_sizes=config.team_sizes,
            obs_type=(blue[0], red_types[0]),
            action_type=(blue[1], red_types[1]),
            masked_actions="hold_fire",
            dead_agents="keep",
            max_cycles=config.max_cycles,
        )
        self.arena = BatchedTankArena(n, options, version=1, autoreset=False)
        agents = self.arena.possible_agents
        blue_agents = [a for a in agents if a.startswith("blue")]
        self.learners = blue_agents[: config.learners()]
        seed = derive(config.seed, (1, index))
        self.seats: dict[str, _Seat | _PastSelves] = {}
        if config.teammate != SELF:
            teammate = _entrant(config.teammate)
            for k, agent in enumerate(blue_agents[1:]):
                self.seats[agent] = _Seat(teammate, self.arena, agent, derive(seed, (1, k)))
        self.selves: _PastSelves | None = None
        reds = [a for a in agents if a.startswith("red")]
        self.reds, self.relative = reds, config.reward == "relative"
        if red is None:
            self.selves = _PastSelves(n, config.pool.keep, np.random.default_rng(derive(seed, (2,))))
            for agent in reds:
                self.seats[agent] = self.selves
        else:
            for k, agent in enumerate(reds):
                self.seats[agent] = _Seat(red, self.arena, agent, derive(seed, (3, k)))
        # a robot whose agent never shoots holds fire: its paper gunner does not fire for it (full actions: its own)
        self.arena.set_hold_fire([a for a, seat in self.seats.items() if isinstance(seat, _Seat) and not seat.shoots])
        self.seed = derive(seed, (4,))
        self.observations: dict[str, BatchedObservation] = {}

    def reset(self) -> None:
        self.observations, _ = self.arena.reset(seed=[derive(self.seed, (i,)) for i in range(self.n)])
        self._new_round(np.ones(self.n, dtype=bool))

    def _new_round(self, arenas: np.ndarray) -> None:
        for seat in {id(s): s for s in self.seats.values()}.values():
            seat.new_round(arenas)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, RoundEnds | None]:
        """``actions`` ``(n, learners)``: the learners' observations (after any reset), rewards, dones and
        truncations ``(n, learners)``, and what ended (None where no round did)."""
        arena, live = self.arena, {a: self.arena.live(a) for a in self.arena.possible_agents}
        all_actions = {a: np.where(live[a], actions[:, k], 0) for k, a in enumerate(self.learners)}
        for agent, seat in self.seats.items():
            all_actions[agent] = seat.act(self.observations[agent], live[agent])
        observations, rewards, terminations, truncations, _ = arena.step(all_actions)
        reward = np.stack([rewards[a] for a in self.learners], axis=1)
        if self.relative:
            reward = reward - np.mean([rewards[a] for a in self.reds], axis=0)[:, None]
        done = np.stack([terminations[a] | truncations[a] for a in self.learners], axis=1)
        truncated = np.stack([truncations[a] & ~terminations[a] for a in self.learners], axis=1)
        ended = arena.round_over()
        ends = None
        if ended.any():
            ends = RoundEnds(terminal=_views(observations, self.learners), state=self.arena.state(),
                             ratios=self._ratios(ended), rows=ended)  # fmt: skip
            arena.reset_arenas(np.flatnonzero(ended))
            self._new_round(ended)
            observations = arena.observations()
        self.observations = observations
        return _views(observations, self.learners), reward, done, truncated, ends

    def _ratios(self, ended: np.ndarray) -> np.ndarray:
        """The blue robots' score ratio per robot in each ended round (DESIGN 4.9)."""
        scores, sizes = self.arena.scores()[ended], self.arena.options.team_sizes
        blue, red = scores[:, : sizes[0]].mean(axis=1), scores[:, sizes[0] :].mean(axis=1)
        return np.array([score_ratio(float(b), float(r)) for b, r in zip(blue, red, strict=True)])

    def state(self) -> np.ndarray:
        return self.arena.state()


def _entrant(spec_text: str) -> Any:
    from aemadm_arena.tournament.entrants import resolve_spec

    return resolve_spec(spec_text)


def _views(observations: dict[str, BatchedObservation], learners: Sequence[str]) -> np.ndarray:
    """``(n, learners, 189)``: each learner's v1 vector (its masked dict's ``"observation"``)."""
    return np.stack([observations[a]["observation"] for a in learners], axis=1)


def _split(num_envs: int, share: float, others: int) -> tuple[int, list[int]]:
    """Arenas for past selves, and for each other member (at least one each)."""
    if others == 0:
        return num_envs, []

    def selves_of(n: int) -> int:
        return round(n * share)

    selves = selves_of(num_envs)
    rest = num_envs - selves
    if rest < others:
        least = next(n for n in range(num_envs, num_envs + 100 * others) if n - selves_of(n) >= others)
        raise ArgumentValueError(
            f"num_envs={num_envs} leaves {rest} arena(s) for {others} pool members besides past selves; "
            f"give at least {least} arenas or a smaller pool"
        )
    counts = [rest // others + (1 if k < rest % others else 0) for k in range(others)]
    return selves, counts


# -- the SB3 VecEnv -----------------------------------------------------------------------------------
class TeamVecEnv(SlotsVecEnv):
    """Every learning robot of every arena of the pool as one slot of an SB3 ``VecEnv`` (see the module
    docstring); ``centralised=True`` appends the arena's state to each slot's observation (MAPPO)."""

    def __init__(self, config: MarlTrainConfig, *, centralised: bool = False) -> None:
        pool = config.pool
        others = pool.others()
        selves, counts = _split(config.num_envs, pool.self_share, len(others))
        self.groups: list[_Group] = []
        if selves:
            self.groups.append(_Group("past selves", selves, config, None, 0))
        for k, (label, n) in enumerate(zip(others, counts, strict=True)):
            self.groups.append(_Group(label, n, config, _entrant(label), k + 1))
        self.centralised = centralised
        first = self.groups[0].arena
        learner = first.possible_agents[0]
        self.agent_action_space = first.action_space(learner)
        vector = cast(spaces.Box, cast(spaces.Dict, first.observation_space(learner))["observation"])
        self.obs_size = int(vector.shape[0])
        size = self.obs_size + (10 * len(first.possible_agents) if centralised else 0)
        low = np.full(size, -np.inf, dtype=np.float32)
        low[: self.obs_size] = vector.low
        high = np.full(size, np.inf, dtype=np.float32)
        high[: self.obs_size] = vector.high
        self.per_arena = config.learners()
        self.slices: list[slice] = []
        at = 0
        for group in self.groups:
            self.slices.append(slice(at, at + group.n * self.per_arena))
            at += group.n * self.per_arena
        super().__init__(at, spaces.Box(low, high, dtype=np.float32), self.agent_action_space)
        self._actions: np.ndarray | None = None
        self.round_ratios: list[tuple[str, float]] = []  # (member, blue's ratio per robot) of every ended round

    def add_self(self, agent: DeepAgent) -> None:
        """A snapshot of the policy joins the past selves."""
        for group in self.groups:
            if group.selves is not None:
                group.selves.add(agent)

    def members(self) -> tuple[str, ...]:
        return tuple(g.label for g in self.groups)

    def _slots(self, group: _Group, views: np.ndarray, state: np.ndarray | None = None) -> np.ndarray:
        flat = views.reshape(group.n * self.per_arena, -1)
        if not self.centralised:
            return flat
        state = np.repeat(group.state() if state is None else state, self.per_arena, axis=0)
        return np.concatenate([flat, state], axis=1)

    def reset(self) -> np.ndarray:
        out = []
        for group in self.groups:
            group.reset()
            out.append(self._slots(group, _views(group.observations, group.learners)))
        self._reset_seeds()
        self._reset_options()
        return np.concatenate(out).astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs).astype(np.int64)

    def step_wait(self) -> Any:
        assert self._actions is not None, "step_async() first"
        observations, rewards, dones = [], [], []
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for group, rows in zip(self.groups, self.slices, strict=True):
            actions = self._actions[rows].reshape(group.n, self.per_arena)
            views, reward, done, truncated, ends = group.step(actions)
            observations.append(self._slots(group, views))
            rewards.append(reward.reshape(-1))
            dones.append(done.reshape(-1))
            if ends is not None:
                terminal = self._slots(group, ends.terminal, ends.state)
                for i, ratio in zip(np.flatnonzero(ends.rows).tolist(), ends.ratios.tolist(), strict=True):
                    self.round_ratios.append((group.label, float(ratio)))
                    for k in range(self.per_arena):
                        slot = i * self.per_arena + k
                        infos[rows.start + slot] = {
                            "terminal_observation": terminal[slot],
                            "TimeLimit.truncated": bool(truncated[i, k]),
                            "score_ratio": float(ratio),
                        }
        return (np.concatenate(observations).astype(np.float32), np.concatenate(rewards).astype(np.float32),
                np.concatenate(dones), infos)  # fmt: skip

    def close(self) -> None:
        for group in self.groups:
            group.arena.close()

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        raise ArgumentValueError(f"TeamVecEnv has no per-slot method {method_name!r}")


# -- MAPPO's policy: the actor reads the robot's own observation, the critic the arena's state too -------
class _SplitExtractor(nn.Module):
    """SB3's ``MlpExtractor`` interface: ``policy_net`` on the first ``actor_inputs`` features, ``value_net``
    on all of them."""

    def __init__(self, actor: MlpExtractor, critic: MlpExtractor, actor_inputs: int) -> None:
        super().__init__()
        self.policy_net, self.value_net, self.actor_inputs = actor.policy_net, critic.value_net, actor_inputs
        self.latent_dim_pi, self.latent_dim_vf = actor.latent_dim_pi, critic.latent_dim_vf

    def forward(self, features: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        return self.forward_actor(features), self.forward_critic(features)

    def forward_actor(self, features: th.Tensor) -> th.Tensor:
        return self.policy_net(features[:, : self.actor_inputs])

    def forward_critic(self, features: th.Tensor) -> th.Tensor:
        return self.value_net(features)


class CentralisedCriticPolicy(ActorCriticPolicy):
    """SB3's ``MlpPolicy`` whose actor reads the first ``actor_inputs`` features (the robot's own
    observation) and whose critic reads them all (the observation and the arena's state). The actor's
    weights have the names and shapes of a plain ``MlpPolicy`` on the observation alone."""

    def __init__(self, *args: Any, actor_inputs: int, **kwargs: Any) -> None:
        self.actor_inputs = actor_inputs
        super().__init__(*args, **kwargs)

    def _build_mlp_extractor(self) -> None:
        actor = MlpExtractor(self.actor_inputs, self.net_arch, self.activation_fn, self.device)
        critic = MlpExtractor(self.features_dim, self.net_arch, self.activation_fn, self.device)
        self.mlp_extractor = _SplitExtractor(actor, critic, self.actor_inputs)


# -- training ---------------------------------------------------------------------------------------------
def actor_spaces() -> tuple[spaces.Space[Any], spaces.Discrete]:
    """The saved actor's spaces: a blue robot's of ``tank_arena_v1`` with vector observations and full
    actions, default options (any team size: v1's observation has a block for every other robot)."""
    from aemadm_arena.envs.tank_arena import spaces as arena_spaces

    options = spec.ArenaOptions.of(obs_type="vector", action_type="full")
    return arena_spaces.observation_space(options, 0, version=1), arena_spaces.action_space(options, 0, version=1)


def _actor(policy: Any, template: DeepAgent) -> DeepAgent:
    """A ``ppo`` DeepAgent acting as ``policy``'s actor (MAPPO's critic is not kept: it reads the state)."""
    agent = DeepAgent(template.name, template.observation_space, template.action_space, seed=template.seed,
                      params=template.settings)  # fmt: skip
    agent.env_id = ENV_ID
    agent.load_actor_from(policy)
    return agent


def _hyperparameters(config: MarlTrainConfig) -> tuple[dict[str, Any], dict[str, Any]]:
    from aemadm_arena.training.deep import _agent_and_hyperparameters
    from aemadm_arena.training.hyperparameters import MARL_HYPERPARAMETERS

    params = dict(config.params)
    if "features" in params or "deterministic" in params:
        raise ArgumentValueError(
            "ippo and mappo train on v1's raw vector and act greedily: no features or deterministic"
        )
    agent_params, hyper = _agent_and_hyperparameters("ppo", {**MARL_HYPERPARAMETERS, **params})
    for key in ("normalize_reward", "relative_reward"):
        if hyper.pop(key, False):
            raise ArgumentValueError(f"{key} is for TankDuel training, not ippo/mappo")
    return agent_params, hyper


def _record(config: MarlTrainConfig, hyper: dict[str, Any]) -> dict[str, Any]:
    """How the actor was trained, kept in its checkpoint."""
    pool = config.pool
    return {
        **hyper,
        "algorithm": config.algorithm,
        "team_sizes": ",".join(map(str, config.team_sizes)),
        "teammate": config.teammate,
        "num_envs": config.num_envs,
        "steps": config.steps,
        "seed": config.seed,
        "reward": config.reward,
        "pool": ",".join(("self", *pool.others())) if pool.self_share > 0 else ",".join(pool.others()),
        "pool_self_share": pool.self_share,
        "pool_keep": pool.keep,
        "pool_snapshot_every": pool.snapshot_every,
    }


Snapshot = Callable[[int, DeepAgent], None]


def train_marl(
    config: MarlTrainConfig, *, snapshots: Sequence[int] = (), on_snapshot: Snapshot | None = None
) -> MarlTrained:
    """Train ``config.algorithm`` (``ippo`` or ``mappo``) for ``config.steps`` SB3 timesteps; see the module
    docstring. The progress bar shows the steps and their rate. ``on_snapshot(steps, actor)`` is called
    once training reaches each of ``snapshots``; ``wall_s`` leaves out the time spent in it."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor

    from aemadm_arena.training.deep import _one_thread

    agent_params, hyper = _hyperparameters(config)
    with _one_thread():
        venv = TeamVecEnv(config, centralised=config.algorithm == "mappo")
        template = DeepAgent("ppo", *actor_spaces(), seed=config.seed,
                             params={**agent_params, "hyperparameters": _record(config, hyper)})  # fmt: skip
        policy_kwargs = template.policy_kwargs()
        policy: Any = "MlpPolicy"
        if venv.centralised:
            policy, policy_kwargs = CentralisedCriticPolicy, {**policy_kwargs, "actor_inputs": venv.obs_size}
        model = PPO(policy, VecMonitor(venv), seed=config.seed, device="cpu", policy_kwargs=policy_kwargs,
                    verbose=0, **hyper)  # fmt: skip
        venv.add_self(_actor(model.policy, template))
        start, paused = time.perf_counter(), [0.0]
        callback = _callback(config, venv, template, sorted(snapshots), on_snapshot, paused)
        model.learn(total_timesteps=config.steps, callback=callback)
        wall_s = time.perf_counter() - start - paused[0]
        agent = _actor(model.policy, template)
        venv.close()
        ratio = None
        if config.eval_rounds:
            ratio = tracker_ratio(agent, config.eval_rounds, derive(config.seed, (9,)), max_cycles=config.max_cycles)
    return MarlTrained(agent, ratio, venv.members(), wall_s, int(model.num_timesteps))


def _callback(
    config: MarlTrainConfig,
    venv: TeamVecEnv,
    template: DeepAgent,
    snapshots: list[int],
    on_snapshot: Snapshot | None,
    paused: list[float],
) -> Any:
    """A tqdm bar (steps, steps/s, the last rounds' score ratio), a snapshot into the past selves every
    ``pool.snapshot_every`` steps, and the caller's ``on_snapshot`` at its steps (its time in ``paused``)."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm import tqdm

    every = config.pool.snapshot_every

    class Progress(BaseCallback):
        def _on_training_start(self) -> None:
            self.bar = tqdm(total=config.steps, desc=f"train {config.algorithm}", unit="step", disable=None)
            self.next_snapshot = every

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            if self.num_timesteps >= self.next_snapshot:
                venv.add_self(_actor(self.model.policy, template))
                self.next_snapshot += every
            while snapshots and self.num_timesteps >= snapshots[0] and on_snapshot is not None:
                begun = time.perf_counter()
                on_snapshot(snapshots.pop(0), _actor(self.model.policy, template))
                paused[0] += time.perf_counter() - begun
            recent = venv.round_ratios[-200:]
            if recent and self.n_calls % 50 == 0:
                self.bar.set_postfix(ratio=f"{np.mean([r for _, r in recent]):.3f}", refresh=False)
            return True

        def _on_training_end(self) -> None:
            self.bar.close()

    return Progress()


def tracker_ratio(
    agent: DeepAgent,
    rounds: int,
    seed: int,
    team_sizes: tuple[int, int] = (1, 1),
    max_cycles: int = spec.MAX_CYCLES,
) -> float:
    """``agent``'s mean score ratio per robot over ``rounds`` rounds of ``TankDuel-v1`` against ``tracker``
    (one round in each of ``rounds`` batched arenas, arena ``i`` seeded ``seed + i``)."""
    envs = gym.make_vec(
        "aemadm_arena/TankDuel-v1", num_envs=integer(rounds, "rounds", minimum=1), opponent="tracker",
        team_sizes=team_sizes, obs_type=("vector", "paper"), action_type=("full", "paper"),
        masked_actions="hold_fire", max_cycles=max_cycles,
    )  # fmt: skip
    policy = agent.batch(rounds)
    assert policy is not None, "a ppo actor acts greedily"
    observations, _ = envs.reset(seed=seed)
    ratios = np.full(rounds, np.nan)
    reds = team_sizes[1]
    while np.isnan(ratios).any():
        acting = np.isnan(ratios)
        actions = policy.act(observations, acting)
        observations, _, terminated, truncated, infos = envs.step(actions)
        for i in np.flatnonzero((terminated | truncated) & acting).tolist():
            ratios[i] = score_ratio(float(infos["score"][i]), float(infos["opponents_score"][i]) / reds)
    envs.close()
    return float(ratios.mean())
