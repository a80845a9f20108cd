"""The pygame surface every env draws on: off-screen for ``rgb_array``, a window at ``fps`` for ``human``.

Imported only by the renderers, which the envs import only when they have a ``render_mode``.
"""

from __future__ import annotations

import os

import numpy as np

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
import pygame

__all__ = ["Canvas", "pygame"]


class Canvas:
    """An off-screen surface plus, in ``human`` mode, the window it is shown in."""

    def __init__(self, size: tuple[int, int], mode: str, fps: int, caption: str) -> None:
        self.size, self.mode, self.fps = size, mode, fps
        pygame.font.init()
        self.font = pygame.font.SysFont(None, 18)
        if mode == "human":
            pygame.display.init()
            pygame.display.set_caption(caption)
            self.screen = pygame.display.set_mode(size)
            self.clock = pygame.time.Clock()
        self.surface = pygame.Surface(size)

    def present(self) -> np.ndarray | None:
        """Show the frame (``human``, returns None) or return it as an ``(H, W, 3)`` uint8 array."""
        if self.mode == "human":
            pygame.event.pump()
            self.screen.blit(self.surface, (0, 0))
            pygame.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.transpose(pygame.surfarray.array3d(self.surface), (1, 0, 2)).copy()

    def close(self) -> None:
        if self.mode == "human":
            pygame.display.quit()
