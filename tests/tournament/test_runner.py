import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from aemadm_arena.tournament import (
    ArenaConfig,
    TournamentConfig,
    leaderboard,
    parse_entrants,
    read_store,
    render,
    run_tournament,
    schedule,
)


def config(**kw):
    base = dict(entrants=tuple(parse_entrants("epsilon-greedy,ae,tracker")), rounds=2, seeds=1, seed=3)
    return TournamentConfig(**(base | kw))


def board_json(db):
    stored, _, rounds = read_store(db)
    return render(leaderboard(stored, rounds), "json")


def test_round_robin_plays_every_ordered_pair_and_opponents_play_every_entrant():
    keys = [(m.blue.label, m.red.label) for m in schedule(config(seeds=2))]
    assert len(keys) == 3 * 2 * 2 and ("ae", "tracker") in keys and ("tracker", "ae") in keys
    assert all(blue != red for blue, red in keys)
    vs = config(entrants=tuple(parse_entrants("ae,madm")), opponents=tuple(parse_entrants("tracker,walls")))
    assert sorted((m.blue.label, m.red.label) for m in schedule(vs)) == [
        ("ae", "tracker"), ("ae", "walls"), ("madm", "tracker"), ("madm", "walls"),
    ]  # fmt: skip


def test_same_leaderboard_json_for_one_and_two_workers(tmp_path):
    run_tournament(config(), tmp_path / "one.sqlite", workers=1, progress=False)
    run_tournament(config(), tmp_path / "two.sqlite", workers=2, progress=False)
    assert board_json(tmp_path / "one.sqlite") == board_json(tmp_path / "two.sqlite")


def test_formations_give_every_red_robot_its_own_copy(tmp_path):
    c = config(entrants=tuple(parse_entrants("ae-madm")), opponents=tuple(parse_entrants("epsilon-greedy")),
               arena=ArenaConfig(team_sizes=(1, 2), formation="wedge"))  # fmt: skip
    run_tournament(c, tmp_path / "f.sqlite", progress=False)
    _, _, rounds = read_store(tmp_path / "f.sqlite")
    assert {r["robot"] for r in rounds} == {"blue_0", "red_0", "red_1"}
    assert len(rounds) == 2 * 3


def test_a_rerun_of_a_finished_tournament_plays_nothing(tmp_path):
    assert run_tournament(config(), tmp_path / "t.sqlite", progress=False) == (6, 6)
    assert run_tournament(config(), tmp_path / "t.sqlite", progress=False) == (0, 6)


def test_frozen_entrants_do_not_learn(tmp_path):
    from aemadm_arena.tournament.match import fight

    frozen, learner = parse_entrants("epsilon-greedy:learn=false,ae")
    _, policies = fight(frozen, learner, ArenaConfig(), rounds=2, env_seed=0, robot_seeds=[1, 2])
    assert not policies["blue_0"].q.any() and policies["red_0"].q.any()


