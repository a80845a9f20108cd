"""The battle simulation: Robocode's turn order, kinematics and scoring on pymunk geometry.

One :meth:`World.tick` is one Robocode turn (``Battle.runTurn``):

1. every robot fires the shot it queued (``Robot.fire_request``) if its gun is cool and it has energy;
2. bullets, in a random order, move, then hit a wall, a robot (a pymunk segment query along the whole
   path, so nothing tunnels; the box is closed, as Robocode's, so a path that ends on or slides along an
   edge hits) or another bullet (segment intersection);
3. robots, in a random order, cool their gun, turn the body (not while recovering from a ram), turn the
   gun, accelerate or brake (Robocode's ``getNewVelocity``), move, hit walls, then hit robots (a pymunk
   shape query): only the robot at fault (moving towards the other) is stopped and scores the ram;
   after 450 turns of inactivity every robot is drained 0.1 energy a turn;
4. deaths are scored (50 survival points to each living robot of another team), and when at most one
   team has living robots the round is over and its survivors get the last-survivor bonus.

Geometry uses pymunk: each robot is a kinematic body with a 36 x 36 box whose angle stays 0 (Robocode's
box never rotates; the heading lives in :class:`Robot`), the walls are static segments. Kinematics are
Robocode's, computed here: no forces, no momentum. As in Robocode, the gun turns with the body. One
deviation, for determinism, documented on the env's page: a bullet hits the nearest robot along its
path (Robocode takes the first of a random order).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pymunk

from aemadm_arena.envs.tank_arena.rules import Rules, normal_absolute_angle, normal_relative_angle

__all__ = ["Bullet", "Robot", "Statistics", "TickEvents", "World"]

_WALL_CATEGORY = 1 << 30
NEAR_DELTA = 1e-5  # Robocode Utils.NEAR_DELTA: isNear(a, b) is |a - b| < 1e-5
# Geometry a pymunk query could only find within this many px of a box: far from every box and wall, the
# queries are skipped (their answer is known to be empty), which changes no result, only the time.
_QUERY_MARGIN = 1.0
_set_position: Any = pymunk.Body.position.fset  # type: ignore[attr-defined]  # the setter, without pymunk's name check


@dataclass
class Statistics:
    """Robocode's per-round score components (``RobotStatistics``)."""

    survival: float = 0.0
    last_survivor: float = 0.0
    bullet_damage: float = 0.0
    bullet_kill: float = 0.0
    ram_damage: float = 0.0
    ram_kill: float = 0.0
    damage_dealt: dict[int, float] = field(default_factory=dict)  # victim index -> bullet and ram damage

    @property
    def total(self) -> float:
        return (
            self.survival + self.last_survivor + self.bullet_damage + self.bullet_kill + self.ram_damage + self.ram_kill
        )


class Robot:
    """One tank: pose, motion, gun, energy, the commands it holds and its score."""

    __slots__ = (
        "alive",
        "body",
        "distance_remaining",
        "energy",
        "fire_request",
        "gun_heading",
        "gun_heat",
        "gun_turn_remaining",
        "heading",
        "in_collision",
        "index",
        "over_driving",
        "shape",
        "stats",
        "team",
        "turn_remaining",
        "velocity",
        "x",
        "y",
    )

    def __init__(self, index: int, team: int, x: float, y: float, heading: float, rules: Rules) -> None:
        self.index, self.team = index, team
        self.x, self.y, self.heading, self.gun_heading = x, y, heading, heading
        self.velocity = 0.0
        self.energy = rules.initial_energy
        self.gun_heat = rules.initial_gun_heat
        self.distance_remaining = 0.0
        self.turn_remaining = 0.0
        self.gun_turn_remaining = 0.0
        self.fire_request = 0.0
        self.over_driving = False
        self.in_collision = False
        self.alive = True
        self.stats = Statistics()
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.body.position = (x, y)
        self.shape = pymunk.Poly.create_box(self.body, (rules.robot_size, rules.robot_size))
        self.shape.filter = pymunk.ShapeFilter(group=index + 1, categories=1 << team)

    @property
    def disabled(self) -> bool:
        """Alive with no energy: it cannot move, turn or fire, and the next damage kills it."""
        return self.alive and self.energy == 0.0


