"""``aemadm-arena list``: the envs, agents, experiments and suites it names."""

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
