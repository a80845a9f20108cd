"""What a newcomer meets on the command line: hints that help, messages said once, summaries that say what happened."""

from aemadm_arena.cli import main


def test_a_misspelled_reference_table_gets_a_did_you_mean(capsys):
    argv = ["evaluate", "tracker", "--quick", "--scenarios", "duel-spinner", "--against", "refrence"]
    assert main(argv) == 2
    assert (
        "--against 'refrence' does not exist (did you mean 'reference', the shipped table?)" in capsys.readouterr().err
    )


def test_an_entrants_file_error_names_its_flag_once(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("not = [toml")
    assert main(["tournament", "--entrants-file", str(bad), "--db", str(tmp_path / "t.sqlite")]) == 2
    err = capsys.readouterr().err
    assert f"error: --entrants-file {str(bad)!r}: not valid TOML" in err and err.count("--entrants-file") == 2  # usage


def test_train_says_what_the_learner_scored_as_it_learned(tmp_path, capsys):
    assert main(["train", "ae", "--opponent", "tracker", "--rounds", "10", "--out", str(tmp_path / "ae.npz")]) == 0
    out = capsys.readouterr().out
    assert "trained ae for 10 rounds against tracker: score ratio per robot " in out
    assert "in the first 1 round(s)" in out and "states have learned values" in out