class Bullet:
    """A bullet in flight: its last path segment is ``(last_x, last_y) -> (x, y)``."""

    __slots__ = ("_heading", "_speed", "active", "dx", "dy", "last_x", "last_y", "owner", "power", "x", "y")

    def __init__(self, owner: Robot, power: float, rules: Rules) -> None:
        self.owner, self.power = owner, power
        self._heading, self._speed = owner.gun_heading, rules.bullet_speed(power)
        self._set_step()
        self.x = self.last_x = owner.x
        self.y = self.last_y = owner.y
        self.active = True

    def _set_step(self) -> None:
        """The move of every turn (``dx``, ``dy``): computed once, since speed and heading stay."""
        self.dx = self._speed * math.sin(self._heading)
        self.dy = self._speed * math.cos(self._heading)

    @property
    def heading(self) -> float:
        return self._heading

    @heading.setter
    def heading(self, value: float) -> None:
        self._heading = value
        self._set_step()

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        self._speed = value
        self._set_step()


@dataclass
class TickEvents:
    """What happened during one tick, by robot index."""

    fired: list[tuple[int, float]] = field(default_factory=list)  # (shooter, power)
    hits: list[tuple[int, int, float]] = field(default_factory=list)  # (shooter, victim, damage)
    rams: list[tuple[int, int]] = field(default_factory=list)  # (at fault, rammed)
    walls: list[int] = field(default_factory=list)
    deaths: list[int] = field(default_factory=list)
    bullet_collisions: int = 0

    def add(self, other: TickEvents) -> None:
        """Append ``other``'s events (a later tick of the same env step)."""
        self.fired += other.fired
        self.hits += other.hits
        self.rams += other.rams
        self.walls += other.walls
        self.deaths += other.deaths
        self.bullet_collisions += other.bullet_collisions


def _closed_box_entry(
    x0: float, y0: float, x1: float, y1: float, left: float, bottom: float, right: float, top: float
) -> float | None:
    """Where the segment first meets the closed box, as a fraction of its length (Liang-Barsky), or None."""
    t_in, t_out = 0.0, 1.0
    for start, delta, low, high in ((x0, x1 - x0, left, right), (y0, y1 - y0, bottom, top)):
        if delta == 0.0:
            if not low <= start <= high:
                return None
            continue
        a, b = sorted(((low - start) / delta, (high - start) / delta))
        t_in, t_out = max(t_in, a), min(t_out, b)
        if t_in > t_out:
            return None
    return t_in


def _segments_intersect(bullet: Bullet, other: Bullet) -> bool:
    """Robocode's ``BulletPeer.intersect(other.boundingLine)``, operand for operand: the line-line
    parameters of both paths in [0, 1]. Parallel paths (``dn == 0``) never meet. In floating point, nearly
    collinear paths far apart can meet (both parameters are quotients of rounding noise): Robocode's engine
    reports those collisions, so this does too, and no distance test may skip a pair."""
    x1, y1, x2, y2 = other.last_x, other.last_y, other.x, other.y
    x3, y3, x4, y4 = bullet.last_x, bullet.last_y, bullet.x, bullet.y
    dx13, dx21, dx43 = x1 - x3, x2 - x1, x4 - x3
    dy13, dy21, dy43 = y1 - y3, y2 - y1, y4 - y3
    dn = dy43 * dx21 - dx43 * dy21
    if dn == 0:
        return False  # Java's x / 0.0 is infinite or NaN: both comparisons fail
    ua = (dx43 * dy13 - dy43 * dx13) / dn
    ub = (dx21 * dy13 - dy21 * dx13) / dn
    return 0 <= ua <= 1 and 0 <= ub <= 1


