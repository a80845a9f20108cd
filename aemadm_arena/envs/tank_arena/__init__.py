"""The tank arena: Robocode's rules (:mod:`.rules`), the simulation (:mod:`.world`), the PettingZoo env
(:mod:`.env`) and its drawing (:mod:`.render`). The public module is :mod:`aemadm_arena.envs.tank_arena_v0`.
"""

from aemadm_arena.envs.tank_arena.env import TankArenaEnv
from aemadm_arena.envs.tank_arena.rules import RULES, Rules

__all__ = ["RULES", "Rules", "TankArenaEnv"]
