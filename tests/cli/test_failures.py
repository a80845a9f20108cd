"""Input the package refuses and machine failures it cannot help: one line each, exit 2, nothing lost."""

import errno
import importlib
import shutil
import sqlite3

import pytest

from aemadm_arena.cli import main


def one_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert "Traceback" not in "\n".join(err)
    return err[-1]


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ("agent = 5", "[a] agent must be a string (a registry name or a file); got 5"),
        ("checkpoint = 5", "[a] checkpoint must be a string (a registry name or a file); got 5"),
        ('agent = "ae"\ncheckpoint = "a.npz"', "[a] gives both agent and checkpoint"),
    ],
)
def test_an_entrants_file_of_the_wrong_types_is_one_line(table, message, tmp_path, capsys):
    file = tmp_path / "entrants.toml"
    file.write_text(f'[a]\n{table}\n[b]\nagent = "madm"\n')
    assert main(["tournament", "--entrants-file", str(file), "--db", str(tmp_path / "t.sqlite")]) == 2
    assert message in one_line(capsys)
    assert not (tmp_path / "t.sqlite").exists()


@pytest.fixture
def store(tmp_path):
    db = tmp_path / "t.sqlite"
    assert main(["tournament", "--entrants", "walls,rammer", "--rounds", "1", "--db", str(db)]) == 0
    return db


def test_leaderboard_plot_at_a_file_is_one_line(store, tmp_path, capsys):
    capsys.readouterr()
    (tmp_path / "plots").write_text("mine")
    assert main(["leaderboard", "--db", str(store), "--plot", str(tmp_path / "plots")]) == 2
    assert "is a file; name a folder for the plots" in one_line(capsys)
    assert (tmp_path / "plots").read_text() == "mine"


def test_a_store_missing_its_config_is_one_line_for_tournament_and_leaderboard(store, capsys):
    with sqlite3.connect(store) as con:
        con.execute("DELETE FROM meta WHERE key = 'config'")
    before = store.read_bytes()
    capsys.readouterr()
    assert main(["tournament", "--entrants", "walls,rammer", "--rounds", "1", "--db", str(store)]) == 2
    assert "its stored configuration is not a tournament's" in one_line(capsys)
    assert main(["leaderboard", "--db", str(store)]) == 2
    assert "its stored configuration is not a tournament's" in one_line(capsys)
    assert store.read_bytes() == before


def test_a_full_disk_in_the_store_is_one_line_and_the_store_resumes(store, tmp_path, capsys, monkeypatch):
    from aemadm_arena.tournament import store as store_module

    copy = tmp_path / "copy.sqlite"
    shutil.copy(store, copy)

    def full(*_args, **_kwargs):
        raise sqlite3.OperationalError("database or disk is full")

    monkeypatch.setattr(store_module.Store, "add_match", full)
    capsys.readouterr()
    argv = ["tournament", "--entrants", "walls,rammer,spinner", "--rounds", "1", "--db", str(copy)]
    assert main(argv) == 2
    line = one_line(capsys)
    assert str(copy) in line and "no space left on the device" in line
    monkeypatch.undo()
    assert main(argv) == 0  # what was stored before is whole: the ladder resumes


@pytest.mark.parametrize(
    ("code", "advice"),
    [(errno.ENOSPC, "no space left"), (errno.EACCES, "permission denied"), (errno.EROFS, "read-only")],
)
def test_an_oserror_of_the_machine_is_one_line_naming_the_path(code, advice, store, tmp_path, capsys, monkeypatch):
    figures = importlib.import_module("aemadm_arena._figures")  # where every plot is written

    def fail(*_args, **_kwargs):
        raise OSError(code, "from the kernel", str(tmp_path / "plots" / "score_ratio.png"))

    monkeypatch.setattr(figures, "replacing", fail)
    main(["tournament", "--entrants", "walls,rammer", "--rounds", "20", "--db", str(tmp_path / "ten.sqlite")])
    capsys.readouterr()
    assert main(["leaderboard", "--db", str(tmp_path / "ten.sqlite"), "--plot", str(tmp_path / "plots")]) == 2
    line = one_line(capsys)
    assert advice in line and "score_ratio.png" in line


def test_a_bug_that_is_an_oserror_without_a_machine_cause_keeps_its_traceback(store, monkeypatch):
    def bug(*_args, **_kwargs):
        raise OSError("a bug of ours")

    monkeypatch.setattr("aemadm_arena.tournament.render", bug)
    with pytest.raises(OSError, match="a bug of ours"):
        main(["leaderboard", "--db", str(store)])
