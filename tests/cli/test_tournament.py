"""``aemadm-arena tournament``: a store played, refused when it is not one."""

from aemadm_arena.cli import main


def test_a_db_that_is_a_directory_or_not_ours_is_refused_and_left_alone(tmp_path, capsys):
    assert main(["tournament", "--entrants", "ae,madm", "--rounds", "1", "--db", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    junk = tmp_path / "junk.sqlite"
    junk.write_text("not sqlite")
    assert main(["tournament", "--entrants", "ae,madm", "--rounds", "1", "--db", str(junk)]) == 2
    assert "not an SQLite file" in capsys.readouterr().err and junk.read_text() == "not sqlite"


def test_tournament_then_leaderboard_and_train(tmp_path, capsys):
    db = str(tmp_path / "t.sqlite")
    argv = ["tournament", "--entrants", "ae-madm,epsilon-greedy", "--rounds", "2", "--db", db]
    assert main(argv) == 0
    assert "2 matches played now" in capsys.readouterr().out
    assert main(["leaderboard", "--db", db, "--format", "csv"]) == 0
    assert capsys.readouterr().out.startswith("rank,entrant,rating")
    assert main(["leaderboard", "--db", db, "--plot", str(tmp_path / "plots")]) == 2  # 2 rounds: no session curve
    assert "the curves need 2 sessions of 10 rounds" in capsys.readouterr().err
    assert not (tmp_path / "plots").exists()
    assert main(["train", "ae", "--rounds", "2", "--out", str(tmp_path / "ae.npz")]) == 0
    import aemadm_arena.agents as agents

    assert agents.load(tmp_path / "ae.npz").q.any()


def test_a_v1_tournament_ranks_a_v1_policy_beside_bots_and_tabular_learners(tmp_path, capsys):
    import json

    import pytest

    pytest.importorskip("stable_baselines3")
    from aemadm_arena.agents.deep import DeepAgent
    from aemadm_arena.training.marl import actor_spaces

    policy = DeepAgent("ppo", *actor_spaces(), seed=0)
    policy.env_id = "aemadm_arena/tank_arena-v1"
    policy.save(tmp_path / "v1.npz")
    db = str(tmp_path / "v1.sqlite")
    entrants = f"{tmp_path / 'v1.npz'},tracker,ae-madm"
    argv = ["tournament", "--entrants", entrants, "--rounds", "1", "--max-cycles", "60", "--team-sizes", "1,2",
            "--arena-version", "1", "--db", db]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    assert main(["leaderboard", "--db", db, "--format", "json"]) == 0
    board = json.loads(capsys.readouterr().out)
    assert board["config"]["arena"]["version"] == 1
    assert {row["label"] for row in board["entrants"]} == {str(tmp_path / "v1.npz"), "tracker", "ae-madm"}
    argv = ["tournament", "--entrants", entrants, "--rounds", "1", "--db", str(tmp_path / "v0.sqlite")]
    assert main(argv) == 2  # the v1 policy in a v0 arena: one line, nothing written
    assert "was made for 'aemadm_arena/tank_arena-v1'" in capsys.readouterr().err
    assert not (tmp_path / "v0.sqlite").exists()
