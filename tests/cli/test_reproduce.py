"""``aemadm-arena reproduce``: quick runs, output folders checked first and replaced whole."""

import dataclasses

import pytest

from aemadm_arena.cli import main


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


@pytest.mark.parametrize("out", ["", "a-file"])
def test_reproduce_checks_its_output_folder_before_any_work(out, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a-file").write_text("x")
    assert main(["reproduce", "wmr", "--out", out]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and ("empty path" in err or "is a file, not a folder" in err)


def test_a_reproduction_replaces_its_folder_whole_and_a_failed_one_keeps_the_old(tmp_path):
    from aemadm_arena.experiments import migration

    out = tmp_path / "m"
    assert main(["reproduce", "migration", "--quick", "--seeds", "1", "--workers", "1", "--out", str(out)]) == 0
    before = (out / "migration" / "migration.json").read_bytes()

    def broken_plot(result, folder):
        raise OSError("disk full")

    failing = dataclasses.replace(migration.reproduce.__self__, plot=broken_plot)  # the experiment, its plot broken
    with pytest.raises(OSError, match="disk full"):
        failing.reproduce(out / "migration", quick=True, seeds=1, workers=1)
    assert (out / "migration" / "migration.json").read_bytes() == before
    names = sorted(p.name for p in out.iterdir())  # no staging folder left behind; the finished jobs kept
    assert len(names) == 2 and names[0].startswith(".migration.migration.jobs-") and names[1] == "migration"
    assert main(["reproduce", "migration", "--quick", "--seeds", "1", "--workers", "1", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["migration"]  # done: the kept jobs go
    assert (out / "migration" / "migration.json").read_bytes() == before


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


def test_num_envs_is_for_the_baselines_only(tmp_path, capsys):
    assert main(["reproduce", "migration", "--quick", "--num-envs", "4", "--out", str(tmp_path)]) == 2
    assert "--num-envs is for reproduce baselines" in capsys.readouterr().err


def test_the_baselines_config_keeps_its_saved_form_at_one_env():
    from aemadm_arena.experiments.baselines import BaselinesConfig

    assert BaselinesConfig().deep_num_envs == 1
    with pytest.raises(ValueError, match="deep_num_envs must be >= 1"):
        BaselinesConfig(deep_num_envs=0)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["reproduce", "migration", "--quick", "--marl", "ippo"], "--marl is for reproduce baselines"),
        (["reproduce", "baselines", "--quick", "--marl-steps", "100"], "--marl-steps needs --marl"),
        (["reproduce", "wmr", "--quick", "--v1", "ppo"], "--v1 is for reproduce baselines"),
        (["reproduce", "baselines", "--quick", "--v1-steps", "100"], "--v1-steps needs --v1"),
    ],
)
def test_the_multi_agent_flags_are_the_baselines_and_checked(tmp_path, capsys, argv, message):
    pytest.importorskip("stable_baselines3")
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err


def test_an_unknown_multi_agent_baseline_is_refused_by_the_parser(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "baselines", "--marl", "ippo,vdn", "--out", str(tmp_path)])
    assert exit_.value.code == 2 and "must be distinct names of ippo, mappo" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "baselines", "--v1", "ppo,a2c", "--out", str(tmp_path)])
    assert exit_.value.code == 2 and "must be distinct names of ppo, maskable-ppo, dqn" in capsys.readouterr().err


def test_reproduce_baselines_passes_the_v1_baselines_on(tmp_path, monkeypatch):
    from aemadm_arena.experiments import baselines

    calls = []
    monkeypatch.setattr(baselines, "reproduce", lambda out, **options: calls.append(options) or [])
    argv = ["reproduce", "baselines", "--v1", "dqn,ppo", "--v1-steps", "5000", "--out", str(tmp_path)]
    assert main(argv) == 0
    assert calls[0]["v1"] == ("DQN v1", "PPO v1") and calls[0]["v1_steps"] == 5000


def test_reproduce_runs_the_experiment_inside_the_backend_it_is_given(tmp_path, monkeypatch):
    import contextlib

    from aemadm_arena import jobs
    from aemadm_arena.experiments import migration

    calls = []

    @contextlib.contextmanager
    def backend(name, **options):  # Ray itself is tested in tests/jobs; here, that the command uses it
        calls.append((name, options))
        yield

    monkeypatch.setattr(jobs, "backend", backend)
    monkeypatch.setattr(migration, "reproduce", lambda out, **options: calls.append(options["workers"]) or [])
    argv = ["reproduce", "migration", "--quick", "--workers", "2", "--backend", "ray", "--address", "h:6379"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    assert calls == [("ray", {"workers": 2, "address": "h:6379"}), 2]


def test_an_address_needs_the_ray_backend(tmp_path, capsys):
    argv = ["reproduce", "migration", "--quick", "--address", "10.0.0.1:6379", "--out", str(tmp_path)]
    assert main(argv) == 2
    assert "--address is for --backend ray" in capsys.readouterr().err and not any(tmp_path.iterdir())
