"""The tank arena's spaces from its options alone: one owner for the pymunk env and the batched arena.

A runner or a trainer that needs an agent's spaces calls these; it builds no env.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from aemadm_arena import arena_spec as spec
from aemadm_arena.envs.tank_arena.rules import RULES, Rules

__all__ = ["action_space", "energy_bound", "observation_space", "state_space"]


def energy_bound(rules: Rules = RULES, max_cycles: int = spec.MAX_CYCLES, action_ticks: int = 1) -> float:
    """The most energy a robot can have, over its initial energy: only a hit adds energy (3p back for a
    bullet that cost p), and the gun cools ``gun_heat(p)`` between shots, so a round of T turns adds at
    most ``2 p_max (1 + T cooling / gun_heat(p_max))``."""
    turns = max_cycles * action_ticks
    shots = 1 + turns * rules.gun_cooling_rate / rules.gun_heat(rules.max_bullet_power)
    return float(np.float32((rules.initial_energy + 2 * rules.max_bullet_power * shots) / rules.initial_energy))


def observation_space(
    options: spec.ArenaOptions, team: int, rules: Rules = RULES, action_ticks: int = 1
) -> spaces.Space[Any]:
    """The observation space of every robot of ``team`` (0 blue, 1 red): one shape per type, the enemy slots
    padded to the larger team, and a ``Dict`` with ``action_mask`` for ``full`` actions unless the mask goes
    to the infos only."""
    obs_type, action_type = options.side(team)
    if obs_type is spec.ObsType.PAPER:
        base: spaces.Space[Any] = spaces.Discrete(spec.N_PAPER_STATES)
    else:
        n_enemies = max(options.team_sizes)
        size = spec.vector_size(n_enemies)
        energy_high = energy_bound(rules, options.max_cycles, action_ticks)
        low = np.full(size, -1.0, dtype=np.float32)
        high = np.ones(size, dtype=np.float32)
        low[spec.OWN_FIELDS.index("energy")] = 0.0
        high[spec.OWN_FIELDS.index("energy")] = energy_high
        for k in range(n_enemies):
            offset = len(spec.OWN_FIELDS) + k * len(spec.ENEMY_FIELDS)
            for name in ("distance", "energy", "alive"):
                low[offset + spec.ENEMY_FIELDS.index(name)] = 0.0
            high[offset + spec.ENEMY_FIELDS.index("energy")] = energy_high
        base = spaces.Box(low, high, dtype=np.float32)
    if action_type is spec.ActionType.PAPER or options.action_mask_in is spec.MaskIn.INFOS:
        return base
    return spaces.Dict({"observation": base, "action_mask": spaces.Box(0, 1, (spec.N_FULL_ACTIONS,), np.int8)})


def action_space(options: spec.ArenaOptions, team: int) -> spaces.Discrete:
    """``Discrete(4)`` for the paper's actions, ``Discrete(60)`` for the full ones."""
    paper = options.side(team)[1] is spec.ActionType.PAPER
    return spaces.Discrete(len(spec.PaperAction) if paper else spec.N_FULL_ACTIONS)


def state_space(n_robots: int, energy_high: float) -> spaces.Box:
    """Per robot: position, heading, speed, energy, gun heat, gun heading, alive; all bounded."""
    per_robot_low = [-1.0, -1.0, -1.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, 0.0]
    per_robot_high = [1.0, 1.0, 1.0, 1.0, 1.0, energy_high, 1.0, 1.0, 1.0, 1.0]
    return spaces.Box(
        np.array(per_robot_low * n_robots, dtype=np.float32),
        np.array(per_robot_high * n_robots, dtype=np.float32),
        dtype=np.float32,
    )
