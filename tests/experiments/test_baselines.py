import dataclasses
import json

import pytest

pytest.importorskip("stable_baselines3")

from aemadm_arena.experiments import baselines
from aemadm_arena.statistics import EVEN, Comparison

TINY = {"seeds": 1, "steps": 400, "checkpoints": 2, "eval_rounds": 1, "rounds": 1, "max_cycles": 60, "workers": 1}
TINY["arenas"] = tuple(baselines.ARENAS)  # every arena, though the smoke run plays only 1 v 1


@pytest.fixture(scope="module")
def result():
    return baselines.run(baselines.BaselinesConfig.smoke(**TINY))


def test_every_learner_has_a_curve_and_every_entrant_a_row(result):
    assert result.config.deep_arenas == ("1 v 1",)
    for arena in baselines.ARENAS:
        deep = list(baselines.DEEP) if arena == "1 v 1" else []
        assert list(result.training[arena]) == [*baselines.TABULAR, *deep]
        for label in result.training[arena]:
            (run,) = result.training[arena][label]
            assert [steps for steps, _ in run["curve"]] == ([300, 600] if label in deep else [200, 400])
            assert all(0 <= ratio <= 1 for _, ratio in run["curve"]) and run["wall_s"] > 0
        table = result.table(arena)
        assert sorted(r["label"] for r in table) == sorted([*baselines.TABULAR, *deep, *baselines.BOTS])
        n = len(table)
        assert all(b["entrants"][0]["matches"] == 2 * (n - 1) for b in result.boards[arena])  # every ordered pair


def test_training_is_deterministic_per_seed():
    config = baselines.BaselinesConfig.smoke(**TINY)
    for label in ("AE-MADM", "DQN"):
        first, second = (baselines._train(baselines.Training("1 v 2", label, 0), config) for _ in range(2))
        assert first["curve"] == second["curve"]
        assert first["policy"].checkpoint_sha256 == second["policy"].checkpoint_sha256


def test_report_json_and_plot(result, tmp_path):
    text = baselines.markdown(result, "aemadm-arena reproduce baselines --quick")
    assert text.startswith("> **Smoke run**") and "### 1 v 4 (wedge)" in text
    assert text.count("is not tested in a smoke run") == 3 and "AE-MADM ranks" not in text
    assert "the deep ones 600 env steps in 1 v 1 only" in text
    full = dataclasses.replace(result, config=dataclasses.replace(result.config, quick=False))
    text = baselines.markdown(full, "aemadm-arena reproduce baselines")
    assert text.count("AE-MADM ranks") == 3 and text.count("The best deep policy") == 1
    assert text.count("beats `tracker` (1 v 1) at the end of training") == len(baselines.DEEP)
    assert "beats `tracker` (1 v 2)" not in text
    json.dumps(result.to_json(), allow_nan=False)
    (path,) = baselines.plot(result, tmp_path)
    assert path.stat().st_size > 10_000


def test_the_arenas_are_named_and_checked():
    assert baselines.BaselinesConfig.smoke().arenas == ("1 v 1",)
    assert baselines.BaselinesConfig().arenas == ("1 v 1", "1 v 2", "1 v 4")
    for bad in (("1 v 3",), (), ("1 v 1", "1 v 1")):
        with pytest.raises(ValueError, match="arenas must be distinct names"):
            baselines.BaselinesConfig(arenas=bad)
    for bad in (("1 v 3",), ("1 v 1", "1 v 1")):
        with pytest.raises(ValueError, match="deep_arenas must be distinct names"):
            baselines.BaselinesConfig(deep_arenas=bad)
    with pytest.raises(ValueError, match="deep_steps"):
        baselines.BaselinesConfig(deep_steps=0)


def test_each_kind_of_learner_has_its_budget_and_the_deep_ones_train_where_told():
    config = baselines.BaselinesConfig()
    assert (config.steps, config.deep_steps) == (30_000, 90_000)
    assert config.snapshots("PPO") == [18_000, 36_000, 54_000, 72_000, 90_000]
    assert config.snapshots("AE-MADM") == [6_000, 12_000, 18_000, 24_000, 30_000]
    assert config.learners("1 v 1") == [*baselines.TABULAR, *baselines.DEEP]
    assert config.learners("1 v 4") == list(baselines.TABULAR)
    everywhere = baselines.BaselinesConfig(deep_arenas=tuple(baselines.ARENAS))
    assert everywhere.learners("1 v 4") == [*baselines.TABULAR, *baselines.DEEP]


