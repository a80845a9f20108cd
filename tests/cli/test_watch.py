"""``aemadm-arena watch``: a round shown, or recorded as a GIF, an mp4 or a replay."""

import pytest

from aemadm_arena.cli import main


def test_watch_records_a_gif(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    out = tmp_path / "match.gif"
    assert main(["watch", "--team-sizes", "1,2", "--max-cycles", "40", "--every", "5", "--out", str(out)]) == 0
    from PIL import Image

    with Image.open(out) as gif:
        assert gif.n_frames == 9  # the start and every 5th of 40 steps
    assert "blue_0" in capsys.readouterr().out


def test_watch_fields_a_bot_with_the_types_a_tournament_gives_it(tmp_path):
    import argparse

    import aemadm_arena.agents as agents
    from aemadm_arena.cli.watch import _arena_types
    from aemadm_arena.envs import tank_arena_v0
    from aemadm_arena.tournament.entrants import parse_spec

    def types(blue, red, obs_type=None, action_type=None):
        args = argparse.Namespace(obs_type=obs_type, action_type=action_type)
        return _arena_types(args, parse_spec(blue), parse_spec(red))

    assert types("tracker", "rammer") == ("paper", "paper")  # ArenaConfig's defaults: the bots that score
    assert types("tracker", "rammer", obs_type="vector") == ("vector", "paper")
    env = tank_arena_v0.parallel_env(action_type="full")
    agents.make("ae", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "ae.npz")
    assert types(str(tmp_path / "ae.npz"), "tracker") == ("paper", ("full", "paper"))  # the bot keeps its own


def test_watch_refuses_other_video_formats(capsys):
    assert main(["watch", "--out", "match.avi"]) == 2
    assert "--out must name a .gif or .mp4 file" in capsys.readouterr().err


def test_watch_records_an_mp4(tmp_path, monkeypatch):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    out = tmp_path / "match.mp4"
    assert main(["watch", "--max-cycles", "40", "--every", "4", "--out", str(out)]) == 0
    frames = imageio_ffmpeg.read_frames(str(out))
    meta = next(frames)
    assert meta["size"] == (800, 628) and sum(1 for _ in frames) == 11  # the start and every 4th of 40 steps


def test_watch_follows_the_agents_and_says_who_won(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    import aemadm_arena.agents as agents
    from aemadm_arena.envs import tank_arena_v0

    env = tank_arena_v0.parallel_env(action_type="full")
    agents.make("ae", env.observation_space("blue_0"), env.action_space("blue_0"), seed=0).save(tmp_path / "ae.npz")
    assert main(["watch", "--blue", str(tmp_path / "ae.npz"), "--red", "sitting-duck", "--max-cycles", "30",
                 "--out", str(tmp_path / "new" / "w.gif")]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "no winner: cut off after 30 steps" in out and (tmp_path / "new" / "w.gif").exists()
    assert main(["watch", "--blue", "ae-madm", "--red", str(tmp_path / "ae.npz"), "--max-cycles", "5",
                 "--out", str(tmp_path / "mixed.gif")]) == 0  # fmt: skip
    assert main(["watch", "--blue", str(tmp_path / "ae.npz"), "--action-type", "paper", "--out", "x.gif"]) == 2
    assert "--blue needs --action-type full; got --action-type paper" in capsys.readouterr().err


def test_watch_without_a_display_says_so_and_suggests_out(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["watch", "--max-cycles", "5"]) == 2
    err = capsys.readouterr().err
    assert "there is no display here" in err and "--out match.gif" in err
