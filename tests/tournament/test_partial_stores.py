"""Every store opens: the leaderboard of each prefix of a run's matches, in every tournament shape.

A store read while a run writes, left by a kill or a full disk, or a ladder whose new entrant has not played
yet holds a prefix of the run's matches, in the order they were stored. Each is rated on what it identifies.
"""

import shutil
import sqlite3

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.cli import main
from aemadm_arena.tournament import (
    ArenaConfig,
    TournamentConfig,
    leaderboard,
    parse_entrants,
    read_store,
    render,
    run_tournament,
)
from aemadm_arena.tournament.ratings import Pairing, connected_groups, fit_ratings
from aemadm_arena.tournament.sprt import parse_sprt


def entrants(text):
    return tuple(parse_entrants(text))


WEDGE = ArenaConfig(team_sizes=(1, 2), formation="wedge")
SHAPES = {
    "round robin": TournamentConfig(entrants("walls,rammer,spinner"), rounds=2),
    "opponents": TournamentConfig(entrants("walls,sitting-duck"), entrants("tracker,spinner"), rounds=2),
    "1 v k": TournamentConfig(entrants("walls,tracker"), arena=WEDGE, rounds=2),
    "sprt": TournamentConfig(entrants("walls"), entrants("sitting-duck"), rounds=6, sprt=parse_sprt("elo0=0,elo1=50")),
}


def stored_order(db):
    with sqlite3.connect(db) as con:
        return [key for (key,) in con.execute("SELECT match_key FROM matches ORDER BY rowid")]


def keep_only(source, target, keys):
    """A copy of the store ``source`` holding only the matches ``keys``: what a stopped run leaves."""
    shutil.copy(source, target)
    with sqlite3.connect(target) as con:
        marks = ", ".join("?" * len(keys))
        for table in ("rounds", "matches"):
            con.execute(f"DELETE FROM {table} WHERE match_key NOT IN ({marks})", tuple(keys))
    return target


def check_board(typed, played):
    board = typed.to_json()
    rows = board["entrants"]
    for row in rows:
        if row["matches"] == 0:
            assert row["rating"] == {"elo": None, "low": None, "high": None} and row["rank"] is row["group"] is None
    groups = {row["group"] for row in rows if row["group"] is not None}
    for group in groups:
        for pool in ("entrants", "opponents"):
            members = [r for r in rows if r["group"] == group and r["pool"] == pool]
            assert [r["rank"] for r in members] == list(range(1, len(members) + 1))
        members = [r["rating"]["elo"] for r in rows if r["group"] == group]
        assert abs(np.mean(members)) < 1e-6  # mean 0 in each group
    assert bool(groups) == played
    for fmt in ("json", "csv", "table"):
        assert render(typed, fmt)


def ladder(tmp_path):
    db = tmp_path / "ladder.sqlite"
    run_tournament(TournamentConfig(entrants("walls,rammer"), rounds=2), db, progress=False)
    run_tournament(TournamentConfig(entrants("walls,rammer,spinner"), rounds=2), db, progress=False)
    return db


@pytest.mark.parametrize("shape", [*SHAPES, "ladder"])
def test_every_prefix_of_a_run_has_a_leaderboard(shape, tmp_path):
    if shape == "ladder":
        db = ladder(tmp_path)
    else:
        db = tmp_path / "full.sqlite"
        run_tournament(SHAPES[shape], db, progress=False)
    order = stored_order(db)
    for stop in range(len(order) + 1):
        prefix = keep_only(db, tmp_path / f"prefix-{stop}.sqlite", order[:stop])
        config, _, rounds = read_store(prefix)
        check_board(leaderboard(config, rounds), played=stop > 0)


def test_a_store_with_no_match_says_so(tmp_path, capsys):
    db = tmp_path / "full.sqlite"
    run_tournament(SHAPES["round robin"], db, progress=False)
    empty = keep_only(db, tmp_path / "empty.sqlite", [])
    assert main(["leaderboard", "--db", str(empty)]) == 0
    out = " ".join(capsys.readouterr().out.split())  # whatever the terminal's width
    assert "no match played yet (3 entrants: rammer, spinner, walls)" in out and "rank" not in out


def test_a_ladder_newcomer_without_a_match_is_listed_unrated(tmp_path, capsys):
    db = ladder(tmp_path)
    order = stored_order(db)
    before = keep_only(db, tmp_path / "before.sqlite", order[:2])  # the first run's two matches only
    assert main(["leaderboard", "--db", str(before)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "no match yet, so no rating: spinner" in out
    board = leaderboard(*read_store(before)[::2]).to_json()
    assert [(r["label"], r["rank"]) for r in board["entrants"]][-1] == ("spinner", None)


def test_groups_that_never_met_are_rated_apart_and_said_so():
    pairings = [Pairing("a", "b", ((10, 7.0),)), Pairing("c", "d", ((10, 2.0),))]
    fit = fit_ratings(["a", "b", "c", "d", "e"], pairings)
    elo = dict(zip(fit.labels, fit.elo, strict=True))
    assert elo["e"] is None and fit.group == (0, 0, 1, 1, None)
    assert elo["a"] == pytest.approx(-elo["b"]) and elo["a"] > 0 > elo["c"]
    alone = fit_ratings(["a", "b"], pairings[:1])
    assert alone.elo == pytest.approx(fit.elo[:2], rel=1e-7)  # a group's ratings do not depend on the others


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)).filter(lambda p: p[0] != p[1]), max_size=8))
def test_groups_are_the_connected_components(edges):
    labels = [f"e{i}" for i in range(6)]
    pairings = [Pairing(labels[a], labels[b], ((1, 0.5),)) for a, b in edges]
    groups = connected_groups(labels, pairings)
    assert sorted(x for g in groups for x in g) == sorted({labels[i] for edge in edges for i in edge})
    where = {label: g for g, members in enumerate(groups) for label in members}
    assert all(where[p.blue] == where[p.red] for p in pairings)
    fit = fit_ratings(labels, pairings)  # never singular
    assert all((e is None) == (g is None) for e, g in zip(fit.elo, fit.group, strict=True))
