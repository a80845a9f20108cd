import itertools
from functools import partial
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pettingzoo
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test, render_test, seed_test

import aemadm_arena  # noqa: F401  (registers the ids)
from aemadm_arena import arena_spec as spec
from aemadm_arena.envs import tank_arena_v0

TEAM_SIZES = [(1, 1), (1, 2), (1, 4), (2, 2)]
pytestmark = [
    pytest.mark.filterwarnings("ignore:Observation space for each agent probably should be"),  # the action-mask Dict
    pytest.mark.filterwarnings("ignore:Observation numpy array is all zeros"),  # a dead robot kept (dead_agents)
    pytest.mark.filterwarnings("ignore:Observation is not a NumPy array"),  # the action-mask Dict
]
# every observation type, action type and dead-agent mode the options know, in four team shapes: a new enum
# member is tested the day it is added
VARIANTS = [
    {"team_sizes": t, "obs_type": str(o), "action_type": str(a), "dead_agents": str(d)}
    for d, t, o, a in itertools.product(spec.DeadAgents, TEAM_SIZES, spec.ObsType, spec.ActionType)
]
IDS = [
    f"{v['team_sizes'][0]}v{v['team_sizes'][1]}-{v['obs_type']}-{v['action_type']}-{v['dead_agents']}" for v in VARIANTS
]


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_parallel_api(kwargs):
    parallel_api_test(tank_arena_v0.parallel_env(**kwargs), num_cycles=300)


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_aec_api(kwargs):
    api_test(tank_arena_v0.env(**kwargs), num_cycles=300)  # also checks observations lie in their spaces


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_parallel_seed(kwargs):
    parallel_seed_test(partial(tank_arena_v0.parallel_env, **kwargs), num_cycles=200)


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_aec_seed(kwargs):
    seed_test(partial(tank_arena_v0.env, **kwargs), num_cycles=200)


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_max_cycles(kwargs):
    module = SimpleNamespace(
        parallel_env=partial(tank_arena_v0.parallel_env, **kwargs), env=partial(tank_arena_v0.env, **kwargs)
    )
    max_cycles_test(module)


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_pettingzoo_render(kwargs, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    render_test(lambda render_mode=None: tank_arena_v0.env(render_mode=render_mode, **kwargs))


def play_round(seed, **kwargs):
    """A whole round with seeded random actions: every step's outputs."""
    env = tank_arena_v0.parallel_env(**kwargs)
    rng = np.random.default_rng(seed)
    observations, infos = env.reset(seed=seed)
    trace = [(observations, infos)]
    while env.agents:
        actions = {}
        for agent in env.agents:
            obs = observations[agent]
            mask = obs["action_mask"] if isinstance(obs, dict) else np.ones(env.action_space(agent).n, np.int8)
            actions[agent] = int(rng.choice(np.flatnonzero(mask)))
        step = env.step(actions)
        observations = step[0]
        trace.append(step)
    return trace


def assert_same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            assert_same(a[k], b[k])
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            assert_same(x, y)
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)
    else:
        assert a == b


@pytest.mark.parametrize("kwargs", VARIANTS, ids=IDS)
def test_whole_rounds_are_deterministic(kwargs):
    first, second = play_round(3, max_cycles=400, **kwargs), play_round(3, max_cycles=400, **kwargs)
    assert len(first) > 20
    assert_same(first, second)  # observations, rewards, terminations, truncations and infos at every step
    other = play_round(4, max_cycles=400, **kwargs)
    with pytest.raises(AssertionError):
        assert_same(first, other)  # and another seed gives another round


def test_rewards_add_up_to_the_robocode_score_and_components_match_events():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type="vector", max_cycles=3000)
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    totals = dict.fromkeys(env.possible_agents, 0.0)
    components = {a: dict.fromkeys(("attack", "evade", "avoid_collision"), 0.0) for a in env.possible_agents}
    hits = dict.fromkeys(env.possible_agents, 0)
    hit_by = dict.fromkeys(env.possible_agents, 0)
    last_info = {}
    while env.agents:
        actions = {a: int(rng.integers(4)) for a in env.agents}
        _, rewards, _, _, infos = env.step(actions)
        for agent, info in infos.items():
            totals[agent] += rewards[agent]
            for k, v in info["reward_components"].items():
                components[agent][k] += v
            hits[agent] += info["events"]["hits"]
            hit_by[agent] += info["events"]["hit_by"]
            last_info[agent] = info
    for agent in env.possible_agents:
        assert totals[agent] == pytest.approx(last_info[agent]["score"])
        assert components[agent]["evade"] == -3.0 * hit_by[agent]
        assert components[agent]["attack"] == 3.0 * hits[agent] - 3.0 * hit_by[agent]
    assert sum(hits.values()) > 0


