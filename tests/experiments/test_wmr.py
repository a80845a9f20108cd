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


def test_fixed_beta_baselines_converge_on_the_simulator():
    result = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    for method in wmr.FIXED_BETAS:
        assert all(np.isfinite(result.steps[method]["nominal"]))


def test_report_json_and_plot(tmp_path):
    result = wmr.run(wmr.WMRConfig(workers=1, **TINY))
    text = wmr.markdown(result, "cmd")
    assert "| AE-MADM |" in text and "| 148 |" in text and "Paired comparisons" in text
    json.dumps(result.to_json(), allow_nan=False)
    (path,) = wmr.plot(result, tmp_path)
    assert path.stat().st_size > 10_000


def test_bad_config():
    with pytest.raises(ValueError, match="train_episodes must be >= 1"):
        wmr.WMRConfig(train_episodes=0)