def _made_up(seeds=10, steps=(10, 20, 30, 40, 50)):
    """A result with known numbers: every learner's curve and every entrant's per-seed score ratio."""
    config = baselines.BaselinesConfig(
        seeds=seeds, steps=steps[-1], deep_steps=steps[-1], checkpoints=len(steps), arenas=("1 v 1",)
    )
    learners = [*baselines.TABULAR, *baselines.DEEP]
    level = {label: 0.30 + 0.02 * i for i, label in enumerate([*learners, *baselines.BOTS])}
    level.update({"walls": 0.80, "rammer": 0.70, "PPO": 0.65, "AE-MADM": 0.60})

    def curve(label, seed):
        rise = {"PPO": (0.30, 0.35, 0.60, 0.60, 0.59), "DQN": (0.30, 0.40, 0.50, 0.60, 0.70)}
        values = rise.get(label, (0.40,) * len(steps))
        return [(s, v + seed / 1000) for s, v in zip(steps, values, strict=True)]

    training = {"1 v 1": {label: [{"seed": s, "curve": curve(label, s), "wall_s": 1.0} for s in range(seeds)]
                          for label in learners}}  # fmt: skip
    boards = {"1 v 1": [{"entrants": [{"label": label, "rating": {"elo": 0.0}, "win_rate": 0.5,
                                       "score_ratio_per_robot": {"mean": level[label] + s / 1000}}
                                      for label in level]} for s in range(seeds)]}  # fmt: skip
    return baselines.BaselinesResult(config, training, boards)


def test_every_claim_is_a_holm_adjusted_test_over_training_seeds():
    result = _made_up()
    leader, deep, ae_madm, *tracker = result.claims("1 v 1")
    assert (leader.a, leader.b) == ("walls", "rammer") and leader.better(higher_is_better=True)
    assert (deep.a, deep.b) == ("PPO", "AE-MADM") and deep.difference == pytest.approx(0.05)
    assert ae_madm.b == EVEN and ae_madm.better(higher_is_better=True)
    assert [t.a for t in tracker] == [f"{label} against tracker" for label in baselines.DEEP]
    ppo, dqn, maskable = tracker
    assert ppo.better(higher_is_better=True) and dqn.better(higher_is_better=True)
    assert maskable.significant and not maskable.better(higher_is_better=True)  # 0.40 < 0.5 in every seed
    ps = [c.p for c in (leader, deep, ae_madm, *tracker)]
    smallest = min(range(len(ps)), key=ps.__getitem__)
    assert [leader, deep, ae_madm, *tracker][smallest].p_holm == pytest.approx(min(1.0, len(ps) * ps[smallest]))
    text = baselines.markdown(result, "aemadm-arena reproduce baselines")
    assert "PPO beats `tracker` (1 v 1) at the end of training: yes" in text
    assert "MaskablePPO beats `tracker` (1 v 1) at the end of training: no, it loses" in text
    assert "| walls vs rammer |" in text


def test_curves_say_where_each_learner_stops_improving():
    curves = {row["label"]: row for row in _made_up().curves("1 v 1")}
    assert curves["PPO"]["stops_improving_at"] == 30  # 0.60 and 0.59 stay inside the CI of 0.60
    assert curves["DQN"]["stops_improving_at"] is None  # still rising at the last checkpoint
    assert curves["AE"]["stops_improving_at"] == 10
    assert Comparison(**curves["DQN"]["last_vs_first"]).better(higher_is_better=True)
    assert not Comparison(**curves["AE"]["last_vs_first"]).significant
    text = baselines.markdown(_made_up(), "cmd")
    assert "| DQN | 0.304 [0.302, 0.307] | 0.704 [0.702, 0.707] | not within the budget | rose |" in text


def test_stops_improving_reads_the_upper_ends_of_the_intervals():
    assert baselines.stops_improving([0.1, 0.5, 0.52, 0.51], [0.2, 0.55, 0.6, 0.6]) == 1
    assert baselines.stops_improving([0.5, 0.4, 0.3], [0.55, 0.45, 0.35]) == 0  # falling is not improving
    assert baselines.stops_improving([0.1, 0.2, 0.3], [0.15, 0.25, 0.35]) is None