def test_the_round_result_reports_the_scores_the_rewards_paid_and_the_last_team_standing():
    from aemadm_arena.envs.tank_arena.result import SCORE_FIELDS, RoundResult

    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type="vector", max_cycles=3000)
    rng = np.random.default_rng(3)
    env.reset(seed=2)
    assert env.round_result().winner is None and env.round_result().length == 0
    paid = dict.fromkeys(env.possible_agents, 0.0)
    while env.agents:
        _, rewards, *_ = env.step({a: int(rng.integers(4)) for a in env.agents})
        for agent, reward in rewards.items():
            paid[agent] += reward
    result = env.round_result()
    assert isinstance(result, RoundResult) and result.length == env.cycles
    assert [r.robot for r in result.robots] == env.possible_agents
    for robot in result.robots:
        assert robot.total == pytest.approx(paid[robot.robot])
        assert robot.total == pytest.approx(sum(getattr(robot, k) for k in SCORE_FIELDS))
        assert robot.side == robot.robot.split("_")[0]
    standing = {r.side for r in result.robots if r.survived}
    assert result.winner == (standing.pop() if env.world.over and len(standing) == 1 else None)
    with pytest.raises(AttributeError):
        result.winner = "red"  # frozen


def test_a_round_cut_off_has_no_winner_and_round_result_needs_a_reset():
    env = tank_arena_v0.parallel_env(max_cycles=2)
    with pytest.raises(RuntimeError, match="before reset"):
        env.round_result()
    env.reset(seed=0)
    while env.agents:
        env.step(dict.fromkeys(env.agents, 0))
    result = env.round_result()
    assert result.winner is None and all(r.survived for r in result.robots) and result.length == 2


def test_paper_observation_encodes_heading_bearing_and_distance():
    env = tank_arena_v0.parallel_env()
    env.reset(seed=0)
    blue, red = env.world.robots
    blue.x, blue.y, blue.heading = 100.0, 300.0, np.pi / 2  # facing east
    red.x, red.y = 340.0, 300.0  # straight ahead, 240 px
    assert spec.decode_paper_observation(int(env._observe(0))) == (1, 0, 4)  # east, ahead, 200-250 px


def test_vector_observation_and_state():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type="vector")
    observations, _ = env.reset(seed=0)
    obs = observations["blue_0"]
    assert obs.shape == (spec.vector_size(2),) and obs.dtype == np.float32
    assert observations["red_0"].shape == obs.shape  # red's one enemy is padded to the same two slots
    assert not observations["red_0"][spec.vector_size(1) :].any()
    assert obs[spec.OWN_FIELDS.index("energy")] == 1.0
    state = env.state()
    assert env.state_space.contains(state) and state.shape == (30,)


def test_full_actions_carry_a_mask_that_forbids_firing_while_hot():
    env = tank_arena_v0.parallel_env(action_type="full")
    observations, _ = env.reset(seed=0)
    mask = observations["blue_0"]["action_mask"]
    assert mask.dtype == np.int8 and mask.sum() == 15  # gun starts hot: 5 body x 3 gun, no fire
    fire = spec.encode_full_action(spec.BodyAction.NONE, spec.GunAction.HOLD, 3)
    with pytest.raises(ValueError, match="action 3 for 'blue_0' is masked out"):
        env.step({"blue_0": fire, "red_0": 0})
    assert all(env.action_space("blue_0").sample() % 4 == 0 for _ in range(50))  # sampling honours the mask


