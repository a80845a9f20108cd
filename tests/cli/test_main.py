"""The command line as a whole (``aemadm_arena.cli``): entry points, bad arguments, errors, start-up cost."""

import subprocess
import sys

import pytest

from aemadm_arena.cli import main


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


def test_every_flag_of_every_subcommand_has_help_and_no_rest_markup():
    from aemadm_arena.cli import _parser

    parser, subcommands = _parser()
    assert "``" not in parser.format_help()
    for name, sub in subcommands.items():
        text = sub.format_help()
        assert "``" not in text and ":mod:" not in text, name
        for action in sub._actions:
            assert action.help, f"{name} {action.dest} has no help"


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
