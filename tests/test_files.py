"""Files written whole with a new file's usual mode, never mkstemp's private 0600."""

import os
import stat

import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena._files import replacing


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def mode(path):
    return stat.S_IMODE(path.stat().st_mode)


def test_a_replaced_file_gets_the_mode_a_new_file_gets(tmp_path, umask_022):
    target = tmp_path / "x.json"
    with replacing(target) as temporary:
        temporary.write_text("{}")
    assert target.read_text() == "{}" and mode(target) == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "x.json"
    target.write_text("old")
    with pytest.raises(OSError), replacing(target, durable=True) as temporary:
        temporary.write_text("half")
        raise OSError(28, "No space left on device")
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["x.json"]


def test_checkpoints_replays_and_plots_share_one_mode(tmp_path, umask_022):
    from aemadm_arena.cli import main

    agents.make("ae", spaces.Discrete(4), spaces.Discrete(2), seed=0).save(tmp_path / "a.npz")
    db = tmp_path / "t.sqlite"
    assert main(["tournament", "--entrants", "walls,rammer", "--rounds", "20", "--record", "1", "--db", str(db)]) == 0
    assert main(["leaderboard", "--db", str(db), "--plot", str(tmp_path / "plots")]) == 0
    written = [tmp_path / "a.npz", *(tmp_path / "t.sqlite.replays").glob("*.json"), *(tmp_path / "plots").glob("*")]
    assert len(written) >= 4 and {mode(p) for p in written} == {0o644}
