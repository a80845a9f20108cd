import json
import subprocess
import sys

import pytest

from aemadm_arena.cli import main


def test_list_names_envs_agents_and_experiments(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in (
        "aemadm_arena/Migration-v0",
        "aemadm_arena/TankDuel-v0",
        "aemadm_arena/WMRServoReal-v0",
        "ae-madm",
        "rammer",
        "migration",
        "wmr",
    ):
        assert name in out


def test_reproduce_migration_quick(tmp_path, capsys):
    assert main(["reproduce", "migration", "--quick", "--seeds", "1", "--workers", "1", "--out", str(tmp_path)]) == 0
    written = capsys.readouterr().out.split()
    assert any(p.endswith("migration.md") for p in written)
    assert (tmp_path / "migration" / "figures").is_dir()
    # every reproduction writes its page: the report's headings and tables, its figures
    page = (tmp_path / "migration" / "index.html").read_text()
    report = (tmp_path / "migration" / "migration.md").read_text()
    heading = next(line for line in report.splitlines() if line.startswith("## "))
    assert f"<h2>{heading[3:]}</h2>" in page and "<table>" in page and "<blockquote>" in page
    for figure in (tmp_path / "migration" / "figures").iterdir():
        assert f'src="figures/{figure.name}"' in page


def test_watch_records_a_gif(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    out = tmp_path / "match.gif"
    assert main(["watch", "--team-sizes", "1,2", "--max-cycles", "40", "--every", "5", "--out", str(out)]) == 0
    from PIL import Image

    with Image.open(out) as gif:
        assert gif.n_frames == 9  # the start and every 5th of 40 steps
    assert "blue_0" in capsys.readouterr().out


def test_watch_fields_a_bot_with_the_types_a_tournament_gives_it(tmp_path):
    import argparse

    import aemadm_arena.agents as agents
    from aemadm_arena.cli.watch import _arena_types
    from aemadm_arena.envs import tank_arena_v0
    from aemadm_arena.tournament.entrants import parse_spec

    def types(blue, red, obs_type=None, action_type=None):
        args = argparse.Namespace(obs_type=obs_type, action_type=action_type)
        return _arena_types(args, parse_spec(blue), parse_spec(red))

    assert types("tracker", "rammer") == ("paper", "paper")  # ArenaConfig's defaults: the bots that score
    assert types("tracker", "rammer", obs_type="vector") == ("vector", "paper")
    env = tank_arena_v0.parallel_env(action_type="full")
    agents.make("ae", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "ae.npz")
    assert types(str(tmp_path / "ae.npz"), "tracker") == ("paper", ("full", "paper"))  # the bot keeps its own


def test_watch_refuses_other_video_formats(capsys):
    assert main(["watch", "--out", "match.avi"]) == 2
    assert "--out must name a .gif or .mp4 file" in capsys.readouterr().err


def test_watch_records_an_mp4(tmp_path, monkeypatch):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    out = tmp_path / "match.mp4"
    assert main(["watch", "--max-cycles", "40", "--every", "4", "--out", str(out)]) == 0
    frames = imageio_ffmpeg.read_frames(str(out))
    meta = next(frames)
    assert meta["size"] == (800, 628) and sum(1 for _ in frames) == 11  # the start and every 4th of 40 steps


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["watch", "--team-sizes", "1x2"], "expected two integers"),
        (["reproduce", "migration", "--seeds", "0"], "expected a positive integer"),
        (["reproduce", "nothing"], "invalid choice"),
        (["bogus"], "invalid choice"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_python_dash_m_entry_point():
    done = subprocess.run([sys.executable, "-m", "aemadm_arena", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("aemadm-arena ")


BAD = [
    (["watch", "--blue", "trackr"], "did you mean 'tracker'"),
    (["watch", "--team-sizes", "0,1"], "each team size must be 1 to 8"),
    (["watch", "--seed", "-1"], "expected an integer >= 0"),
    (["reproduce", "wmr", "--workers", "0"], "expected a positive integer"),
    (["tournament"], "--entrants or --entrants-file is required"),
    (["tournament", "--entrants", "ae-madm,aee"], "--entrants: entrant 'aee': unknown agent"),
    (["tournament", "--entrants", "ae,ae"], "used twice"),
    (["tournament", "--entrants", "ae,madm", "--team-sizes", "1,9"], "each team size must be 1 to 8"),
    (["tournament", "--entrants", "ae,madm", "--formation", "blob"], "expected one of line, column"),
    (["tournament", "--entrants", "ae,madm", "--rounds", "0"], "expected a positive integer"),
    (["tournament", "--entrants", "ae,madm", "--seeds", "0"], "expected a positive integer"),
    (["tournament", "--entrants", "ae,madm", "--seed", "-1"], "expected an integer >= 0"),
    (["tournament", "--entrants", "epsilon-greedy:sigma=1,ae"], "takes no parameter 'sigma'"),
    (["tournament", "--entrants", "ae"], "round robin needs at least two entrants"),
    (["tournament", "--entrants", "ae,madm", "--backend", "spark"], "invalid choice"),
    (["leaderboard", "--db", "no/such.sqlite"], "does not exist"),
    (["leaderboard", "--format", "xml"], "invalid choice"),
    (["train", "ae"], "the following arguments are required: --out"),
    (["train", "ae", "--out", "x.txt"], "--out must name a .npz file"),
    (["train", "ucb", "--subtasks", "--out", "x.npz"], "--subtasks pre-trains sub-task tables for madm and ae-madm"),
    (["train", "ae", "--team-sizes", "2,2", "--out", "x.npz"], "--team-sizes must be 1,k"),
    (["train", "nope", "--out", "x.npz"], "unknown agent 'nope'"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_every_subcommand_answers_bad_arguments_in_one_line_with_status_2(argv, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    done = subprocess.run([sys.executable, "-m", "aemadm_arena", *argv], capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert message in done.stderr
    assert done.stderr.startswith("usage:")
    assert not (tmp_path / "results").exists() and not (tmp_path / "x.npz").exists()  # nothing written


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


@pytest.mark.parametrize("out", ["", "a-file"])
def test_reproduce_checks_its_output_folder_before_any_work(out, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a-file").write_text("x")
    assert main(["reproduce", "wmr", "--out", out]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and ("empty path" in err or "is a file, not a folder" in err)


def test_a_reproduction_replaces_its_folder_whole_and_a_failed_one_keeps_the_old(tmp_path, monkeypatch):
    from aemadm_arena.experiments import migration

    out = tmp_path / "m"
    assert main(["reproduce", "migration", "--quick", "--seeds", "1", "--workers", "1", "--out", str(out)]) == 0
    before = (out / "migration" / "migration.json").read_bytes()

    def broken_plot(result, folder):
        raise OSError("disk full")

    monkeypatch.setattr(migration, "plot", broken_plot)
    with pytest.raises(OSError, match="disk full"):
        migration.reproduce(out / "migration", quick=True, seeds=1, workers=1)
    assert (out / "migration" / "migration.json").read_bytes() == before
    names = sorted(p.name for p in out.iterdir())  # no staging folder left behind; the finished jobs kept
    assert len(names) == 2 and names[0].startswith(".migration.migration.jobs-") and names[1] == "migration"
    monkeypatch.undo()
    assert main(["reproduce", "migration", "--quick", "--seeds", "1", "--workers", "1", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["migration"]  # done: the kept jobs go
    assert (out / "migration" / "migration.json").read_bytes() == before


def test_every_flag_of_every_subcommand_has_help_and_no_rest_markup():
    from aemadm_arena.cli import _parser

    parser, subcommands = _parser()
    assert "``" not in parser.format_help()
    for name, sub in subcommands.items():
        text = sub.format_help()
        assert "``" not in text and ":mod:" not in text, name
        for action in sub._actions:
            assert action.help, f"{name} {action.dest} has no help"


def test_watch_follows_the_agents_and_says_who_won(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    import aemadm_arena.agents as agents
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(action_type="full")
    agents.make("ae", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "ae.npz")
    assert main(["watch", "--blue", str(tmp_path / "ae.npz"), "--red", "sitting-duck", "--max-cycles", "30",
                 "--out", str(tmp_path / "new" / "w.gif")]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "no winner: cut off after 30 steps" in out and (tmp_path / "new" / "w.gif").exists()
    assert main(["watch", "--blue", "ae-madm", "--red", str(tmp_path / "ae.npz"), "--max-cycles", "5",
                 "--out", str(tmp_path / "mixed.gif")]) == 0  # fmt: skip
    assert main(["watch", "--blue", str(tmp_path / "ae.npz"), "--action-type", "paper", "--out", "x.gif"]) == 2
    assert "--blue needs --action-type full; got --action-type paper" in capsys.readouterr().err


def test_the_seeds_help_gives_each_experiments_own_default():
    from aemadm_arena.cli import _parser
    from aemadm_arena.experiments import baselines, confrontation, migration, transfer, wmr

    help_text = " ".join(_parser()[1]["reproduce"].format_help().split())
    configs = {
        "migration": migration.MigrationConfig,
        "wmr": wmr.WMRConfig,
        "confrontation": confrontation.ConfrontationConfig,
        "transfer": transfer.TransferConfig,
        "baselines": baselines.BaselinesConfig,
    }
    for name, config in configs.items():
        assert f"{name} {config().seeds}" in help_text
    assert f"(--quick: {', '.join(str(c.smoke().seeds) for c in configs.values())})" in help_text


def test_train_a_deep_policy_load_it_and_rank_it_in_a_tournament(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import aemadm_arena.agents as agents

    out = tmp_path / "ppo.npz"
    argv = ["train", "ppo:n_steps=512:net_arch=32x32", "--steps", "2048", "--opponent", "epsilon-decreasing",
            "--env", "aemadm_arena/TankDuel-v0:obs_type=vector:max_cycles=300", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "evaluation at 2048 steps" in printed and str(out) in printed
    policy = agents.load(out)
    assert policy.name == "ppo" and policy.net_arch == [32, 32] and policy.hyperparameters["n_steps"] == 512
    db = tmp_path / "t.sqlite"
    argv = ["tournament", "--entrants", f"{out},ae-madm,tracker", "--rounds", "2", "--max-cycles", "300",
            "--db", str(db)]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    assert main(["leaderboard", "--db", str(db), "--format", "json"]) == 0
    board = json.loads(capsys.readouterr().out)
    assert {row["label"] for row in board["entrants"]} == {str(out), "ae-madm", "tracker"}


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["train", "dqn", "--env", "Pendulum-v1"], "dqn needs a Discrete action space"),
        (["train", "maskable-ppo", "--env", "aemadm_arena/Migration-v0"], "needs an env with action_masks"),
        (["train", "ppo", "--rounds", "5"], "--rounds is for tabular agents"),
        (["train", "ae", "--steps", "5"], "--steps is for ppo, dqn and maskable-ppo"),
        (["train", "ppo", "--team-sizes", "2,1"], "--team-sizes must be 1,k"),
        (["train", "ppo2"], "unknown agent 'ppo2'"),
    ],
)
def test_train_refuses_what_a_deep_agent_cannot_take(tmp_path, capsys, argv, message):
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "x.npz"
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()[-1]) > 0 and not out.exists()


def test_a_policy_for_other_spaces_is_one_line(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import aemadm_arena.agents as agents
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(obs_type="vector")  # 1 v 1: one enemy slot
    agents.make("ppo", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "p.npz")
    argv = ["tournament", "--entrants", f"{tmp_path / 'p.npz'},tracker", "--team-sizes", "1,4", "--db",
            str(tmp_path / "t.sqlite")]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "observation_space" in err[-1] and not (tmp_path / "t.sqlite").exists()


def test_watch_without_a_display_says_so_and_suggests_out(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["watch", "--max-cycles", "5"]) == 2
    err = capsys.readouterr().err
    assert "there is no display here" in err and "--out match.gif" in err


def test_train_refuses_a_bot_that_cannot_learn(tmp_path, capsys):
    assert main(["train", "tracker", "--out", str(tmp_path / "t.npz")]) == 2
    assert "'tracker' is a scripted bot: it does not learn" in capsys.readouterr().err
    assert not (tmp_path / "t.npz").exists()


def test_a_misspelled_tank_duel_opponent_fails_in_make_with_the_close_name():
    import gymnasium as gym

    with pytest.raises(ValueError, match="did you mean 'tracker'"):
        gym.make("aemadm_arena/TankDuel-v0", opponent="trakcer")


def test_importing_the_package_pulls_in_no_heavy_library():
    code = (
        "import sys, aemadm_arena, aemadm_arena.cli; "
        "print(sorted(m for m in ('scipy', 'matplotlib', 'torch', 'ray') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_command_line_builds_its_parser_without_the_subcommands_machinery():
    code = (
        "import sys; from aemadm_arena.cli import _parser; _parser(); "
        "heavy = tuple('aemadm_arena.' + m for m in ('tournament', 'agents', 'testing', 'experiments.')); "
        "print(sorted(m for m in sys.modules if m.startswith(heavy)), 'pymunk' in sys.modules)"
    )  # the experiments package itself is only the lazy name -> reproduce mapping
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[] False"


def test_a_bug_keeps_its_traceback_and_only_the_packages_own_errors_are_usage_errors(monkeypatch, capsys):
    from aemadm_arena.cli import list_
    from aemadm_arena.errors import ArgumentValueError

    def broken(args):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(list_, "run", broken)
    with pytest.raises(ZeroDivisionError):
        main(["list"])
    for error in (ValueError("from numpy, say"), TypeError("a bug too")):
        monkeypatch.setattr(list_, "run", lambda args, error=error: (_ for _ in ()).throw(error))
        with pytest.raises(type(error)):
            main(["list"])

    def refused(args):
        raise ArgumentValueError("layers must be >= 2; got 1")

    monkeypatch.setattr(list_, "run", refused)
    assert main(["list"]) == 2
    assert capsys.readouterr().err.strip().endswith("error: layers must be >= 2; got 1")


def test_a_missing_optional_dependency_names_its_extra(monkeypatch, capsys):
    from aemadm_arena.cli import list_

    def needs_torch(args):
        raise ModuleNotFoundError("No module named 'torch'", name="torch")

    monkeypatch.setattr(list_, "run", needs_torch)
    assert main(["list"]) == 2
    assert "pip install 'aemadm-arena[sb3]'" in capsys.readouterr().err
    monkeypatch.setattr(list_, "run", lambda args: (_ for _ in ()).throw(ModuleNotFoundError("x", name="nothing_ours")))
    with pytest.raises(ModuleNotFoundError):
        main(["list"])
