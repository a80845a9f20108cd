"""Environments. :func:`register_envs` (called on ``import aemadm_arena``) registers every id.

Gymnasium: ``aemadm_arena/Migration-v0``, ``aemadm_arena/TankDuel-v0``, ``aemadm_arena/TankDuel-v1``,
``aemadm_arena/WMRServo-v0`` and ``aemadm_arena/WMRServoReal-v0``. PettingZoo (where the installed
PettingZoo has a registry, 1.27 does): ``aemadm_arena/tank_arena-v0`` and ``-v1`` as ``"parallel"`` and
``"aec"``. The PettingZoo modules are :mod:`aemadm_arena.envs.tank_arena_v0` and ``tank_arena_v1``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

__all__ = ["ENV_IDS", "PETTINGZOO_IDS", "register_envs"]

ENV_IDS: dict[str, dict[str, Any]] = {
    "aemadm_arena/Migration-v0": {"entry_point": "aemadm_arena.envs.migration:MigrationEnv"},
    "aemadm_arena/TankDuel-v0": {
        "entry_point": "aemadm_arena.envs.tank_duel:TankDuelEnv",
        "vector_entry_point": "aemadm_arena.envs.tank_duel_vector:TankDuelVectorEnv",
        "kwargs": {"make_policy": "aemadm_arena.agents:make"},
    },
    "aemadm_arena/TankDuel-v1": {
        "entry_point": "aemadm_arena.envs.tank_duel:TankDuelEnvV1",
        "vector_entry_point": "aemadm_arena.envs.tank_duel_vector:TankDuelVectorEnvV1",
        "kwargs": {"make_policy": "aemadm_arena.agents:make"},
    },
    "aemadm_arena/WMRServo-v0": {
        "entry_point": "aemadm_arena.envs.wmr.env:WMRServoEnv",
        "kwargs": {"plant": "nominal"},
    },
    "aemadm_arena/WMRServoReal-v0": {
        "entry_point": "aemadm_arena.envs.wmr.env:WMRServoEnv",
        "kwargs": {"plant": "real"},
    },
}
PETTINGZOO_IDS: dict[str, dict[str, str]] = {
    f"aemadm_arena/tank_arena-v{v}": {
        "parallel": f"aemadm_arena.envs.tank_arena_v{v}:parallel_env",
        "aec": f"aemadm_arena.envs.tank_arena_v{v}:env",
    }
    for v in (0, 1)
}


def register_envs() -> None:
    """Register every id of the package with Gymnasium and PettingZoo (idempotent)."""
    for env_id, spec in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, **spec)
    try:
        import pettingzoo
    except ImportError:  # pragma: no cover - pettingzoo is a dependency
        return
    if not hasattr(pettingzoo, "register"):  # PettingZoo before its registry (< 1.27)
        return
    for env_id, entry_points in PETTINGZOO_IDS.items():
        for kind, entry_point in entry_points.items():
            registry = pettingzoo.parallel_registry if kind == "parallel" else pettingzoo.aec_registry
            if env_id not in registry:
                pettingzoo.register(kind, env_id, entry_point)
