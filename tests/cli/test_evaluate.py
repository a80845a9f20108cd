"""``aemadm-arena evaluate``: an evaluation written, bad input refused in one line, v1 policies in arena-v1."""

import json

import pytest

from aemadm_arena.cli import main
from aemadm_arena.outputs import MANIFEST


def test_evaluate_writes_json_markdown_and_figure(tmp_path, capsys):
    out = tmp_path / "eval"
    args = ["evaluate", "tracker", "--quick", "--scenarios", "duel-spinner", "--workers", "1", "--out", str(out)]
    assert main(args) == 0
    written = ["evaluation.json", "evaluation.md", "evaluation.png", "index.html"]
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, *written]
    assert json.loads((out / MANIFEST).read_text())["files"] == written
    data = json.loads((out / "evaluation.json").read_text())
    assert data["entrant"]["label"] == "tracker" and data["quick"]
    printed = capsys.readouterr().out
    assert "Smoke run" in printed and "duel-spinner" in printed
    assert (out / "evaluation.md").read_text().strip() in printed


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["trakcer"], "did you mean 'tracker'"),
        (["tracker", "--suite", "arena-v9"], "unknown suite 'arena-v9'"),
        (["tracker", "--scenarios", "duel-nobody"], "has no scenario 'duel-nobody'"),
        (["tracker", "--against", "missing.json"], "does not exist"),
    ],
)
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "eval"
    assert main(["evaluate", *args, "--quick", "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert message in error and "Traceback" not in error
    assert not out.exists() and not list(tmp_path.glob(".eval*"))


def test_an_output_folder_that_cannot_be_written_is_refused_first(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["evaluate", "tracker", "--quick", "--out", str(blocker / "eval")]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err


def test_a_vector_policy_for_one_enemy_is_refused_in_one_whole_line(tmp_path, monkeypatch, capsys):
    """A vector observation grows with the enemies: the line names the scenario and both spaces in full
    (a Box's bounds span lines when printed, and only the first line reaches the user)."""
    import gymnasium as gym

    import aemadm_arena.agents as agents

    monkeypatch.chdir(tmp_path)
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type="full")
    agents.make("tracker", env.observation_space, env.action_space, seed=0).save(tmp_path / "duel.npz")
    out = tmp_path / "eval"
    assert (
        main(["evaluate", "duel.npz", "--quick", "--scenarios", "duel-tracker,wedge2-tracker", "--out", str(out)]) == 2
    )
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert (
        "the checkpoint's observation_space is Dict(action_mask: Box(shape=(60,), dtype=int8), observation: "
        "Box(shape=(17,), dtype=float32))" in error
    )
    assert "the arena's Dict(action_mask: Box(shape=(60,), dtype=int8), observation: Box(shape=(25,)" in error
    assert error.endswith("so it cannot play arena-v0/wedge2-tracker") and not out.exists()


def test_a_deep_policy_evaluates_on_two_workers_without_hanging(tmp_path):
    """The parent builds the policy with torch before the pool forks its workers; torch's OpenMP pool is not
    fork-safe, so a worker that ran it with more than one thread hung (the run never ended)."""
    import subprocess
    import sys

    pytest.importorskip("stable_baselines3")
    from aemadm_arena.agents.deep import DeepAgent
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(obs_type="vector")
    policy = DeepAgent("ppo", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0)
    policy.save(tmp_path / "ppo.npz")
    argv = ["evaluate", str(tmp_path / "ppo.npz"), "--quick", "--workers", "2", "--scenarios",
            "duel-tracker,duel-walls", "--out", str(tmp_path / "out")]  # fmt: skip
    code = f"import sys; from aemadm_arena.cli import main; sys.exit(main({argv!r}))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "evaluation.json").is_file()


def test_a_v1_policy_plays_arena_v1_and_is_refused_in_arena_v0(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    from aemadm_arena.agents.deep import DeepAgent
    from aemadm_arena.training.marl import actor_spaces

    policy = DeepAgent("ppo", *actor_spaces(), seed=0)
    policy.env_id = "aemadm_arena/tank_arena-v1"
    policy.save(tmp_path / "v1.npz")
    argv = ["evaluate", str(tmp_path / "v1.npz"), "--quick", "--workers", "1", "--scenarios",
            "duel-spinner,pair-tracker", "--suite", "arena-v1", "--out", str(tmp_path / "v1")]  # fmt: skip
    assert main(argv) == 0
    data = json.loads((tmp_path / "v1" / "evaluation.json").read_text())
    assert data["suite"] == "arena-v1"
    capsys.readouterr()
    argv[argv.index("arena-v1")], argv[-1] = "arena-v0", str(tmp_path / "v0")
    assert main(argv) == 2
    assert "was made for 'aemadm_arena/tank_arena-v1'" in capsys.readouterr().err and not (tmp_path / "v0").exists()
