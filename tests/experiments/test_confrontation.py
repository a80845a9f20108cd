import json

import numpy as np
import pytest

from aemadm_arena.experiments import confrontation
from aemadm_arena.experiments._arena import session_ratios

TINY = {"seeds": 2, "rounds": 10, "train_rounds": 2, "pretrain_blocks": 1, "workers": 1}


@pytest.fixture(scope="module")
def result():
    return confrontation.run(confrontation.ConfrontationConfig.smoke(**TINY))


def test_every_learner_of_every_figure_fights_once_per_seed(result):
    for figure, (_, learners) in confrontation.FIGURES.items():
        assert set(result.fights[figure]) == set(learners)
        for runs in result.fights[figure].values():
            assert len(runs) == 2 and all(0 <= r["ratio"] <= 1 and len(r["sessions"]) == 1 for r in runs)


def test_the_report_starts_with_the_smoke_banner_and_names_every_claim(result, tmp_path):
    text = confrontation.markdown(result, "aemadm-arena reproduce confrontation --quick")
    assert text.startswith("> **Smoke run**")
    assert "AE adds to MADM" in text and "fluctuates less than AE's" in text and "VDBE" in text
    data = result.to_json()
    json.dumps(data, allow_nan=False)
    assert set(data["comparisons"]) == set(confrontation.FIGURES)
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