def test_killed_with_sigkill_and_rerun_it_resumes_and_equals_the_uninterrupted_run(tmp_path):
    argv = [sys.executable, "-m", "aemadm_arena", "tournament", "--entrants", "epsilon-greedy,ae,softmax,tracker",
            "--rounds", "3", "--seed", "5"]  # fmt: skip
    killed = tmp_path / "killed.sqlite"
    env = os.environ | {"SDL_VIDEODRIVER": "dummy"}
    proc = subprocess.Popen([*argv, "--db", str(killed)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    done = 0
    while time.time() < deadline and proc.poll() is None:
        if killed.exists():
            try:
                with sqlite3.connect(f"file:{killed}?mode=ro", uri=True) as con:
                    done = con.execute("SELECT COUNT(*) FROM matches").fetchone()[0]
            except sqlite3.Error:
                done = 0
            if done >= 2:
                break
        time.sleep(0.02)
    if proc.poll() is not None:
        pytest.fail("the tournament finished before it could be killed")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    _, matches, _ = read_store(killed)
    assert 2 <= len(matches) < 12
    subprocess.run([*argv, "--db", str(killed)], env=env, check=True, capture_output=True)
    whole = tmp_path / "whole.sqlite"
    subprocess.run([*argv, "--db", str(whole)], env=env, check=True, capture_output=True)
    assert board_json(killed) == board_json(whole)
    assert len(read_store(killed)[1]) == 12


def test_ray_backend_gives_the_local_leaderboard(tmp_path):
    pytest.importorskip("ray")
    run_tournament(config(), tmp_path / "local.sqlite", workers=2, progress=False)
    run_tournament(config(), tmp_path / "ray.sqlite", workers=2, backend="ray", progress=False)
    assert board_json(tmp_path / "local.sqlite") == board_json(tmp_path / "ray.sqlite")


def test_a_checkpoint_for_other_spaces_is_refused_before_the_store_is_made(tmp_path):
    from gymnasium import spaces

    import aemadm_arena.agents as agents
    from aemadm_arena.tournament import EntrantError

    agents.make("ae", spaces.Discrete(31), spaces.Discrete(2), seed=0, env_id="aemadm_arena/Migration-v0").save(
        tmp_path / "migration.npz"
    )
    bad = config(entrants=tuple(parse_entrants(f"ae,{tmp_path / 'migration.npz'}")))
    with pytest.raises(EntrantError, match="made for 'aemadm_arena/Migration-v0'"):
        run_tournament(bad, tmp_path / "t.sqlite", progress=False)
    assert not (tmp_path / "t.sqlite").exists()


def _default_sigint() -> None:
    """Ctrl-C as a terminal delivers it: a background job's shell hands its children SIGINT ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_keeps_the_finished_matches_and_says_how_to_resume(tmp_path):
    db = tmp_path / "t.sqlite"
    argv = [
        sys.executable,
        "-m",
        "aemadm_arena",
        "tournament",
        "--entrants",
        "epsilon-greedy,ae,softmax,tracker",
        "--rounds",
        "60",
        "--db",
        str(db),
    ]  # 60 rounds a match: long enough not to end before the signal
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        try:
            with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
                if con.execute("SELECT COUNT(*) FROM matches").fetchone()[0] >= 1:
                    break
        except sqlite3.Error:
            pass
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "rerun the same command to resume" in err
    assert len(read_store(db)[1]) >= 1


def test_progress_on_a_redirected_stderr_is_lines_with_the_time_left(tmp_path, capsys):
    run_tournament(config(), tmp_path / "t.sqlite", progress=True)
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("matches: ")]
    assert lines[-1].startswith("matches: 6/6 (100%)") and all("left" in line for line in lines)
    assert 1 < len(lines) <= 7


def test_a_store_that_cannot_be_written_names_the_flag_and_is_left_alone(tmp_path, monkeypatch):
    from aemadm_arena.tournament import StoreError

    db = tmp_path / "t.sqlite"
    run_tournament(config(), db, progress=False)
    before = db.read_bytes()
    real_open = os.open

    def read_only(path, flags, *args):  # what a read-only file gives a non-root user
        if str(path) == str(db) and flags & os.O_RDWR:
            raise PermissionError(13, "Permission denied")
        return real_open(path, flags, *args)

    monkeypatch.setattr(os, "open", read_only)
    with pytest.raises(StoreError, match=r"--db '.*t.sqlite' cannot be opened for writing \(Permission denied\)"):
        run_tournament(config(), db, progress=False)
    monkeypatch.setattr(os, "open", real_open)
    monkeypatch.setattr(os, "access", lambda path, mode: str(path) != str(tmp_path / "ro"))
    with pytest.raises(StoreError, match=r"--db '.*ro/t.sqlite': the folder '.*ro' is not writable"):
        run_tournament(config(), tmp_path / "ro" / "t.sqlite", progress=False)
    assert db.read_bytes() == before


def _wait_for_a_stored_match(proc: subprocess.Popen, db, seconds: float) -> None:
    """Until the tournament ``proc`` has stored a match in ``db``; fails if it ends first."""
    deadline = time.time() + seconds
    while time.time() < deadline and proc.poll() is None:
        try:
            with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
                if con.execute("SELECT COUNT(*) FROM matches").fetchone()[0] >= 1:
                    return
        except sqlite3.Error:
            pass
        time.sleep(0.02)
    pytest.fail("the tournament finished (or never stored a match) before it could be killed")


def _processes_naming(text: str) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/cmdline", "rb") as f:
                    if text.encode() in f.read():
                        found.append(int(entry))
            except OSError:
                pass
    return found


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGTERM])
def test_killing_the_parent_of_two_workers_ends_them_and_the_rerun_resumes(tmp_path, how):
    db = tmp_path / "killed.sqlite"
    argv = [sys.executable, "-m", "aemadm_arena", "tournament", "--entrants", "epsilon-greedy,ae,tracker",
            "--rounds", "4", "--seed", "5", "--workers", "2"]  # fmt: skip
    proc = subprocess.Popen([*argv, "--db", str(db)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _wait_for_a_stored_match(proc, db, 120)
    proc.send_signal(how)
    proc.wait()
    for _ in range(100):  # the workers get SIGKILL when their parent dies
        if not _processes_naming(str(db)):
            break
        time.sleep(0.05)
    assert not _processes_naming(str(db)), "orphan workers outlived their parent"
    done = subprocess.run([*argv, "--db", str(db)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    whole = tmp_path / "whole.sqlite"
    subprocess.run([*argv, "--db", str(whole)], check=True, capture_output=True)
    assert board_json(db) == board_json(whole)


def test_a_worker_killed_mid_run_is_one_line_and_the_finished_matches_are_kept(tmp_path, monkeypatch):
    from aemadm_arena.tournament.runner import WorkerError

    (tmp_path / "zkill.py").write_text(
        "import os, signal\n"
        "class Killer:\n"
        "    def __init__(self, observation_space, action_space, *, seed=None):\n"
        "        pass\n"
        "    def act(self, observation, action_mask=None):\n"
        "        os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    entrants = tuple(parse_entrants("rammer,tracker,zkill:Killer"))
    with pytest.raises(WorkerError, match=r"a worker process died .* rerun the same command to resume"):
        run_tournament(TournamentConfig(entrants, rounds=2), tmp_path / "t.sqlite", workers=2, progress=False)
    _, matches, _ = read_store(tmp_path / "t.sqlite")
    assert all("zkill:Killer" not in (m["blue"], m["red"]) for m in matches)


def test_killing_a_ray_driver_takes_its_local_ray_with_it(tmp_path):
    pytest.importorskip("ray")
    db = tmp_path / "ray.sqlite"
    argv = [sys.executable, "-m", "aemadm_arena", "tournament", "--entrants", "tracker,walls,spinner",
            "--rounds", "3", "--workers", "2", "--backend", "ray", "--db", str(db)]  # fmt: skip
    before = set(_processes_naming("raylet"))
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _wait_for_a_stored_match(proc, db, 180)
    started = set(_processes_naming("raylet")) - before
    assert started, "no local Ray was started"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    for _ in range(100):
        if not set(_processes_naming("raylet")) & started:
            break
        time.sleep(0.1)
    assert not set(_processes_naming("raylet")) & started, "the local Ray outlived its driver"


def test_the_plan_is_said_at_once_with_its_rough_cost(tmp_path, capsys):
    from aemadm_arena.cli import main

    assert main(["tournament", "--entrants", "walls,tracker,spinner", "--rounds", "2", "--seeds", "2",
                 "--db", str(tmp_path / "t.sqlite")]) == 0  # fmt: skip
    first = capsys.readouterr().err.splitlines()[0]
    assert first.startswith("plan: 12 matches of 2 rounds (24 rounds); at least about ")
    assert "on 1 worker(s), a store of about 8.6 KB" in first


def test_a_match_too_long_to_hold_is_refused_in_one_line(capsys):
    from aemadm_arena.cli import main

    assert main(["tournament", "--entrants", "walls,tracker", "--rounds", str(10**9)]) == 2
    assert "rounds must be at most 100,000 a match" in capsys.readouterr().err


def test_a_tournament_whose_store_cannot_fit_is_refused_before_anything_is_written(tmp_path, monkeypatch):
    import shutil
    from collections import namedtuple

    from aemadm_arena.tournament.runner import Plan

    specs = ",".join(f"epsilon-greedy:epsilon={0.01 + i / 1e4:.4f}" for i in range(1000))
    config = TournamentConfig(tuple(parse_entrants(specs)), rounds=500)
    plan = Plan.of(config, workers=2)
    assert plan.matches == 999_000 and "at least about 144.5 days on 2 worker(s)" in plan.line()
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda _: usage(10**12, 0, 10**9))
    with pytest.raises(ValueError, match=r"cannot finish on this disk: its store needs about 179.8 GB, 1.0 GB"):
        run_tournament(config, tmp_path / "t.sqlite", progress=False)
    assert not (tmp_path / "t.sqlite").exists()


def test_a_ctrl_c_that_a_c_callback_swallows_still_stops_the_match(capsys):
    """pymunk's queries call back into Python through cffi, which reports an exception raised there and drops
    it: a Ctrl-C landing there is noted silently and the match stops at its next step."""
    from types import SimpleNamespace

    from aemadm_arena.tournament import match
    from aemadm_arena.tournament.entrants import parse_spec

    with match.noting_interrupts():
        sys.unraisablehook(SimpleNamespace(exc_type=KeyboardInterrupt, exc_value=KeyboardInterrupt(),
                                           exc_traceback=None, err_msg="Exception ignored from cffi callback",
                                           object=None))  # fmt: skip
        assert match.INTERRUPTED.is_set()
        with pytest.raises(KeyboardInterrupt):
            match.fight(parse_spec("tracker"), parse_spec("walls"), match.ArenaConfig(max_cycles=50), rounds=1,
                        env_seed=0, robot_seeds=[1, 2])  # fmt: skip
    assert not match.INTERRUPTED.is_set() and capsys.readouterr().err == ""
