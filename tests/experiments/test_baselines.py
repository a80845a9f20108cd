import dataclasses
import json

import pytest

pytest.importorskip("stable_baselines3")

from aemadm_arena.experiments import baselines

TINY = {"seeds": 1, "steps": 400, "checkpoints": 2, "eval_rounds": 1, "rounds": 1, "max_cycles": 60, "workers": 1}
TINY["arenas"] = tuple(baselines.ARENAS)  # every arena, though the smoke run plays only 1 v 1


@pytest.fixture(scope="module")
def result():
    return baselines.run(baselines.BaselinesConfig.smoke(**TINY))


def test_every_learner_has_a_curve_and_every_entrant_a_row(result):
    for arena in baselines.ARENAS:
        for label in [*baselines.TABULAR, *baselines.DEEP]:
            (run,) = result.training[arena][label]
            assert [steps for steps, _ in run["curve"]] == [200, 400]
            assert all(0 <= ratio <= 1 for _, ratio in run["curve"]) and run["wall_s"] > 0
        table = result.table(arena)
        assert sorted(r["label"] for r in table) == sorted([*baselines.TABULAR, *baselines.DEEP, *baselines.BOTS])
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
    full = dataclasses.replace(result, config=dataclasses.replace(result.config, quick=False))
    assert "AE-MADM ranks" in baselines.markdown(full, "aemadm-arena reproduce baselines")
    json.dumps(result.to_json(), allow_nan=False)
    (path,) = baselines.plot(result, tmp_path)
    assert path.stat().st_size > 10_000


def test_the_arenas_are_named_and_checked():
    assert baselines.BaselinesConfig.smoke().arenas == ("1 v 1",)
    assert baselines.BaselinesConfig().arenas == ("1 v 1", "1 v 2", "1 v 4")
    for bad in (("1 v 3",), (), ("1 v 1", "1 v 1")):
        with pytest.raises(ValueError, match="arenas must be distinct names"):
            baselines.BaselinesConfig(arenas=bad)
