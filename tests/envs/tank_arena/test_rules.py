import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aemadm_arena.envs.tank_arena.rules import RULES, Rules, normal_absolute_angle, normal_relative_angle


def test_robocode_golden_values():
    assert RULES.new_velocity(8.0, 0.0) == 6.0  # from speed 8 with nothing left to travel
    assert RULES.distance_to_stop(8.0) == 12.0  # 6 + 4 + 2
    assert RULES.bullet_speed(3.0) == 11.0
    assert RULES.bullet_damage(3.0) == 16.0
    assert RULES.bullet_hit_bonus(3.0) == 9.0
    assert RULES.gun_heat(3.0) == pytest.approx(1.6)
    assert math.degrees(RULES.turn_rate(8.0)) == pytest.approx(4.0)
    assert math.degrees(RULES.turn_rate(0.0)) == pytest.approx(10.0)
    assert RULES.bullet_damage(0.5) == 2.0 and RULES.bullet_damage(2.0) == 10.0
    assert RULES.wall_hit_damage(8.0) == 3.0 and RULES.wall_hit_damage(1.5) == 0.0


def test_fire_power_is_clamped_like_robocode():
    assert RULES.fire_power(5.0, 100.0) == 3.0
    assert RULES.fire_power(0.01, 100.0) == 0.1
    assert RULES.fire_power(3.0, 1.2) == 1.2  # never more than the energy left


def test_acceleration_and_braking_limits():
    assert RULES.new_velocity(0.0, math.inf) == 1.0
    assert RULES.new_velocity(8.0, math.inf) == 8.0
    assert RULES.new_velocity(8.0, -math.inf) == 6.0  # braking first
    assert RULES.new_velocity(1.0, -math.inf) == -0.5  # half a turn braking by 2, half accelerating by 1
    assert RULES.new_velocity(-8.0, 0.0) == -6.0


@given(st.floats(0.0, 600.0))
def test_a_move_ends_exactly_at_its_distance_and_stops(distance):
    velocity, remaining, travelled = 0.0, distance, 0.0
    for _ in range(200):
        new = RULES.new_velocity(velocity, remaining)
        assert abs(new) <= RULES.max_velocity + 1e-9
        assert new - velocity <= RULES.acceleration + 1e-9 and velocity - new <= RULES.deceleration + 1e-9
        velocity, remaining, travelled = new, remaining - new, travelled + new
    assert travelled == pytest.approx(distance, abs=1e-6) and velocity == pytest.approx(0.0, abs=1e-9)


@given(st.floats(-50.0, 50.0))
def test_angle_normalization(angle):
    assert 0.0 <= normal_absolute_angle(angle) < 2 * math.pi
    assert -math.pi <= normal_relative_angle(angle) < math.pi
    assert math.isclose(math.sin(normal_relative_angle(angle)), math.sin(angle), abs_tol=1e-9)


def test_rules_are_frozen():
    with pytest.raises(AttributeError):
        RULES.max_velocity = 10.0  # type: ignore[misc]
    assert Rules(max_velocity=4.0).new_velocity(4.0, math.inf) == 4.0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"max_velocity": 0.0}, r"Rules.max_velocity must be > 0"),
        ({"arena_width": float("inf")}, r"Rules.arena_width must be a finite number"),
        ({"initial_energy": -1.0}, r"Rules.initial_energy must be > 0"),
        ({"bullet_kill_bonus": -0.2}, r"Rules.bullet_kill_bonus must be >= 0"),
        ({"max_bullet_power": float("nan")}, r"Rules.max_bullet_power must be a finite number"),
        ({"min_bullet_power": 4.0}, r"min_bullet_power \(4.0\) must be <= max_bullet_power"),
        ({"robot_size": 200.0}, r"robot_size \(200.0\) must be at most a quarter"),
        ({"inactivity_time": True}, r"Rules.inactivity_time must be a finite number"),
    ],
)
def test_rules_that_cannot_make_a_game_are_refused(changes, message):
    import dataclasses

    with pytest.raises(ValueError, match=message):
        dataclasses.replace(RULES, **changes)
