"""The benchmarks' workloads still run on the current API (each block once; nothing is timed here)."""

import sys
from pathlib import Path

import pytest

bench_speed = pytest.importorskip("bench_speed")


@pytest.mark.parametrize("name", ["epsilon-greedy", "ae-madm", "tracker"])
def test_decision_blocks_do_their_steps(name):
    assert bench_speed.decision_block(name, n=20)() == 20


def test_match_blocks_count_rounds_or_steps():
    from aemadm_arena.tournament.entrants import parse_spec

    blue, red = parse_spec("ae-madm"), parse_spec(bench_speed.ROBOT)
    assert bench_speed.match_block(blue, red, rounds=1)() == 1
    assert bench_speed.match_block(blue, red, rounds=1, count_steps=True)() > 0


def test_interleaved_rates_give_every_block_a_positive_rate():
    rates = bench_speed.interleaved_rates({"a": lambda: 1, "b": lambda: 2}, 0.001, 2)
    assert set(rates) == {"a", "b"} and all(rate > 0 for rate in rates.values())


def test_timed_run_times_a_command_and_fails_loudly():
    import subprocess

    from _common import timed_run

    timing = timed_run([sys.executable, "-c", "sum(range(10**6))"])
    assert set(timing) == {"wall_s", "cpu_s"} and timing["wall_s"] >= 0 and timing["cpu_s"] >= 0
    with pytest.raises(subprocess.CalledProcessError):
        timed_run([sys.executable, "-c", "raise SystemExit(3)"])


def test_the_demo_benchmark_times_the_makefiles_demo_command():
    import bench_tournament

    makefile = (Path(__file__).parents[1] / "Makefile").read_text()
    recipe = " ".join(makefile.split("\ndemo: ")[1].split("\n\n")[0].replace("\\\n", " ").split())
    assert " ".join(bench_tournament.DEMO) in recipe
