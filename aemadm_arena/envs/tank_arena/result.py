"""What a round of the tank arena ended with: every robot's Robocode score by category, and who won.

:meth:`TankArenaEnv.round_result` reports it; the tournament's store derives its round columns from it.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from aemadm_arena.envs.tank_arena.world import World

__all__ = ["SCORE_FIELDS", "RobotResult", "RoundResult"]

TEAMS = ("blue", "red")


@dataclass(frozen=True)
class RobotResult:
    """One robot's round: Robocode's score categories (``RobotStatistics``), their total, the bullet and ram
    damage it dealt, and whether it was alive when the round ended."""

    robot: str
    side: str
    survival: float
    last_survivor: float
    bullet_damage: float
    bullet_kill: float
    ram_damage: float
    ram_kill: float
    total: float
    damage_dealt: float
    survived: bool


#: Robocode's score categories, in :class:`RobotResult`'s order (their sum is ``total``)
SCORE_FIELDS = tuple(f.name for f in fields(RobotResult)[2:8])


@dataclass(frozen=True)
class RoundResult:
    """A round: its length in env steps, the winning side (the last team standing; ``None`` for a round cut
    off at ``max_cycles`` or one nobody survived) and one :class:`RobotResult` per robot, in agent order."""

    length: int
    winner: str | None
    robots: tuple[RobotResult, ...]

    @classmethod
    def of(cls, world: World, agents: tuple[str, ...] | list[str], length: int) -> RoundResult:
        winner = TEAMS[world.winner] if world.over and world.winner is not None else None
        robots = tuple(
            RobotResult(
                robot=name,
                side=TEAMS[robot.team],
                **{k: float(getattr(robot.stats, k)) for k in SCORE_FIELDS},
                total=float(robot.stats.total),
                damage_dealt=float(sum(robot.stats.damage_dealt.values())),
                survived=bool(robot.alive),
            )
            for name, robot in zip(agents, world.robots, strict=True)
        )
        return cls(length=int(length), winner=winner, robots=robots)