def test_a_saved_result_makes_the_same_report_again():
    result = _made_up()
    saved = json.loads(json.dumps(result.to_json()))
    again = baselines.BaselinesResult.from_json(saved)
    assert again.config == result.config
    assert baselines.markdown(again, "cmd") == baselines.markdown(result, "cmd")
    assert json.dumps(again.to_json(), sort_keys=True) == json.dumps(saved, sort_keys=True)


def test_a_result_saved_before_deep_arenas_reads_as_deep_learners_everywhere_at_the_same_budget():
    saved = json.loads(json.dumps(_made_up().to_json()))
    for key in ("deep_steps", "deep_arenas"):
        del saved["config"][key]
    again = baselines.BaselinesResult.from_json(saved)
    assert again.config.deep_arenas == ("1 v 1",) and again.config.deep_steps == again.config.steps == 50


def test_the_deep_learners_train_with_their_tank_duel_settings_and_a_result_says_which():
    config = baselines.BaselinesConfig()
    assert config.agent_params("MaskablePPO") == (("features", "aim"),)
    assert config.agent_params("DQN") == () and not config.dqn_normalize_reward
    assert baselines.BaselinesConfig(dqn_normalize_reward=True).agent_params("DQN") == (("normalize_reward", True),)
    assert config.agent_params("PPO") == () and config.agent_params("AE-MADM") == ()
    text = baselines.markdown(_made_up(), "cmd")
    assert "MaskablePPO the vector observation and its gun-to-enemy angles (`features=aim`)" in text
    assert "normalize_reward" not in text
    normalized = _made_up()
    normalized = baselines.BaselinesResult(dataclasses.replace(normalized.config, dqn_normalize_reward=True),
                                           normalized.training, normalized.boards)  # fmt: skip
    assert "DQN on normalized rewards (`normalize_reward=true`)" in baselines.markdown(normalized, "cmd")
    saved = json.loads(json.dumps(_made_up().to_json()))
    for key in ("maskable_ppo_features", "dqn_normalize_reward"):  # a result saved before the settings
        del saved["config"][key]
    older = baselines.BaselinesResult.from_json(saved).config
    assert (older.maskable_ppo_features, older.dqn_normalize_reward) == ("raw", False)
    text = baselines.markdown(baselines.BaselinesResult.from_json(saved), "cmd")
    assert "normalize_reward" not in text and "features=aim" not in text
    with pytest.raises(ValueError, match="features must be one of"):
        baselines.BaselinesConfig(maskable_ppo_features="gun")
    with pytest.raises(ValueError, match="dqn_normalize_reward must be True or False"):
        baselines.BaselinesConfig(dqn_normalize_reward="yes")


def _with_marl(seeds=10, steps=(10, 20, 30, 40, 50)):
    """The made-up result with multi-agent baselines: IPPO rising past an even fight, MAPPO below it."""
    result = _made_up(seeds, steps)
    config = dataclasses.replace(result.config, marl=("IPPO", "MAPPO"), marl_steps=steps[-1])
    levels = {"IPPO": (0.2, 0.4, 0.6, 0.7, 0.7), "MAPPO": (0.1, 0.2, 0.3, 0.3, 0.3)}
    marl = {label: [{"seed": s, "curve": [(x, v + s / 1000) for x, v in zip(steps, levels[label], strict=True)],
                     "wall_s": 2.0} for s in range(seeds)] for label in levels}  # fmt: skip
    return dataclasses.replace(result, config=config, marl=marl)


def test_the_multi_agent_baselines_are_tested_against_tracker_and_said_plainly(tmp_path):
    result = _with_marl()
    ippo, mappo = result.marl_rows()
    assert ippo["label"] == "IPPO" and ippo["median"][-1] == pytest.approx(0.7045)
    assert ippo["last_range"] == [pytest.approx(0.7), pytest.approx(0.709)] and ippo["stops_improving_at"] == 40
    better, worse = (Comparison(**row["against_tracker"]) for row in (ippo, mappo))
    assert better.better(higher_is_better=True) and worse.significant and not worse.better(higher_is_better=True)
    text = baselines.markdown(result, "aemadm-arena reproduce baselines --marl ippo,mappo")
    assert "### Multi-agent baselines (tank_arena-v1)" in text
    assert "- IPPO beats `tracker` 1 v 1 at the end of training: yes" in text
    assert "- MAPPO beats `tracker` 1 v 1 at the end of training: no, it loses" in text
    paths = baselines.plot(result, tmp_path)
    assert [p.name for p in paths] == ["baselines_sample_efficiency.png", "baselines_marl.png"]
    saved = json.loads(json.dumps(result.to_json()))
    assert saved["config"]["marl"] == ["IPPO", "MAPPO"]
    again = baselines.BaselinesResult.from_json(saved)
    assert again.config == result.config and baselines.markdown(again, "cmd") == baselines.markdown(result, "cmd")


