"""N tank arenas stepped together by compiled array code, each equal to a pymunk arena step for step.

```python
from aemadm_arena.envs.tank_arena.batched import BatchedTankArena
arena = BatchedTankArena(4096, team_sizes=(1, 1), obs_type="paper")
observations, infos = arena.reset(seed=0)           # arena i as TankArenaEnv().reset(seed=0 + i)
actions = {agent: arena.sample_actions(agent) for agent in arena.possible_agents}
observations, rewards, terminations, truncations, infos = arena.step(actions)
observations["blue_0"].shape                         # (4096,): one row per arena
```

The batched API is PettingZoo's parallel one with an array of shape ``(N, ...)`` where a single env has
one value, as VMAS keeps its per-agent tensors: ``observations[agent]`` (a ``dict`` of arrays for a
masked observation), ``rewards[agent]``, ``terminations[agent]``, ``truncations[agent]`` and the infos'
fields (``infos[agent]["score"]``, ``infos[agent]["events"]["hits"]``, ...). Where a single env would
not return an agent (it was done before the step), ``infos[agent]["live"]`` is False and its values are
zeros. The spaces are a single arena's (:meth:`observation_space`), and ``state()`` gives ``(N, 10 R)``.

Autoreset (``autoreset=True``, Gymnasium's ``NEXT_STEP``): an arena whose round ended at the last step
is reset by the next ``step`` instead of stepped, returning its first observations with zero rewards
(its actions are ignored); ``infos[agent]["reset"]`` marks those arenas. With ``autoreset=False`` an
ended arena stays as it is until :meth:`reset_arenas`.

Exactness: arena ``i`` reset with ``seed=s`` is ``TankArenaEnv(...).reset(seed=s + i)``, and every step
gives the same observations, rewards, ends, scores and events as that env given the same actions,
bit for bit (``tests/envs/tank_arena/test_batched.py`` and ``benchmarks/check_batched.py``). The one
deliberate difference is listed on the env's page: a robot at fault against two robots in one tick rams
the lower-indexed one (pymunk: the first of its spatial tree).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from numpy.typing import ArrayLike, NDArray

from aemadm_arena import arena_spec as spec
from aemadm_arena._pcg64 import ROW, to_generator, to_row
from aemadm_arena._validate import env_seed, integer
from aemadm_arena.envs.tank_arena import _kernels as k
from aemadm_arena.envs.tank_arena import spaces as arena_spaces
from aemadm_arena.envs.tank_arena.env import MOVE_DISTANCE, TURN_ANGLE, fixed_starts, start_poses
from aemadm_arena.envs.tank_arena.result import TEAMS
from aemadm_arena.envs.tank_arena.rules import RULES, Rules
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = ["BatchedInfo", "BatchedObservation", "BatchedTankArena", "arena_row", "bytes_per_arena"]

_EVENT_NAMES = ("hits", "hit_by", "rams", "rammed_by")
_COMPONENTS = ("attack", "evade", "avoid_collision")


def _bullet_slots(rules: Rules) -> int:
    """Bullets one robot can have in flight at once: its longest flight over its shortest time between
    shots (both from the rules), plus one."""
    slowest = rules.bullet_speed(rules.max_bullet_power)
    if slowest <= 0:
        raise ArgumentValueError(
            f"the batched arena needs bullets that move: Rules.max_bullet_power {rules.max_bullet_power} gives "
            f"speed {slowest} (20 - 3 p); use max_bullet_power < 20 / 3"
        )
    flight = math.ceil(math.hypot(rules.arena_width, rules.arena_height) / slowest) + 1
    if rules.gun_cooling_rate <= 0:
        return 1
    between = max(1, math.floor(rules.gun_heat(rules.min_bullet_power) / rules.gun_cooling_rate))
    return math.ceil(flight / between) + 1


_OUTPUTS = ("_paper_out", "_vector_out")  # the observations; everything else of the layout is the state


def _layout(team_sizes: tuple[int, int], rules: Rules, vector_size: int) -> dict[str, tuple[tuple[int, ...], Any]]:
    """Every per-arena array of a batch: its name, its shape without the leading ``num_envs`` axis, its dtype.
    The batch allocates these, and :func:`bytes_per_arena` counts them, so the estimate is the allocation."""
    r = sum(team_sizes)
    bullets = r * _bullet_slots(rules)
    return {
        "_rf": ((r, k.N_RF), np.float64),  # robots' floats
        "_ri": ((r, k.N_RI), np.int8),  # robots' flags
        "_ai": ((k.N_AI,), np.int64),
        "_af": ((k.N_AF,), np.float64),
        "_bf": ((bullets, k.N_BF), np.float64),
        "_bi": ((bullets, k.N_BI), np.int64),
        "_dd": ((r, r), np.float64),  # damage dealt, by robot and victim
        "_ev": ((r, k.N_EV), np.int32),
        "_comp": ((r, len(_COMPONENTS)), np.float64),
        "_rng": ((ROW,), np.uint64),
        "_seeded": ((), np.bool_),  # whether the arena's stream is in its rng row (it was reset once)
        "_rewards": ((r,), np.float64),
        "_terminated": ((r,), np.bool_),
        "_truncated": ((r,), np.bool_),
        "_scores": ((r,), np.float64),  # every robot's score total, written by the step kernel and reset
        "_needs_reset": ((), np.bool_),
        "_everyone": ((), np.bool_),  # two constant masks over the arenas (made ones and zeros)
        "_nobody": ((), np.bool_),
        "_paper_out": ((r,), np.int64),
        "_vector_out": ((r, vector_size), np.float32),
    }


def bytes_per_arena(team_sizes: tuple[int, int], rules: Rules = RULES, obs_bytes: int = 0) -> int:
    """The memory one arena of a batch takes: its state arrays and ``obs_bytes`` of observations."""
    layout = _layout(team_sizes, rules, 0)
    state = sum(math.prod(shape) * np.dtype(dtype).itemsize for name, (shape, dtype) in layout.items()
                if name not in _OUTPUTS)  # fmt: skip
    return state + obs_bytes


def arena_row(observations: Any, i: int) -> Any:
    """Arena ``i``'s observation out of one agent's batched observations, as a single env returns it: a
    masked dict's fields row by row, a paper state as ``np.int64``."""
    if isinstance(observations, dict):
        return {key: value[i] for key, value in observations.items()}
    value = observations[i]
    return np.int64(value) if np.ndim(value) == 0 else value


