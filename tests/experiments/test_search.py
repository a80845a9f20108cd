import json
import math

import pytest

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.experiments import search
from aemadm_arena.statistics import EVEN
from aemadm_arena.training.hyperparameters import HYPERPARAMETERS


@pytest.fixture(scope="module")
def result():
    with pytest.MonkeyPatch.context() as patch:
        patch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4)})
        return search.run(search.SearchConfig("dqn", steps=150, seeds=2, eval_rounds=1, workers=1))


def test_every_point_is_trained_with_every_seed_over_the_reviewed_values(result):
    assert [row["point"] for row in result["trials"]] == [{"learning_rate": 1e-4}, {"learning_rate": 5e-4}]
    for row in result["trials"]:
        assert row["hyperparameters"] == {**HYPERPARAMETERS["dqn"], **row["point"]}
        assert len(row["score_ratio_per_seed"]) == 2 and row["steps"] == [30, 60, 90, 120, 150]
        assert all(0.0 <= x <= 1.0 for seed in row["score_ratio_per_seed"] for x in seed)
    assert result["settings"] == {}  # the baselines train DQN with no setting of their own
    finals = [result["trials"][i]["final_median"] for i in result["ranking"]]
    assert finals == sorted(finals, reverse=True)
    assert result["schema"] == search.SCHEMA
    json.dumps(result, allow_nan=False)


def test_the_report_marks_the_reviewed_value_and_says_what_it_cannot_claim(result):
    text = search.markdown(result, "python -m aemadm_arena.experiments.search dqn")
    assert "**0.0001**" in text and "| 0.0005 |" in text
    assert "no point is claimed better than another" in text
    assert "as `reproduce baselines` trains DQN;" in text


def test_grids_vary_only_hyperparameters_the_reviewed_file_has():
    for algorithm, grid in search.GRIDS.items():
        assert set(grid) <= set(HYPERPARAMETERS[algorithm])
        assert len(search.grid_points(algorithm)) == math.prod(len(values) for values in grid.values())


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--steps", "0"], "steps must be an int >= 1"),
        (["--top", "-1"], "--top must be an int >= 0"),
        ([], "is a file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2_with_nothing_written(flags, message, capsys, tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("a file")
    out = tmp_path / "out" if flags else taken
    with pytest.raises(SystemExit) as stop:
        search.main(["ppo", "--out", str(out), *flags])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists() and taken.read_text() == "a file"


def test_unknown_algorithm_is_refused():
    with pytest.raises(ArgumentValueError, match="algorithm must be one of"):
        search.SearchConfig("a2c")


def test_a_stopped_search_resumes_with_the_trials_it_finished(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4)})
    ran = []

    def fake(trial, config):
        if trial.point == 1 and not ran.count("stopped"):
            ran.append("stopped")
            raise KeyboardInterrupt
        ran.append(trial)
        return {"curve": [(config.steps, 0.25 + trial.point / 4)], "wall_s": 1.0}

    monkeypatch.setattr(search, "_run_trial", fake)
    argv = ["dqn", "--quick", "--workers", "1", "--out", str(tmp_path / "search")]
    with pytest.raises(KeyboardInterrupt):
        search.main(argv)
    search.main(argv)
    assert ran == [search.Trial(0, 0), "stopped", search.Trial(1, 0)]  # the finished trial is not run again
    data = json.loads((tmp_path / "search" / "dqn" / "search.json").read_text())
    assert data["ranking"] == [1, 0] and "Smoke run" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["search"]  # the kept trials are gone with the run
    assert sorted(p.name for p in (tmp_path / "search").iterdir()) == ["dqn"]


def test_a_confirmation_reruns_the_reviewed_and_the_best_points_with_fresh_seeds_and_tests_them(monkeypatch):
    monkeypatch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4, 1e-3)})
    screen = {"config": {"algorithm": "dqn"}, "ranking": [2, 0, 1]}
    assert search.reviewed_point("dqn") == 0
    assert search.confirm_points(screen, top=1) == (0, 2)
    assert search.confirm_points(screen, top=5) == (0, 2, 1)
    seen = []

    def fake(trial, config):
        seen.append(trial)
        last = {0: 0.40, 2: 0.60}[trial.point] + trial.seed / 1000
        return {"curve": [(config.steps, last)], "wall_s": 1.0}

    monkeypatch.setattr(search, "_run_trial", fake)
    result = search.run(search.SearchConfig("dqn", steps=10, seeds=8, workers=1, confirm=(0, 2)))
    assert all(trial.confirm for trial in seen) and {t.point for t in seen} == {0, 2}
    assert result["schema"] == search.CONFIRM_SCHEMA and [row["index"] for row in result["trials"]] == [0, 2]
    first, *rest = result["tests"]
    assert first["b"] == "reviewed" and first["p_holm"] < 0.05 and first["difference"] == pytest.approx(0.2)
    assert [t["b"] for t in rest] == [EVEN] * 2
    assert search.adopted(result)["index"] == 2
    assert "**Adopt learning_rate=0.001**" in search.confirm_markdown(result, "cmd")


