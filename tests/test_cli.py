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


def test_watch_records_a_gif(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    out = tmp_path / "match.gif"
    assert main(["watch", "--team-sizes", "1,2", "--max-cycles", "40", "--every", "5", "--out", str(out)]) == 0
    from PIL import Image

    with Image.open(out) as gif:
        assert gif.n_frames == 9  # the start and every 5th of 40 steps
    assert "blue_0" in capsys.readouterr().out


def test_watch_refuses_other_video_formats():
    with pytest.raises(SystemExit, match=r"must name a \.gif"):
        main(["watch", "--out", "match.mp4"])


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
