import json

import pytest
from _support import recorded

from aemadm_arena.experiments import transfer

TINY = recorded.TINY["transfer"]


@pytest.fixture(scope="module")
def result():
    return transfer.run(transfer.TransferConfig.smoke(**TINY))


def test_both_groups_have_both_sides_per_seed_in_both_readings(result):
    for group in transfer.GROUPS:
        for side in ("with TF", "without TF"):
            runs = result.runs[group][side]
            assert len(runs) == 2
            for r in runs:
                assert 0 <= r["eq28"]["all"] <= r["per_robot"]["all"] <= 1  # red's team total >= its mean robot


def test_report_json_and_plot(result, tmp_path):
    text = transfer.markdown(result, "aemadm-arena reproduce transfer --quick")
    assert text.startswith("> **Smoke run**") and "| 1 v 2 | with TF |" in text and "first 220 rounds" in text
    # 10-round fights have no phase after round 220: neither phase claim is judged
    assert text.count("not tested in a smoke run: its fights are 10 rounds") == 2 and "| - |" in text
    assert "Sub-task pre-training (Algorithm 1) converged for" in text
    assert [len(result.comparisons(g)) for g in transfer.GROUPS] == [1, 1]
    json.dumps(result.to_json(), allow_nan=False)
    (path,) = transfer.plot(result, tmp_path)
    assert path.stat().st_size > 10_000


def test_results_are_the_recorded_ones_that_the_committed_results_were_made_with(result):
    """Fails when the code's results move: regenerate docs/results/transfer and run recorded.py with it."""
    assert recorded.digest(result) == recorded.recorded("transfer")
