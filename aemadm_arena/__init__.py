"""aemadm-arena: the AE-MADM method of Hu & Xu (IEEE Access 2020) and its experiments as a benchmark.

Importing the package registers its Gymnasium ids (``aemadm_arena/Migration-v0``, ...).
"""

from __future__ import annotations

from aemadm_arena.envs import register_envs

__all__ = ["__version__"]
__version__ = "0.1.0"

register_envs()