def _available_memory() -> int | None:
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not on Linux
        return None


#: one agent's observations in every arena: an ``(N, ...)`` array, or PettingZoo's ``{"observation",
#: "action_mask"}`` of such arrays
BatchedObservation = NDArray[Any] | dict[str, NDArray[Any]]
#: one agent's infos in every arena: ``(N,)`` arrays, and dicts of them (``reward_components``, ``events``)
BatchedInfo = dict[str, NDArray[Any] | dict[str, NDArray[Any]]]


class BatchedTankArena:
    """``num_envs`` tank arenas with one set of options (see the module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {"name": "tank_arena_v0_batched", "autoreset_mode": "NextStep"}
    # the per-arena arrays (:func:`_layout`), each with a leading num_envs axis
    _rf: np.ndarray
    _ri: np.ndarray
    _ai: np.ndarray
    _af: np.ndarray
    _bf: np.ndarray
    _bi: np.ndarray
    _dd: np.ndarray
    _ev: np.ndarray
    _comp: np.ndarray
    _rng: np.ndarray
    _seeded: np.ndarray
    _rewards: np.ndarray
    _terminated: np.ndarray
    _truncated: np.ndarray
    _scores: np.ndarray
    _needs_reset: np.ndarray
    _everyone: np.ndarray
    _nobody: np.ndarray
    _paper_out: np.ndarray
    _vector_out: np.ndarray

    def __init__(
        self,
        num_envs: int,
        options: spec.ArenaOptions | None = None,
        *,
        rules: Rules = RULES,
        action_ticks: int = 1,
        autoreset: bool = True,
        version: int = 0,
        **arena_kwargs: Any,
    ) -> None:
        self.num_envs = integer(num_envs, "num_envs", minimum=1)
        if version not in (0, 1):
            raise ArgumentValueError(f"version must be 0 (tank_arena_v0) or 1 (tank_arena_v1); got {version!r}")
        self.version = version
        if options is not None and arena_kwargs:
            raise ArgumentValueError(
                f"give options or the arena's keyword arguments, not both; got {sorted(arena_kwargs)}"
            )
        for name in ("render_mode", "event_names", "flat_infos"):
            if arena_kwargs.get(name):
                raise ArgumentValueError(f"the batched arena has no {name}; use the PettingZoo env for it")
            arena_kwargs.pop(name, None)
        self.options = options if options is not None else spec.ArenaOptions(**arena_kwargs)
        if not isinstance(self.options, spec.ArenaOptions):
            raise ArgumentTypeError(f"options must be an ArenaOptions; got {type(self.options).__name__}")
        if not isinstance(rules, Rules):
            raise ArgumentTypeError(f"rules must be a Rules instance; got {type(rules).__name__}")
        if not isinstance(autoreset, bool):
            raise ArgumentTypeError(f"autoreset must be a bool; got {type(autoreset).__name__}")
        self.rules, self.autoreset = rules, autoreset
        self.action_ticks = integer(action_ticks, "action_ticks", minimum=1)
        sizes = self.options.team_sizes
        self.possible_agents = [f"{team}_{i}" for team, n in zip(TEAMS, sizes, strict=True) for i in range(n)]
        self._team = np.array([0] * sizes[0] + [1] * sizes[1], dtype=np.int64)
        self._paper_obs = np.array([self.options.side(t)[0] is spec.ObsType.PAPER for t in self._team], np.int8)
        self._paper_act = np.array([self.options.side(t)[1] is spec.ActionType.PAPER for t in self._team], np.int8)
        self._observation_spaces = {
            a: arena_spaces.observation_space(self.options, int(t), rules, self.action_ticks, version)
            for a, t in zip(self.possible_agents, self._team, strict=True)
        }
        self._action_spaces = {
            a: arena_spaces.action_space(self.options, int(t), version)
            for a, t in zip(self.possible_agents, self._team, strict=True)
        }
        self._slots = max(sizes)
        self._allocate(self._check_memory())
        #: what an autoreset does to the arenas it restarts (None: reset_arenas, each generator's next draws);
        #: a wrapper whose single env seeds its arena itself (TankDuel) sets it
        self.autoreset_hook: Callable[[np.ndarray], None] | None = None

    # -- set-up --------------------------------------------------------------------------------------
    def _check_memory(self) -> int:
        robots = len(self.possible_agents)
        obs_bytes = robots * (8 + 4 * self._vector_size() + arena_spaces.full_actions(self.version)) * 2
        per_arena = bytes_per_arena(self.options.team_sizes, self.rules, obs_bytes)
        needed, available = per_arena * self.num_envs, _available_memory()
        if available is not None and needed > available:
            raise ArgumentValueError(
                f"num_envs={self.num_envs} needs about {needed / 2**20:,.0f} MiB ({per_arena:,} bytes an arena) and "
                f"{available / 2**20:,.0f} MiB is free; use at most {max(1, available // per_arena):,} arenas"
            )
        return _bullet_slots(self.rules) * robots

    def _allocate(self, bullets: int) -> None:
        n, r, rules = self.num_envs, len(self.possible_agents), self.rules
        for name, (shape, dtype) in _layout(self.options.team_sizes, rules, self._vector_size()).items():
            setattr(self, name, np.zeros((n, *shape), dtype=dtype))
        self._generators: list[np.random.Generator | None] = [None] * n
        self._starts = self._fixed_starts()
        enemies = [[j for j in range(r) if self._team[j] != self._team[i]] for i in range(r)]
        self._enemies = np.array([e + [0] * (r - len(e)) for e in enemies], dtype=np.int64)
        self._n_enemies = np.array([len(e) for e in enemies], dtype=np.int64)
        self._team_size = np.array(self.options.team_sizes, dtype=np.int64)
        cfg = np.zeros(k.N_CFG)
        cfg[[k.C_WIDTH, k.C_HEIGHT, k.C_SIZE, k.C_HALF]] = (
            rules.arena_width,
            rules.arena_height,
            rules.robot_size,
            rules.half_size,
        )
        cfg[[k.C_MAX_VEL, k.C_ACCEL, k.C_DECEL]] = rules.max_velocity, rules.acceleration, rules.deceleration
        cfg[[k.C_TURN_DEG, k.C_SLOWDOWN_DEG, k.C_GUN_RATE]] = (
            rules.max_turn_rate_deg,
            rules.turn_rate_slowdown_deg,
            rules.gun_turn_rate,
        )
        cfg[[k.C_MIN_POWER, k.C_MAX_POWER, k.C_RADIUS, k.C_COOLING]] = (
            rules.min_bullet_power, rules.max_bullet_power, rules.bullet_radius, rules.gun_cooling_rate
        )  # fmt: skip
        cfg[[k.C_HIT_DAMAGE, k.C_HIT_BONUS, k.C_INACTIVITY_ENERGY, k.C_ZAP]] = (
            rules.robot_hit_damage, rules.robot_hit_bonus, rules.inactivity_energy, rules.inactivity_zap
        )  # fmt: skip
        cfg[[k.C_SURVIVAL, k.C_LAST_SURVIVOR, k.C_BULLET_KILL, k.C_RAM_KILL, k.C_DISABLED]] = (
            rules.survival_score, rules.last_survivor_bonus, rules.bullet_kill_bonus, rules.ram_kill_bonus,
            rules.disabled_energy,
        )  # fmt: skip
        cfg[[k.C_INITIAL_ENERGY, k.C_INITIAL_HEAT]] = rules.initial_energy, rules.initial_gun_heat
        cfg[k.C_DIAGONAL] = math.hypot(rules.arena_width, rules.arena_height)
        cfg[[k.C_MOVE, k.C_TURN_ANGLE, k.C_TWO_PI, k.C_DEG, k.C_HALF_PI]] = (
            MOVE_DISTANCE, TURN_ANGLE, 2.0 * math.pi, math.pi / 180.0, math.pi / 2
        )  # fmt: skip
        cfg[k.C_GUN_TURNS : k.C_GUN_TURNS + k.N_GUN_V1] = [math.radians(d) for d in spec.GUN_TURNS_DEG_V1]
        self._cfg = cfg
        icfg = np.zeros(k.N_ICFG, dtype=np.int64)
        icfg[k.I_ROBOTS], icfg[k.I_BULLETS] = r, bullets
        icfg[k.I_FRIENDLY_FIRE], icfg[k.I_ACTION_TICKS] = int(self.options.friendly_fire), self.action_ticks
        icfg[k.I_MAX_CYCLES] = self.options.max_cycles
        icfg[k.I_KEEP_DEAD] = int(self.options.dead_agents is spec.DeadAgents.KEEP)
        icfg[k.I_INACTIVITY_TIME], icfg[k.I_GUNNERS] = rules.inactivity_time, int(self._paper_act.any())
        icfg[k.I_VERSION] = self.version
        self._icfg = icfg
        # the kernels' scratch (they allocate nothing: aemadm_arena._jit)
        self._order = np.empty(max(r, bullets) + 1, dtype=np.int64)
        self._deaths = np.empty(r, dtype=np.int64)
        self._distances = np.empty(r)
        self._keep_dead = bool(icfg[k.I_KEEP_DEAD])
        self._raise_masked = self.options.masked_actions is spec.MaskedActions.RAISE
        self._mask_in_obs = self.options.action_mask_in is not spec.MaskIn.INFOS
        self._mask_in_info = self.options.action_mask_in is not spec.MaskIn.OBSERVATION
        self._everyone[:] = True

    # -- spaces ---------------------------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Space[Any]:
        """One arena's observation space for ``agent`` (a batch of it has a leading ``num_envs`` axis)."""
        return self._observation_spaces[self._check_agent(agent)]

    def action_space(self, agent: str) -> spaces.Discrete:
        """One arena's action space for ``agent``."""
        return self._action_spaces[self._check_agent(agent)]

    def _check_agent(self, agent: str) -> str:
        if agent not in self._observation_spaces:
            raise ArgumentValueError(f"unknown agent {agent!r}; the agents are {', '.join(self.possible_agents)}")
        return agent

    # -- reset ----------------------------------------------------------------------------------------
    def reset(
        self, seed: int | Sequence[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, BatchedObservation], dict[str, BatchedInfo]]:
        """Start a round in every arena: arena ``i`` seeded ``seed + i`` (or ``seed[i]`` for a sequence)."""
        seeds = self._seeds(seed)
        self.reset_arenas(np.arange(self.num_envs), seeds)
        live = np.ones((self.num_envs, len(self.possible_agents)), dtype=bool)
        return self._observations(self._everyone), self._infos(live, reset=self._everyone)

    def _seeds(self, seed: Any) -> list[int | None]:
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != self.num_envs:
                raise ArgumentValueError(
                    f"seed must be an int or {self.num_envs} ints (one per arena); got {len(seed)}"
                )
            return [env_seed(s) for s in seed]
        first = env_seed(seed)
        assert first is not None
        return [first + i for i in range(self.num_envs)]

    def reset_arenas(self, indices: Sequence[int] | np.ndarray, seeds: Sequence[int | None] | None = None) -> None:
        """Start a new round in the arenas ``indices`` (each with its seed, or its generator's next draws)."""
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        if indices.size and (indices.min() < 0 or indices.max() >= self.num_envs):
            raise ArgumentValueError(f"arena indices must be in [0, {self.num_envs}); got {indices.tolist()}")
        seeds = [None] * indices.size if seeds is None else list(seeds)
        if not indices.size:
            return
        if self._starts is not None and all(seed is None for seed in seeds) and self._seeded[indices].all():
            poses = self._drawn_poses(indices)  # an autoreset: the next draws of each arena's stream, compiled
        else:
            poses = np.array([self._start_poses(n, seed) for n, seed in zip(indices.tolist(), seeds, strict=True)])
        self._start_rounds(indices, poses)
        self._needs_reset[indices] = False
        mask = np.zeros(self.num_envs, dtype=bool)
        mask[indices] = True
        self._observe(mask)

    def _start_poses(self, n: int, seed: int | None) -> list[tuple[float, float, float]]:
        """Arena ``n``'s start poses, drawn as a single env draws them, from its seed or its generator."""
        generator = self._generators[n]
        if seed is not None or generator is None:
            generator, _ = seeding.np_random(seed)
            self._generators[n] = generator
        else:
            to_generator(self._rng[n], generator)
        poses = start_poses(self.rules, self.options.team_sizes, str(self.options.formation), generator)
        to_row(generator, self._rng[n])
        self._seeded[n] = True
        return poses

    def _fixed_starts(self) -> tuple[np.ndarray, ...] | None:
        """The start geometry of a fixed formation as arrays: the centres' bounds (blue x, blue y, red x,
        red y), every robot's offsets and facing, and its team; None for ``random`` (drawn in Python)."""
        starts = fixed_starts(self.rules, self.options.team_sizes, str(self.options.formation))
        if starts is None:
            return None
        low = np.array([v for t in starts for v in (t.low_x, t.low_y)])
        high = np.array([v for t in starts for v in (t.high_x, t.high_y)])
        x_offsets = np.array([t.mirror * dx for t in starts for dx, _ in t.offsets])
        y_offsets = np.array([dy for t in starts for _, dy in t.offsets])
        facing = np.array([t.facing for t in starts for _ in t.offsets])
        team = np.array([i for i, t in enumerate(starts) for _ in t.offsets], dtype=np.int64)
        return low, high, x_offsets, y_offsets, facing, team

    def _drawn_poses(self, indices: np.ndarray) -> np.ndarray:
        """:func:`start_poses` of a fixed formation for the arenas ``indices``, from their streams: the same
        draws, in the same order, on the same doubles (``tests/envs/tank_arena/test_batched.py``)."""
        assert self._starts is not None
        low, high, x_offsets, y_offsets, facing, team = self._starts
        centres = np.empty((indices.size, 4))
        k.start_centres(indices, self._rng, low, high, centres)
        poses = np.empty((indices.size, team.size, 3))
        poses[:, :, 0] = centres[:, 2 * team] + x_offsets
        poses[:, :, 1] = centres[:, 2 * team + 1] + y_offsets
        poses[:, :, 2] = facing
        return poses

    def _start_rounds(self, indices: np.ndarray, poses: np.ndarray) -> None:
        """The arenas ``indices`` at the start of a round, their robots at ``poses`` ``(len, robots, 3)``."""
        rf, ri, rules = self._rf, self._ri, self.rules
        masked = ri[indices, :, k.MASKED]  # v0's reset info repeats the last step's masked_action (kept as it is)
        rf[indices] = 0.0
        ri[indices] = 0
        ri[indices, :, k.MASKED] = masked
        for field, column in ((k.X, 0), (k.Y, 1), (k.HEADING, 2), (k.GUN, 2)):
            rf[indices, :, field] = poses[:, :, column]
        rf[indices, :, k.ENERGY] = rules.initial_energy
        rf[indices, :, k.HEAT] = rules.initial_gun_heat
        ri[indices, :, k.ALIVE] = 1
        ri[indices, :, k.ACTIVE] = 1
        self._ai[indices] = 0
        self._ai[indices, k.WINNER] = -1
        for array in (self._af, self._bi, self._dd, self._scores, self._ev, self._comp):
            array[indices] = 0

    # -- step -----------------------------------------------------------------------------------------
    def step(
        self, actions: Mapping[str, ArrayLike]
    ) -> tuple[
        dict[str, BatchedObservation],
        dict[str, NDArray[np.float64]],
        dict[str, NDArray[np.bool_]],
        dict[str, NDArray[np.bool_]],
        dict[str, BatchedInfo],
    ]:
        """One env step of every arena (arenas that ended at the last step are reset instead, with
        ``autoreset``); ``actions[agent]`` is an int array of shape ``(num_envs,)``."""
        if self._generators[0] is None:
            raise RuntimeError("step() called before reset()")
        resetting = self._needs_reset.copy() if self.autoreset else self._nobody
        live = self._ri[:, :, k.ACTIVE] != 0
        stepping = live.any(axis=1) & ~resetting
        if not self.autoreset and not stepping.any():
            raise RuntimeError("step() called after every arena's round is over; call reset() or reset_arenas()")
        commands, masked = self._commands(actions, stepping, live)
        failed = k.step_arenas(
            stepping, commands, self._rf, self._ri, self._ai, self._af, self._bf, self._bi, self._dd, self._team,
            self._team_size, self._paper_act, self._enemies, self._n_enemies, self._ev, self._comp, self._rewards,
            self._terminated, self._truncated, self._scores, self._rng, self._cfg, self._icfg, self._order,
            self._deaths,
        )  # fmt: skip
        if failed >= 0:
            raise RuntimeError(f"arena {failed}: more bullets in flight than its {self._icfg[k.I_BULLETS]} slots")
        self._ri[stepping, :, k.MASKED] = masked[stepping]
        reset_now = np.flatnonzero(resetting)
        if reset_now.size:
            (self.autoreset_hook or self.reset_arenas)(reset_now)
        self._observe(stepping)
        ended = stepping & (self._ri[:, :, k.ACTIVE] == 0).all(axis=1)
        self._needs_reset |= ended
        was_live = live & stepping[:, None]
        if reset_now.size:
            was_live[reset_now] = True
        observations = self._observations(self._everyone)
        rewards, terminations, truncations = {}, {}, {}
        for r, agent in enumerate(self.possible_agents):
            rewards[agent] = np.where(stepping, self._rewards[:, r], 0.0)
            terminations[agent] = self._terminated[:, r] & stepping
            truncations[agent] = self._truncated[:, r] & stepping
        return observations, rewards, terminations, truncations, self._infos(was_live, reset=resetting.copy())

    def _commands(
        self, actions: Mapping[str, ArrayLike], stepping: np.ndarray, live: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The checked actions as commands (-1: none), and which were masked and held fire."""
        if not isinstance(actions, dict):
            raise ArgumentTypeError(
                f"actions must be a dict agent -> array of {self.num_envs} ints; got {type(actions).__name__}"
            )
        for agent in actions:
            self._check_agent(agent)
        n = self.num_envs
        commands = np.full((n, len(self.possible_agents)), -1, dtype=np.int64)
        masked = np.zeros((n, len(self.possible_agents)), dtype=np.int8)
        alive = self._ri[:, :, k.ALIVE] != 0
        for r, agent in enumerate(self.possible_agents):
            acting = stepping & live[:, r] & alive[:, r]
            if agent not in actions:
                if acting.any():
                    raise ArgumentValueError(
                        f"missing actions for {agent!r}: it is live in arena {int(np.argmax(acting))}"
                    )
                continue
            action = self._action_array(agent, actions[agent])
            limit = int(self._action_spaces[agent].n)
            bad = acting & ((action < 0) | (action >= limit))
            if bad.any():
                i = int(np.argmax(bad))
                raise ArgumentValueError(
                    f"arena {i}: action for {agent!r} must be an int in [0, {limit}); got {int(action[i])}"
                )
            if not self._paper_act[r]:
                hot = (self._rf[:, r, k.HEAT] > 0) | (self._rf[:, r, k.ENERGY] == 0)
                blocked = acting & hot & (action % len(spec.FIRE_POWERS) != 0)
                if blocked.any():
                    if self._raise_masked:
                        i = int(np.argmax(blocked))
                        raise ArgumentValueError(
                            f"arena {i}: action {int(action[i])} for {agent!r} is masked out "
                            "(the gun is hot or energy is 0)"
                        )
                    action = np.where(blocked, action - action % len(spec.FIRE_POWERS), action)
                    masked[:, r] = blocked
            commands[:, r] = np.where(acting, action, -1)
        return commands, masked

    def _action_array(self, agent: str, value: Any) -> np.ndarray:
        array = np.asarray(value)
        if array.shape != (self.num_envs,) or array.dtype.kind not in "iu":
            raise ArgumentValueError(
                f"actions[{agent!r}] must be an int array of shape ({self.num_envs},); got "
                f"{array.dtype} of shape {array.shape}"
            )
        return array.astype(np.int64, copy=False)

    # -- observations and infos -------------------------------------------------------------------------
    def _observe(self, mask: np.ndarray) -> None:
        if self.version == 1:
            k.observe_v1(mask, self._rf, self._ri, self._paper_obs, self._team, self._enemies, self._n_enemies,
                         self._paper_out, self._vector_out, self._cfg, self._icfg, self._order,
                         self._distances)  # fmt: skip
            return
        k.observe(mask, self._rf, self._ri, self._paper_obs, self._enemies, self._n_enemies, self._slots,
                  self._paper_out, self._vector_out, self._cfg, self._icfg)  # fmt: skip

    def _vector_size(self) -> int:
        return spec.vector_size_v1() if self.version == 1 else spec.vector_size(self._slots)

    def set_hold_fire(self, agents: Sequence[str]) -> None:
        """v1: the robots (of ``paper`` actions) the shared gunner never aims or fires for, in every arena."""
        if self.version != 1:
            raise ArgumentValueError("hold_fire is tank_arena_v1's (v0's gunner serves every paper-action robot)")
        for agent in agents:
            self._check_agent(agent)
        for r, agent in enumerate(self.possible_agents):
            if self._paper_act[r]:
                self._paper_act[r] = k.HOLDING if agent in agents else k.PAPER

    def action_masks(self) -> np.ndarray:
        """``(num_envs, robots, actions)`` int8: the env's ``action_mask`` of every robot in every arena."""
        alive = self._ri[:, :, k.ALIVE] != 0
        hot = (self._rf[:, :, k.HEAT] > 0) | (self._rf[:, :, k.ENERGY] == 0) | ~alive
        n_actions = max(int(s.n) for s in self._action_spaces.values())
        mask = np.ones((self.num_envs, len(self.possible_agents), n_actions), dtype=np.int8)
        fire = np.arange(n_actions) % len(spec.FIRE_POWERS) != 0
        full = self._paper_act == 0
        mask[:, :, fire] = np.where((hot & full[None, :])[:, :, None], 0, 1)
        if self._keep_dead:
            mask[:, :, 1:] = np.where(alive[:, :, None], mask[:, :, 1:], 0)
        return mask

    def action_mask(self, agent: str) -> np.ndarray:
        """``(num_envs, n)`` int8: ``agent``'s allowed actions in every arena."""
        r = self.possible_agents.index(self._check_agent(agent))
        return self.action_masks()[:, r, : int(self._action_spaces[agent].n)]

    def sample_actions(self, agent: str, rng: np.random.Generator | None = None) -> np.ndarray:
        """A uniformly random allowed action for ``agent`` in every arena."""
        rng = rng if rng is not None else np.random.default_rng()
        mask = self.action_mask(agent).astype(bool)
        u = rng.random(mask.shape) * mask
        return np.argmax(u, axis=1).astype(np.int64)

    def _observations(self, mask: np.ndarray) -> dict[str, BatchedObservation]:
        out: dict[str, BatchedObservation] = {}
        masks = self.action_masks() if not self._paper_act.all() else None
        for r, agent in enumerate(self.possible_agents):
            base = self._paper_out[:, r].copy() if self._paper_obs[r] else self._vector_out[:, r].copy()
            if self._paper_act[r] or not self._mask_in_obs:
                out[agent] = base
            else:
                assert masks is not None
                out[agent] = {"observation": base, "action_mask": masks[:, r].copy()}
        return out

    def scores(self) -> np.ndarray:
        """``(num_envs, robots)``: every robot's Robocode score of the round so far."""
        return self._scores.copy()

    def _infos(self, live: np.ndarray, reset: np.ndarray) -> dict[str, BatchedInfo]:
        masks = self.action_masks() if not self._paper_act.all() and self._mask_in_info else None
        robots, n = len(self.possible_agents), self.num_envs
        comp = np.empty((robots, len(_COMPONENTS), n))
        events = np.empty((robots, len(_EVENT_NAMES) + 1, n), dtype=np.int64)
        floats = np.empty((robots, 2, n))
        flags = np.empty((robots, 5, n), dtype=np.bool_)
        k.fill_infos(live, reset, self._rf, self._ri, self._ai, self._scores, self._comp, self._ev, comp, events,
                     floats, flags)  # fmt: skip
        infos: dict[str, BatchedInfo] = {}
        for r, agent in enumerate(self.possible_agents):
            info: BatchedInfo = {
                "reward_components": dict(zip(_COMPONENTS, comp[r], strict=True)),
                "energy": floats[r, 0],
                "score": floats[r, 1],
                "alive": flags[r, 0],
                "disabled": flags[r, 1],
                "masked_action": flags[r, 2],
                "events": dict(zip((*_EVENT_NAMES, "deaths"), events[r], strict=True)),
                "live": flags[r, 3],
                "reset": flags[r, 4],
            }
            if masks is not None and not self._paper_act[r]:
                info["action_mask"] = masks[:, r].copy()
            infos[agent] = info
        return infos

    def state(self) -> np.ndarray:
        """``(num_envs, 10 robots)`` float32: the env's ``state()`` of every arena."""
        rf, rules = self._rf, self.rules
        heading, gun = rf[:, :, k.HEADING], rf[:, :, k.GUN]
        columns = [
            2 * rf[:, :, k.X] / rules.arena_width - 1, 2 * rf[:, :, k.Y] / rules.arena_height - 1,
            np.sin(heading), np.cos(heading), rf[:, :, k.VEL] / rules.max_velocity,
            rf[:, :, k.ENERGY] / rules.initial_energy, rf[:, :, k.HEAT] / rules.initial_gun_heat,
            np.sin(gun), np.cos(gun), (self._ri[:, :, k.ALIVE] != 0).astype(np.float64),
        ]  # fmt: skip
        return np.stack(columns, axis=2).reshape(self.num_envs, -1).astype(np.float32)

    def live(self, agent: str) -> np.ndarray:
        """``(num_envs,)`` bool: the arenas where ``agent`` acts at the next step (in the round and alive)."""
        r = self.possible_agents.index(self._check_agent(agent))
        return (self._ri[:, r, k.ACTIVE] != 0) & (self._ri[:, r, k.ALIVE] != 0) & ~self._needs_reset

    def observations(self) -> dict[str, BatchedObservation]:
        """Every agent's current observation in every arena (what the last ``step`` or reset returned)."""
        return self._observations(self._everyone)

    def round_over(self) -> np.ndarray:
        """``(num_envs,)`` bool: the arenas whose round is over (or truncated): every agent done."""
        return (self._ri[:, :, k.ACTIVE] == 0).all(axis=1)

    def close(self) -> None:
        """Nothing to release (no window, no process); kept for the env protocol."""
