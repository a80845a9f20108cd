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
    options: spec.ArenaOptions, team: int, rules: Rules = RULES, action_ticks: int = 1, version: int = 0
) -> spaces.Space[Any]:
    """The observation space of every robot of ``team`` (0 blue, 1 red): one shape per type (v0: the enemy
    slots padded to the larger team; v1: a block for every other robot of the largest arena), and a
    ``Dict`` with ``action_mask`` for ``full`` actions unless the mask goes to the infos only."""
    obs_type, action_type = options.side(team)
    if obs_type is spec.ObsType.PAPER:
        base: spaces.Space[Any] = spaces.Discrete(spec.N_PAPER_STATES)
    elif version == 1:
        base = _vector_v1(energy_bound(rules, options.max_cycles, action_ticks))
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
    mask = spaces.Box(0, 1, (full_actions(version),), np.int8)
    return spaces.Dict({"observation": base, "action_mask": mask})


def full_actions(version: int = 0) -> int:
    """How many ``full`` actions a version has: v0 60, v1 180 (its gun turns by any of 9 bins)."""
    return spec.N_FULL_ACTIONS_V1 if version == 1 else spec.N_FULL_ACTIONS


def _vector_v1(energy_high: float) -> spaces.Box:
    size, per_other = spec.vector_size_v1(), len(spec.OTHER_FIELDS_V1)
    low, high = np.full(size, -1.0, dtype=np.float32), np.ones(size, dtype=np.float32)
    energy = spec.OWN_FIELDS.index("energy")
    low[energy], high[energy] = 0.0, energy_high
    for k in range(spec.MAX_OTHERS_V1):
        at = len(spec.OWN_FIELDS) + k * per_other
        for name in ("present", "enemy", "alive", "distance", "energy"):
            low[at + spec.OTHER_FIELDS_V1.index(name)] = 0.0
        high[at + spec.OTHER_FIELDS_V1.index("energy")] = energy_high
    return spaces.Box(low, high, dtype=np.float32)


def action_space(options: spec.ArenaOptions, team: int, version: int = 0) -> spaces.Discrete:
    """``Discrete(4)`` for the paper's actions, ``Discrete(60)`` (v1: 180) for the full ones."""
    paper = options.side(team)[1] is spec.ActionType.PAPER
    return spaces.Discrete(len(spec.PaperAction) if paper else full_actions(version))


def state_space(n_robots: int, energy_high: float) -> spaces.Box:
    """Per robot: position, heading, speed, energy, gun heat, gun heading, alive; all bounded."""
    per_robot_low = [-1.0, -1.0, -1.0, -1.0, -1.0, 0.0, 0.0, -1.0, -1.0, 0.0]
    per_robot_high = [1.0, 1.0, 1.0, 1.0, 1.0, energy_high, 1.0, 1.0, 1.0, 1.0]
    return spaces.Box(
        np.array(per_robot_low * n_robots, dtype=np.float32),
        np.array(per_robot_high * n_robots, dtype=np.float32),
        dtype=np.float32,
    )
