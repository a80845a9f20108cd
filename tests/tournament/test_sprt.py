import math

import pytest

from aemadm_arena.cli import main
from aemadm_arena.tournament import TournamentConfig, leaderboard, parse_entrants, read_store, render, run_tournament
from aemadm_arena.tournament.sprt import SPRT, parse_sprt


def test_llr_and_bounds_by_hand():
    test = SPRT(elo0=0, elo1=100, alpha=0.05, beta=0.1)
    s1 = 1 / (1 + 10 ** (-100 / 400))
    outcomes = [1.0, 0.5, 0.25]
    expected = 1.75 * math.log(s1 / 0.5) + 1.25 * math.log((1 - s1) / 0.5)
    assert test.llr(outcomes) == pytest.approx(expected)
    assert test.bounds == pytest.approx((math.log(0.1 / 0.95), math.log(0.9 / 0.05)))
    assert test.decision(outcomes) is None
    assert test.decision([1.0] * 40) == "H1" and test.decision([0.0] * 40) == "H0"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("elo0=0", "needs elo1"),
        ("elo0=5,elo1=1", "elo0 < elo1"),
        ("elo0=0,elo1=5,alpha=0.7", "alpha must be in"),
        ("elo0=0,elo1=x", "elo1 must be a number"),
        ("elo=0,elo1=5", "takes elo0=E0"),
    ],
)
def test_bad_sprt_text_is_one_line_naming_the_flag(text, message):
    with pytest.raises(ValueError, match=message):
        parse_sprt(text)


def test_walls_beats_sitting_duck_decided_well_before_200_rounds_and_stored_resumable(tmp_path):
    entrant, opponent = parse_entrants("walls"), parse_entrants("sitting-duck")
    config = TournamentConfig(tuple(entrant), tuple(opponent), rounds=200, sprt=parse_sprt("elo0=0,elo1=50"))
    db = tmp_path / "sprt.sqlite"
    assert run_tournament(config, db, progress=False) == (1, 1)
    stored, _, rounds = read_store(db)
    board = leaderboard(stored, rounds)
    sprt = board.sprt
    assert sprt["decision"] == "H1" and sprt["llr"] >= sprt["upper_bound"] and sprt["rounds"] < 100
    assert len({r["round"] for r in rounds}) == sprt["rounds"]
    text = " ".join(render(board, "table").split())
    assert f"up to 200 rounds, {sprt['rounds']} played (SPRT)" in text
    assert f"after {sprt['rounds']} rounds the log-likelihood ratio is {sprt['llr']:.3f}, at or above the upper" in text
    assert run_tournament(config, db, progress=False) == (0, 1)  # decided and stored: nothing replayed
    again = tmp_path / "again.sqlite"
    run_tournament(config, again, progress=False)
    assert leaderboard(*read_store(again)[::2]) == board


def test_sprt_needs_one_entrant_one_opponent(tmp_path, capsys):
    argv = ["tournament", "--entrants", "walls,tracker", "--opponents", "rammer", "--sprt", "elo0=0,elo1=5"]
    assert main([*argv, "--db", str(tmp_path / "t.sqlite")]) == 2
    assert "--sprt needs exactly one --entrants" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["tournament", "--entrants", "walls", "--opponents", "rammer", "--sprt", "elo0=9,elo1=5"])
    assert exc.value.code == 2 and "elo0 < elo1" in capsys.readouterr().err
