"""``aemadm-arena check``: the command over :func:`aemadm_arena.testing.check_agent` (tested in
tests/test_testing.py)."""

from aemadm_arena.cli import main


def test_the_check_command_says_what_passed_and_what_failed(capsys):
    assert main(["check", "ucb:c=2"]) == 0
    assert "passed determinism" in capsys.readouterr().out
    assert main(["check", "tracker", "--obs-type", "vector", "--action-type", "full"]) == 0
    assert main(["check", "no-such-agent"]) == 2
    assert "unknown agent 'no-such-agent'" in capsys.readouterr().err