def test_without_multi_agent_baselines_the_json_is_the_committed_tables_shape():
    saved = _made_up().to_json()
    assert not {"marl", "marl_rows", "v1", "v1_rows"} & set(saved)
    assert not {"marl", "marl_steps", "marl_num_envs", "marl_team_sizes", "deep_num_envs", "v1", "v1_steps",
                "v1_num_envs", "v1_checkpoints", "v1_eval_rounds"} & set(saved["config"])  # fmt: skip
    with pytest.raises(ValueError, match="marl must be distinct names of"):
        baselines.BaselinesConfig(marl=("VDN",))
    with pytest.raises(ValueError, match=r"v1 must be distinct names of \['PPO v1', 'MaskablePPO v1', 'DQN v1'\]"):
        baselines.BaselinesConfig(v1=("PPO",))  # the v0 label


def test_the_tankduel_v1_baselines_get_their_own_section_and_verdicts(tmp_path):
    result = _made_up()
    steps = (10, 20, 30, 40, 50)
    config = dataclasses.replace(result.config, v1=("PPO v1", "DQN v1"), v1_steps=50, v1_checkpoints=5)
    levels = {"PPO v1": (0.2, 0.4, 0.6, 0.7, 0.7), "DQN v1": (0.1, 0.2, 0.3, 0.3, 0.3)}
    v1 = {label: [{"seed": s, "curve": [(x, v + s / 1000) for x, v in zip(steps, levels[label], strict=True)],
                   "wall_s": 2.0} for s in range(10)] for label in levels}  # fmt: skip
    result = dataclasses.replace(result, config=config, v1=v1)
    assert result.v1_rows() == baselines.tracker_rows(v1) and result.v1_rows()[0]["stops_improving_at"] == 40
    text = baselines.markdown(result, "aemadm-arena reproduce baselines --v1 ppo,dqn")
    assert "### Single-agent deep baselines on TankDuel-v1" in text
    assert "- PPO v1 beats `tracker` 1 v 1 at the end of training: yes" in text
    assert "- DQN v1 beats `tracker` 1 v 1 at the end of training: no, it loses" in text
    assert [p.name for p in baselines.plot(result, tmp_path)] == ["baselines_sample_efficiency.png", "baselines_v1.png"]
    again = baselines.BaselinesResult.from_json(json.loads(json.dumps(result.to_json())))
    assert again.config == result.config and again.v1 == json.loads(json.dumps(v1))


def test_a_tankduel_v1_baseline_trains_the_same_twice_and_keeps_its_policy():
    from aemadm_arena import agents

    options = {"steps": 256, "checkpoints": 2, "eval_rounds": 1, "num_envs": 8, "max_cycles": 60}
    first, second = (baselines.train_v1("ppo", 0, **options) for _ in range(2))
    assert [steps for steps, _ in first["curve"]] == [128, 256] and first["curve"] == second["curve"]
    assert first["policy"] == second["policy"]
    policy = agents.load(first["policy"])
    assert policy.name == "ppo" and policy.env_id == "aemadm_arena/TankDuel-v1"


def test_a_multi_agent_baseline_trains_and_is_scored_at_its_checkpoints():
    config = baselines.BaselinesConfig.smoke(**TINY, marl=("MAPPO",), marl_steps=256, marl_num_envs=12,
                                             marl_team_sizes=(1, 1))  # fmt: skip
    first, second = (baselines._train_marl(baselines.MarlTraining("MAPPO", 0), config) for _ in range(2))
    assert [steps for steps, _ in first["curve"]] == [128, 256]
    assert all(0 <= ratio <= 1 for _, ratio in first["curve"]) and first["wall_s"] > 0
    assert first["curve"] == second["curve"]  # the same seed, the same policy and scores
