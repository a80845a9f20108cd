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


@pytest.mark.parametrize(
    ("argv", "message"),
    [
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
