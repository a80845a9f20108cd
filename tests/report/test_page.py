"""The results page and replays, without a browser: what is written, what is refused, what recording changes."""

import json

import pytest

from aemadm_arena.cli import main
from aemadm_arena.envs.tank_arena.replay import ReplayError, load_replay, round_size
from aemadm_arena.tournament import TournamentConfig, leaderboard, parse_entrants, read_store, run_tournament
from aemadm_arena.tournament.runner import replays_folder

from .conftest import HOSTILE


def test_recording_changes_no_result(tmp_path):
    config = TournamentConfig(tuple(parse_entrants(["ae", "tracker"])), rounds=6, seed=3)
    plain, with_replays = tmp_path / "plain.sqlite", tmp_path / "recorded.sqlite"
    run_tournament(config, plain, progress=False)
    run_tournament(config, with_replays, progress=False, record=3)
    boards = [json.dumps(leaderboard(*read_store(p)[::2]).to_json(), sort_keys=True) for p in (plain, with_replays)]
    assert boards[0] == boards[1]
    assert not replays_folder(plain).exists()
    assert len(list(replays_folder(with_replays).glob("*.json"))) == 2  # one per match


def test_a_replay_holds_the_stored_rounds(recorded):
    db, _ = recorded
    stored = read_store(db)
    totals = {(r["match_key"], r["round"], r["robot"]): r["total"] for r in stored.rounds}
    for path in replays_folder(db).glob("*.json"):
        replay = load_replay(path)
        assert [r["round"] for r in replay["rounds"]] == [0, 1]
        for r in replay["rounds"]:
            names = [robot["name"] for robot in replay["robots"]]
            assert r["scores"] == pytest.approx([totals[(r["match"], r["round"], n)] for n in names])
            assert r["frames"][-1]["robots"][0][6] == pytest.approx(r["scores"][0], abs=0.01)
            assert round_size(r) / len(r["frames"]) < 200  # bytes per step of a 1 v 1 (about 135)


def test_the_page_is_one_offline_file_with_the_leaderboards_numbers(recorded):
    db, page = recorded
    text = (page / "index.html").read_text()
    assert "http://" not in text.replace("http://www.w3.org/2000/svg", "") and "https://" not in text
    assert "fetch(" not in text and "XMLHttpRequest" not in text
    board = json.loads((page / "leaderboard.json").read_text())
    assert board == json.loads(json.dumps(leaderboard(*read_store(db)[::2]).to_json()))
    assert HOSTILE not in text  # the label is in the page only as escaped JSON text
    assert sorted(p.suffix for p in (page / "replays").iterdir()) == [".html"] * 6


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("{", "not a replay file"),
        ('{"format": "aemadm-arena/replay", "version": 99}', "replay version 99"),
        ('{"format": "something else"}', "not a replay file"),
    ],
)
def test_a_bad_replay_is_one_line_exit_2_nothing_written(tmp_path, capsys, content, message):
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    out = tmp_path / "page"
    assert main(["report", "--replay", str(bad), "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_a_hostile_replay_is_refused_field_by_field(recorded, tmp_path):
    db, _ = recorded
    replay = load_replay(next(replays_folder(db).glob("*.json")))
    frame = replay["rounds"][0]["frames"][1]
    for broken, message in [
        ({**frame, "robots": [["<script>", 0, 0, 0, 0, 0, 0]] * 2}, "must be a number"),
        ({**frame, "robots": [[10**400, 0, 0, 0, 0, 0, 0]] * 2}, "within .* got a 401-digit number"),
        ({**frame, "bullets": [[0, 0, 1, 9]]}, "must be a robot index"),
        ({**frame, "events": {"eval": []}}, "events are some of"),
    ]:
        path = tmp_path / "hostile.json"
        rounds = [{**replay["rounds"][0], "frames": [frame, broken]}]
        path.write_text(json.dumps({**replay, "rounds": rounds}))
        with pytest.raises(ReplayError, match=message):
            load_replay(path)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"arena": {"width": 1e12}}, "arena width must be a finite number within"),
        ({"arena": {"height": 1e308}}, "arena height must be a finite number within"),
        ({"arena": {"width": 10**400}}, "got a 401-digit number"),
        ({"rounds": []}, "rounds must not be empty"),
    ],
)
def test_a_replay_beyond_what_an_arena_holds_is_refused(recorded, tmp_path, capsys, change, message):
    db, _ = recorded
    replay = load_replay(next(replays_folder(db).glob("*.json")))
    changed = {**replay, **change}
    if "arena" in change:
        changed["arena"] = {**replay["arena"], **change["arena"]}
    path = tmp_path / "big.json"
    path.write_text(json.dumps(changed))
    with pytest.raises(ReplayError, match=message):
        load_replay(path)
    assert main(["report", "--replay", str(path), "--out", str(tmp_path / "page")]) == 2
    assert "Traceback" not in capsys.readouterr().err and not (tmp_path / "page").exists()


def test_an_integer_beyond_python_s_digit_limit_is_not_a_replay(tmp_path):
    path = tmp_path / "huge.json"
    path.write_text('{"format": "aemadm-arena/replay", "version": 1, "n": ' + "9" * 5000 + "}")
    with pytest.raises(ReplayError, match="not a replay file"):
        load_replay(path)


def test_report_refuses_what_is_not_a_store_and_writes_nothing(tmp_path, capsys):
    junk = tmp_path / "junk.sqlite"
    junk.write_text("not a database")
    out = tmp_path / "page"
    assert main(["report", "--db", str(junk), "--out", str(out)]) == 2
    assert "junk.sqlite" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.glob(".page*"))


def test_report_refuses_an_unwritable_folder_first(recorded, tmp_path, capsys):
    db, _ = recorded
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["report", "--db", str(db), "--out", str(blocker / "page")]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err


def test_watch_record_writes_a_replay_the_report_shows(tmp_path):
    replay = tmp_path / "round.json"
    gif = tmp_path / "round.gif"
    assert main(["watch", "--max-cycles", "30", "--out", str(gif), "--record", str(replay)]) == 0
    data = load_replay(replay)
    assert len(data["rounds"]) == 1 and len(data["rounds"][0]["frames"]) == 31
    assert main(["report", "--replay", str(replay), "--out", str(tmp_path / "page")]) == 0
    assert (tmp_path / "page" / "index.html").is_file()


def test_markdown_pages_escape_everything_but_the_reports_own_markup():
    from aemadm_arena.report.markdown import to_html

    page = to_html(
        "## A <b>title</b>\n\n| a | b |\n|---|---|\n| `x<y` | **bold** |\n\n- [link](javascript:alert(1)) and "
        "![a figure](figures/f.png)\n"
    )
    assert "<h2>A &lt;b&gt;title&lt;/b&gt;</h2>" in page
    assert "<code>x&lt;y</code>" in page and "<strong>bold</strong>" in page
    assert '<a href="#">link</a>' in page and "javascript" not in page
    assert '<img src="figures/f.png" alt="a figure"' in page
