"""Recorded trajectories: the digests of whole episodes, made before the speed work of issue 12.

    python tests/_support/trajectories.py   # rewrites recorded_trajectories.json (only on purpose)

Each case steps the arena with seeded random actions (the allowed ones for ``full`` actions) and hashes
every step's observations, rewards, terminations, truncations and infos, and every robot's final state,
floats by their exact bits. ``test_recorded_trajectories.py`` checks the digests are unchanged.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena.envs import tank_arena_v0

PATH = Path(__file__).parents[1] / "envs" / "tank_arena" / "recorded_trajectories.json"
CASES: dict[str, dict[str, Any]] = {
    "1v1 paper": {"kwargs": {}, "episodes": 8},
    "1v4 wedge paper": {"kwargs": {"team_sizes": (1, 4), "formation": "wedge"}, "episodes": 3},
    "1v2 box vector full hold_fire": {
        "kwargs": {
            "team_sizes": (1, 2),
            "formation": "box",
            "obs_type": "vector",
            "action_type": "full",
            "masked_actions": "hold_fire",
        },
        "episodes": 3,
        "any_action": True,
    },
    "2v2 random friendly_fire ticks2 vector": {
        "kwargs": {
            "team_sizes": (2, 2),
            "formation": "random",
            "obs_type": "vector",
            "friendly_fire": True,
            "action_ticks": 2,
            "max_cycles": 800,
        },
        "episodes": 3,
    },
    "4v4 column paper full keep": {
        "kwargs": {
            "team_sizes": (4, 4),
            "formation": "column",
            "action_type": "full",
            "dead_agents": "keep",
            "event_names": True,
            "max_cycles": 600,
        },
        "episodes": 2,
    },
}


def _encode(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _encode(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_encode(v) for v in value]
    if isinstance(value, np.ndarray):
        return [value.dtype.str, list(value.shape), value.tobytes().hex()]
    if isinstance(value, (float, np.floating)):
        return float(value).hex()
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    return value


def run_case(name: str) -> dict[str, Any]:
    case = CASES[name]
    env = tank_arena_v0.parallel_env(**case["kwargs"])
    rng = np.random.default_rng(7)
    digest, steps, finals = hashlib.sha256(), 0, []
    for episode in range(case["episodes"]):
        observations, infos = env.reset(seed=episode if episode % 2 == 0 else None)
        digest.update(json.dumps(_encode([observations, infos])).encode())
        while env.agents:
            actions = {}
            for agent in env.agents:
                obs, n = observations[agent], int(env.action_space(agent).n)
                if isinstance(obs, dict) and not case.get("any_action"):
                    allowed = np.flatnonzero(obs["action_mask"])
                    actions[agent] = int(allowed[rng.integers(allowed.size)])
                else:
                    actions[agent] = int(rng.integers(n))
            out = env.step(actions)
            observations = out[0]
            digest.update(json.dumps(_encode(out)).encode())
            steps += 1
        world = env.unwrapped.world
        finals.append([[r.x, r.y, r.heading, r.gun_heading, r.energy, r.stats.total] for r in world.robots])
        digest.update(json.dumps(_encode(finals[-1])).encode())
    return {"sha256": digest.hexdigest(), "steps": steps, "final_scores": [[r[-1] for r in f] for f in finals]}


MATCHES = {
    "AE-MADM vs epsilon-decreasing 1v1": ((1, 1), "line"),
    "MADM vs epsilon-decreasing 1v2": ((1, 2), "wedge"),
}


def run_match(name: str) -> dict[str, Any]:
    """A learning match (both sides learn online): the round rows and both agents' final tables."""
    from aemadm_arena.tournament import ArenaConfig, parse_spec
    from aemadm_arena.tournament.match import fight

    blue = parse_spec("ae-madm:h_c=0.025" if name.startswith("AE-MADM") else "madm:epsilon=0.05")
    red = parse_spec("epsilon-decreasing:epsilon=0.95:decay=0.999:min_epsilon=0.01")
    sizes, formation = MATCHES[name]
    rows, policies = fight(blue, red, ArenaConfig(team_sizes=sizes, formation=formation), rounds=6, env_seed=11,
                           robot_seeds=list(range(1 + sizes[1])))  # fmt: skip
    digest = hashlib.sha256(json.dumps(_encode([r.as_dict() for r in rows])).encode())
    for agent in sorted(policies):
        for key, array in sorted(policies[agent]._arrays().items()):
            digest.update(key.encode() + array.tobytes())
    return {"sha256": digest.hexdigest(), "rounds": len({r.round for r in rows}),
            "blue_total": sum(r.total for r in rows if r.side == "blue")}  # fmt: skip


def record() -> dict[str, Any]:
    return {**{name: run_case(name) for name in CASES}, **{name: run_match(name) for name in MATCHES}}


if __name__ == "__main__":
    PATH.write_text(json.dumps(record(), indent=2, sort_keys=True) + "\n")
    print(PATH)
