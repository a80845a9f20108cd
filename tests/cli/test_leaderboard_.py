"""``aemadm-arena leaderboard``: the table, the JSON and the plots."""

import json

from aemadm_arena.cli import main


def test_leaderboard_json_with_plots_stays_json_on_stdout(tmp_path, capsys):
    db = str(tmp_path / "t.sqlite")
    assert main(["tournament", "--entrants", "walls,sitting-duck", "--rounds", "20", "--db", db]) == 0
    capsys.readouterr()
    assert main(["leaderboard", "--db", db, "--format", "json", "--plot", str(tmp_path / "plots")]) == 0
    out, err = capsys.readouterr()
    board = json.loads(out)
    assert [e["rank"] for e in board["entrants"]] == [1, 2]
    assert "plot: " in err and (tmp_path / "plots" / "score_ratio.png").is_file()
    assert not [p for p in (tmp_path / "plots").iterdir() if p.name.startswith(".")]  # no temporary file left
