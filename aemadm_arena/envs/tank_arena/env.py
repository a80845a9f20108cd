"""The tank arena as a PettingZoo ``ParallelEnv``; its docs page is :mod:`aemadm_arena.envs.tank_arena_v0`."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any, ClassVar, cast

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv

from aemadm_arena import arena_spec as spec
from aemadm_arena._validate import choice, env_seed, integer
from aemadm_arena.envs.tank_arena import spaces as arena_spaces
from aemadm_arena.envs.tank_arena.replay import Frame
from aemadm_arena.envs.tank_arena.result import TEAMS, RoundResult
from aemadm_arena.envs.tank_arena.rules import RULES, Rules, normal_relative_angle
from aemadm_arena.envs.tank_arena.world import Robot, TickEvents, World
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = ["FORMATIONS", "TankArenaEnv", "start_poses"]

FORMATIONS = spec.FORMATIONS
OBS_TYPES = spec.ObsType.values()
ACTION_TYPES = spec.ActionType.values()
MOVE_DISTANCE = 100.0  # px a forward/backward macro asks for (Robocode's setAhead(100))
TURN_ANGLE = math.radians(30.0)  # a turn macro asks for 30 degrees (Robocode's setTurnRight(30))
FORMATION_SPACING = 60.0
SUBTASK_REWARDS = {"hit": 3.0, "hit_by": -3.0, "collision": -2.0}


class MaskedDiscrete(spaces.Discrete):
    """A ``Discrete`` whose ``sample()`` without a mask draws among the actions allowed right now.

    The env's strictness stays (a masked action raises), while checkers and random baselines that call
    ``action_space(agent).sample()`` get valid actions.
    """

    def __init__(self, n: int, current_mask: Callable[[], np.ndarray | None]) -> None:
        super().__init__(n)
        self._current_mask = current_mask

    def sample(self, mask: Any = None, probability: Any = None) -> np.int64:
        if mask is None and probability is None:
            mask = self._current_mask()
        return super().sample(mask=mask, probability=probability)

    def __reduce__(self) -> Any:  # copies and pickles are plain Discrete spaces
        return (spaces.Discrete, (int(self.n),))


def gunner_power(distance: float) -> float:
    """The scripted gunner's fire power by distance: 3 under 200 px, 2 under 400 px, else 1."""
    return 3.0 if distance < 200 else 2.0 if distance < 400 else 1.0


