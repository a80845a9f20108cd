import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.envs.tank_arena.rules import RULES
from aemadm_arena.envs.tank_arena.world import Bullet, World, _segments_intersect

EAST, WEST, NORTH = math.pi / 2, 3 * math.pi / 2, 0.0


def world(*poses, teams=None, friendly_fire=False, seed=0):
    teams = teams or list(range(len(poses)))
    return World(RULES, teams, list(poses), np.random.default_rng(seed), friendly_fire=friendly_fire)


def cool(w):
    for robot in w.robots:
        robot.gun_heat = 0.0


def test_power_3_bullet_travels_11_hits_for_16_and_refunds_9():
    w = world((100.0, 300.0, EAST), (300.0, 300.0, WEST))
    cool(w)
    shooter, target = w.robots
    shooter.fire_request = 3.0
    w.tick()
    assert len(w.bullets) == 1 and w.bullets[0].x == pytest.approx(111.0)
    assert shooter.energy == pytest.approx(97.0) and shooter.gun_heat == pytest.approx(1.5)  # 1.6, cooled once
    hits = []
    for _ in range(30):
        hits += w.tick().hits
        if hits:
            break
    assert hits == [(0, 1, 16.0)]
    assert target.energy == pytest.approx(84.0)
    assert shooter.energy == pytest.approx(97.0 + 9.0)
    assert shooter.stats.bullet_damage == 16.0


