import json

import numpy as np
import pytest

from aemadm_arena.experiments import migration
from aemadm_arena.experiments._common import job_seed, summarize

TINY = {"seeds": 3, "budgets": {4: 400}, "curve_points": 20}


def test_optimum_of_the_tracked_moves():
    assert migration.optimum(4) == pytest.approx(1000.0)
    assert migration.optimum(10) == pytest.approx(1000.0 * 0.9**8)


def test_same_results_on_any_worker_count():
    one = migration.run(migration.MigrationConfig(workers=1, **TINY))
    two = migration.run(migration.MigrationConfig(workers=2, **TINY))
    assert one.steps == two.steps and one.episodes == two.episodes
    for label, curves in one.curves[4].items():
        np.testing.assert_array_equal(curves, two.curves[4][label])


def test_convergence_definition_on_a_run():
    out = migration.run_one(migration.MigrationRun(4, 0, 0), migration.MigrationConfig(workers=1, **TINY))
    steps, curve = out["steps"], out["curve"]
    assert np.isfinite(steps) and 1 <= steps <= 400
    assert abs(curve[-1] - 1000.0) <= 50.0
    assert 1 <= out["episodes"] <= steps  # at least one step per episode


def test_paper_annealing_never_converges():
    label = "Boltzmann + SA (paper Eq 5)"
    assert label in {m.label for m in migration.METHODS}
    result = migration.run(migration.MigrationConfig(workers=1, **TINY))
    assert all(x == float("inf") for x in result.steps[4][label])


def test_reproduce_writes_json_markdown_and_pngs(tmp_path):
    result = migration.run(migration.MigrationConfig(workers=1, **TINY))
    paths = migration.plot(result, tmp_path)
    assert [p.suffix for p in paths] == [".png"] and paths[0].stat().st_size > 10_000
    text = migration.markdown(result, "cmd")
    assert "| AE (repaired Eq 21) |" in text and "| 12 |" in text and "`cmd`" in text
    data = result.to_json()
    json.dumps(data)  # finite numbers or null only
    assert set(data["results"][4]) == {m.label for m in migration.METHODS}
    assert len(data["comparisons"][4]) == len(migration.METHODS) + 1  # AE vs the others, Boltzmann vs both eps
    assert all(0 <= c["p"] <= c["p_holm"] <= 1 for c in data["comparisons"][4])
    assert "The paper's claims on 4 layers" in text and "AE's exploration helps" in text


def test_a_quick_report_says_so_first_and_gives_no_verdict_without_a_significant_test():
    result = migration.run(migration.MigrationConfig.smoke(workers=1, seeds=2, budgets={4: 400}, curve_points=20))
    text = migration.markdown(result, "aemadm-arena reproduce migration --quick")
    assert text.startswith("> **Smoke run**")
    assert "Not reproduced" not in text  # a non-significant test says "too few runs to tell" instead
    assert "Too few runs to tell" in text


def test_epsilon_used_is_recorded_for_epsilon_based_methods_only():
    result = migration.run(migration.MigrationConfig(workers=1, **TINY))
    assert np.isfinite(result.epsilons[4]["AE (repaired Eq 21)"][:, -1]).all()
    assert np.isnan(result.epsilons[4]["UCB1 (c = 1)"]).all()
    assert (result.epsilons[4]["AE ablation: epsilon = 0 (greedy)"][:, -1] == 0).all()


def test_job_seeds_depend_on_the_key_only():
    assert job_seed(1, (4, 0)) == job_seed(1, (4, 0)) != job_seed(1, (4, 1))
    assert job_seed(1, (4, 0)) != job_seed(2, (4, 0))


def test_bootstrap_summary():
    s = summarize([1.0, 2.0, 3.0, 4.0, 100.0], seed=0)
    assert s.median == 3.0 and s.low <= 3.0 <= s.high and s.n_finite == 5
    censored = summarize([1.0, float("inf"), float("inf")], seed=0)
    assert censored.median == float("inf") and censored.n_finite == 1 and censored.format().startswith("never")
    with pytest.raises(ValueError, match="empty"):
        summarize([])


def test_bad_config():
    with pytest.raises(ValueError, match="seeds must be >= 1"):
        migration.MigrationConfig(seeds=0)
    with pytest.raises(ValueError, match="budgets must map"):
        migration.MigrationConfig(budgets={5: 1000})