class TankArenaEnv(ParallelEnv):
    """Robocode-rules tank battle; see :mod:`aemadm_arena.envs.tank_arena_v0` for the full docs."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": "tank_arena_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": 30,
        "is_parallelizable": True,
    }

    options: spec.ArenaOptions  # every option below is read from it

    # the options as the keyword arguments give them (plain strings), read-only: self.options owns them
    @property
    def team_sizes(self) -> tuple[int, int]:
        return self.options.team_sizes

    @property
    def formation(self) -> str:
        return str(self.options.formation)

    @property
    def obs_type(self) -> str | tuple[str, str]:
        return self.options.kwargs()["obs_type"]

    @property
    def action_type(self) -> str | tuple[str, str]:
        return self.options.kwargs()["action_type"]

    @property
    def friendly_fire(self) -> bool:
        return self.options.friendly_fire

    @property
    def max_cycles(self) -> int:
        return self.options.max_cycles

    @max_cycles.setter
    def max_cycles(self, value: int) -> None:  # PettingZoo's convention (its parallel_api_test sets it)
        self.options = dataclasses.replace(self.options, max_cycles=value)

    @property
    def masked_actions(self) -> str:
        return str(self.options.masked_actions)

    @property
    def dead_agents(self) -> str:
        return str(self.options.dead_agents)

    @property
    def action_mask_in(self) -> str:
        return str(self.options.action_mask_in)

    def __init__(
        self,
        team_sizes: Sequence[int] = (1, 1),
        formation: str = "line",
        obs_type: str | Sequence[str] = "paper",
        action_type: str | Sequence[str] = "paper",
        friendly_fire: bool = False,
        max_cycles: int = spec.MAX_CYCLES,
        action_ticks: int = 1,
        rules: Rules = RULES,
        render_mode: str | None = None,
        masked_actions: str = "raise",
        dead_agents: str = "remove",
        event_names: bool = False,
        action_mask_in: str = "both",
        flat_infos: bool = False,
    ) -> None:
        self.options = spec.ArenaOptions.of(
            team_sizes=team_sizes,
            formation=formation,
            obs_type=obs_type,
            action_type=action_type,
            friendly_fire=friendly_fire,
            max_cycles=max_cycles,
            masked_actions=masked_actions,
            dead_agents=dead_agents,
            action_mask_in=action_mask_in,
        )
        self._mask_in_obs = self.options.action_mask_in is not spec.MaskIn.INFOS
        self._mask_in_info = self.options.action_mask_in is not spec.MaskIn.OBSERVATION
        # the modes as flags, read every step
        self._keep_dead = self.options.dead_agents is spec.DeadAgents.KEEP
        self._raise_masked = self.options.masked_actions is spec.MaskedActions.RAISE
        self.action_ticks = integer(action_ticks, "action_ticks", minimum=1)
        if not isinstance(event_names, bool):
            raise ArgumentTypeError(f"event_names must be a bool; got {type(event_names).__name__}")
        self.event_names = event_names
        if not isinstance(flat_infos, bool):
            raise ArgumentTypeError(f"flat_infos must be a bool; got {type(flat_infos).__name__}")
        if flat_infos and event_names:
            raise ArgumentValueError("flat_infos holds event counts; it cannot take event_names=True (lists of names)")
        self.flat_infos = flat_infos
        self._masked_this_step: set[str] = set()
        if not isinstance(rules, Rules):
            raise ArgumentTypeError(f"rules must be a Rules instance; got {type(rules).__name__}")
        self.rules = rules
        if render_mode is not None:
            choice(render_mode, "render_mode", self.metadata["render_modes"])
        self.render_mode = render_mode
        self.possible_agents = [f"{team}_{i}" for team, n in zip(TEAMS, self.team_sizes, strict=True) for i in range(n)]
        self.agents: list[str] = []
        self._index = {name: i for i, name in enumerate(self.possible_agents)}
        self._team_of = [TEAMS.index(name.split("_")[0]) for name in self.possible_agents]
        self._paper_obs = [self.options.side(t)[0] is spec.ObsType.PAPER for t in self._team_of]
        self._paper_act = [self.options.side(t)[1] is spec.ActionType.PAPER for t in self._team_of]
        self._any_gunner = any(self._paper_act)  # the scripted gunner serves the paper-action robots
        self._enemies = [[j for j, t in enumerate(self._team_of) if t != team] for team in self._team_of]
        self._diagonal = math.hypot(rules.arena_width, rules.arena_height)  # 1000 px in Robocode's arena
        self._enemy_slots = max(self.team_sizes)  # every agent's vector has as many enemy slots: one shape for all
        self._vector_size = spec.vector_size(self._enemy_slots)
        self._energy_high = arena_spaces.energy_bound(rules, self.max_cycles, self.action_ticks)
        self._observation_spaces = {a: self._build_observation_space(self._index[a]) for a in self.possible_agents}
        self._action_spaces = {a: self._build_action_space(a) for a in self.possible_agents}
        self._n_actions = [int(cast(spaces.Discrete, self._action_spaces[a]).n) for a in self.possible_agents]
        self.state_space = arena_spaces.state_space(len(self.possible_agents), self._energy_high)
        self.np_random, _ = seeding.np_random(None)
        self.world: World | None = None
        self.cycles = 0
        self.rounds = 0  # rounds started by this env (reset() starts one)
        self.last_events = TickEvents()  # the last step's (read by frame() for replays)
        self._mask_cache: tuple[Any, Any] = (None, None)
        self._renderer: Any = None

    def __getstate__(self) -> dict[str, Any]:
        """Everything but the renderer (a window or fonts) and the mask-aware action spaces (bound to this env)."""
        state = dict(self.__dict__)
        state["_renderer"] = None
        state.pop("_action_spaces")
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._action_spaces = {a: self._build_action_space(a) for a in self.possible_agents}

    # -- spaces ---------------------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Space[Any]:
        self._check_agent(agent)
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space[Any]:
        self._check_agent(agent)
        return self._action_spaces[agent]

    def _build_observation_space(self, index: int) -> spaces.Space[Any]:
        return arena_spaces.observation_space(self.options, self._team_of[index], self.rules, self.action_ticks)

    def _build_action_space(self, agent: str) -> spaces.Space[Any]:
        if self._paper_act[self._index[agent]]:
            return spaces.Discrete(len(spec.PaperAction))
        return MaskedDiscrete(spec.N_FULL_ACTIONS, lambda: self._current_mask(agent))

    def _current_mask(self, agent: str) -> np.ndarray | None:
        if self.world is None or agent not in self.agents:
            return None
        return self._mask(self.world.robots[self._index[agent]]).astype(np.int8)

    def action_mask(self, agent: str) -> np.ndarray:
        """The actions ``agent`` may take now (int8, 1 = allowed): all of them for ``paper`` actions; for
        ``full`` ones the fire powers are masked while the gun is hot; a dead robot kept by
        ``dead_agents="keep"`` may only do nothing (action 0)."""
        self._check_agent(agent)
        if self.world is None:
            raise RuntimeError("action_mask() called before reset()")
        robot = self.world.robots[self._index[agent]]
        if self._paper_act[robot.index]:
            mask = np.ones(len(spec.PaperAction), dtype=np.int8)
            if not robot.alive:
                mask[1:] = 0
            return mask
        return self._mask(robot).astype(np.int8)

    def _check_agent(self, agent: str) -> None:
        if agent not in self._index:
            raise ArgumentValueError(f"unknown agent {agent!r}; the agents are {', '.join(self.possible_agents)}")

    # -- reset ----------------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[dict, dict]:
        if seed is not None:
            self.np_random, _ = seeding.np_random(env_seed(seed))
        poses = self._start_poses()
        self.world = World(self.rules, self._team_of, poses, self.np_random, friendly_fire=self.friendly_fire)
        self.agents = list(self.possible_agents)
        self.cycles = 0
        self.rounds += 1
        observations = {a: self._observe(self._index[a]) for a in self.agents}
        infos = {a: self._info(self._index[a], _empty_components(), TickEvents()) for a in self.agents}
        if self.render_mode == "human":
            self.render()
        return observations, infos

    def _start_poses(self) -> list[tuple[float, float, float]]:
        return start_poses(self.rules, self.team_sizes, self.formation, self.np_random)

    # -- step -----------------------------------------------------------------------------------
    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if self.world is None:
            raise RuntimeError("step() called before reset()")
        if not self.agents:
            raise RuntimeError("step() called after every agent is done (the round is over); call reset()")
        world = self.world
        self._masked_this_step = set()
        self._apply_actions(actions)
        index, robots, live = self._index, world.robots, self.agents
        components = {a: {"attack": 0.0, "evade": 0.0, "avoid_collision": 0.0} for a in live}
        # a robot dead before this step earns no reward (in either dead_agents mode), though its bullets in
        # flight still add to its Robocode score, as in Robocode
        scores_before = [r.stats.total if r.alive else None for r in (robots[index[a]] for a in live)]
        gunners = self._any_gunner
        if self.action_ticks == 1:
            if gunners:
                self._run_gunners()
            events = world.tick()
        else:
            events = TickEvents()
            for _ in range(self.action_ticks):
                if gunners:
                    self._run_gunners()
                events.add(world.tick())
                if world.over:
                    break
        self.cycles += 1
        self.last_events = events
        if events.hits or events.rams:
            self._count_components(events, components)
        observations, rewards, terminations, truncations, infos = {}, {}, {}, {}, {}
        truncated = self.cycles >= self.max_cycles and not world.over
        keep = self._keep_dead
        quiet = not (events.hits or events.rams or events.deaths)
        over = world.over
        still = []
        for agent, before in zip(live, scores_before, strict=True):
            i = index[agent]
            robot = robots[i]
            observations[agent] = self._observe(i)
            score = robot.stats.total
            rewards[agent] = 0.0 if before is None else score - before
            terminations[agent] = done = over or (not robot.alive and not keep)
            truncations[agent] = truncated
            infos[agent] = self._info(i, components[agent], events, quiet, score)
            if not (done or truncated):
                still.append(agent)
        self.agents = still
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def _apply_actions(self, actions: dict[str, Any]) -> None:
        if not isinstance(actions, dict):
            raise ArgumentTypeError(f"actions must be a dict agent -> action; got {type(actions).__name__}")
        missing = [a for a in self.agents if a not in actions]
        if missing or len(actions) != len(self.agents):  # else the keys are exactly the live agents
            for agent in actions:
                if agent not in self._index:
                    raise ArgumentValueError(
                        f"action for unknown agent {agent!r}; the agents are {', '.join(self.possible_agents)}"
                    )
            if missing:
                raise ArgumentValueError(
                    f"missing actions for live agents {missing}; every agent in env.agents must act"
                )
        assert self.world is not None
        # every action is checked before any is applied, so a bad one changes nothing; actions of agents
        # already done are ignored, as PettingZoo's AEC conversion sends them (as None), and so are a kept
        # dead robot's
        robots, index, n_actions, paper = self.world.robots, self._index, self._n_actions, self._paper_act
        checked = []
        for agent in self.agents:
            robot = robots[index[agent]]
            if robot.alive:
                action = actions[agent]
                i = robot.index
                if not (type(action) is int and paper[i] and 0 <= action < n_actions[i]):  # else: valid as it is
                    action = self._check_action(agent, action, robot)
                checked.append((robot, action))
        for robot, action in checked:
            if not robot.disabled:
                self._command(robot, action)

    def _check_action(self, agent: str, action: Any, robot: Robot) -> int:
        n = self._n_actions[robot.index]
        if type(action) is not int:
            if isinstance(action, np.ndarray) and action.shape == ():
                action = action.item()
            if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
                raise ArgumentValueError(f"action for {agent!r} must be an int in [0, {n}); got {action!r}")
        if not 0 <= action < n:
            raise ArgumentValueError(f"action for {agent!r} must be an int in [0, {n}); got {action!r}")
        if not self._paper_act[robot.index] and not self._mask(robot)[int(action)]:
            if self._raise_masked:
                raise ArgumentValueError(
                    f"action {int(action)} for {agent!r} is masked out (the gun is hot or energy is 0)"
                )
            self._masked_this_step.add(agent)  # "hold_fire": move and aim as asked, do not fire; infos say so
            return int(action) - int(action) % len(spec.FIRE_POWERS)
        return int(action)

    def _command(self, robot: Robot, action: int) -> None:
        if self._paper_act[robot.index]:
            body = action + 1  # the paper's moves are BodyAction 1-4
        else:
            rest, fire = divmod(action, len(spec.FIRE_POWERS))
            body, gun = divmod(rest, len(spec.GunAction))
            rate = self.rules.gun_turn_rate
            robot.gun_turn_remaining = (
                0.0 if gun == spec.GunAction.HOLD else rate if gun == spec.GunAction.TURN_CW else -rate
            )
            robot.fire_request = spec.FIRE_POWERS[fire]
        move = _BODY_COMMANDS[body]
        if move is not None:
            robot.distance_remaining, robot.turn_remaining = move

    def _run_gunners(self) -> None:
        """The shared scripted gunner of ``paper`` actions: turn towards the nearest live enemy, fire when
        cool and on target."""
        assert self.world is not None
        robots, paper, world = self.world.robots, self._paper_act, self.world
        for robot in robots:
            if not robot.alive or robot.energy == 0.0 or not paper[robot.index]:  # dead, disabled or its own gunner
                continue
            enemies = self._enemies[robot.index]
            if len(enemies) == 1:
                target: Robot | None = robots[enemies[0]] if robots[enemies[0]].alive else None
            else:
                target = self._nearest_enemy(robot.index, live_only=True)
            if target is None:
                robot.gun_turn_remaining = 0.0
                continue
            dx, dy = target.x - robot.x, target.y - robot.y
            distance = math.hypot(dx, dy)
            error = normal_relative_angle(math.atan2(dx, dy) - robot.gun_heading)
            robot.gun_turn_remaining = error - world.body_turn_this_tick(robot)  # the body carries the gun
            if robot.gun_heat == 0.0 and abs(error) <= math.atan2(self.rules.half_size, max(distance, 1.0)):
                robot.fire_request = gunner_power(distance)

    def _nearest_enemy(self, index: int, *, live_only: bool) -> Robot | None:
        assert self.world is not None
        robots, me = self.world.robots, self.world.robots[index]
        best, best_d2 = None, math.inf
        for j in self._enemies[index]:
            other = robots[j]
            if live_only and not other.alive:
                continue
            d2 = (other.x - me.x) ** 2 + (other.y - me.y) ** 2
            if d2 < best_d2:
                best, best_d2 = other, d2
        return best

    def _count_components(self, events: TickEvents, components: dict[str, dict[str, float]]) -> None:
        """The paper's sub-task rewards (Eq 27 and the two after it), summed over the step's ticks."""
        names, team = self.possible_agents, self._team_of
        for shooter, victim, _ in events.hits:
            if team[shooter] == team[victim]:
                continue
            if names[shooter] in components:
                components[names[shooter]]["attack"] += SUBTASK_REWARDS["hit"]
            if names[victim] in components:
                components[names[victim]]["attack"] += SUBTASK_REWARDS["hit_by"]
                components[names[victim]]["evade"] += SUBTASK_REWARDS["hit_by"]
        for a, b in events.rams:
            if team[a] == team[b]:
                continue
            for k in (a, b):
                if names[k] in components:
                    components[names[k]]["avoid_collision"] += SUBTASK_REWARDS["collision"]

    # -- observations and infos -----------------------------------------------------------------
    def _observe(self, index: int) -> Any:
        assert self.world is not None
        robot = self.world.robots[index]
        if not robot.alive and self._keep_dead:
            base: Any = np.int64(0) if self._paper_obs[index] else np.zeros(self._vector_size, dtype=np.float32)
        else:
            base = self._observe_paper(index) if self._paper_obs[index] else self._observe_vector(index)
        if self._paper_act[index] or not self._mask_in_obs:
            return base
        return {"observation": base, "action_mask": self._int8_mask(robot)}

    def _int8_mask(self, robot: Robot) -> np.ndarray:
        """:meth:`action_mask` for ``full`` actions; built once per robot and step, each caller its own copy."""
        key = (self.cycles, self.rounds, robot.index)
        if self._mask_cache[0] != key:
            self._mask_cache = (key, self._mask(robot).astype(np.int8))
        return self._mask_cache[1].copy()

    def _observe_paper(self, index: int) -> np.int64:
        assert self.world is not None
        robots = self.world.robots
        me = robots[index]
        enemies = self._enemies[index]
        target: Robot | None
        if len(enemies) == 1:  # 1 v 1, or a red robot of 1 v k: the nearest enemy is the only one, alive or not
            target = robots[enemies[0]]
        else:
            target = self._nearest_enemy(index, live_only=True) or self._nearest_enemy(index, live_only=False)
        assert target is not None
        dx, dy = target.x - me.x, target.y - me.y
        bearing = math.atan2(dx, dy) - me.heading
        return np.int64(spec.encode_paper_observation(me.heading, bearing, math.hypot(dx, dy)))

    def _observe_vector(self, index: int) -> np.ndarray:
        assert self.world is not None
        rules, robots = self.rules, self.world.robots
        me = robots[index]
        values = self._robot_features(me, me.gun_heading - me.heading)
        for j in self._enemies[index]:
            other = robots[j]
            if not other.alive:
                values += [0.0] * len(spec.ENEMY_FIELDS)
                continue
            dx, dy = other.x - me.x, other.y - me.y
            bearing = math.atan2(dx, dy) - me.heading
            relative = other.heading - me.heading
            values += [
                math.sin(bearing),
                math.cos(bearing),
                math.hypot(dx, dy) / self._diagonal,
                math.sin(relative),
                math.cos(relative),
                other.velocity / rules.max_velocity,
                other.energy / rules.initial_energy,
                1.0,
            ]
        values += [0.0] * (len(spec.ENEMY_FIELDS) * (self._enemy_slots - len(self._enemies[index])))
        return np.array(values, dtype=np.float32)

    def _mask(self, robot: Robot) -> np.ndarray:
        mask = np.ones(spec.N_FULL_ACTIONS, dtype=bool)
        if not robot.alive and self._keep_dead:
            mask[1:] = False  # only "do nothing" (no move, no gun turn, no shot)
        elif robot.gun_heat > 0 or robot.energy == 0 or not robot.alive:
            mask.reshape(-1, len(spec.FIRE_POWERS))[:, 1:] = False
        return mask

    def _info(
        self,
        index: int,
        components: dict[str, float],
        events: TickEvents,
        quiet: bool = False,
        score: float | None = None,
    ) -> dict[str, Any]:
        """An agent's info; ``quiet``: nothing was hit, rammed or killed this step; ``score``: its total."""
        assert self.world is not None
        robot, names = self.world.robots[index], self.possible_agents
        info = {
            "reward_components": components,
            "energy": robot.energy,
            "score": robot.stats.total if score is None else score,
            "alive": robot.alive,
            "disabled": robot.disabled,
            "masked_action": names[index] in self._masked_this_step,
            "events": self._events(index, events) if not quiet else _quiet_events(self.event_names),
        }
        if self.flat_infos:
            info = _flat(info)
        if not self._paper_act[index] and self._mask_in_info:
            info["action_mask"] = self._int8_mask(robot)
        return info

    def _events(self, index: int, events: TickEvents) -> Events:
        """This step's events for one robot: counts (fixed structure), or the agent names with ``event_names``."""
        names = self.possible_agents
        named = {
            "hits": [names[v] for s, v, _ in events.hits if s == index],
            "hit_by": [names[s] for s, v, _ in events.hits if v == index],
            "rams": [names[o] for a, o in events.rams if a == index],
            "rammed_by": [names[a] for a, o in events.rams if o == index],
            "deaths": [names[d] for d in events.deaths],
        }
        return named if self.event_names else {k: len(v) for k, v in named.items()}

    def state(self) -> np.ndarray:
        """Every robot's pose, motion, energy, gun and life, for centralized critics (``state_space``)."""
        if self.world is None:
            raise RuntimeError("state() called before reset()")
        out: list[float] = []
        for r in self.world.robots:
            out += [*self._robot_features(r, r.gun_heading), float(r.alive)]
        return np.array(out, dtype=np.float32)

    def _robot_features(self, r: Robot, gun_angle: float) -> list[float]:
        """Position in [-1, 1], sin/cos heading, speed, energy, gun heat, sin/cos of ``gun_angle``."""
        rules = self.rules
        return [
            2 * r.x / rules.arena_width - 1,
            2 * r.y / rules.arena_height - 1,
            math.sin(r.heading),
            math.cos(r.heading),
            r.velocity / rules.max_velocity,
            r.energy / rules.initial_energy,
            r.gun_heat / rules.initial_gun_heat,
            math.sin(gun_angle),
            math.cos(gun_angle),
        ]

    # -- rendering ------------------------------------------------------------------------------
    def frame(self) -> Frame:
        """The arena now, for a replay (:mod:`aemadm_arena.envs.tank_arena.replay`): every robot's pose, gun,
        energy and score, the bullets in flight and the last step's events (all by robot index)."""
        if self.world is None:
            raise RuntimeError("frame() called before reset()")
        robots = [
            [r.x, r.y, r.heading, r.gun_heading, r.energy, float(r.alive), r.stats.total] for r in self.world.robots
        ]
        bullets = [[b.x, b.y, b.power, b.owner.index] for b in self.world.bullets if b.active]
        events = self.last_events if self.cycles else TickEvents()
        happened: dict[str, list[Any]] = {
            "fired": [[i, p] for i, p in events.fired],
            "hits": [[s, v, d] for s, v, d in events.hits],
            "rams": [list(pair) for pair in events.rams],
            "deaths": list(events.deaths),
        }
        return {"robots": robots, "bullets": bullets, "events": {k: v for k, v in happened.items() if v}}

    def round_result(self) -> RoundResult:
        """The round so far: every robot's score by category and, once the round is over, the winning side."""
        if self.world is None:
            raise RuntimeError("round_result() called before reset()")
        return RoundResult.of(self.world, self.possible_agents, self.cycles)

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            return None
        if self.world is None:
            raise RuntimeError("render() called before reset()")
        if self._renderer is None:
            from aemadm_arena.envs.tank_arena.render import Renderer

            self._renderer = Renderer(self.rules, self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self.world, self.possible_agents, self.rounds, self.cycles)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


