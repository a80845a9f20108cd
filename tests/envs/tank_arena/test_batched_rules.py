"""Robocode's golden rules on the batched engine: the scenarios of test_world.py, ticked by the compiled
kernels, with the pymunk world ticked beside them from the same state and held equal every tick."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aemadm_arena import arena_spec as spec
from aemadm_arena._pcg64 import to_row
from aemadm_arena.envs.tank_arena import _kernels as k
from aemadm_arena.envs.tank_arena.batched import BatchedTankArena
from aemadm_arena.envs.tank_arena.rules import RULES
from aemadm_arena.envs.tank_arena.world import World

EAST, WEST, NORTH = math.pi / 2, 3 * math.pi / 2, 0.0
_FIELDS = {"x": k.X, "y": k.Y, "heading": k.HEADING, "gun_heading": k.GUN, "velocity": k.VEL,
           "energy": k.ENERGY, "gun_heat": k.HEAT, "distance_remaining": k.DIST, "turn_remaining": k.TURN,
           "gun_turn_remaining": k.GUN_TURN}  # fmt: skip


class Pair:
    """One arena of the batched engine and a pymunk World, started from the same poses and generator."""

    def __init__(self, *poses, friendly_fire=False, seed=0):
        teams = [0] + [1] * (len(poses) - 1)
        self.world = World(RULES, teams, list(poses), np.random.default_rng(seed), friendly_fire=friendly_fire)
        options = spec.ArenaOptions(team_sizes=(1, len(poses) - 1), friendly_fire=friendly_fire)
        self.arena = a = BatchedTankArena(1, options)
        a.reset(seed=0)
        a._rf[0, :, [k.X, k.Y, k.HEADING]] = np.array(poses).T
        a._rf[0, :, k.GUN] = a._rf[0, :, k.HEADING]
        to_row(np.random.default_rng(seed), a._rng[0])

    def set(self, robot, **values):
        for name, value in values.items():
            setattr(self.world.robots[robot], name, value)
            self.arena._rf[0, robot, _FIELDS[name] if name != "fire_request" else k.FIRE] = value

    def get(self, robot, name):
        return self.arena._rf[0, robot, _FIELDS[name]]

    def cool(self):
        for robot in range(len(self.world.robots)):
            self.set(robot, gun_heat=0.0)

    def tick(self):
        """One World tick, and one step of the arena with no commands and no gunner: the same one tick."""
        a = self.arena
        events = self.world.tick()
        icfg = a._icfg.copy()
        icfg[k.I_GUNNERS], icfg[k.I_ACTION_TICKS], icfg[k.I_MAX_CYCLES] = 0, 1, 10**9
        none = np.full((1, len(a.possible_agents)), -1, dtype=np.int64)
        k.step_arenas(np.ones(1, dtype=bool), none, a._rf, a._ri, a._ai, a._af, a._bf, a._bi, a._dd, a._team,
                      a._team_size, a._paper_act, a._enemies, a._n_enemies, a._ev, a._comp, a._rewards,
                      a._terminated, a._truncated, a._scores, a._rng, a._cfg, icfg, a._order,
                      a._deaths)  # fmt: skip
        for r, robot in enumerate(self.world.robots):
            for name, field in _FIELDS.items():
                assert a._rf[0, r, field] == getattr(robot, name), f"robot {r} {name}"
            assert bool(a._ri[0, r, k.ALIVE]) == robot.alive
            assert a._rf[0, r, k.BULLET_DAMAGE] == robot.stats.bullet_damage
            assert k.total(a._rf[0, r]) == robot.stats.total
        assert int(a._ai[0, k.N_BULLETS]) == len(self.world.bullets)
        return events


def test_power_3_bullet_travels_11_hits_for_16_and_refunds_9():
    p = Pair((100.0, 300.0, EAST), (300.0, 300.0, WEST))
    p.cool()
    p.set(0, fire_request=3.0)
    p.tick()
    assert p.arena._bf[0, 0, k.BX] == pytest.approx(111.0)
    assert p.get(0, "energy") == pytest.approx(97.0) and p.get(0, "gun_heat") == pytest.approx(1.5)
    for _ in range(30):
        if p.tick().hits:
            break
    assert p.get(1, "energy") == pytest.approx(84.0) and p.get(0, "energy") == pytest.approx(106.0)


def test_gun_heat_after_power_3_takes_16_turns_and_the_first_shot_waits_for_heat_3():
    p = Pair((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    p.cool()
    p.set(0, fire_request=3.0)
    p.tick()
    turns = 1
    while p.get(0, "gun_heat") > 0:
        p.tick()
        turns += 1
    assert turns == 16
    q = Pair((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    fired_at = next(t for t in range(1, 40) if (q.set(0, fire_request=1.0), q.tick())[1].fired)
    assert fired_at == 31


def test_stopping_from_8_covers_12_px_and_the_body_turns_4_degrees_at_8():
    p = Pair((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    p.set(0, velocity=8.0, distance_remaining=0.0, turn_remaining=math.radians(30))
    start = p.get(0, "x")
    p.tick()
    assert math.degrees(p.get(0, "heading") - EAST) == pytest.approx(4.0)
    while p.get(0, "velocity") != 0:
        p.tick()
    assert p.get(0, "x") - start == pytest.approx(12.0, abs=0.2)


def test_hitting_a_wall_at_speed_8_costs_3_and_stops():
    p = Pair((25.0, 300.0, WEST), (700.0, 300.0, WEST))
    p.set(0, velocity=8.0, distance_remaining=100.0)
    p.tick()
    assert p.get(0, "energy") == pytest.approx(97.0) and p.get(0, "velocity") == 0.0 and p.get(0, "x") == 18.0


def test_ram_only_the_robot_at_fault_stops_and_scores():
    p = Pair((100.0, 300.0, EAST), (135.0, 300.0, EAST))
    p.set(0, velocity=8.0, distance_remaining=100.0)
    events = p.tick()
    assert events.rams == [(0, 1)] and p.get(0, "velocity") == 0.0
    assert p.arena._rf[0, 0, k.RAM_DAMAGE] == pytest.approx(1.2)
    assert p.get(0, "energy") == pytest.approx(99.4) and p.get(1, "energy") == pytest.approx(99.4)


def test_crossing_bullets_collide_and_inactivity_drains_after_450_turns():
    p = Pair((100.0, 300.0, EAST), (300.0, 300.0, NORTH), (200.0, 200.0, NORTH))
    p.cool()
    p.set(0, fire_request=1.0)
    p.set(2, fire_request=1.0)
    collided = sum(p.tick().bullet_collisions for _ in range(15))
    assert collided == 1
    q = Pair((100.0, 300.0, EAST), (700.0, 300.0, WEST))
    for _ in range(452):
        q.tick()
    assert q.get(0, "energy") == pytest.approx(99.9)


def test_a_kill_is_scored_with_the_bonus_and_the_round_ends():
    p = Pair((100.0, 300.0, EAST), (300.0, 300.0, WEST))
    p.set(1, energy=1.0)
    p.cool()
    p.set(0, fire_request=3.0)
    for _ in range(30):
        p.tick()
        if p.world.over:
            break
    assert p.world.over and p.arena._ai[0, k.OVER] == 1 and p.arena._ai[0, k.WINNER] == 0
    assert p.arena._rf[0, 0, k.BULLET_KILL] == pytest.approx(0.2 * 1.0)
    assert p.arena._rf[0, 0, k.SURVIVAL] == 50.0 and p.arena._rf[0, 0, k.LAST_SURVIVOR] == 10.0


def test_the_kernels_movement_is_robocodes():
    cfg = BatchedTankArena(1)._cfg
    assert k.new_velocity(8.0, 0.0, cfg) == RULES.new_velocity(8.0, 0.0) == 6.0
    assert k.distance_to_stop(8.0, cfg) == RULES.distance_to_stop(8.0) == 12.0
    for v in np.linspace(-8, 8, 33):
        for d in (-150.0, -3.3, 0.0, 0.5, 7.0, 100.0):
            assert k.new_velocity(v, d, cfg) == RULES.new_velocity(v, d)
        assert k.distance_to_stop(v, cfg) == RULES.distance_to_stop(v)
    assert math.degrees(k.turn_rate(8.0, cfg)) == pytest.approx(4.0)