def test_rgb_array_render_opens_no_window_and_none_renders_nothing(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = tank_arena_v0.parallel_env(team_sizes=(1, 4), formation="wedge", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (628, 800, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10
    import pygame

    assert not pygame.display.get_init()
    silent = tank_arena_v0.parallel_env()
    silent.reset(seed=0)
    assert silent.render() is None and silent._renderer is None


@pytest.mark.parametrize("formation", ["line", "column", "wedge", "box", "random"])
def test_formations_start_inside_and_apart_for_every_pair_of_team_sizes(formation):
    for sizes in itertools.product(range(1, 9), repeat=2):
        env = tank_arena_v0.parallel_env(team_sizes=sizes, formation=formation)
        for seed in range(2):
            env.reset(seed=seed)
            robots = env.world.robots
            for r in robots:
                assert 18 <= r.x <= 782 and 18 <= r.y <= 582, (sizes, seed)
            for a, b in itertools.combinations(robots, 2):
                assert max(abs(a.x - b.x), abs(a.y - b.y)) > 36, (sizes, seed)  # apart: boxes do not touch
            assert all(r.x < 400 for r in robots[: sizes[0]]) and all(r.x > 400 for r in robots[sizes[0] :])


def test_registered_with_pettingzoo():
    if not hasattr(pettingzoo, "make"):
        pytest.skip(f"PettingZoo {pettingzoo.__version__} has no registry (it came in 1.27)")
    env = pettingzoo.make("parallel", "aemadm_arena/tank_arena-v0", team_sizes=(1, 2))
    assert env.possible_agents == ["blue_0", "red_0", "red_1"]
    aec = pettingzoo.make("aec", "aemadm_arena/tank_arena-v0")
    aec.reset(seed=0)
    assert aec.agent_selection == "blue_0"


def test_metadata():
    meta = tank_arena_v0.raw_env.metadata
    assert meta["name"] == "tank_arena_v0" and meta["is_parallelizable"] and meta["render_fps"] > 0
    assert set(meta["render_modes"]) == {"human", "rgb_array"}


def test_dead_agents_leave_and_their_actions_are_ignored():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2))
    env.reset(seed=0)
    env.world.robots[2].energy = 0.0
    env.world.robots[2].alive = False
    env.world.space.remove(env.world.robots[2].body, env.world.robots[2].shape)
    env.agents.remove("red_1")
    _, _, terms, _, _ = env.step({"blue_0": 0, "red_0": 0, "red_1": 0})
    assert "red_1" not in terms


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"team_sizes": (0, 1)}, ValueError, "team_sizes entries must be >= 1"),
        ({"team_sizes": (1, 9)}, ValueError, r"pair \(blue, red\) of ints in \[1, 8\]"),
        ({"team_sizes": "1,1"}, ValueError, "pair"),
        ({"team_sizes": (1, 1, 1)}, ValueError, "pair"),
        ({"formation": "circle"}, ValueError, "formation must be one of 'line', 'column'"),
        ({"obs_type": "pixels"}, ValueError, "obs_type must be one of 'paper', 'vector'"),
        ({"action_type": "any"}, ValueError, "action_type must be one of 'paper', 'full'"),
        ({"max_cycles": -1}, ValueError, "max_cycles must be >= 1"),
        ({"max_cycles": 2.5}, TypeError, "max_cycles must be an int"),
        ({"action_ticks": 0}, ValueError, "action_ticks must be >= 1"),
        ({"friendly_fire": "yes"}, TypeError, "friendly_fire must be a bool"),
        ({"render_mode": "ansi"}, ValueError, "render_mode must be one of 'human', 'rgb_array'"),
        ({"rules": {"max_velocity": 9}}, TypeError, "rules must be a Rules instance"),
        ({"speed": 3}, TypeError, "unexpected keyword argument 'speed'"),
        ({"dead_agents": "kept"}, ValueError, "dead_agents must be one of 'remove', 'keep'"),
        ({"event_names": "yes"}, TypeError, "event_names must be a bool"),
    ],
)
def test_bad_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        tank_arena_v0.parallel_env(**kwargs)


