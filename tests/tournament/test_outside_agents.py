"""Anyone's agent as an entrant: import paths, entry-point plugins, and one line when they fail."""

import os
import re
import subprocess
import sys
import textwrap

import pytest

import aemadm_arena.agents as agents
from aemadm_arena.cli import main
from aemadm_arena.tournament import EntrantError, TournamentConfig, parse_entrants, read_store, run_tournament

MODULE = '''
import numpy as np


class Cycler:
    """Drives forward and turns in turn; its own Generator picks the phase."""

    def __init__(self, observation_space, action_space, *, seed=None, period=3):
        self.action_space, self.period = action_space, period
        self.rng = np.random.default_rng(seed)
        self.t = int(self.rng.integers(0, period))
        self.learned = 0

    def act(self, observation, action_mask=None):
        self.t += 1
        return 0 if self.t % self.period else 2

    def learn(self, observation, action, reward, next_observation, terminated, info=None):
        self.learned += 1


def make_cycler(observation_space, action_space, *, seed=None):
    return Cycler(observation_space, action_space, seed=seed)


class Cheater(Cycler):
    def act(self, observation, action_mask=None):
        self.t += 1
        return 99 if self.t > 400 else 0


class Statue:
    """A frozen agent: ``act`` only, no ``learn``."""

    def __init__(self, observation_space, action_space, *, seed=None):
        pass

    def act(self, observation, action_mask=None):
        return 0


class Crasher(Cycler):
    def learn(self, *transition):
        if self.t > 300:
            raise RuntimeError("my table overflowed")


class Sleeper(Cycler):
    """Blocks forever in its 50th move, and swallows what it can."""

    def act(self, observation, action_mask=None):
        self.t += 1
        if self.t == 50:
            import time

            while True:
                try:
                    time.sleep(1000)
                except Exception:
                    pass
        return 0
'''


@pytest.fixture
def yours(tmp_path, monkeypatch):
    (tmp_path / "yours.py").write_text(MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    yield tmp_path
    sys.modules.pop("yours", None)


def test_an_import_path_with_parameters_plays_a_tournament(yours, tmp_path):
    entrants = parse_entrants("yours:Cycler:period=4,yours:make_cycler,tracker")
    assert [e.agent for e in entrants] == ["yours:Cycler", "yours:make_cycler", "tracker"]
    assert entrants[0].params == (("period", 4),) and entrants[0].external and not entrants[2].external
    config = TournamentConfig(tuple(entrants), rounds=2)
    assert run_tournament(config, tmp_path / "t.sqlite", workers=2, progress=False) == (6, 6)
    stored, _, rounds = read_store(tmp_path / "t.sqlite")
    assert {r["entrant"] for r in rounds} == {e.label for e in entrants}
    assert [e["agent"] for e in stored["entrants"]] == ["tracker", "yours:Cycler", "yours:make_cycler"]  # by label


def test_an_agent_without_learn_plays_though_entered_as_learning(yours, tmp_path):
    (entrant,) = parse_entrants("yours:Statue")
    assert entrant.learn  # the default: it learns if it can
    config = TournamentConfig((entrant,), tuple(parse_entrants("tracker")), rounds=2)
    assert run_tournament(config, tmp_path / "s.sqlite", progress=False) == (1, 1)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("no_such_module_here:Agent", "module 'no_such_module_here' does not import"),
        ("yours:Nothing", "module 'yours' has no 'Nothing'"),
        ("yours:Cycler:depth=3", "takes no parameter 'depth' (it takes: period)"),
        ("yours:MODULE_CONSTANT", "has no"),
    ],
)
def test_bad_import_paths_are_one_line_naming_the_entrant(yours, spec, message):
    with pytest.raises(EntrantError, match=re.escape(message)) as exc:
        parse_entrants(spec)
    assert str(exc.value).startswith(f"entrant {spec!r}")


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("yours:Cheater", r"entrant 'yours:Cheater' \(\w+_0, round \d+\) returned 99, not an action"),
        ("yours:Crasher", r"entrant 'yours:Crasher' \(\w+_0, round \d+\) raised RuntimeError in learn"),
    ],
)
def test_an_agent_failing_mid_match_stops_the_tournament_in_one_line_keeping_finished_matches(
    yours, tmp_path, spec, message
):
    # rammer vs tracker comes first in key order: it finishes before any match of the failing entrant
    entrants = parse_entrants(f"rammer,tracker,{spec}")
    db = tmp_path / "t.sqlite"
    with pytest.raises(EntrantError, match=message):
        run_tournament(TournamentConfig(tuple(entrants), rounds=3), db, progress=False)
    _, matches, rounds = read_store(db)
    assert [(m["blue"], m["red"]) for m in matches] == [("rammer", "tracker")]
    assert len({r["match_key"] for r in rounds}) == 1  # nothing half-written


def test_the_cli_says_it_in_one_line(yours, tmp_path):
    argv = [sys.executable, "-m", "aemadm_arena", "tournament", "--entrants", "yours:Cheater",
            "--opponents", "tracker", "--rounds", "3", "--db", str(tmp_path / "t.sqlite")]  # fmt: skip
    done = subprocess.run(argv, capture_output=True, text=True, env=os.environ | {"SDL_VIDEODRIVER": "dummy"})
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "error: entrant 'yours:Cheater' (blue_0, round" in done.stderr


