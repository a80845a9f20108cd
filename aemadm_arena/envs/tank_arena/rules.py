"""Robocode's rules as one frozen dataclass (robo-code/robocode ``Rules.java``, ``RobotPeer.java``,
``BulletPeer.java``, ``Battle.java``, ``RobotStatistics.java``).

Conventions are Robocode's: x grows to the right, y grows upwards, a heading of 0 points up (north) and
headings grow clockwise, so a robot at heading h moves by ``(v sin h, v cos h)``. Angles are radians inside
the package; the constants below that Robocode states in degrees say so in their names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from aemadm_arena.errors import ArgumentValueError

__all__ = ["RULES", "Rules", "normal_absolute_angle", "normal_relative_angle"]

TWO_PI = 2.0 * math.pi


def normal_absolute_angle(angle: float) -> float:
    """``angle`` in [0, 2 pi)."""
    angle %= TWO_PI
    return 0.0 if angle >= TWO_PI else angle


def normal_relative_angle(angle: float) -> float:
    """``angle`` in [-pi, pi)."""
    return (angle + math.pi) % TWO_PI - math.pi


_MAY_BE_ZERO = frozenset(
    {"turn_rate_slowdown_deg", "robot_hit_damage", "robot_hit_bonus", "inactivity_zap", "survival_score",
     "last_survivor_bonus", "bullet_kill_bonus", "ram_kill_bonus", "disabled_energy", "initial_gun_heat",
     "inactivity_energy"}
)  # fmt: skip


@dataclass(frozen=True)
class Rules:
    """Every number of the game. The defaults are Robocode's."""

    arena_width: float = 800.0
    arena_height: float = 600.0
    robot_size: float = 36.0
    initial_energy: float = 100.0
    max_velocity: float = 8.0
    acceleration: float = 1.0
    deceleration: float = 2.0
    max_turn_rate_deg: float = 10.0  # at speed 0; 10 - 0.75 |v| deg/turn
    turn_rate_slowdown_deg: float = 0.75
    gun_turn_rate_deg: float = 20.0
    min_bullet_power: float = 0.1
    max_bullet_power: float = 3.0
    bullet_radius: float = 3.0
    gun_cooling_rate: float = 0.1
    initial_gun_heat: float = 3.0
    robot_hit_damage: float = 0.6
    robot_hit_bonus: float = 1.2
    inactivity_time: int = 450
    inactivity_energy: float = 10.0  # energy lost (in total) that resets the inactivity count
    inactivity_zap: float = 0.1
    survival_score: float = 50.0
    last_survivor_bonus: float = 10.0  # per enemy
    bullet_kill_bonus: float = 0.2  # of the damage dealt to the victim
    ram_kill_bonus: float = 0.3
    disabled_energy: float = 0.01  # energy below this is 0 (disabled)

    def __post_init__(self) -> None:
        """Every number finite, sizes, speeds, powers and energies positive, and robots that fit the arena."""
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ArgumentValueError(f"Rules.{f.name} must be a finite number; got {value!r}")
            if value < 0 or (value == 0 and f.name not in _MAY_BE_ZERO):
                allowed = ">= 0" if f.name in _MAY_BE_ZERO else "> 0"
                raise ArgumentValueError(f"Rules.{f.name} must be {allowed}; got {value!r}")
        if self.min_bullet_power > self.max_bullet_power:
            low, high = self.min_bullet_power, self.max_bullet_power
            raise ArgumentValueError(f"Rules.min_bullet_power ({low}) must be <= max_bullet_power ({high})")
        if 4 * self.robot_size > min(self.arena_width, self.arena_height):
            raise ArgumentValueError(
                f"Rules.robot_size ({self.robot_size}) must be at most a quarter of the arena's smaller side "
                f"({min(self.arena_width, self.arena_height)}): robots start two robot sizes from the walls"
            )

    # -- derived numbers ---------------------------------------------------------------------------
    @property
    def half_size(self) -> float:
        return self.robot_size / 2.0

    @property
    def gun_turn_rate(self) -> float:
        return math.radians(self.gun_turn_rate_deg)

    def turn_rate(self, velocity: float) -> float:
        """Maximum body turn per turn at ``velocity``, radians: ``10 - 0.75 |v|`` degrees."""
        return math.radians(self.max_turn_rate_deg - self.turn_rate_slowdown_deg * abs(velocity))

    def bullet_speed(self, power: float) -> float:
        return 20.0 - 3.0 * power

    def bullet_damage(self, power: float) -> float:
        return 4.0 * power + 2.0 * max(0.0, power - 1.0)

    def bullet_hit_bonus(self, power: float) -> float:
        """Energy the shooter regains when its bullet hits."""
        return 3.0 * power

    def gun_heat(self, power: float) -> float:
        """Gun heat added by firing a bullet of ``power``."""
        return 1.0 + power / 5.0

    def wall_hit_damage(self, velocity: float) -> float:
        return max(abs(velocity) / 2.0 - 1.0, 0.0)

    def fire_power(self, requested: float, energy: float) -> float:
        """The power a shot actually gets: clamped to [0.1, 3] as Robocode does, and to the energy left."""
        return min(energy, min(max(requested, self.min_bullet_power), self.max_bullet_power))

    # -- movement (RobotPeer.getNewVelocity and friends) ------------------------------------------
    def max_velocity_for_distance(self, distance: float) -> float:
        """The highest speed from which ``distance`` can still be covered and stopped at exactly."""
        decel_time = max(1.0, math.ceil((math.sqrt((4.0 * 2.0 / self.deceleration) * distance + 1.0) - 1.0) / 2.0))
        if math.isinf(decel_time):
            return self.max_velocity
        decel_distance = (decel_time / 2.0) * (decel_time - 1.0) * self.deceleration
        return (decel_time - 1.0) * self.deceleration + (distance - decel_distance) / decel_time

    def _max_decel(self, speed: float) -> float:
        decel_time = speed / self.deceleration
        accel_time = 1.0 - decel_time
        return min(1.0, decel_time) * self.deceleration + max(0.0, accel_time) * self.acceleration

    def new_velocity(self, velocity: float, distance: float, max_velocity: float | None = None) -> float:
        """Next turn's velocity for ``distance`` still to travel (signed; ``inf`` for 'keep going')."""
        cap = self.max_velocity if max_velocity is None else max_velocity
        if distance < 0:
            return -self.new_velocity(-velocity, -distance, cap)
        goal = cap if math.isinf(distance) else min(self.max_velocity_for_distance(distance), cap)
        if velocity >= 0:
            return max(velocity - self.deceleration, min(goal, velocity + self.acceleration))
        return max(velocity - self.acceleration, min(goal, velocity + self._max_decel(-velocity)))

    def distance_to_stop(self, velocity: float) -> float:
        """Distance covered from ``|velocity|`` until standing still with nothing left to travel."""
        distance, speed = 0.0, abs(velocity)
        while speed > 0:
            speed = self.new_velocity(speed, 0.0)
            distance += speed
        return distance


RULES = Rules()
