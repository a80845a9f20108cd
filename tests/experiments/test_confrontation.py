import json

import numpy as np
import pytest
from _support import recorded

from aemadm_arena.experiments import confrontation
from aemadm_arena.scoring import session_ratios

TINY = recorded.TINY["confrontation"]


@pytest.fixture(scope="module")
def result():
    return confrontation.run(confrontation.ConfrontationConfig.smoke(**TINY))


def test_every_learner_of_every_figure_fights_once_per_seed(result):
    for figure, f in confrontation.FIGURES.items():
        assert set(result.fights[figure]) == set(f.fought)
        for learner in f.learners:
            runs = result.runs(figure, learner)
            assert len(runs) == 2 and all(0 <= r["ratio"] <= 1 and len(r["sessions"]) == 1 for r in runs)
    reading = "Fig 6 (eps = 0.05), score reward"
    assert result.runs(reading, "AE-MADM") is result.fights["Fig 6 (eps = 0.05)"]["AE-MADM"]  # borrowed
    assert len(result.pretraining) == 2 and set(result.pretraining[0]) == {"attack", "evade", "avoid_collision"}


def test_fig5_has_epsilon_decreasing_and_figs_7_8_compare_the_papers_pairs():
    assert "epsilon-decreasing" in confrontation.FIGURES["Fig 5"].learners
    paper = [(c.a, c.b) for c in confrontation.claims("Fig 6 (eps = 0.05)") if c.paper and c.measure == "fluctuation"]
    assert paper == [("AE-MADM", "epsilon-decreasing"), ("AE-MADM", "softmax-greedy")]
    extra = [c.b for c in confrontation.claims("Fig 6 (eps = 0.05)") if not c.paper]
    assert {"VDBE", "UCB", "AE-MADM ablation: epsilon = 0", "AE", "MADM"} <= set(extra)
    fig5 = [(c.a, c.b) for c in confrontation.claims("Fig 5") if c.paper and c.measure == "ratio"]
    assert ("epsilon-decreasing", "AE") in fig5 and ("AE-MADM", "epsilon-decreasing") in fig5


def test_single_table_learners_learn_the_readings_reward():
    from aemadm_arena.experiments._arena import learner_entrant

    assert dict(learner_entrant("AE", None, reward="subtasks").params)["reward"] == "subtasks"
    assert "reward" not in dict(learner_entrant("AE", None, reward="score").params)
    with pytest.raises(ValueError, match="reward must be"):
        learner_entrant("AE", None, reward="env")


def test_the_report_starts_with_the_smoke_banner_and_names_every_claim(result, tmp_path):
    text = confrontation.markdown(result, "aemadm-arena reproduce confrontation --quick")
    assert text.startswith("> **Smoke run**")
    assert "AE adds to MADM" in text and "fluctuates less than AE's" in text and "VDBE" in text
    assert "(Fig 7)" in text and "(Fig 8)" in text and "score reward" in text and "robots learning" in text
    assert "Algorithm 1 converged for" in text
    data = result.to_json()
    json.dumps(data, allow_nan=False)
    assert set(data["comparisons"]) == set(confrontation.FIGURES)
    assert all(set(by) == {"paper", "extra"} for by in data["comparisons"].values())
    paths = confrontation.plot(result, tmp_path)
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_same_results_on_any_worker_count(result):
    two = confrontation.run(confrontation.ConfrontationConfig.smoke(**{**TINY, "workers": 2}))
    one_json, two_json = result.to_json(), two.to_json()
    assert one_json.pop("config")["workers"] == 1 and two_json.pop("config")["workers"] == 2
    assert one_json == two_json


def test_session_ratio_hand_example():
    blue, red = np.array([3.0, 1.0, 0.0, 0.0]), np.array([1.0, 1.0, 0.0, 0.0])
    np.testing.assert_allclose(session_ratios(blue, red, 2), [4 / 6, 0.5])  # nobody scored: 0.5


def test_results_are_the_recorded_ones_that_the_committed_results_were_made_with(result):
    """Fails when the code's results move: regenerate docs/results/confrontation and run recorded.py with it."""
    assert recorded.digest(result) == recorded.recorded("confrontation")