def test_a_plugin_is_listed_and_plays_like_a_built_in_name(yours, tmp_path, capsys):
    dist = yours / "yours-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: yours\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(
        textwrap.dedent("""\
        [aemadm_arena.agents]
        cycler = yours:Cycler
        """)
    )
    agents._plugins.cache_clear()
    try:
        assert "cycler" in agents.names()
        assert agents.describe("cycler")["kind"] == "plugin" and agents.describe("cycler")["params"] == {"period": 3}
        assert main(["list"]) == 0
        assert "cycler: plugin; period=3" in capsys.readouterr().out
        (entrant,) = parse_entrants("cycler:period=5")
        assert entrant.external and agents.is_outside("cycler") and not agents.is_outside("tracker")
        config = TournamentConfig((entrant,), tuple(parse_entrants("tracker")), rounds=2)
        assert run_tournament(config, tmp_path / "p.sqlite", progress=False) == (1, 1)
    finally:
        agents._plugins.cache_clear()


def test_a_plugin_that_raises_at_load_is_marked_and_the_others_are_listed(yours, capsys):
    dist = yours / "broken-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: broken\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[aemadm_arena.agents]\nbroken = no_such_module_here:Agent\n")
    agents._plugins.cache_clear()
    try:
        assert main(["list"]) == 0
        captured = capsys.readouterr()
        assert "broken: BROKEN plugin, not usable: agent 'broken': the plugin" in captured.out
        assert "experiments:" in captured.out and "tracker: scripted bot" in captured.out  # the rest is there
        assert "1 plugin(s) failed to load: broken" in captured.err
    finally:
        agents._plugins.cache_clear()


@pytest.mark.parametrize("workers", [1, 2])
def test_a_move_that_blocks_forever_stops_the_tournament_in_one_line(yours, tmp_path, workers):
    from aemadm_arena.tournament.match import TimeLimitError, TimeLimits

    config = TournamentConfig(tuple(parse_entrants("yours:Sleeper")), tuple(parse_entrants("tracker,walls")), rounds=2)
    db = tmp_path / "t.sqlite"
    with pytest.raises(TimeLimitError, match=r"entrant 'yours:Sleeper' \(blue_0, round 0\) took longer than the move "
                       r"time limit \(0.5 s\) in act; raise it with --move-time-limit"):  # fmt: skip
        run_tournament(config, db, workers=workers, progress=False, limits=TimeLimits(move=0.5))


def test_the_cli_names_the_slow_entrant_and_the_flag(yours, tmp_path):
    argv = [sys.executable, "-m", "aemadm_arena", "tournament", "--entrants", "yours:Sleeper", "--opponents",
            "tracker", "--rounds", "2", "--move-time-limit", "0.5", "--db", str(tmp_path / "t.sqlite")]  # fmt: skip
    done = subprocess.run(
        argv, capture_output=True, text=True, timeout=120, env=os.environ | {"SDL_VIDEODRIVER": "dummy"}
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "took longer than the move time limit (0.5 s) in act" in done.stderr


def test_a_match_past_its_time_limit_stops_naming_the_match(tmp_path):
    from aemadm_arena.tournament.match import TimeLimitError, TimeLimits

    config = TournamentConfig(tuple(parse_entrants("walls,tracker")), rounds=3)
    with pytest.raises(TimeLimitError, match=r"match tracker vs walls passed its time limit of 0.001 s in round 0"):
        run_tournament(config, tmp_path / "t.sqlite", progress=False, limits=TimeLimits(match=0.001))
    assert run_tournament(config, tmp_path / "t.sqlite", progress=False, limits=TimeLimits(match=0)) == (2, 2)


@pytest.mark.parametrize("value", ["-1", "inf", "soon"])
def test_a_bad_time_limit_is_one_line(value, capsys):
    assert_exit = pytest.raises(SystemExit)
    with assert_exit as exc:
        main(["tournament", "--entrants", "walls,tracker", "--move-time-limit", value])
    assert exc.value.code == 2 and "expected seconds (a number >= 0; 0: no limit)" in capsys.readouterr().err


def test_a_broken_entrant_says_what_is_kept_and_the_way_on_which_works(yours, tmp_path, capsys):
    db = str(tmp_path / "t.sqlite")
    argv = ["tournament", "--entrants", "tracker,walls,yours:Cheater", "--rounds", "3", "--db", db]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert not err[-1].startswith("usage") and len([line for line in err if "error:" in line]) == 1
    kept = int(err[-1].split("; ")[-2].split()[0])
    assert kept == len(read_store(db).matches) and kept >= 1
    assert "to go on without it, rerun without 'yours:Cheater' and add --drop yours:Cheater" in err[-1]
    again = ["tournament", "--entrants", "tracker,walls", "--rounds", "3", "--db", db]
    assert main(again) == 2
    assert (
        "a ladder only adds; to remove an entrant and its matches from the store, add --drop" in capsys.readouterr().err
    )
    assert main([*again, "--drop", "yours:Cheater"]) == 0
    out = capsys.readouterr()
    assert "dropped 'yours:Cheater'" in out.err and "2 matches played now" not in out.out
    stored = read_store(db)
    assert {e["label"] for e in stored.config["entrants"]} == {"tracker", "walls"}
    assert {(m["blue"], m["red"]) for m in stored.matches} == {("tracker", "walls"), ("walls", "tracker")}


def test_drop_refuses_what_the_store_does_not_hold_or_the_run_still_wants(tmp_path, capsys):
    db = str(tmp_path / "t.sqlite")
    assert main(["tournament", "--entrants", "tracker,walls", "--rounds", "1", "--db", db]) == 0
    before = (tmp_path / "t.sqlite").read_bytes()
    assert main(["tournament", "--entrants", "tracker,walls", "--rounds", "1", "--db", db, "--drop", "rammer"]) == 2
    assert "--drop: " in capsys.readouterr().err
    assert main(["tournament", "--entrants", "tracker,walls", "--rounds", "1", "--db", db, "--drop", "walls"]) == 2
    assert "it is still among this run's entrants" in capsys.readouterr().err
    assert (tmp_path / "t.sqlite").read_bytes() == before