@pytest.mark.parametrize(
    ("actions", "message"),
    [
        ({"blue_0": 0}, r"missing actions for live agents \['red_0'\]"),
        ({"blue_0": 0, "red_0": 0, "green_0": 1}, "action for unknown agent 'green_0'"),
        ({"blue_0": 4, "red_0": 0}, r"action for 'blue_0' must be an int in \[0, 4\); got 4"),
        ({"blue_0": 1.0, "red_0": 0}, "action for 'blue_0' must be an int"),
    ],
)
def test_bad_actions(actions, message):
    env = tank_arena_v0.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(actions)
    assert env.cycles == 0


def test_step_after_the_round_is_over():
    env = tank_arena_v0.parallel_env(max_cycles=1)
    env.reset(seed=0)
    env.step({"blue_0": 0, "red_0": 0})
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})


def test_step_and_state_before_reset():
    env = tank_arena_v0.parallel_env()
    with pytest.raises(RuntimeError, match="before reset"):
        env.step({})
    with pytest.raises(RuntimeError, match="before reset"):
        env.state()
    with pytest.raises(ValueError, match="unknown agent 'red_7'"):
        env.observation_space("red_7")


def test_no_module_level_state_between_envs():
    a, b = tank_arena_v0.parallel_env(), tank_arena_v0.parallel_env()
    a.reset(seed=0)
    b.reset(seed=0)
    assert a.world.space is not b.world.space


def test_envs_are_garbage_collected():
    import gc
    import weakref

    env = tank_arena_v0.parallel_env(action_type="full")
    env.reset(seed=0)
    env.observation_space("blue_0")
    env.action_space("blue_0").sample()
    ref = weakref.ref(env)
    del env
    gc.collect()
    assert ref() is None  # no cache or space keeps a finished env (and its pymunk space) alive


def test_hold_fire_carries_out_a_masked_action_without_the_shot_and_says_so():
    env = tank_arena_v0.parallel_env(action_type="full", masked_actions="hold_fire")
    env.reset(seed=0)
    fire = spec.encode_full_action(spec.BodyAction.FORWARD, spec.GunAction.TURN_CW, 3)  # the gun is still hot
    _, _, _, _, infos = env.step({"blue_0": fire, "red_0": 0})
    blue = env.world.robots[0]
    assert infos["blue_0"]["masked_action"] and not infos["red_0"]["masked_action"]
    assert blue.distance_remaining > 0 and not env.world.bullets  # moved, did not fire
    with pytest.raises(ValueError, match="masked_actions must be one of 'raise', 'hold_fire'"):
        tank_arena_v0.parallel_env(masked_actions="ignore")


def test_a_bad_action_changes_nothing():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2))
    env.reset(seed=0)
    before = [(r.distance_remaining, r.turn_remaining) for r in env.world.robots]
    with pytest.raises(ValueError, match="action for 'red_1'"):
        env.step({"blue_0": 0, "red_0": 2, "red_1": 9})
    assert [(r.distance_remaining, r.turn_remaining) for r in env.world.robots] == before


def _kill(env, index):
    robot = env.world.robots[index]
    robot.energy, robot.alive = 0.0, False
    env.world.space.remove(robot.body, robot.shape)


@pytest.mark.parametrize("obs_type", ["paper", "vector"])
@pytest.mark.parametrize("action_type", ["paper", "full"])
def test_kept_dead_agents_stay_with_zero_observations_rewards_and_only_the_none_action(obs_type, action_type):
    env = tank_arena_v0.parallel_env(
        team_sizes=(1, 2), obs_type=obs_type, action_type=action_type, dead_agents="keep", max_cycles=6
    )
    observations, _ = env.reset(seed=0)
    _kill(env, 2)
    for _ in range(5):
        actions = {a: (0 if a == "red_1" else env.action_space(a).sample()) for a in env.agents}
        actions["red_1"] = 3  # ignored: a dead robot's action is never checked or carried out
        observations, rewards, terminations, truncations, infos = env.step(actions)
        assert "red_1" in env.agents and not terminations["red_1"] and rewards["red_1"] == 0.0
        obs = observations["red_1"]
        base = obs["observation"] if action_type == "full" else obs
        assert np.all(np.asarray(base) == 0) and env.observation_space("red_1").contains(obs)
        mask = env.action_mask("red_1")
        assert mask[0] == 1 and not mask[1:].any()
        assert infos["red_1"]["alive"] is False
    _, _, _, truncations, _ = env.step({a: 0 for a in env.agents})  # the 6th step: the round ends for all
    assert all(truncations.values()) and not env.agents


