"""One match: one entrant on blue against one on red for R rounds in one arena, learners learning online.

Every match starts from its entrants' initial states and draws all its randomness from
``SeedSequence(tournament_seed, spawn_key=match_key)``: the arena's seed and one seed per robot. So a match
is independent of every other, of the worker that plays it and of the order it is played in.

Per round and robot it records Robocode's score by category, the damage dealt, whether the robot survived,
whether its team won the round (its team is the last standing; a round cut off at ``max_cycles`` has no
winner), the round length in env steps and, for epsilon-based learners, the mean epsilon used.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from aemadm_arena.envs import tank_arena_v0
from aemadm_arena.tournament.entrants import Entrant

__all__ = [
    "SCORE_FIELDS",
    "ArenaConfig",
    "MatchSpec",
    "build_policies",
    "fight",
    "play_match",
    "play_rounds",
    "seed_ints",
]

SCORE_FIELDS = ("survival", "last_survivor", "bullet_damage", "bullet_kill", "ram_damage", "ram_kill")


@dataclass(frozen=True)
class ArenaConfig:
    """The arena every match of a tournament is played in (``tank_arena_v0.parallel_env`` arguments)."""

    team_sizes: tuple[int, int] = (1, 1)
    formation: str = "line"
    obs_type: str = "paper"
    action_type: str = "paper"
    max_cycles: int = 2000

    def make(self, blue: Entrant | None = None, red: Entrant | None = None) -> Any:
        """The arena; a side whose entrant needs other observation or action types gets them (a checkpoint
        plays with the spaces it was made for, a tabular learner with ``paper`` ones)."""
        obs_type, action_type = self.types(blue, red)
        return tank_arena_v0.parallel_env(
            team_sizes=self.team_sizes,
            formation=self.formation,
            obs_type=obs_type,
            action_type=action_type,
            max_cycles=self.max_cycles,
        )

    def types(self, blue: Entrant | None, red: Entrant | None) -> tuple[Any, Any]:
        """``(obs_type, action_type)`` for the env: one type, or a ``(blue, red)`` pair where the sides differ."""
        needs = [e.needs() if e is not None else (None, None) for e in (blue, red)]
        chosen = []
        for k, default in enumerate((self.obs_type, self.action_type)):
            pair = tuple(need[k] or default for need in needs)
            chosen.append(pair[0] if pair[0] == pair[1] else pair)
        return chosen[0], chosen[1]

    def to_dict(self) -> dict[str, Any]:
        return {**asdict(self), "team_sizes": list(self.team_sizes)}


@dataclass(frozen=True)
class MatchSpec:
    """What a worker needs to play one match; ``key`` orders matches and seeds them."""

    key: tuple[int, int, int]  # (blue entrant, red entrant, seed index)
    blue: Entrant
    red: Entrant
    arena: ArenaConfig
    rounds: int
    tournament_seed: int

    @property
    def key_text(self) -> str:
        return "-".join(f"{k:03d}" for k in self.key)


def seed_ints(seeds: np.random.SeedSequence, n: int) -> list[int]:
    """``n`` non-negative 63-bit ints drawn from ``seeds``: the arena's seed and one per robot."""
    return [int(x >> np.uint64(1)) for x in seeds.generate_state(n, np.uint64)]


def build_policies(
    env: Any, blue: Entrant, red: Entrant, robot_seeds: list[int]
) -> tuple[dict[str, Any], dict[str, bool], dict[str, str]]:
    """One agent per robot (its entrant's initial state, its own seed); who learns; each robot's entrant."""
    policies, learning, entrant_of = {}, {}, {}
    for agent, seed in zip(env.possible_agents, robot_seeds, strict=True):
        entrant = blue if agent.startswith("blue") else red
        policies[agent] = entrant.build(env.observation_space(agent), env.action_space(agent), seed=seed)
        learning[agent] = entrant.learn and hasattr(policies[agent], "learn")
        entrant_of[agent] = entrant.label
    return policies, learning, entrant_of


def play_rounds(
    env: Any,
    policies: dict[str, Any],
    learning: dict[str, bool],
    entrant_of: dict[str, str],
    *,
    rounds: int,
    env_seed: int,
    on_round: Any = None,
) -> list[dict[str, Any]]:
    """Play ``rounds`` rounds, learners learning online after every step; one row per round and robot."""
    rows: list[dict[str, Any]] = []
    for round_index in range(rounds):
        observations, _ = env.reset(seed=env_seed if round_index == 0 else None)
        while env.agents:
            live = list(env.agents)
            actions = {a: policies[a].act(observations[a]) for a in live}
            following, rewards, terminations, _, infos = env.step(actions)
            for a in live:
                if learning[a]:
                    policies[a].learn(observations[a], actions[a], rewards[a], following[a], terminations[a], infos[a])
            observations = following
        rows += _round_rows(env, round_index, policies, entrant_of)
        if on_round is not None:
            on_round()
    return rows


def fight(
    blue: Entrant,
    red: Entrant,
    arena: ArenaConfig,
    *,
    rounds: int,
    env_seed: int,
    robot_seeds: list[int],
    on_round: Any = None,
) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """``blue`` against ``red`` for ``rounds`` rounds in a fresh arena: the round rows and every robot's agent."""
    env = arena.make(blue, red)
    policies, learning, entrant_of = build_policies(env, blue, red, robot_seeds)
    rows = play_rounds(env, policies, learning, entrant_of, rounds=rounds, env_seed=env_seed, on_round=on_round)
    env.close()
    return rows, policies


def play_match(spec: MatchSpec) -> dict[str, Any]:
    """Play the match; returns ``{"key", "rows", "wall_s"}`` with one row per round and robot."""
    start = time.perf_counter()
    seeds = np.random.SeedSequence(spec.tournament_seed, spawn_key=spec.key)
    env_seed, *robot_seeds = seed_ints(seeds, 1 + sum(spec.arena.team_sizes))
    rows, _ = fight(spec.blue, spec.red, spec.arena, rounds=spec.rounds, env_seed=env_seed, robot_seeds=robot_seeds)
    return {"key": spec.key_text, "rows": rows, "wall_s": time.perf_counter() - start}


def _round_rows(env: Any, round_index: int, policies: dict[str, Any], entrant_of: dict[str, str]) -> list[dict]:
    world = env.world
    teams_alive = {
        name.split("_")[0] for name, robot in zip(env.possible_agents, world.robots, strict=True) if robot.alive
    }
    winner = next(iter(teams_alive)) if world.over and len(teams_alive) == 1 else None
    rows = []
    for name, robot in zip(env.possible_agents, world.robots, strict=True):
        side = name.split("_")[0]
        mean_epsilon = getattr(policies[name], "mean_epsilon", None)
        epsilon = mean_epsilon() if callable(mean_epsilon) else None
        rows.append(
            {
                "round": round_index,
                "robot": name,
                "side": side,
                "entrant": entrant_of[name],
                **{k: float(getattr(robot.stats, k)) for k in SCORE_FIELDS},
                "total": float(robot.stats.total),
                "damage_dealt": float(sum(robot.stats.damage_dealt.values())),
                "survived": bool(robot.alive),
                "won": winner == side,
                "length": int(env.cycles),
                "epsilon": None if epsilon is None else float(epsilon),
            }
        )
    return rows