# BodyAction -> (distance_remaining, turn_remaining) it sets (Robocode's setAhead / setTurnRight); NONE: nothing
_BODY_COMMANDS: dict[int, tuple[float, float] | None] = {
    spec.BodyAction.NONE: None,
    spec.BodyAction.FORWARD: (MOVE_DISTANCE, 0.0),
    spec.BodyAction.BACKWARD: (-MOVE_DISTANCE, 0.0),
    spec.BodyAction.TURN_CW: (0.0, TURN_ANGLE),
    spec.BodyAction.TURN_CCW: (0.0, -TURN_ANGLE),
}


@dataclasses.dataclass(frozen=True)
class TeamStart:
    """Where one team starts: its centre drawn as ``rng.uniform(low_x, high_x)``, then
    ``rng.uniform(low_y, high_y)``; each robot at the centre plus its offset (``dx`` mirrored towards the
    enemy), facing ``facing``."""

    low_x: float
    high_x: float
    low_y: float
    high_y: float
    facing: float
    mirror: float
    offsets: tuple[tuple[float, float], ...]


def team_start(rules: Rules, team: int, offsets: Sequence[tuple[float, float]]) -> TeamStart:
    """Team ``team``'s start (blue on the left third, red on the right third) for its formation's offsets."""
    margin = rules.robot_size * 2
    span_x = max(abs(dx) for dx, _ in offsets)
    span_y = max(abs(dy) for _, dy in offsets)
    third = rules.arena_width / 3
    lo_x = (margin if team == 0 else 2 * third) + span_x
    hi_x = (third if team == 0 else rules.arena_width - margin) - span_x
    if lo_x > hi_x:  # too deep for its third (a column of 6 or more): its half, closer spaced if need be,
        half = rules.arena_width / 2  # a robot's width clear of the middle, so the two heads start apart
        room = half - margin - rules.robot_size
        offsets = [(dx * min(1.0, room / (2 * span_x)), dy) for dx, dy in offsets]
        span_x = min(span_x, room / 2)
        lo_x = (margin if team == 0 else half + rules.robot_size) + span_x
        hi_x = lo_x + max(0.0, room - 2 * span_x)
    lo_y, hi_y = margin + span_y, rules.arena_height - margin - span_y
    if lo_y > hi_y:  # a lopsided formation (a wedge of 8) fits only by its exact extent
        lo_y = margin - min(dy for _, dy in offsets)
        hi_y = rules.arena_height - margin - max(dy for _, dy in offsets)
    facing = math.pi / 2 if team == 0 else 3 * math.pi / 2
    return TeamStart(lo_x, max(lo_x, hi_x), lo_y, hi_y, facing, 1.0 if team == 0 else -1.0, tuple(offsets))