def test_infos_keep_their_keys_types_and_shapes_at_every_step():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), action_type="full", dead_agents="keep")
    _, infos = env.reset(seed=1)

    def shape(value):
        if isinstance(value, dict):
            return {k: shape(v) for k, v in value.items()}
        return (type(value), np.shape(value))

    first = {a: shape(i) for a, i in infos.items()}
    for _ in range(400):
        if not env.agents:
            break
        _, _, _, _, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
        assert {a: shape(i) for a, i in infos.items()} == {a: first[a] for a in infos}


def test_event_names_are_an_opt_in():
    env = tank_arena_v0.parallel_env(event_names=True)
    _, infos = env.reset(seed=0)
    assert infos["blue_0"]["events"]["hits"] == []
    counts = tank_arena_v0.parallel_env()
    _, infos = counts.reset(seed=0)
    assert infos["blue_0"]["events"] == {"hits": 0, "hit_by": 0, "rams": 0, "rammed_by": 0, "deaths": 0}


def test_masks_are_where_every_library_looks():
    import gymnasium as gym

    env = tank_arena_v0.parallel_env(action_type="full")
    observations, infos = env.reset(seed=0)
    np.testing.assert_array_equal(env.action_mask("blue_0"), observations["blue_0"]["action_mask"])
    np.testing.assert_array_equal(infos["blue_0"]["action_mask"], observations["blue_0"]["action_mask"])
    duel = gym.make("aemadm_arena/TankDuel-v0", action_type="full").unwrapped
    obs, _ = duel.reset(seed=0)
    assert duel.action_masks().dtype == bool
    np.testing.assert_array_equal(duel.action_masks(), obs["action_mask"].astype(bool))


@pytest.mark.parametrize("obs_type", ["vector"])
def test_observation_and_state_bounds_are_finite(obs_type):
    env = tank_arena_v0.parallel_env(team_sizes=(1, 4), obs_type=obs_type)
    assert np.isfinite(env.observation_space("blue_0").high).all()
    assert np.isfinite(env.state_space.high).all() and np.isfinite(env.state_space.low).all()
    env.reset(seed=0)
    assert env.state_space.contains(env.state())


def _returns_and_scores(dead_agents, seed):
    """Every robot's return and final Robocode score for one round of fixed random full actions."""
    env = tank_arena_v0.parallel_env(team_sizes=(2, 2), action_type="full", dead_agents=dead_agents, max_cycles=1500)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    plan = {a: rng.integers(0, 60, size=1500) for a in env.possible_agents}
    returns = dict.fromkeys(env.possible_agents, 0.0)
    while env.agents:
        actions = {}
        for a in env.agents:
            mask = env.action_mask(a)
            wanted = int(plan[a][env.cycles])
            actions[a] = wanted if mask[wanted] else 0
        _, rewards, _, _, _ = env.step(actions)
        for a, r in rewards.items():
            returns[a] += r
    return returns, {r.robot: r.total for r in env.round_result().robots}, env.cycles


@pytest.mark.parametrize("seed", [0, 2, 5])
def test_both_dead_agent_modes_give_the_same_return_for_the_same_play(seed):
    keep, keep_scores, keep_steps = _returns_and_scores("keep", seed)
    remove, remove_scores, remove_steps = _returns_and_scores("remove", seed)
    assert keep_steps == remove_steps and keep_scores == remove_scores
    assert keep == pytest.approx(remove)
    late = {agent: keep_scores[agent] - keep[agent] for agent in keep}
    assert all(gap >= -1e-9 for gap in late.values())  # a return stops at death; the score may gain later
    if seed == 2:  # red_1's last bullet lands after it died: 16 points of score, no reward, in both modes
        assert late["red_1"] == pytest.approx(16.0)


