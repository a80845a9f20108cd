"""Environments. Gymnasium ids are registered by :func:`register_envs` (called on ``import aemadm_arena``)."""

from __future__ import annotations

import gymnasium as gym

__all__ = ["ENV_IDS", "register_envs"]

ENV_IDS: dict[str, str] = {
    "aemadm_arena/Migration-v0": "aemadm_arena.envs.migration:MigrationEnv",
}


def register_envs() -> None:
    """Register every Gymnasium id of the package (idempotent)."""
    for env_id, entry_point in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point)