def fixed_starts(rules: Rules, team_sizes: tuple[int, int], formation: str) -> tuple[TeamStart, TeamStart] | None:
    """Both teams' starts where the formation draws nothing but the centres (every one but ``random``)."""
    if formation == "random":
        return None
    blue, red = (team_start(rules, team, _formation_offsets(formation, size, None)) for team, size in
                 enumerate(team_sizes))  # fmt: skip
    return blue, red


def start_poses(
    rules: Rules, team_sizes: tuple[int, int], formation: str, rng: np.random.Generator
) -> list[tuple[float, float, float]]:
    """Blue on the left third, red on the right third, each team in ``formation`` around a seeded centre."""
    poses: list[tuple[float, float, float]] = []
    for team, size in enumerate(team_sizes):
        start = team_start(rules, team, _formation_offsets(formation, size, rng))
        cx = rng.uniform(start.low_x, start.high_x)
        cy = rng.uniform(start.low_y, start.high_y)
        for dx, dy in start.offsets:
            heading = rng.uniform(0, 2 * math.pi) if formation == "random" else start.facing
            poses.append((cx + start.mirror * dx, cy + dy, heading))
    return poses


def _quiet_events(names: bool) -> Events:
    """:meth:`TankArenaEnv._events` of a step in which nothing was hit, rammed or killed."""
    if names:
        nobody: dict[str, list[str]] = {"hits": [], "hit_by": [], "rams": [], "rammed_by": [], "deaths": []}
        return nobody
    return {"hits": 0, "hit_by": 0, "rams": 0, "rammed_by": 0, "deaths": 0}


