"""IPPO and MAPPO on the batched arena: the slots, the pool, the actor that is saved, determinism."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from aemadm_arena.arena_spec import vector_size_v1
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.training.marl import (
    CentralisedCriticPolicy,
    MarlTrainConfig,
    PoolConfig,
    TeamVecEnv,
    actor_spaces,
    train_marl,
)

SMALL_POOL = PoolConfig(self_share=0.5, bots=("tracker", "sitting-duck"), learners=("reference:epsilon-greedy",))


def small(algorithm: str = "ippo", **changes: object) -> MarlTrainConfig:
    values: dict[str, object] = {"team_sizes": (2, 2), "num_envs": 6, "pool": SMALL_POOL, "max_cycles": 40,
                                 "eval_rounds": 0, "steps": 256,
                                 "params": (("n_steps", 32), ("batch_size", 64))}  # fmt: skip
    values.update(changes)
    return MarlTrainConfig(algorithm, **values)  # type: ignore[arg-type]


def with_self(venv: TeamVecEnv) -> TeamVecEnv:
    """The pool's past selves get one policy: an untrained actor."""
    from aemadm_arena.agents.deep import DeepAgent

    venv.add_self(DeepAgent("ppo", *actor_spaces(), seed=0))
    return venv


def play(venv: TeamVecEnv, steps: int, seed: int = 0) -> tuple[list[np.ndarray], list[dict[str, object]]]:
    rng = np.random.default_rng(seed)
    observations, infos = [venv.reset()], []
    for _ in range(steps):
        venv.step_async(rng.integers(0, venv.action_space.n, venv.num_envs))
        obs, _, _, info = venv.step_wait()
        observations.append(obs)
        infos.extend(i for i in info if i)
    return observations, infos


def test_slots_split_the_pool_and_every_round_ends_with_a_ratio() -> None:
    venv = TeamVecEnv(small())
    assert venv.members() == ("past selves", "tracker", "sitting-duck", "reference:epsilon-greedy")
    assert [g.n for g in venv.groups] == [3, 1, 1, 1]  # half the arenas against past selves
    assert venv.num_envs == 12  # two learning robots an arena
    assert venv.observation_space.shape == (vector_size_v1(),)
    with pytest.raises(RuntimeError, match="past selves have no policy yet"):
        venv.reset()
    observations, infos = play(with_self(venv), 45)
    assert all(o.shape == (12, vector_size_v1()) and o.dtype == np.float32 for o in observations)
    assert infos, "rounds of 40 cycles end within 45 steps"
    for info in infos:
        assert 0.0 <= info["score_ratio"] <= 1.0
        assert info["terminal_observation"].shape == (vector_size_v1(),)
    assert len(infos) == 12  # every slot's round ended once, at cycle 40 or before
    assert {member for member, _ in venv.round_ratios} == set(venv.members())


def test_a_silent_bot_holds_fire_and_the_tabular_learner_sees_paper_states() -> None:
    venv = TeamVecEnv(small())
    by_label = {g.label: g for g in venv.groups}
    duck = by_label["sitting-duck"].arena
    assert duck._paper_act[duck.possible_agents.index("red_0")] == 2  # HOLDING: the gunner never fires for it
    learner = by_label["reference:epsilon-greedy"].arena
    assert learner.observation_space("red_0").n == 320
    assert learner.observation_space("blue_0")["observation"].shape == (vector_size_v1(),)


def test_mappo_slots_carry_the_state_and_the_actor_reads_only_the_observation() -> None:
    venv = TeamVecEnv(small("mappo"), centralised=True)
    size = vector_size_v1()
    assert venv.observation_space.shape == (size + 10 * 4,)
    import torch

    policy = CentralisedCriticPolicy(venv.observation_space, venv.action_space, lambda _: 3e-4, actor_inputs=size)
    x = torch.zeros((2, size + 40))
    x[1, size:] = 1.0  # only the state differs
    with torch.no_grad():
        logits = policy.get_distribution(x).distribution.logits
        values = policy.predict_values(x)
    assert torch.equal(logits[0], logits[1])
    assert not torch.equal(values[0], values[1])


def test_same_seed_same_slots_other_seed_other_rounds() -> None:
    a, _ = play(with_self(TeamVecEnv(small())), 30)
    b, _ = play(with_self(TeamVecEnv(small())), 30)
    c, _ = play(with_self(TeamVecEnv(small(seed=1))), 30)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])


