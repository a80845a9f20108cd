"""pygame drawing of the arena: tanks (body and gun headings, team colours), bullets, energy, scores, tick.

Imported only when an env has a ``render_mode``, so nothing of pygame runs with ``render_mode=None``.
``rgb_array`` draws on an off-screen surface and opens no window (it works with ``SDL_VIDEODRIVER=dummy``);
``human`` shows a window at ``render_fps``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aemadm_arena.envs._pygame import Canvas, pygame
from aemadm_arena.envs.tank_arena.rules import Rules
from aemadm_arena.envs.tank_arena.world import World

__all__ = ["Renderer"]

TEAM_COLOURS = ((60, 120, 230), (220, 60, 60))
BACKGROUND, GRID, TEXT = (24, 26, 30), (38, 41, 47), (230, 230, 230)
HUD_HEIGHT = 28


class Renderer:
    """Draws a :class:`World`; one per env, created on the first ``render()``."""

    def __init__(self, rules: Rules, mode: str, fps: int) -> None:
        self.rules = rules
        size = (int(rules.arena_width), int(rules.arena_height) + HUD_HEIGHT)
        self.window = Canvas(size, mode, fps, "aemadm-arena: tank_arena_v0")
        self.canvas, self.font, self.size = self.window.surface, self.window.font, size

    def _to_screen(self, x: float, y: float) -> tuple[int, int]:
        """Robocode's y grows upwards; the screen's grows downwards."""
        return round(x), round(self.rules.arena_height - y) + HUD_HEIGHT

    def draw(self, world: World, names: list[str], round_number: int, cycle: int) -> np.ndarray | None:
        c, rules = self.canvas, self.rules
        c.fill(BACKGROUND)
        for gx in range(0, int(rules.arena_width), 100):
            pygame.draw.line(c, GRID, self._to_screen(gx, 0), self._to_screen(gx, rules.arena_height))
        for gy in range(0, int(rules.arena_height), 100):
            pygame.draw.line(c, GRID, self._to_screen(0, gy), self._to_screen(rules.arena_width, gy))
        for bullet in world.bullets:
            pygame.draw.circle(c, (250, 220, 90), self._to_screen(bullet.x, bullet.y), max(2, int(1 + bullet.power)))
        for robot, name in zip(world.robots, names, strict=True):
            self._draw_robot(robot, name)
        scores = "   ".join(f"{n}: {r.stats.total:.0f}" for n, r in zip(names, world.robots, strict=True))
        hud = self.font.render(f"round {round_number}  tick {world.time}  cycle {cycle}   {scores}", True, TEXT)
        pygame.draw.rect(c, (14, 15, 18), (0, 0, self.size[0], HUD_HEIGHT))
        c.blit(hud, (8, 7))
        return self.window.present()

    def _draw_robot(self, robot: Any, name: str) -> None:
        c, half = self.canvas, self.rules.half_size
        colour = TEAM_COLOURS[robot.team] if robot.alive else (90, 90, 90)
        cx, cy = self._to_screen(robot.x, robot.y)
        body = pygame.Surface((2 * half, 2 * half), pygame.SRCALPHA)
        pygame.draw.rect(body, colour, (4, 2, 2 * half - 8, 2 * half - 4), border_radius=4)
        pygame.draw.rect(body, (20, 20, 20), (4, 2, 6, 2 * half - 4))
        pygame.draw.rect(body, (20, 20, 20), (2 * half - 10, 2 * half - 2 - (2 * half - 4), 6, 2 * half - 4))
        rotated = pygame.transform.rotate(body, -math.degrees(robot.heading))
        c.blit(rotated, rotated.get_rect(center=(cx, cy)))
        if robot.alive:
            gx = cx + int(24 * math.sin(robot.gun_heading))
            gy = cy - int(24 * math.cos(robot.gun_heading))
            pygame.draw.line(c, (235, 235, 235), (cx, cy), (gx, gy), 3)
            pygame.draw.circle(c, (235, 235, 235), (cx, cy), 5)
        bar = max(0.0, min(1.0, robot.energy / self.rules.initial_energy))
        pygame.draw.rect(c, (60, 60, 60), (cx - half, cy - half - 9, 2 * half, 4))
        pygame.draw.rect(
            c, (80, 220, 100) if bar > 0.3 else (240, 160, 40), (cx - half, cy - half - 9, int(2 * half * bar), 4)
        )
        label = self.font.render(f"{name} {robot.energy:.0f}", True, TEXT)
        c.blit(label, (cx - label.get_width() // 2, cy + half + 2))

    def close(self) -> None:
        self.window.close()
