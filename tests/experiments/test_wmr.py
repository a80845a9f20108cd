import json

import numpy as np
import pytest

from aemadm_arena.experiments import wmr

TINY = {"seeds": 2, "tests_per_seed": 2, "train_episodes": 3}


def test_same_results_on_any_worker_count():
    one = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    two = wmr.run(wmr.WMRConfig(workers=2, **TINY))
    assert one.steps == two.steps and one.train_lengths == two.train_lengths
    for method in wmr.METHODS:
        np.testing.assert_array_equal(one.curves[method], two.curves[method])


def test_every_method_is_tested_on_the_same_poses_on_both_plants():
    result = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    for method in wmr.METHODS:
        for plant in wmr.PLANTS:
            assert len(result.steps[method][plant]) == 4
    assert result.curves["AE-MADM"].shape == (4, 401, 2)
    assert all(len(lengths) == 3 for lengths in result.train_lengths["AE-MADM"])
    assert all(len(eps) == 3 and all(0 <= e <= 1 for e in eps) for eps in result.train_epsilons["AE-MADM"])
    assert result.train_epsilons["Softmax-SA"] == [[None] * 3] * 2
    assert result.clusters == [0, 0, 1, 1]


def test_fixed_beta_baselines_converge_on_the_simulator():
    result = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    for method in wmr.FIXED_BETAS:
        assert all(np.isfinite(result.steps[method]["nominal"]))


def test_report_json_and_plot(tmp_path):
    result = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    text = wmr.markdown(result, "cmd")
    assert "| AE-MADM |" in text and "| 148 |" in text and "Paired comparisons" in text
    assert "epsilon-greedy, eps = 0.95 random" in text and "AE-MADM ablation: epsilon = 0" in text
    assert "The paper's claims" in text and "scale-only" in text
    data = result.to_json()
    json.dumps(data, allow_nan=False)
    assert len(data["comparisons"]) == 2 * (len(wmr.METHODS) + 1)
    assert all("per-training medians" in c["test"] for c in data["comparisons"])
    paths = wmr.plot(result, tmp_path)
    assert [p.name for p in paths] == ["wmr_feature_error.png", "wmr_epsilon.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_a_quick_report_starts_with_the_smoke_banner():
    result = wmr.run(wmr.WMRConfig.smoke(workers=1, **TINY))
    assert wmr.markdown(result, "cmd --quick").startswith("> **Smoke run**")


def test_bad_config():
    with pytest.raises(ValueError, match="train_episodes must be >= 1"):
        wmr.WMRConfig(train_episodes=0)
