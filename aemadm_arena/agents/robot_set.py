"""A network input that does not care about the other robots' order: tank_arena_v1's vector as a set.

:class:`RobotSetExtractor` is an SB3 features extractor for ``features="robot-set"``. It reads the own
fields through one layer, and every other robot's block (:data:`~aemadm_arena.arena_spec.OTHER_FIELDS_V1`)
through one encoder shared by all blocks. It then pools the encoded blocks whose ``present`` flag is set,
by their mean and their maximum (Deep Sets), and hands on the own part beside the two pools. Permuting the
blocks leaves the features as they are, up to the rounding of the mean, and one policy plays 1 v 1, 1 v 2,
1 v 4 and 2 v 2 alike.
"""

from __future__ import annotations

from typing import Any

import torch
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from aemadm_arena.arena_spec import MAX_OTHERS_V1, OTHER_FIELDS_V1, OWN_FIELDS

__all__ = ["RobotSetExtractor"]

_OWN, _BLOCK = len(OWN_FIELDS), len(OTHER_FIELDS_V1)


class RobotSetExtractor(BaseFeaturesExtractor):
    """Own fields and the pooled blocks of the other robots (see the module docstring)."""

    def __init__(self, observation_space: spaces.Box, width: int = 64) -> None:
        super().__init__(observation_space, features_dim=3 * width)
        self.own = nn.Sequential(nn.Linear(_OWN, width), nn.Tanh())
        self.block = nn.Sequential(nn.Linear(_BLOCK, width), nn.Tanh(), nn.Linear(width, width), nn.Tanh())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        own = self.own(observations[:, :_OWN])
        blocks = observations[:, _OWN:].reshape(-1, MAX_OTHERS_V1, _BLOCK)
        present = blocks[:, :, :1] > 0.5
        encoded = self.block(blocks)
        count = present.sum(dim=1).clamp(min=1)
        mean = torch.where(present, encoded, torch.zeros_like(encoded)).sum(dim=1) / count
        largest = torch.where(present, encoded, torch.full_like(encoded, -1.0)).amax(dim=1)  # tanh >= -1
        return torch.cat([own, mean, largest], dim=1)


def extractor_kwargs(**kwargs: Any) -> dict[str, Any]:
    """``policy_kwargs`` entries that put the extractor under an SB3 policy."""
    return {"features_extractor_class": RobotSetExtractor, "features_extractor_kwargs": dict(kwargs)}
