"""Rankings that measure the play: order-free, side-aware, and the same after a ladder."""

import csv
import io
import itertools
import random

import pytest

from aemadm_arena.tournament import (
    ArenaConfig,
    StoreError,
    TournamentConfig,
    leaderboard,
    parse_entrants,
    read_store,
    render,
    run_tournament,
)

BOTS = "walls,rammer,tracker,spinner,sitting-duck"
WEDGE = ArenaConfig(team_sizes=(1, 2), formation="wedge")


def config(entrants, **kw):
    return TournamentConfig(tuple(parse_entrants(entrants)), arena=WEDGE, rounds=6, seeds=2, seed=4, **kw)


@pytest.fixture(scope="module")
def bots(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rank")
    run_tournament(config(BOTS), folder / "forward.sqlite", workers=2, progress=False)
    run_tournament(config(",".join(reversed(BOTS.split(",")))), folder / "reversed.sqlite", workers=2, progress=False)
    return folder


def board(db):
    return leaderboard(*read_store(db)[::2])


def test_listing_the_bots_in_reverse_gives_the_same_leaderboard_byte_for_byte(bots):
    assert render(board(bots / "forward.sqlite"), "json") == render(board(bots / "reversed.sqlite"), "json")


def test_the_rating_order_follows_per_robot_score_ratios_where_their_intervals_separate(bots):
    rows = board(bots / "forward.sqlite").to_json()["entrants"]
    for better, worse in itertools.pairwise(rows):
        a, b = better["score_ratio_per_robot"], worse["score_ratio_per_robot"]
        if a["low"] is not None and b["high"] is not None and (a["low"] > b["high"] or b["low"] > a["high"]):
            assert a["mean"] > b["mean"], (better["label"], worse["label"])
    assert rows[0]["label"] == "walls"


def test_the_formation_advantage_goes_to_the_side_term(bots):
    data = board(bots / "forward.sqlite").to_json()
    side = data["rating_model"]["side_advantage"]
    assert side["elo"] < 0 and side["high"] < 0  # red's two robots against blue's one
    for row in data["entrants"]:
        assert row["sides"]["blue"]["rounds"] == row["sides"]["red"]["rounds"] == 48
        assert row["wins"] + row["draws"] + row["losses"] == row["rounds"] == 96


def test_shuffled_rounds_give_the_same_leaderboard(bots):
    stored, _, rounds = read_store(bots / "forward.sqlite")
    shuffled = list(rounds)
    random.Random(7).shuffle(shuffled)
    assert render(leaderboard(stored, shuffled), "json") == render(leaderboard(stored, rounds), "json")


def test_cross_table_covers_every_pairing_with_its_rounds(bots):
    data = board(bots / "forward.sqlite").to_json()
    cells = {(c["entrant"], c["opponent"]): c for c in data["cross_table"]}
    assert len(cells) == 5 * 4
    walls = cells["walls", "sitting-duck"]
    assert walls["rounds"] == 24 and walls["matches"] == 4
    mirror = cells["sitting-duck", "walls"]["score_ratio_per_robot"]["mean"]
    assert walls["score_ratio_per_robot"]["mean"] > 0.5 > mirror
    assert walls["score_ratio_per_robot"]["low"] < walls["score_ratio_per_robot"]["high"]


def test_a_ladder_plays_only_the_new_pairings_and_equals_a_fresh_run(bots, tmp_path):
    db = tmp_path / "ladder.sqlite"
    assert run_tournament(config("walls,rammer,tracker"), db, progress=False) == (12, 12)
    lines = []
    played, total = run_tournament(config("sitting-duck,walls,spinner,rammer,tracker"), db, progress=False,
                                   log=lines.append)  # fmt: skip
    assert (played, total) == (28, 40)
    assert lines[0].startswith("plan: 40 matches of 6 rounds")
    assert "'sitting-duck', 'spinner' added" in lines[1] and "12 of 40 matches were already played" in lines[1]
    assert render(board(db), "json") == render(board(bots / "forward.sqlite"), "json")


def test_a_ladder_cannot_drop_an_entrant_or_change_anything_else(tmp_path):
    db = tmp_path / "ladder.sqlite"
    run_tournament(config("walls,rammer"), db, progress=False)
    before = db.read_bytes()
    with pytest.raises(StoreError, match="this run lacks rammer"):
        run_tournament(config("walls,tracker"), db, progress=False)
    with pytest.raises(StoreError, match="rounds: store has 6, this run 7"):
        run_tournament(TournamentConfig(tuple(parse_entrants("walls,rammer,tracker")), arena=WEDGE, rounds=7,
                                        seeds=2, seed=4), db, progress=False)  # fmt: skip
    with pytest.raises(StoreError, match="round robin cannot become"):
        run_tournament(config("walls,rammer", opponents=tuple(parse_entrants("tracker"))), db, progress=False)
    assert db.read_bytes() == before


def test_one_match_of_one_session_has_no_interval_and_prints_a_dash(tmp_path):
    db = tmp_path / "one.sqlite"
    run_tournament(TournamentConfig(tuple(parse_entrants("walls")), tuple(parse_entrants("tracker")), rounds=5), db,
                   progress=False)  # fmt: skip
    data = board(db)
    assert all(row.score_ratio_per_robot.low is None for row in data.entrants)
    assert all(row.rating.low is None for row in data.entrants)
    assert data.rating_model.side_advantage is None
    rows = list(csv.reader(io.StringIO(render(data, "csv"))))
    header = rows[0]
    for row in rows[1:3]:
        assert row[header.index("rating 95% CI")] == "-" and row[header.index("per robot 95% CI")] == "-"


def test_against_opponents_the_two_pools_are_ranked_apart(tmp_path):
    db = tmp_path / "vs.sqlite"
    config = TournamentConfig(tuple(parse_entrants("walls,sitting-duck")), tuple(parse_entrants("tracker,spinner")),
                              rounds=3, seeds=2)  # fmt: skip
    run_tournament(config, db, progress=False)
    rows = board(db).to_json()["entrants"]
    assert [(r["pool"], r["rank"]) for r in rows] == [("entrants", 1), ("entrants", 2), ("opponents", 1),
                                                      ("opponents", 2)]  # fmt: skip
    assert rows[0]["label"] == "walls"
