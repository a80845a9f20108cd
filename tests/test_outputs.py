"""Output folders never lose a user's files: only what the package wrote there (its manifest) is replaced."""

import json
from pathlib import Path

import pytest

from aemadm_arena.cli import main
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.outputs import MANIFEST, check_output_folder, keeping_other_files, write_folder
from aemadm_arena.tournament import TournamentConfig, parse_entrants, run_tournament


def results(names):
    def fill(staged):
        for name in names:
            (staged / name).parent.mkdir(parents=True, exist_ok=True)
            (staged / name).write_text(name)

    return fill


def decoy(folder):
    (folder / "sub").mkdir(parents=True)
    (folder / "thesis.txt").write_text("four years")
    (folder / "sub" / "data.csv").write_text("1,2")
    return {p.relative_to(folder): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def contents(folder):
    return {p.relative_to(folder): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_a_folder_written_by_the_package_is_replaced_whole_with_its_manifest(tmp_path):
    out = tmp_path / "out"
    write_folder(check_output_folder(out), results(["index.html", "figures/a.png"]))
    assert json.loads((out / MANIFEST).read_text())["files"] == ["figures/a.png", "index.html"]
    write_folder(check_output_folder(out), results(["index.html"]))
    assert sorted(p.name for p in out.rglob("*")) == [MANIFEST, "index.html"]  # its own old files go


def test_a_folder_holding_a_users_files_is_refused_and_nothing_changes(tmp_path):
    out = tmp_path / "mine"
    before = decoy(out)
    with pytest.raises(
        ArgumentValueError, match=r"holds files aemadm-arena did not write \(sub/data.csv, thesis.txt\)"
    ):
        check_output_folder(out)
    with pytest.raises(ArgumentValueError, match="--keep-other-files"):
        write_folder(out, results(["index.html"]))  # checked again before the swap
    assert contents(out) == before and not list(tmp_path.glob(".mine.*"))


def test_a_file_added_to_the_package_s_folder_makes_it_a_users_folder(tmp_path):
    out = tmp_path / "out"
    write_folder(check_output_folder(out), results(["index.html"]))
    (out / "notes.md").write_text("mine")
    with pytest.raises(ArgumentValueError, match=r"\(notes.md\)"):
        check_output_folder(out)


def test_keep_other_files_writes_beside_them_and_replaces_only_its_own(tmp_path):
    out = tmp_path / "mine"
    before = decoy(out)
    with keeping_other_files():
        write_folder(check_output_folder(out), results(["index.html", "figures/a.png"]))
        write_folder(check_output_folder(out), results(["index.html"]))
    after = contents(out)
    assert {k: after[k] for k in before} == before
    assert sorted(map(str, after)) == [MANIFEST, "index.html", "sub/data.csv", "thesis.txt"]


def test_keep_other_files_never_overwrites_a_users_file_of_the_same_name(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "index.html").write_text("my page")
    with keeping_other_files(), pytest.raises(ArgumentValueError, match=r"index\.html, which aemadm-arena did not"):
        write_folder(check_output_folder(out), results(["index.html"]))
    assert (out / "index.html").read_text() == "my page"


def test_through_a_symlink_the_target_is_judged_and_kept(tmp_path):
    target = tmp_path / "target"
    before = decoy(target)
    link = tmp_path / "link"
    link.symlink_to(target)
    with pytest.raises(ArgumentValueError, match="did not write"):
        check_output_folder(link)
    assert contents(target) == before and link.is_symlink()


@pytest.mark.parametrize("where", [".", "~", "/"])
def test_the_working_folder_home_and_root_are_refused(where, tmp_path, monkeypatch):
    home = tmp_path / "home"
    decoy(home)
    monkeypatch.chdir(home)
    path = str(home) if where == "~" else where  # the shell expands ~; the command sees the path
    with pytest.raises(ArgumentValueError, match=r"did not write|root folder"):
        check_output_folder(path)


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    db = tmp_path_factory.mktemp("store") / "t.sqlite"
    run_tournament(TournamentConfig(tuple(parse_entrants("walls,rammer")), rounds=2), db, progress=False)
    return db


def test_report_refuses_a_users_folder_in_one_line_and_keeps_it(store, tmp_path, capsys):
    out = tmp_path / "thesis"
    before = decoy(out)
    assert main(["report", "--db", str(store), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "did not write (sub/data.csv, thesis.txt)" in err[-1] and "Traceback" not in "".join(err)
    assert contents(out) == before
    assert main(["report", "--db", str(store), "--out", str(out), "--keep-other-files"]) == 0
    after = contents(out)
    assert {k: after[k] for k in before} == before and Path("index.html") in after


def test_report_at_the_root_is_one_line(store, capsys):
    assert main(["report", "--db", str(store), "--out", "/"]) == 2
    assert "is the root folder" in capsys.readouterr().err


def test_a_full_disk_is_one_line_naming_the_path(store, tmp_path, capsys, monkeypatch):
    import errno

    def full(*_args, **_kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "out" / "index.html"))

    monkeypatch.setattr(Path, "write_text", full)
    assert main(["report", "--db", str(store), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "no space left on the device" in err and "index.html" in err
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".out.staging-*"))