@pytest.mark.parametrize("where", ["observation", "infos"])
def test_the_action_mask_goes_where_it_is_asked_and_the_env_still_passes_the_api_test(where):
    kwargs = {"team_sizes": (1, 2), "action_type": "full", "obs_type": "vector", "action_mask_in": where}
    env = tank_arena_v0.parallel_env(**kwargs)
    observations, infos = env.reset(seed=3)
    for agent in env.agents:
        in_obs = isinstance(observations[agent], dict)
        assert in_obs == (where == "observation") and ("action_mask" in infos[agent]) == (where == "infos")
        assert isinstance(env.observation_space(agent), gym.spaces.Dict) == in_obs
        mask = observations[agent]["action_mask"] if in_obs else infos[agent]["action_mask"]
        np.testing.assert_array_equal(mask, env.action_mask(agent))
    parallel_api_test(tank_arena_v0.parallel_env(**kwargs), num_cycles=60)
    with pytest.raises(ValueError, match="action_mask_in must be one of 'both', 'observation', 'infos'"):
        tank_arena_v0.parallel_env(action_mask_in="obs")


def test_tank_duel_with_the_mask_in_the_infos_gives_sb3_contrib_its_masks():
    duel = gym.make("aemadm_arena/TankDuel-v0", action_type="full", obs_type="vector", action_mask_in="infos")
    observation, info = duel.reset(seed=0)
    assert isinstance(observation, np.ndarray) and "action_mask" in info
    np.testing.assert_array_equal(duel.unwrapped.action_masks(), info["action_mask"].astype(bool))


def test_flat_infos_hold_scalars_under_fixed_keys_step_after_step():
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), action_type="full", obs_type="vector", flat_infos=True)
    _, infos = env.reset(seed=1)
    keys = {a: set(info) for a, info in infos.items()}
    for _ in range(80):
        if not env.agents:
            break
        _, _, _, _, infos = env.step(dict.fromkeys(env.agents, 0))
        for agent, info in infos.items():
            assert set(info) == keys[agent]
            assert all(np.isscalar(v) for k, v in info.items() if k != "action_mask")
    assert {"reward_attack", "events_hits", "score", "action_mask"} <= keys["blue_0"]
    with pytest.raises(ValueError, match=r"flat_infos .* cannot take event_names=True"):
        tank_arena_v0.parallel_env(flat_infos=True, event_names=True)


def test_torchrl_wraps_the_arena_with_flat_infos_and_the_mask_in_the_infos():
    pytest.importorskip("torchrl")
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper

    kwargs = {"action_type": "full", "obs_type": "vector"}
    with pytest.raises(RuntimeError, match="Could not infer dtype of dict"):  # what the issue saw
        PettingZooWrapper(env=tank_arena_v0.parallel_env(**kwargs), use_mask=True, categorical_actions=True)
    env = tank_arena_v0.parallel_env(**kwargs, action_mask_in="infos", flat_infos=True)
    wrapped = PettingZooWrapper(env=env, use_mask=True, categorical_actions=True, done_on_any=False)
    rollout = wrapped.rollout(8)
    assert rollout["blue", "observation"].shape[-1] == env.observation_space("blue_0").shape[0]
    assert rollout["blue", "action_mask"].shape[-1] == 60 and "score" in rollout["blue", "info"].keys()  # noqa: SIM118  (a TensorDict: in tests its keys)


def test_the_envs_option_attributes_are_views_of_its_options():
    """One owner: env.obs_type and the rest are read from env.options, so they cannot disagree with it."""
    env = tank_arena_v0.parallel_env(team_sizes=(1, 2), obs_type=("vector", "paper"), masked_actions="hold_fire")
    assert env.team_sizes == (1, 2) and env.obs_type == ("vector", "paper") and env.masked_actions == "hold_fire"
    assert env.options.kwargs() == {name: getattr(env, name) for name in env.options.kwargs()}
    with pytest.raises(AttributeError):
        env.obs_type = "paper"
    env.max_cycles = 7  # PettingZoo's convention: its parallel_api_test sets it
    assert env.options.max_cycles == 7
    env.reset(seed=0)
    steps = 0
    while env.agents:
        env.step({a: 0 for a in env.agents})
        steps += 1
    assert steps <= 7
    with pytest.raises(ValueError, match="max_cycles"):
        env.max_cycles = 0