def _flat(info: dict[str, Any]) -> dict[str, Any]:
    """An info with its nested dicts spread out: ``reward_<sub-task>``, ``events_<event>``, scalars only."""
    flat = {f"reward_{k}": float(v) for k, v in info.pop("reward_components").items()}
    events = info.pop("events")
    return {**flat, **info, **{f"events_{k}": int(v) for k, v in events.items()}}


#: an agent's events of one step (``infos[agent]["events"]``): how many hits, rams and deaths, or with
#: ``event_names`` the agents involved
Events = dict[str, int] | dict[str, list[str]]


def _empty_components() -> dict[str, float]:
    return {"attack": 0.0, "evade": 0.0, "avoid_collision": 0.0}


def _formation_offsets(formation: str, size: int, rng: np.random.Generator | None) -> list[tuple[float, float]]:
    """Offsets (dx towards the enemy, dy) of a team's robots from its centre (``random`` draws from ``rng``)."""
    s = FORMATION_SPACING
    if formation == "line":  # side by side, facing the enemy
        return [(0.0, (k - (size - 1) / 2) * s) for k in range(size)]
    if formation == "column":  # one behind the other
        return [(-(k - (size - 1) / 2) * s, 0.0) for k in range(size)]
    if formation == "wedge":  # a V with its point towards the enemy
        return [
            (-((k + 1) // 2) * s * 0.8 + (size // 2) * s * 0.4, ((k + 1) // 2) * s * (1 if k % 2 else -1))
            for k in range(size)
        ]
    if formation == "box":  # rows of two
        rows = math.ceil(size / 2)
        return [((k // 2 - (rows - 1) / 2) * s, (k % 2 - 0.5) * s if size > 1 else 0.0) for k in range(size)]
    # "random": the box's places, each shifted by up to 10 px, so that no two robots overlap
    if rng is None:
        raise ArgumentValueError("a random formation draws its offsets: give it a generator")
    jitter = rng.uniform(-10.0, 10.0, size=(size, 2))
    return [
        (dx + float(jx), dy + float(jy))
        for (dx, dy), (jx, jy) in zip(_formation_offsets("box", size, rng), jitter, strict=True)
    ]