def test_a_confirmation_keeps_the_reviewed_values_when_no_candidate_is_shown_better(monkeypatch):
    monkeypatch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4)})
    monkeypatch.setattr(
        search, "_run_trial", lambda t, config: {"curve": [(10, 0.5 + (t.seed % 2) / 10)], "wall_s": 1.0}
    )
    result = search.run(search.SearchConfig("dqn", steps=10, seeds=4, workers=1, confirm=(0, 1)))
    assert search.adopted(result) is None
    assert "**Keep the reviewed values**" in search.confirm_markdown(result, "cmd")


@pytest.mark.parametrize(
    ("screen", "message"),
    [
        ("not json", "not a readable search.json"),
        ('{"schema": "other"}', "not a screen of schema"),
        ('{"schema": "aemadm-arena/search/1", "config": {"algorithm": "dqn"}, "grid": {}}', "screened dqn, not ppo"),
        ('{"schema": "aemadm-arena/search/1", "config": {"algorithm": "ppo"}, "grid": {}}', "another grid"),
    ],
)
def test_a_screen_that_cannot_be_confirmed_is_refused_with_exit_2_and_nothing_written(
    screen, message, tmp_path, capsys
):
    path = tmp_path / "search.json"
    path.write_text(screen)
    with pytest.raises(SystemExit) as stop:
        search.main(["ppo", "--confirm", str(path), "--out", str(tmp_path / "out")])
    assert stop.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_confirm_points_must_be_distinct_grid_points():
    with pytest.raises(ArgumentValueError, match=r"confirm must be distinct grid points 0\.\.7"):
        search.SearchConfig("ppo", confirm=(0, 8))


def test_top_0_reruns_the_reviewed_values_alone(monkeypatch):
    monkeypatch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4)})
    assert search.confirm_points({"config": {"algorithm": "dqn"}, "ranking": [1, 0]}, top=0) == (0,)
    monkeypatch.setattr(search, "_run_trial", lambda t, config: {"curve": [(10, 0.6)], "wall_s": 1.0})
    result = search.run(search.SearchConfig("dqn", steps=10, seeds=10, workers=1, confirm=(0,)))
    (even,) = result["tests"]
    assert even["b"] == EVEN and even["p_holm"] < 0.05 and search.adopted(result) is None
    text = search.confirm_markdown(result, "cmd")
    assert "the reviewed values, each trained with 10 fresh" in text and "no candidate to adopt" in text
    assert text.startswith("## Budget probe: DQN")


def test_a_report_names_the_baselines_settings_its_trials_trained_with():
    assert search._with_settings({"settings": {"features": "aim"}}) == " (with features=aim)"
    assert search._with_settings({"settings": {}}) == search._with_settings({}) == ""  # or saved before them


def test_with_trains_every_trial_with_a_setting_off_the_grid_on_the_same_seeds(monkeypatch):
    monkeypatch.setitem(search.GRIDS, "dqn", {"learning_rate": (1e-4, 5e-4)})
    trained = []

    def fake_train(label, arena, baselines, seed, params):
        trained.append((seed, dict(params)))
        return {"curve": [(10, 0.5)], "wall_s": 1.0}

    monkeypatch.setattr(search, "_train_deep", fake_train)
    plain = search.run(search.SearchConfig("dqn", steps=10, seeds=2, workers=1, confirm=(0,)))
    with_ = search.run(search.SearchConfig("dqn", steps=10, seeds=2, workers=1, confirm=(0,), extra=(("n_steps", 3),)))
    (first, second), (third, fourth) = trained[:2], trained[2:]
    assert [first[0], second[0]] == [third[0], fourth[0]]  # the same confirmation seeds: they pair
    assert first[1] == {"learning_rate": 1e-4} and third[1] == {"learning_rate": 1e-4, "n_steps": 3}
    assert plain["settings"] == {} and with_["settings"] == {"n_steps": 3}
    assert with_["trials"][0]["hyperparameters"]["n_steps"] == 3 and with_["config"]["extra"] == [["n_steps", 3]]
    assert "as `reproduce baselines` trains DQN in 1 v 1 (with n_steps=3);" in search.confirm_markdown(with_, "cmd")
    json.dumps(with_, allow_nan=False)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ((("learning_rate", 1e-3),), "none the grid varies"),
        ((("n_steps", 3), ("n_steps", 5)), "each hyperparameter once"),
        ((("n_stepz", 3),), "dqn takes no hyperparameter 'n_stepz'"),
    ],
)
def test_with_refuses_a_grid_setting_a_repeat_or_an_unknown_name(extra, message):
    with pytest.raises(ArgumentValueError, match=message):
        search.SearchConfig("dqn", extra=extra)


def test_with_on_the_command_line_is_read_as_typed_values_and_bad_ones_exit_2(capsys, tmp_path):
    with pytest.raises(SystemExit) as stop:
        search.main(["dqn", "--with", "n_steps", "--out", str(tmp_path / "out")])
    assert stop.value.code == 2 and "written key=value" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        search.main(["dqn", "--with", "learning_rate=0.001", "--out", str(tmp_path / "out")])
    assert stop.value.code == 2 and "none the grid varies" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