@pytest.mark.parametrize("algorithm", ["ippo", "mappo"])
def test_train_gives_a_v1_ppo_actor_that_plays_tracker(algorithm: str) -> None:
    trained = train_marl(small(algorithm, eval_rounds=2, pool=PoolConfig(snapshot_every=128, keep=2, bots=("tracker",),
                                                                         learners=())))  # fmt: skip
    agent = trained.agent
    assert agent.name == "ppo" and agent.env_id == "aemadm_arena/tank_arena-v1"
    assert (agent.observation_space, agent.action_space) == actor_spaces()
    assert agent.hyperparameters["algorithm"] == algorithm
    assert trained.steps >= 256 and trained.tracker_ratio is not None and 0.0 <= trained.tracker_ratio <= 1.0
    assert trained.members == ("past selves", "tracker")


def test_training_is_reproducible() -> None:
    first = train_marl(small("mappo", team_sizes=(1, 1)))
    second = train_marl(small("mappo", team_sizes=(1, 1)))
    for (name, x), (_, y) in zip(first.agent._arrays().items(), second.agent._arrays().items(), strict=True):
        assert np.array_equal(x, y), name


def test_the_saved_actor_is_the_trained_one(tmp_path: object) -> None:
    import torch

    from aemadm_arena.agents import load

    trained = train_marl(small("mappo", team_sizes=(1, 1)))
    path = f"{tmp_path}/mappo.npz"
    trained.agent.save(path)
    again = load(path)
    obs = np.zeros(vector_size_v1(), dtype=np.float32)
    obs[:9] = 0.3
    mask = np.ones(180, dtype=np.int8)
    assert again.act({"observation": obs, "action_mask": mask}) == trained.agent.act(
        {"observation": obs, "action_mask": mask}
    )
    with torch.no_grad():
        assert torch.equal(
            again.policy.mlp_extractor.policy_net[0].weight, trained.agent.policy.mlp_extractor.policy_net[0].weight
        )
    from aemadm_arena.tournament.entrants import parse_spec

    entrant = parse_spec(path)  # a v1 checkpoint plays v1 arenas: vector observations, v1's full actions
    assert entrant.needs() == ("vector", "full")
    assert entrant.build(*actor_spaces(), seed=3).act({"observation": obs, "action_mask": mask}) == again.act(
        {"observation": obs, "action_mask": mask}
    )


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"algorithm": "vdn"}, "algorithm must be one of ippo, mappo"),
        ({"teammate": "tracker", "team_sizes": (1, 2)}, "needs two or more blue robots"),
        ({"num_envs": 3}, "leaves 1 arena(s) for 3 pool members besides past selves; give at least 5 arenas"),
        ({"params": (("features", "aim"),)}, "no features"),
        ({"params": (("n_stepz", 3),)}, "takes no hyperparameter 'n_stepz'"),
        ({"params": (("relative_reward", True),)}, "relative_reward is for TankDuel"),
    ],
)
def test_bad_configs_are_refused_in_one_line(changes: dict[str, object], message: str) -> None:
    algorithm = str(changes.pop("algorithm", "ippo"))
    with pytest.raises(ArgumentValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        config = small(algorithm, **changes)
        train_marl(config)


def test_pool_is_checked() -> None:
    with pytest.raises(ArgumentValueError, match="self_share must be in"):
        PoolConfig(self_share=1.5)
    with pytest.raises(ArgumentValueError, match="needs bots or learners"):
        PoolConfig(self_share=0.5, bots=(), learners=())


@pytest.mark.parametrize("centralised", [False, True])
def test_the_exported_actor_scores_actions_as_the_trained_policy(centralised: bool) -> None:
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    from aemadm_arena.agents.deep import DeepAgent
    from aemadm_arena.training.marl import _actor

    template = DeepAgent("ppo", *actor_spaces(), seed=0)
    venv = TeamVecEnv(small(team_sizes=(1, 1)), centralised=centralised)
    cls, extra = (CentralisedCriticPolicy, {"actor_inputs": venv.obs_size}) if centralised else (ActorCriticPolicy, {})
    torch.manual_seed(7)  # other weights than the template's
    policy = cls(venv.observation_space, venv.action_space, lambda _: 3e-4, **template.policy_kwargs(), **extra)
    actor = _actor(policy, template)
    x = torch.as_tensor(
        np.random.default_rng(0).uniform(-1, 1, (5, venv.observation_space.shape[0])), dtype=torch.float32
    )
    with torch.no_grad():
        want = policy.get_distribution(x).distribution.logits
        got = actor.policy.get_distribution(x[:, : venv.obs_size]).distribution.logits
        untrained = template.policy.get_distribution(x[:, : venv.obs_size]).distribution.logits
    assert torch.equal(want, got)
    assert not torch.equal(want, untrained)


def test_training_moves_the_actor() -> None:
    from aemadm_arena.agents.deep import DeepAgent

    trained = train_marl(small("ippo", team_sizes=(1, 1)))
    untrained = DeepAgent("ppo", *actor_spaces(), seed=0)
    moved = [
        not np.array_equal(x, untrained._arrays()[k]) for k, x in trained.agent._arrays().items() if "policy_net" in k
    ]
    assert all(moved)
