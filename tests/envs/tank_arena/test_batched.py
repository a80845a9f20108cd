"""The batched arena: equal to the pymunk env step for step, its own arithmetic equal to Python's and
numpy's, and bad input refused with the arena's index."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gymnasium.utils import seeding
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from aemadm_arena import _pcg64
from aemadm_arena import arena_spec as spec
from aemadm_arena.envs.tank_arena import _kernels, batched
from aemadm_arena.envs.tank_arena.batched import BatchedTankArena
from aemadm_arena.envs.tank_arena.env import TankArenaEnv
from aemadm_arena.envs.tank_arena.equivalence import compare
from aemadm_arena.envs.tank_arena.rules import normal_absolute_angle, normal_relative_angle
from aemadm_arena.errors import ArgumentValueError

# one case per observation x action type pair, and the team shapes of the paper and the suite
SAMPLE = [
    spec.ArenaOptions(),
    spec.ArenaOptions(obs_type="vector", action_type="full", masked_actions="hold_fire"),
    spec.ArenaOptions(team_sizes=(1, 2), formation="wedge", obs_type="vector", action_type="paper"),
    spec.ArenaOptions(team_sizes=(1, 4), formation="random", action_type="full", dead_agents="keep"),
    spec.ArenaOptions(team_sizes=(2, 2), formation="box", obs_type=("vector", "paper"), friendly_fire=True,
                      action_type=("full", "paper"), action_mask_in="infos", max_cycles=300),
    spec.ArenaOptions(team_sizes=(8, 3), formation="column", max_cycles=150),
]  # fmt: skip


@pytest.mark.parametrize("options", SAMPLE, ids=str)
def test_each_arena_is_the_pymunk_env_seeded_seed_plus_its_index(options):
    done = compare(options, num_envs=3, rounds=2, seed=11)
    assert done.rounds + done.diverged >= 6 - done.diverged  # every arena ended its rounds, or parted at a double ram
    assert done.diverged <= 1
    assert done.steps > 0


def test_action_ticks_are_followed_too():
    assert compare(spec.ArenaOptions(team_sizes=(1, 2)), num_envs=2, rounds=1, seed=5, action_ticks=3).rounds == 2


def test_the_shuffle_draws_what_numpy_draws():
    row, order = np.zeros(_pcg64.ROW, dtype=np.uint64), np.zeros(40, dtype=np.int64)
    for seed in range(20):
        generator, reference = seeding.np_random(seed)[0], seeding.np_random(seed)[0]
        _pcg64.to_row(generator, row)
        for n in [2, 3, 5, 17, 33, 2, 9] * 3:
            items = list(range(n))
            reference.shuffle(items)
            _pcg64.shuffle(row, order, n)
            assert order[:n].tolist() == items
        _pcg64.to_generator(row, generator)
        assert generator.bit_generator.state == reference.bit_generator.state
        assert generator.random() == reference.random()


@njit  # not cached: numba's cache would not see a change in the kernels it inlines
def _python_ops(values, out):  # type: ignore[no-untyped-def]
    for i in range(values.size):
        x, y = values[i], values[(i * 7 + 3) % values.size]
        out[i, 0] = _kernels.hypot(x, y)
        out[i, 1] = _kernels.normal_relative(x, 2 * math.pi, math.pi)
        out[i, 2] = _kernels.normal_absolute(x, 2 * math.pi)
        out[i, 3] = _kernels.pymin(x, y)
        out[i, 4] = _kernels.pymax(x, y)


EDGES = st.sampled_from([0.0, -0.0, 2 * math.pi, -2 * math.pi, math.pi])


@njit  # not cached, as _python_ops
def _distance_bins(dx, dy, out):  # type: ignore[no-untyped-def]
    for i in range(dx.size):
        out[i] = _kernels.distance_bin(dx[i], dy[i])


@njit  # not cached, as _python_ops
def _quarters(angles, out):  # type: ignore[no-untyped-def]
    for i in range(angles.size):
        out[i] = _kernels.quarter(angles[i], 2 * math.pi)


def _near_a_quarter_edge(k: int, ulps: int) -> float:
    """An angle whose ``angle + w / 2`` is ``ulps`` ulps from the bin edge ``k w`` (found by stepping the
    angle until the sum rounds there; the edge itself where no angle does)."""
    width = math.pi / 2
    target = k * width
    for _ in range(abs(ulps)):
        target = float(np.nextafter(target, math.inf if ulps > 0 else -math.inf))
    angle = target - width / 2
    for step in range(64):
        candidate = float(np.nextafter(angle, math.inf if step % 2 else -math.inf) if step else angle)
        for _ in range(step // 2):
            candidate = float(np.nextafter(candidate, math.inf if step % 2 else -math.inf))
        if candidate + width / 2 == target:
            return candidate
    return k * width - width / 2


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.floats(-20, 20, allow_nan=False) | st.builds(_near_a_quarter_edge, st.integers(1, 4), st.integers(-4, 4)),
        min_size=1,
        max_size=40,
    )
)
def test_the_paper_heading_and_bearing_bins_are_pythons_exactly(angles):
    """The floor(x / w) path may answer only away from a bin edge; at one (a few ulps either side) Python's
    floor division decides."""
    out = np.empty(len(angles), dtype=np.int64)
    _quarters(np.array(angles), out)
    width = 2 * math.pi / 4
    assert out.tolist() == [int(((a + width / 2) % (2 * math.pi)) // width) % 4 for a in angles]


def _near_a_bin_edge(draw_edge: int, angle: float, ulps: int) -> tuple[float, float]:
    distance = np.nextafter(50.0 * draw_edge, math.inf if ulps > 0 else -math.inf) if ulps else 50.0 * draw_edge
    for _ in range(abs(ulps) - 1):
        distance = np.nextafter(distance, math.inf if ulps > 0 else -math.inf)
    return float(distance * math.sin(angle)), float(distance * math.cos(angle))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-1500, 1500, allow_nan=False), st.floats(-1500, 1500, allow_nan=False))
        | st.builds(_near_a_bin_edge, st.integers(0, 21), st.floats(-4, 4), st.integers(-3, 3))
        | st.tuples(st.floats(-1e-150, 1e-150), st.floats(-1e-150, 1e-150)),
        min_size=1,
        max_size=40,
    )
)
def test_the_paper_distance_bin_is_the_hypot_bin_exactly(pairs):
    """The cheap sqrt path may answer only where it cannot differ from CPython's hypot: near a bin edge
    (a few ulps either side of 50 k) and for tiny offsets it falls back to hypot."""
    dx, dy = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    out = np.empty(dx.size, dtype=np.int64)
    _distance_bins(dx, dy, out)
    assert out.tolist() == [min(19, int(math.hypot(x, y) // 50.0)) for x, y in pairs]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1e4, 1e4, allow_nan=False) | EDGES, min_size=2, max_size=50))
def test_the_kernels_arithmetic_is_pythons_bit_for_bit(values):
    array = np.array(values)
    out = np.empty((array.size, 5))
    _python_ops(array, out)
    for i, x in enumerate(values):
        y = values[(i * 7 + 3) % len(values)]
        expected = [math.hypot(x, y), normal_relative_angle(x), normal_absolute_angle(x), min(x, y), max(x, y)]
        assert out[i].view(np.int64).tolist() == np.array(expected).view(np.int64).tolist()


def test_the_spaces_come_from_the_options_and_equal_the_envs():
    for options in SAMPLE:
        arena, env = BatchedTankArena(2, options), TankArenaEnv(**options.kwargs())
        for agent in env.possible_agents:
            assert arena.observation_space(agent) == env.observation_space(agent)
            assert arena.action_space(agent).n == env.action_space(agent).n


def test_same_seed_same_whole_rounds():
    def play(seed):
        arena = BatchedTankArena(8, spec.ArenaOptions(team_sizes=(1, 2), max_cycles=200))
        rng = np.random.default_rng(0)
        trace = [arena.reset(seed=seed)[0]["blue_0"]]
        for _ in range(250):
            out = arena.step({a: arena.sample_actions(a, rng) for a in arena.possible_agents})
            trace += [out[0]["blue_0"], out[1]["blue_0"], out[2]["blue_0"]]
        return trace

    first, again, other = play(3), play(3), play(4)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not all(np.array_equal(a, b) for a, b in zip(first, other, strict=True))


def test_an_ended_round_restarts_on_the_next_step():
    arena = BatchedTankArena(2, spec.ArenaOptions(max_cycles=3))
    arena.reset(seed=0)
    zeros = {a: np.zeros(2, dtype=np.int64) for a in arena.possible_agents}
    for _ in range(3):
        _, _, _, truncations, infos = arena.step(zeros)
    assert truncations["blue_0"].all() and not infos["blue_0"]["reset"].any()
    _, rewards, _, truncations, infos = arena.step(zeros)
    assert infos["blue_0"]["reset"].all() and not truncations["blue_0"].any() and (rewards["blue_0"] == 0).all()


@pytest.mark.parametrize(
    ("actions", "message"),
    [
        ({"blue_0": np.zeros(3, np.int64)}, "missing actions for 'red_0': it is live in arena 0"),
        ({"blue_0": np.zeros(2, np.int64), "red_0": np.zeros(3, np.int64)}, r"shape \(3,\)"),
        ({"blue_0": np.zeros(3), "red_0": np.zeros(3, np.int64)}, "must be an int array"),
        ({"blue_0": np.array([0, 4, 0]), "red_0": np.zeros(3, np.int64)},
         r"arena 1: action for 'blue_0' must be an int in \[0, 4\); got 4"),
        ({"blue_0": np.zeros(3, np.int64), "nobody": np.zeros(3, np.int64)}, "unknown agent 'nobody'"),
    ],
)  # fmt: skip
def test_bad_actions_are_refused_with_the_arena_and_change_nothing(actions, message):
    arena = BatchedTankArena(3)
    arena.reset(seed=0)
    before = arena._rf.copy()
    with pytest.raises(ArgumentValueError, match=message):
        arena.step(actions)
    assert np.array_equal(arena._rf, before)


def test_a_masked_action_names_its_arena():
    arena = BatchedTankArena(2, spec.ArenaOptions(action_type="full"))
    arena.reset(seed=0)  # the gun starts hot: every shot is masked
    shoot = np.array([0, 3], dtype=np.int64)
    with pytest.raises(ArgumentValueError, match="arena 1: action 3 for 'blue_0' is masked out"):
        arena.step({"blue_0": shoot, "red_0": np.zeros(2, np.int64)})


@pytest.mark.parametrize("num_envs", [0, -1, 1.5, "4"])
def test_num_envs_must_be_a_positive_int(num_envs):
    with pytest.raises((ArgumentValueError, TypeError), match="num_envs"):
        BatchedTankArena(num_envs)


def test_a_batch_larger_than_free_memory_is_refused_with_the_estimate(monkeypatch):
    monkeypatch.setattr(batched, "_available_memory", lambda: 10 * 2**20)
    with pytest.raises(ArgumentValueError, match=r"num_envs=100000 needs about .* MiB .* use at most"):
        BatchedTankArena(100_000)


@pytest.mark.parametrize("team_sizes", [(1, 1), (2, 2), (1, 4)])
def test_the_memory_estimate_counts_every_array_an_arena_holds(team_sizes):
    arena = BatchedTankArena(7, team_sizes=team_sizes)
    per_arena = [v for k, v in vars(arena).items() if isinstance(v, np.ndarray) and v.shape[:1] == (7,)
                 and k not in ("_paper_out", "_vector_out")]  # fmt: skip
    assert sum(a.nbytes for a in per_arena) == 7 * batched.bytes_per_arena(team_sizes)
    assert batched.bytes_per_arena((1, 1)) < 8 * 1024


@pytest.mark.parametrize(
    ("options", "hold_fire"),
    [
        (spec.ArenaOptions(obs_type="vector", action_type="full", masked_actions="hold_fire", max_cycles=300), ()),
        (spec.ArenaOptions(team_sizes=(2, 3), formation="random", obs_type="vector", max_cycles=200), ("red_1",)),
        (spec.ArenaOptions(team_sizes=(1, 4), obs_type=("vector", "paper"), action_type=("full", "paper"),
                           dead_agents="keep", max_cycles=200), ("red_0", "red_3")),
    ],
    ids=["1v1-full", "2v3-hold", "1v4-mixed-keep"],
)  # fmt: skip
def test_v1_arenas_are_tank_arena_v1_seeded_seed_plus_index(options, hold_fire):
    done = compare(options, num_envs=3, rounds=1, seed=7, version=1, hold_fire=hold_fire)
    assert done.rounds + done.diverged == 3 and done.diverged <= 1


def test_hold_fire_is_v1s():
    with pytest.raises(ArgumentValueError, match="hold_fire is tank_arena_v1's"):
        BatchedTankArena(2).set_hold_fire(["red_0"])
    with pytest.raises(ArgumentValueError, match="version must be 0"):
        BatchedTankArena(2, version=2)
