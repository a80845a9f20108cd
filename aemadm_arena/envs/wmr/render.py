"""pygame drawing of the WMR env: the image plane (current and desired corners, their trajectories) beside
a top view of the robot and the target. Imported only when the env has a ``render_mode``."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aemadm_arena.envs._pygame import Canvas, pygame
from aemadm_arena.envs.wmr.model import Camera, Geometry

__all__ = ["Renderer"]

TOP_WIDTH = 360
CORNER_COLOURS = ((240, 90, 90), (90, 200, 120), (90, 150, 240), (240, 200, 80))


class Renderer:
    def __init__(self, camera: Camera, geometry: Geometry, mode: str, fps: int) -> None:
        self.camera, self.geometry = camera, geometry
        self.window = Canvas((camera.width + TOP_WIDTH, camera.height), mode, fps, "aemadm-arena: WMR visual servoing")
        self.canvas, self.font = self.window.surface, self.window.font

    def draw(self, history: list[np.ndarray], desired: np.ndarray, poses: list[Any], step: int) -> np.ndarray | None:
        c = self.canvas
        c.fill((250, 250, 250))
        pygame.draw.rect(c, (30, 30, 34), (0, 0, self.camera.width, self.camera.height))
        for k, colour in enumerate(CORNER_COLOURS):
            x, y = desired[k]
            pygame.draw.rect(c, colour, (x - 6, y - 6, 12, 12), 2)
            track = [(float(p[k, 0]), float(p[k, 1])) for p in history]
            if len(track) > 1:
                pygame.draw.lines(c, colour, False, track, 1)
            pygame.draw.circle(c, colour, track[-1], 5)
        pygame.draw.polygon(c, (200, 200, 200), [tuple(p) for p in history[-1]], 1)
        error = float(np.linalg.norm(history[-1] - desired, axis=1).mean())
        c.blit(self.font.render(f"step {step}   feature error {error:.1f} px", True, (230, 230, 230)), (8, 8))
        self._draw_top_view(poses)
        return self.window.present()

    def _draw_top_view(self, poses: list[Any]) -> None:
        """World X to the right, Y up, 125 px per metre; the wall near the right edge."""
        c, g = self.canvas, self.geometry
        ox, scale = self.camera.width, 125.0

        def to_screen(x: float, y: float) -> tuple[float, float]:
            return ox + TOP_WIDTH - 20 - (g.wall_x - x) * scale, self.camera.height / 2 - (y - g.target_y) * scale

        wall_top, wall_bottom = to_screen(g.wall_x, 1.8), to_screen(g.wall_x, -1.8)
        pygame.draw.line(c, (60, 60, 60), wall_top, wall_bottom, 3)
        half = g.target_size / 2
        pygame.draw.line(
            c, (20, 20, 20), to_screen(g.wall_x, g.target_y + half), to_screen(g.wall_x, g.target_y - half), 7
        )
        gx, gy, _ = g.goal_pose()
        pygame.draw.circle(c, (90, 170, 90), to_screen(gx, gy), 6, 2)
        c.blit(self.font.render("top view", True, (60, 60, 60)), (ox + 8, 8))
        if not poses:
            c.blit(self.font.render("(no pose from this plant)", True, (60, 60, 60)), (ox + 8, 28))
            return
        if len(poses) > 1:
            pygame.draw.lines(c, (150, 170, 220), False, [to_screen(p[0], p[1]) for p in poses], 2)
        x, y, theta = poses[-1]
        tip = to_screen(x + 0.14 * math.cos(theta), y + 0.14 * math.sin(theta))
        left = to_screen(x + 0.08 * math.cos(theta + 2.4), y + 0.08 * math.sin(theta + 2.4))
        right = to_screen(x + 0.08 * math.cos(theta - 2.4), y + 0.08 * math.sin(theta - 2.4))
        pygame.draw.polygon(c, (50, 100, 220), [tip, left, right])

    def close(self) -> None:
        self.window.close()
