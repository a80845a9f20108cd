import csv
import io
import json

import pytest

from aemadm_arena.tournament import (
    Leaderboard,
    TournamentConfig,
    leaderboard,
    parse_entrants,
    plot,
    read_store,
    render,
    run_tournament,
)


@pytest.fixture(scope="module")
def board(tmp_path_factory):
    db = tmp_path_factory.mktemp("lb") / "t.sqlite"
    entrants = tuple(parse_entrants("ae-madm,sitting-duck"))
    run_tournament(TournamentConfig(entrants, rounds=12, seeds=2, seed=1), db, progress=False)
    stored, _, rounds = read_store(db)
    return leaderboard(stored, rounds), rounds


def test_score_ratio_hand_check_from_the_rounds(board):
    data, rounds = board
    row = next(r for r in data.entrants if r.label == "ae-madm")
    ratios = []
    for key in sorted({r["match_key"] for r in rounds}):
        mine = [r for r in rounds if r["match_key"] == key]
        own = sum(r["total"] for r in mine if r["entrant"] == "ae-madm")
        other = sum(r["total"] for r in mine if r["entrant"] != "ae-madm")
        ratios.append(own / (own + other))
    assert row.score_ratio.mean == pytest.approx(sum(ratios) / len(ratios))
    assert row.score_ratio.low <= row.score_ratio.mean <= row.score_ratio.high
    assert row.matches == 4 and row.rounds == 48
    assert len(row.sessions) == 2  # 12 rounds: a full session and a partial one


def test_a_sitting_duck_ranks_last(board):
    data, _ = board
    assert [r.label for r in data.entrants] == ["ae-madm", "sitting-duck"]


def test_json_is_stable_csv_has_a_header_and_table_renders(board, tmp_path):
    data, _ = board
    text = render(data, "json")
    assert Leaderboard.from_json(json.loads(text)) == data  # the JSON is the whole leaderboard
    assert text == render(Leaderboard.from_json(json.loads(text)), "json")
    rows = list(csv.reader(io.StringIO(render(data, "csv"))))
    assert rows[0][:3] == ["rank", "entrant", "rating"] and rows[3] == []  # two entrants, then the cross table
    assert rows[4][:3] == ["entrant", "opponent", "score ratio per robot"] and len(rows) == 4 + 1 + 2
    assert "ae-madm" in render(data, "table")
    paths = plot(data, tmp_path)
    assert [p.name for p in paths] == ["score_ratio.png", "fluctuation.png"]


def test_labels_are_plain_text_markup_and_control_characters_shown_not_obeyed(tmp_path):
    from aemadm_arena.tournament import from_toml

    toml = tmp_path / "e.toml"
    toml.write_text('["[/bold]"]\nagent = "walls"\n\n["red\\u001b[31mtext"]\nagent = "sitting-duck"\n')
    db = tmp_path / "t.sqlite"
    run_tournament(TournamentConfig(tuple(from_toml(toml)), rounds=1), db, progress=False)
    table = render(leaderboard(*read_store(db)[::2]), "table")
    assert "[/bold]" in table and "\x1b" not in table and "red\\x1b[31mtext" in table


def test_a_toml_file_nested_too_deep_is_one_line(tmp_path):
    from aemadm_arena.tournament import EntrantError, from_toml

    toml = tmp_path / "deep.toml"
    toml.write_text("[a]\nagent = " + "[" * 2000 + "]" * 2000 + "\n")
    with pytest.raises(EntrantError, match="nested too deeply"):
        from_toml(toml)


def test_a_plot_that_fails_half_written_leaves_the_old_one_whole(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    db = tmp_path / "t.sqlite"
    run_tournament(TournamentConfig(tuple(parse_entrants("walls,sitting-duck")), rounds=20), db, progress=False)
    data = leaderboard(*read_store(db)[::2])
    old = plot(data, tmp_path / "plots")[0].read_bytes()

    def full_disk(self, path, **kw):
        with open(path, "wb") as f:
            f.write(b"\x89PNG half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", full_disk)
    with pytest.raises(OSError, match="No space left"):
        plot(data, tmp_path / "plots")
    assert (tmp_path / "plots" / "score_ratio.png").read_bytes() == old
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == ["fluctuation.png", "score_ratio.png"]