def test_gun_heat_after_power_3_takes_16_turns_to_cool():
    w = world((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    cool(w)
    shooter = w.robots[0]
    shooter.fire_request = 3.0
    w.tick()  # fires (heat 1.6), then cools once in the same turn
    turns = 1
    while shooter.gun_heat > 0:
        w.tick()
        turns += 1
    assert turns == 16


def test_first_shot_waits_for_the_initial_heat_of_3():
    w = world((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    shooter, fired_at = w.robots[0], None
    for t in range(1, 40):
        shooter.fire_request = 1.0
        if w.tick().fired:
            fired_at = t
            break
    assert fired_at is not None and fired_at > 30


def test_stopping_from_8_covers_12_px():
    w = world((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    robot = w.robots[0]
    robot.velocity, robot.distance_remaining = 8.0, 0.0
    start = robot.x
    for _ in range(5):
        w.tick()
    assert robot.x - start == pytest.approx(12.0) and robot.velocity == 0.0


def test_body_turns_at_most_4_degrees_at_speed_8_and_carries_the_gun():
    w = world((100.0, 300.0, NORTH), (700.0, 300.0, WEST))
    robot = w.robots[0]
    robot.velocity, robot.distance_remaining, robot.turn_remaining = 8.0, math.inf, math.radians(90)
    w.tick()
    assert math.degrees(robot.heading) == pytest.approx(4.0)
    assert math.degrees(robot.gun_heading) == pytest.approx(4.0)


def test_hitting_a_wall_at_speed_8_costs_3_and_stops():
    w = world((30.0, 300.0, WEST), (700.0, 300.0, WEST))
    robot = w.robots[0]
    robot.velocity, robot.distance_remaining = 8.0, math.inf
    events = w.tick()  # 30 - 8 = 22: inside
    events = w.tick()  # 22 - 8 = 14 < 18: the wall
    assert events.walls == [0]
    assert robot.x == 18.0 and robot.velocity == 0.0 and robot.energy == pytest.approx(97.0)


def test_ram_only_the_robot_at_fault_stops_and_scores():
    w = world((100.0, 300.0, EAST), (140.0, 300.0, NORTH))
    rammer, rammed = w.robots
    rammer.velocity, rammer.distance_remaining = 8.0, math.inf
    events = w.tick()
    assert events.rams == [(0, 1)]
    assert rammer.velocity == 0.0 and rammer.x == pytest.approx(100.0)  # moved back
    assert rammer.stats.ram_damage == pytest.approx(1.2)
    assert rammer.energy == pytest.approx(99.4) and rammed.energy == pytest.approx(99.4)
    assert rammed.stats.ram_damage == 0.0


def test_disabled_at_zero_energy_then_dead_on_the_next_damage():
    w = world((100.0, 300.0, EAST), (300.0, 300.0, NORTH))
    cool(w)
    shooter, victim = w.robots
    victim.energy = 0.3
    victim.fire_request = 0.3  # its last energy: disabled, not dead
    w.tick()
    assert victim.alive and victim.disabled
    shooter.fire_request = 0.1
    deaths = []
    for _ in range(30):
        deaths += w.tick().deaths
        if deaths:
            break
    assert deaths == [1] and not victim.alive
    # 1v1 kill: survival 50, last survivor 10 per enemy, bullet damage scored up to the energy left (0),
    # kill bonus 20% of the damage dealt to the victim (0)
    assert shooter.stats.survival == 50.0 and shooter.stats.last_survivor == 10.0
    assert w.over and w.winner == 0


def test_kill_bonus_is_20_percent_of_damage_dealt():
    w = world((100.0, 300.0, EAST), (300.0, 300.0, WEST))
    cool(w)
    shooter, victim = w.robots
    victim.energy = 10.0
    victim.gun_heat = 99.0
    shooter.fire_request = 3.0
    for _ in range(40):
        w.tick()
        if w.over:
            break
    assert not victim.alive
    assert shooter.stats.bullet_damage == pytest.approx(10.0)  # only the energy it had counts
    assert shooter.stats.bullet_kill == pytest.approx(2.0)
    assert shooter.stats.total == pytest.approx(10.0 + 2.0 + 50.0 + 10.0)


def test_crossing_bullets_collide():
    w = world((100.0, 300.0, EAST), (300.0, 100.0, NORTH))
    cool(w)
    for robot in w.robots:
        robot.fire_request = 1.0
    collisions = 0
    for _ in range(20):
        collisions += w.tick().bullet_collisions
    assert collisions == 1 and not w.bullets
    assert all(r.energy == pytest.approx(99.0) for r in w.robots)


def test_head_on_bullets_on_one_line_pass_each_other_as_in_robocode():
    w = world((100.0, 300.0, EAST), (400.0, 300.0, WEST))  # parallel segments never intersect
    cool(w)
    for robot in w.robots:
        robot.fire_request = 1.0
    assert sum(w.tick().bullet_collisions for _ in range(10)) == 0


def test_a_bullet_clipping_a_corner_between_turns_still_hits():
    w = world((600.0, 100.0, NORTH), (200.0, 200.0, NORTH))
    owner = w.robots[0]
    bullet = Bullet(owner, 0.1, RULES)  # 19.7 px/turn
    bullet.x, bullet.y, bullet.heading = 170.0, 205.0, math.pi / 4
    end = (170.0 + 19.7 * math.sin(math.pi / 4), 205.0 + 19.7 * math.cos(math.pi / 4))
    assert not (182 < end[0] < 218 and 182 < end[1] < 218)  # both ends outside the box
    w.bullets.append(bullet)
    assert w.tick().hits == [(0, 1, 0.4)]


@pytest.mark.parametrize(("friendly_fire", "damaged"), [(False, False), (True, True)])
def test_friendly_fire(friendly_fire, damaged):
    w = world(
        (100.0, 300.0, EAST), (300.0, 300.0, WEST), (700.0, 100.0, WEST), teams=[0, 0, 1], friendly_fire=friendly_fire
    )
    cool(w)
    w.robots[0].fire_request = 3.0
    hits = []
    for _ in range(30):
        hits += w.tick().hits
    assert (w.robots[1].energy < 100.0) == damaged
    assert w.robots[0].stats.bullet_damage == 0.0  # team damage never scores


def test_inactivity_drain_after_450_turns():
    w = world((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    for _ in range(451):
        w.tick()
    assert all(r.energy == pytest.approx(100.0) for r in w.robots)
    w.tick()
    assert all(r.energy == pytest.approx(99.9) for r in w.robots)


def test_a_round_that_is_over_refuses_more_turns():
    w = world((100.0, 300.0, EAST), (300.0, 300.0, WEST))
    w.over = True
    with pytest.raises(RuntimeError, match="round is over"):
        w.tick()


commands = st.lists(
    st.tuples(st.floats(-200, 200), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.sampled_from([0.0, 0.5, 1.0, 3.0])),
    min_size=1,
    max_size=4,
)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**16), st.lists(commands, min_size=1, max_size=60))
def test_invariants_hold_for_any_commands(seed, script):
    w = world((100.0, 300.0, EAST), (160.0, 330.0, WEST), (700.0, 100.0, NORTH), teams=[0, 1, 1], seed=seed)
    for orders in script:
        for robot, (distance, turn, gun, fire) in zip(w.robots, orders * 3, strict=False):
            robot.distance_remaining, robot.turn_remaining, robot.gun_turn_remaining = distance, turn, gun
            robot.fire_request = fire
        w.tick()
        for r in w.robots:
            assert r.energy >= 0.0
            assert abs(r.velocity) <= RULES.max_velocity
            if r.alive:
                assert 18.0 <= r.x <= 782.0 and 18.0 <= r.y <= 582.0
                assert 0.0 <= r.heading < 2 * math.pi and 0.0 <= r.gun_heading < 2 * math.pi
            assert min(r.stats.survival, r.stats.bullet_damage, r.stats.ram_damage, r.stats.bullet_kill) >= 0.0
        if w.over:
            assert len({r.team for r in w.robots if r.alive}) <= 1
            break


def test_a_bullet_whose_move_ends_exactly_on_a_robots_edge_hits_that_turn():
    w = world((600.0, 100.0, NORTH), (200.0, 200.0, NORTH))
    bullet = Bullet(w.robots[0], 1.0, RULES)  # 17 px/turn
    bullet.x, bullet.y, bullet.heading = 165.0, 200.0, EAST  # ends at x = 182.0, the target's left edge
    w.bullets.append(bullet)
    assert w.tick().hits == [(0, 1, 4.0)]


def test_a_bullet_sliding_along_a_robots_edge_hits():
    w = world((600.0, 100.0, NORTH), (200.0, 200.0, NORTH))
    bullet = Bullet(w.robots[0], 1.0, RULES)
    bullet.x, bullet.y, bullet.heading = 182.0, 170.0, NORTH  # along x = 182 into y in [182, 218]
    w.bullets.append(bullet)
    assert w.tick().hits == [(0, 1, 4.0)]


def test_a_bullet_passing_just_beside_an_edge_misses():
    w = world((600.0, 100.0, NORTH), (200.0, 200.0, NORTH))
    bullet = Bullet(w.robots[0], 1.0, RULES)
    bullet.x, bullet.y, bullet.heading = 181.999, 170.0, NORTH
    w.bullets.append(bullet)
    assert w.tick().hits == []


def test_an_overdrive_stop_uses_robocodes_is_near_tolerance():
    """RobotPeer.updateMovement: ``isNear(velocity, 0)`` is ``|v| < 1e-5``, so a creeping 3e-6 px/turn counts."""
    w = world((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    robot = w.robots[0]
    robot.velocity, robot.distance_remaining, robot.over_driving = 0.0, 3e-6, True
    w.tick()
    assert robot.velocity == pytest.approx(3e-6)
    assert robot.distance_remaining == pytest.approx(-3e-6)  # the remaining distance was dropped, then moved


def test_the_random_order_is_numpys_permutation_with_the_same_draws():
    w = world((100.0, 100.0, NORTH), (300.0, 300.0, NORTH))
    reference = np.random.default_rng(11)
    w.rng = np.random.default_rng(11)
    for n in [0, 1, 2, 3, 5, 2, 8, 1, 4] * 20:
        assert list(w._order(n)) == reference.permutation(n).tolist()
    assert w.rng.bit_generator.state == reference.bit_generator.state


def test_a_bullets_move_follows_its_heading_and_speed():
    w = world((100.0, 100.0, NORTH), (300.0, 300.0, NORTH))
    bullet = Bullet(w.robots[0], 3.0, RULES)
    bullet.heading, bullet.speed = 1.0, 12.0
    assert (bullet.dx, bullet.dy) == (12.0 * math.sin(1.0), 12.0 * math.cos(1.0))


def _robocode_intersect(line, bounding_line):
    """BulletPeer.intersect as Robocode's engine computes it, operand for operand (Java doubles)."""
    (x1, y1, x2, y2), (x3, y3, x4, y4) = line, bounding_line
    dx13, dx21, dx43 = x1 - x3, x2 - x1, x4 - x3
    dy13, dy21, dy43 = y1 - y3, y2 - y1, y4 - y3
    dn = dy43 * dx21 - dx43 * dy21
    ua = (dx43 * dy13 - dy43 * dx13) / dn if dn else math.nan
    ub = (dx21 * dy13 - dy21 * dx13) / dn if dn else math.nan
    return 0 <= ua <= 1 and 0 <= ub <= 1


# Two bullets flying at each other on one line, 325 px apart: in exact arithmetic their paths do not meet,
# but both of Robocode's line parameters are quotients of rounding noise and land in [0, 1].
FAR_COLLINEAR = (
    (331.2098880426426, 358.8245397801351, 345.684575150183, 345.46140268068115),
    (570.2429456436273, 138.14747116428572, 557.7520989010798, 149.6791123160988),
)


def _bullet_at(w, owner, path):
    x0, y0, x1, y1 = path
    bullet = Bullet(w.robots[owner], 1.0, RULES)
    bullet.x, bullet.y, bullet.dx, bullet.dy = x0, y0, x1 - x0, y1 - y0
    return bullet


def test_nearly_collinear_bullets_far_apart_collide_as_robocodes_engine_says():
    mine, theirs = FAR_COLLINEAR
    assert math.hypot(theirs[0] - mine[0], theirs[1] - mine[1]) > 300
    assert _robocode_intersect(theirs, mine) and _robocode_intersect(mine, theirs)
    w = world((100.0, 500.0, EAST), (700.0, 500.0, WEST))
    w.bullets = [_bullet_at(w, 0, mine), _bullet_at(w, 1, theirs)]
    events = w.tick()
    assert events.bullet_collisions == 1 and not w.bullets


@given(
    st.lists(st.floats(-1000, 1000, allow_nan=False), min_size=8, max_size=8),
)
def test_bullet_pair_test_is_robocodes_formula(coordinates):
    a, b = tuple(coordinates[:4]), tuple(coordinates[4:])
    w = world((100.0, 500.0, EAST), (700.0, 500.0, WEST))
    first, second = _bullet_at(w, 0, a), _bullet_at(w, 1, b)
    first.last_x, first.last_y, first.x, first.y = a
    second.last_x, second.last_y, second.x, second.y = b
    assert _segments_intersect(first, second) == _robocode_intersect(b, a)


def _turns_as_robocode(robot, rules):
    """RobotPeer.updateGunHeading and updateHeading, one call each as Robocode makes them (the reference the
    inlined turning in World._move replaced): the body turn at turn_rate(velocity), carrying the gun, unless
    the robot is in a collision; the gun's own turn at gun_turn_rate."""
    from aemadm_arena.envs.tank_arena.rules import normal_absolute_angle

    heading, gun = robot.heading, robot.gun_heading
    body_left, gun_left = robot.turn_remaining, robot.gun_turn_remaining
    if not robot.in_collision and body_left != 0.0:
        rate = rules.turn_rate(robot.velocity)
        step = max(-rate, min(rate, body_left))
        heading, gun, body_left = (
            normal_absolute_angle(heading + step),
            normal_absolute_angle(gun + step),
            body_left - step,
        )
    if gun_left != 0.0:
        step = max(-rules.gun_turn_rate, min(rules.gun_turn_rate, gun_left))
        gun, gun_left = normal_absolute_angle(gun + step), gun_left - step
    return heading, gun, body_left, gun_left


@settings(max_examples=200, deadline=None)
@given(
    heading=st.floats(0, 2 * math.pi, exclude_max=True),
    gun=st.floats(0, 2 * math.pi, exclude_max=True),
    velocity=st.floats(-8, 8),
    body_left=st.one_of(st.just(0.0), st.floats(-4, 4)),
    gun_left=st.one_of(st.just(0.0), st.floats(-4, 4)),
    in_collision=st.booleans(),
)
def test_the_inlined_turning_of_a_move_is_robocodes_update_of_the_headings(
    heading, gun, velocity, body_left, gun_left, in_collision
):
    w = world((400.0, 300.0, heading), (100.0, 100.0, 0.0))
    robot = w.robots[0]
    robot.gun_heading, robot.velocity, robot.in_collision = gun, velocity, in_collision
    robot.turn_remaining, robot.gun_turn_remaining, robot.distance_remaining = body_left, gun_left, 0.0
    expected = _turns_as_robocode(robot, RULES)
    from aemadm_arena.envs.tank_arena.world import TickEvents

    w._move(robot, TickEvents())
    assert (robot.heading, robot.gun_heading, robot.turn_remaining, robot.gun_turn_remaining) == expected


@settings(max_examples=300, deadline=None)
@given(heading=st.floats(-20, 20), bearing=st.floats(-20, 20), distance=st.floats(0, 1500))
def test_the_inlined_paper_state_encoding_is_the_angle_bins_it_replaced(heading, bearing, distance):
    from aemadm_arena import arena_spec as spec

    d_bin = min(spec.DISTANCE_BINS - 1, int(distance // spec.DISTANCE_BIN_WIDTH))
    expected = (spec.angle_bin(heading, spec.HEADING_BINS) * spec.BEARING_BINS
                + spec.angle_bin(bearing, spec.BEARING_BINS)) * spec.DISTANCE_BINS + d_bin  # fmt: skip
    assert spec.encode_paper_observation(heading, bearing, distance) == expected