class World:
    """A round in progress: robots, bullets, the pymunk space and the inactivity counter."""

    def __init__(
        self,
        rules: Rules,
        team_of: list[int],
        poses: list[tuple[float, float, float]],
        rng: np.random.Generator,
        *,
        friendly_fire: bool = False,
    ) -> None:
        self.rules, self.rng, self.friendly_fire = rules, rng, friendly_fire
        self.space = pymunk.Space()
        self.robots = [Robot(i, team, *pose, rules) for i, (team, pose) in enumerate(zip(team_of, poses, strict=True))]
        self.teams = sorted(set(team_of))
        self.team_size = {t: team_of.count(t) for t in self.teams}
        self.bullets: list[Bullet] = []
        self.time = 0
        self.inactive_turns = 0
        self.inactivity_energy = 0.0
        self.over = False
        self.winner: int | None = None
        w, h = rules.arena_width, rules.arena_height
        walls = [
            pymunk.Segment(self.space.static_body, a, b, 0.0)
            for a, b in (((0, 0), (w, 0)), ((w, 0), (w, h)), ((w, h), (0, h)), ((0, h), (0, 0)))
        ]
        for wall in walls:
            wall.filter = pymunk.ShapeFilter(categories=_WALL_CATEGORY)
        self.space.add(*walls)
        for robot in self.robots:
            self.space.add(robot.body, robot.shape)
        all_teams = sum(1 << t for t in self.teams)
        self._bullet_mask = {t: (all_teams if friendly_fire else all_teams & ~(1 << t)) for t in self.teams}
        self._bullet_filters = [
            pymunk.ShapeFilter(group=r.index + 1, mask=self._bullet_mask[r.team]) for r in self.robots
        ]
        self._stop_distance: dict[float, float] = {}  # rules.distance_to_stop by speed: a pure function
        self._velocities: dict[tuple[float, float], float] = {}  # rules.new_velocity, pure too
        self._contested = False  # two teams or more alive at the last death check (none yet: check)
        self._touch = (rules.half_size + _QUERY_MARGIN, rules.robot_size + _QUERY_MARGIN, w, h)  # _may_touch's
        self._box_reach = rules.robot_size / 2 + _QUERY_MARGIN  # a box's half size and the margin

    # -- energy and death (RobotPeer.updateEnergy / setEnergy / kill) --------------------------------
    def _lose_energy(self, robot: Robot, amount: float, *, counts_as_activity: bool = True) -> None:
        if counts_as_activity and amount > 0:
            self.inactivity_energy += amount
            while self.inactivity_energy >= self.rules.inactivity_energy:
                self.inactivity_energy -= self.rules.inactivity_energy
                self.inactive_turns = 0
        robot.energy -= amount
        if robot.energy < self.rules.disabled_energy:
            robot.energy = 0.0
            robot.distance_remaining = robot.turn_remaining = 0.0

    def _kill(self, robot: Robot, events: TickEvents) -> None:
        self.inactive_turns = 0
        if robot.alive:
            robot.alive = False
            robot.energy = 0.0
            robot.velocity = 0.0
            self.space.remove(robot.body, robot.shape)
            events.deaths.append(robot.index)

    def _credit(self, scorer: Robot, victim: Robot, damage: float, kind: str) -> None:
        scorer.stats.damage_dealt[victim.index] = scorer.stats.damage_dealt.get(victim.index, 0.0) + damage
        if kind == "bullet":
            scorer.stats.bullet_damage += damage
        else:
            scorer.stats.ram_damage += self.rules.robot_hit_bonus

    def _kill_bonus(self, scorer: Robot, victim: Robot, share: float) -> float:
        """Robocode's kill bonus: a share of the damage the scorer's whole team dealt to the victim."""
        return share * sum(r.stats.damage_dealt.get(victim.index, 0.0) for r in self.robots if r.team == scorer.team)

    # -- one turn --------------------------------------------------------------------------------
    def tick(self) -> TickEvents:
        """Advance one Robocode turn; robots' commands (fields of :class:`Robot`) must be set before."""
        if self.over:
            raise RuntimeError("the round is over; start a new World")
        events = TickEvents()
        self._fire(events)
        self._update_bullets(events)
        self._update_robots(events)
        self._score_deaths(events)
        self.inactive_turns += 1
        self.time += 1
        return events

    def _fire(self, events: TickEvents) -> None:
        rules = self.rules
        for robot in self.robots:
            request, robot.fire_request = robot.fire_request, 0.0
            if request <= 0 or not robot.alive or robot.gun_heat > 0 or robot.energy == 0:
                continue
            power = rules.fire_power(request, robot.energy)
            self._lose_energy(robot, power)
            robot.gun_heat += rules.gun_heat(power)
            self.bullets.append(Bullet(robot, power, rules))
            events.fired.append((robot.index, power))

    def _update_bullets(self, events: TickEvents) -> None:
        bullets = self.bullets
        if not bullets:
            return
        rules, robots, radius = self.rules, self.robots, self.rules.bullet_radius
        box = self._box_reach
        w, h = rules.arena_width, rules.arena_height
        for i in self._order(len(bullets)):
            bullet = bullets[i]
            if not bullet.active:
                continue
            bullet.last_x, bullet.last_y = x0, y0 = bullet.x, bullet.y
            bullet.x = x1 = x0 + bullet.dx
            bullet.y = y1 = y0 + bullet.dy
            if x1 - radius <= 0 or y1 - radius <= 0 or x1 + radius >= w or y1 + radius >= h:
                bullet.active = False
                continue
            owner = bullet.owner
            victim = None
            low_x, high_x = (x0 - box, x1 + box) if x0 <= x1 else (x1 - box, x0 + box)
            low_y, high_y = (y0 - box, y1 + box) if y0 <= y1 else (y1 - box, y0 + box)
            for robot in robots:  # any other living robot's box within a px of the path's: ask pymunk
                if robot is not owner and robot.alive and low_x <= robot.x <= high_x and low_y <= robot.y <= high_y:
                    victim = self._bullet_victim(bullet)
                    break
            if victim is not None:
                self._bullet_hits(bullet, victim, events)
                continue
            for other in bullets:
                if (
                    other.owner is not owner  # also: other is not bullet
                    and other.active
                    and _segments_intersect(bullet, other)
                ):
                    bullet.active = other.active = False
                    bullet.x, bullet.y, other.x, other.y = bullet.last_x, bullet.last_y, other.last_x, other.last_y
                    events.bullet_collisions += 1
                    break
        self.bullets = [b for b in bullets if b.active]

    def _order(self, n: int) -> list[int] | range:
        """``rng.permutation(n)`` as a list: shuffling a list makes the same draws in a third of the time,
        and fewer than two items draw nothing."""
        if n < 2:
            return range(n)
        order = list(range(n))
        self.rng.shuffle(order)
        return order

    def _bullet_victim(self, bullet: Bullet) -> Robot | None:
        """The robot the path hits: pymunk's first along it, else one whose box it only touches."""
        query = self._bullet_filters[bullet.owner.index]
        hit = self.space.segment_query_first((bullet.last_x, bullet.last_y), (bullet.x, bullet.y), 0.0, query)
        return self.robots[hit.shape.filter.group - 1] if hit is not None else self._edge_hit(bullet, query)

    def _edge_hit(self, bullet: Bullet, query: pymunk.ShapeFilter) -> Robot | None:
        """The nearest robot whose box the path only touches (ends on or slides along an edge).

        Robocode's box is closed (``Rectangle2D.intersectsLine``); pymunk's segment query misses a path that
        ends exactly on an edge, so those are found here from the boxes the path's bounding box touches.
        """
        x0, y0, x1, y1 = bullet.last_x, bullet.last_y, bullet.x, bullet.y
        bb = pymunk.BB(min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))
        half, best, nearest = self.rules.robot_size / 2, None, math.inf
        for shape in self.space.bb_query(bb, query):
            robot = self.robots[shape.filter.group - 1]
            t = _closed_box_entry(x0, y0, x1, y1, robot.x - half, robot.y - half, robot.x + half, robot.y + half)
            if t is not None and (t, robot.index) < (nearest, best.index if best else math.inf):
                best, nearest = robot, t
        return best

    def _bullet_hits(self, bullet: Bullet, victim: Robot, events: TickEvents) -> None:
        rules, owner = self.rules, bullet.owner
        bullet.active = False
        damage = rules.bullet_damage(bullet.power)
        scored = min(damage, victim.energy)
        self._lose_energy(victim, damage)
        team_fire = owner.team == victim.team
        if not team_fire:
            self._credit(owner, victim, scored, "bullet")
        events.hits.append((owner.index, victim.index, scored))
        if victim.energy == 0.0 and victim.alive:
            self._kill(victim, events)
            if not team_fire:
                owner.stats.bullet_kill += self._kill_bonus(owner, victim, rules.bullet_kill_bonus)
        if owner.alive:
            owner.energy += rules.bullet_hit_bonus(bullet.power)

    def _update_robots(self, events: TickEvents) -> None:
        zap = self.rules.inactivity_zap if self.inactive_turns > self.rules.inactivity_time else 0.0
        for i in self._order(len(self.robots)):
            robot = self.robots[i]
            if robot.alive:
                self._move(robot, events)
                if zap and robot.alive:
                    self._zap(robot, zap, events)

    def _zap(self, robot: Robot, amount: float, events: TickEvents) -> None:
        if robot.energy == 0.0:
            self._kill(robot, events)
            return
        robot.energy -= amount
        if robot.energy < 0.1:
            robot.energy = 0.0
            robot.distance_remaining = robot.turn_remaining = 0.0

    def _move(self, robot: Robot, events: TickEvents) -> None:
        rules = self.rules
        robot.gun_heat = max(0.0, robot.gun_heat - rules.gun_cooling_rate)
        remaining = robot.turn_remaining
        if not robot.in_collision and remaining != 0.0:  # _turn_body, inlined
            rate = rules.turn_rate(robot.velocity)
            step = max(-rate, min(rate, remaining))
            robot.heading = normal_absolute_angle(robot.heading + step)
            robot.gun_heading = normal_absolute_angle(robot.gun_heading + step)  # the gun turns with the body
            robot.turn_remaining = remaining - step
        remaining = robot.gun_turn_remaining
        if remaining != 0.0:  # _turn_gun, inlined
            rate = rules.gun_turn_rate
            step = max(-rate, min(rate, remaining))
            robot.gun_heading = normal_absolute_angle(robot.gun_heading + step)
            robot.gun_turn_remaining = remaining - step
        self._advance(robot)
        _set_position(robot.body, (robot.x, robot.y))
        self.space.reindex_shapes_for_body(robot.body)  # every move, so pymunk's index has the same history
        if not self._may_touch(robot):
            robot.in_collision = False  # what _hit_robots concludes when nothing is in contact
            return
        contacts = self.space.shape_query(robot.shape)
        if any(c.shape.filter.categories == _WALL_CATEGORY for c in contacts) and self._hit_wall(robot):
            events.walls.append(robot.index)
            robot.body.position = (robot.x, robot.y)
            self.space.reindex_shapes_for_body(robot.body)
            contacts = self.space.shape_query(robot.shape)
        self._hit_robots(robot, [c.shape for c in contacts if c.shape.filter.categories != _WALL_CATEGORY], events)

    def _may_touch(self, robot: Robot) -> bool:
        """Whether the robot's box comes within the query margin of a wall or of another living robot."""
        half, reach, width, height = self._touch
        x, y = robot.x, robot.y
        if x - half <= 0 or y - half <= 0 or x + half >= width or y + half >= height:
            return True
        for other in self.robots:
            if other is not robot and other.alive and abs(other.x - x) <= reach and abs(other.y - y) <= reach:
                return True
        return False

    def body_turn_this_tick(self, robot: Robot) -> float:
        """How far the body (and with it the gun) will turn in the coming tick, radians."""
        if robot.in_collision or robot.turn_remaining == 0.0:
            return 0.0
        rate = self.rules.turn_rate(robot.velocity)
        return max(-rate, min(rate, robot.turn_remaining))

    def _advance(self, robot: Robot) -> None:
        """RobotPeer.updateMovement: new velocity, the over-driving flag, then the move."""
        rules = self.rules
        distance = robot.distance_remaining
        # new_velocity(0, 0) is 0: standing still with nothing to do, the common case, costs nothing
        if distance == 0.0 and robot.velocity == 0.0:
            velocity = 0.0
        else:
            key = (robot.velocity, distance)
            velocity = self._velocities.get(key)  # type: ignore[assignment]
            if velocity is None:
                if len(self._velocities) > 10_000:
                    self._velocities.clear()
                velocity = self._velocities[key] = rules.new_velocity(robot.velocity, distance)
        robot.velocity = velocity
        if abs(velocity) < NEAR_DELTA and robot.over_driving:  # Robocode's Utils.isNear
            distance = 0.0
            robot.over_driving = False
        if distance * velocity >= 0:
            stop = self._stop_distance.get(velocity)
            if stop is None:
                stop = self._stop_distance[velocity] = rules.distance_to_stop(velocity)
            robot.over_driving = stop > abs(distance)
        robot.distance_remaining = distance - velocity
        if velocity != 0.0:
            robot.x += velocity * math.sin(robot.heading)
            robot.y += velocity * math.cos(robot.heading)

    def _hit_wall(self, robot: Robot) -> bool:
        """RobotPeer.checkWallCollision: push back along the heading, damage, stop. True if it hit."""
        rules, half = self.rules, self.rules.half_size
        min_x, min_y = half, half
        max_x, max_y = rules.arena_width - half, rules.arena_height - half
        adjust_x = min_x - robot.x if robot.x < min_x else (max_x - robot.x if robot.x > max_x else 0.0)
        adjust_y = min_y - robot.y if robot.y < min_y else (max_y - robot.y if robot.y > max_y else 0.0)
        if adjust_x == 0.0 and adjust_y == 0.0:
            return False
        if robot.heading % (math.pi / 2) != 0:
            tan_heading = math.tan(robot.heading)
            if adjust_x == 0.0:
                adjust_x = adjust_y * tan_heading
            elif adjust_y == 0.0 or abs(adjust_x / tan_heading) > abs(adjust_y):
                adjust_y = adjust_x / tan_heading
            elif abs(adjust_y * tan_heading) > abs(adjust_x):
                adjust_x = adjust_y * tan_heading
        robot.x = min(max(robot.x + adjust_x, min_x), max_x)
        robot.y = min(max(robot.y + adjust_y, min_y), max_y)
        self._lose_energy(robot, rules.wall_hit_damage(robot.velocity), counts_as_activity=False)
        robot.distance_remaining = 0.0
        robot.velocity = 0.0
        return True

    def _hit_robots(self, robot: Robot, shapes: list[pymunk.Shape], events: TickEvents) -> None:
        """RobotPeer.checkRobotCollision: only the robot moving towards the other is at fault."""
        rules, size = self.rules, self.rules.robot_size
        robot.in_collision = False
        for shape in shapes:
            other = self.robots[shape.filter.group - 1]
            if not other.alive or abs(other.x - robot.x) >= size or abs(other.y - robot.y) >= size:
                continue
            bearing = normal_relative_angle(math.atan2(other.x - robot.x, other.y - robot.y) - robot.heading)
            ahead = -math.pi / 2 < bearing < math.pi / 2
            if not ((robot.velocity > 0 and ahead) or (robot.velocity < 0 and not ahead)):
                continue
            robot.in_collision = True
            robot.x -= robot.velocity * math.sin(robot.heading)
            robot.y -= robot.velocity * math.cos(robot.heading)
            robot.velocity = robot.distance_remaining = 0.0
            team_fire = robot.team == other.team
            events.rams.append((robot.index, other.index))
            if team_fire and not self.friendly_fire:
                continue  # teammates still block each other, but do not hurt each other
            if not team_fire:
                self._credit(robot, other, rules.robot_hit_damage, "ram")
            self._lose_energy(robot, rules.robot_hit_damage)
            self._lose_energy(other, rules.robot_hit_damage)
            if other.energy == 0.0 and other.alive:
                self._kill(other, events)
                if not team_fire:
                    robot.stats.ram_kill += self._kill_bonus(robot, other, rules.ram_kill_bonus)
        if robot.in_collision:
            robot.body.position = (robot.x, robot.y)
            self.space.reindex_shapes_for_body(robot.body)

    def _score_deaths(self, events: TickEvents) -> None:
        if not events.deaths and self._contested:
            return  # nobody died, and two teams or more were alive: nothing to score, the round goes on
        rules = self.rules
        for i in self._order(len(events.deaths)):
            dead = self.robots[events.deaths[i]]
            for robot in self.robots:
                if robot.alive and robot.team != dead.team:
                    robot.stats.survival += rules.survival_score
        alive_teams = {r.team for r in self.robots if r.alive}
        self._contested = len(alive_teams) > 1
        if not self._contested:
            self.over = True
            self.winner = next(iter(alive_teams)) if alive_teams else None
            for robot in self.robots:
                if robot.alive:
                    enemies = len(self.robots) - self.team_size[robot.team]
                    robot.stats.last_survivor += rules.last_survivor_bonus * enemies
