"""``aemadm-arena train``: tabular and deep learners trained, what they cannot take refused."""

import json

import pytest

from aemadm_arena.cli import main


def test_train_a_deep_policy_load_it_and_rank_it_in_a_tournament(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import aemadm_arena.agents as agents

    out = tmp_path / "ppo.npz"
    argv = ["train", "ppo:n_steps=512:net_arch=32x32", "--steps", "2048", "--opponent", "epsilon-decreasing",
            "--env", "aemadm_arena/TankDuel-v0:obs_type=vector:max_cycles=300", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "evaluation at 2048 steps" in printed and str(out) in printed
    policy = agents.load(out)
    assert policy.name == "ppo" and policy.net_arch == [32, 32] and policy.hyperparameters["n_steps"] == 512
    db = tmp_path / "t.sqlite"
    argv = ["tournament", "--entrants", f"{out},ae-madm,tracker", "--rounds", "2", "--max-cycles", "300",
            "--db", str(db)]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    assert main(["leaderboard", "--db", str(db), "--format", "json"]) == 0
    board = json.loads(capsys.readouterr().out)
    assert {row["label"] for row in board["entrants"]} == {str(out), "ae-madm", "tracker"}


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["train", "dqn", "--env", "Pendulum-v1"], "dqn needs a Discrete action space"),
        (["train", "maskable-ppo", "--env", "aemadm_arena/Migration-v0"], "needs an env with action_masks"),
        (["train", "ppo", "--rounds", "5"], "--rounds is for tabular agents"),
        (["train", "ae", "--steps", "5"], "--steps is for ppo, dqn and maskable-ppo"),
        (["train", "ppo", "--team-sizes", "2,1"], "--team-sizes must be 1,k"),
        (["train", "ppo2"], "unknown agent 'ppo2'"),
    ],
)
def test_train_refuses_what_a_deep_agent_cannot_take(tmp_path, capsys, argv, message):
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "x.npz"
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()[-1]) > 0 and not out.exists()


def test_a_policy_for_other_spaces_is_one_line(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import aemadm_arena.agents as agents
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(obs_type="vector")  # 1 v 1: one enemy slot
    agents.make("ppo", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "p.npz")
    argv = ["tournament", "--entrants", f"{tmp_path / 'p.npz'},tracker", "--team-sizes", "1,4", "--db",
            str(tmp_path / "t.sqlite")]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "observation_space" in err[-1] and not (tmp_path / "t.sqlite").exists()


def test_train_refuses_a_bot_that_cannot_learn(tmp_path, capsys):
    assert main(["train", "tracker", "--out", str(tmp_path / "t.npz")]) == 2
    assert "'tracker' is a scripted bot: it does not learn" in capsys.readouterr().err
    assert not (tmp_path / "t.npz").exists()


def test_a_misspelled_tank_duel_opponent_fails_in_make_with_the_close_name():
    import gymnasium as gym

    with pytest.raises(ValueError, match="did you mean 'tracker'"):
        gym.make("aemadm_arena/TankDuel-v0", opponent="trakcer")


def test_train_ippo_on_the_batched_arena_saves_a_v1_actor(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import aemadm_arena.agents as agents

    out = tmp_path / "ippo.npz"
    argv = ["train", "ippo:n_steps=16:batch_size=64:net_arch=32x32", "--steps", "256", "--num-envs", "4",
            "--team-sizes", "2,1", "--pool-bots", "tracker", "--pool-learners", "", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "trained ippo for 256 steps on 4 arenas against past selves, tracker" in printed
    assert "score ratio per robot against tracker, 1 v 1, 32 rounds:" in printed
    policy = agents.load(out)
    assert policy.name == "ppo" and policy.env_id == "aemadm_arena/tank_arena-v1" and policy.net_arch == [32, 32]
    assert policy.hyperparameters["algorithm"] == "ippo" and policy.hyperparameters["team_sizes"] == "2,1"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["train", "ippo", "--opponent", "tracker"], "--opponent is not for ippo/mappo"),
        (["train", "mappo", "--rounds", "3"], "--rounds is not for ippo/mappo"),
        (["train", "ippo", "--team-sizes", "1,1", "--teammate", "tracker"], "needs two or more blue robots"),
        (["train", "ippo", "--pool-bots", "trackr"], "pool member 'trackr'"),
        (["train", "ippo", "--pool-self-share", "2"], "must be a number in [0, 1]"),
        (["train", "ppo", "--teammate", "tracker"], "--teammate is for ippo and mappo"),
    ],
)
def test_train_refuses_what_ippo_and_mappo_cannot_take(tmp_path, capsys, argv, message):
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "x.npz"
    try:
        code = main([*argv, "--out", str(out)])
    except SystemExit as exit_:  # argparse's own refusal of a flag's value
        code = exit_.code
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and not out.exists()
