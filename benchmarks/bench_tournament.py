"""Tournament throughput: rounds per second and matches per minute, local with 1 and 2 workers and Ray,
and the wall time of ``make demo``'s tournament (the quick reproductions: ``benchmarks/bench_quick.py``).

    python benchmarks/bench_tournament.py [--rounds 20] [--out FILE]

The tournament is the demo's design (AE-MADM, AE and MADM against epsilon-greedy, epsilon-decreasing and
softmax, 1 v 1 paper mode), all learning; every backend plays the same matches into a fresh store, and the
leaderboards are checked equal. Prints one JSON object; the goals are DESIGN's and the issue's.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from _common import emit, machine, timed_run

from aemadm_arena.tournament import TournamentConfig, leaderboard, parse_entrants, read_store, render, run_tournament

#: make demo's tournament (the Makefile's `demo` target), without its --db
DEMO = ["tournament", "--entrants", "ae-madm,ae,madm", "--opponents", "epsilon-greedy,epsilon-decreasing,softmax",
        "--rounds", "10", "--seeds", "2", "--workers", "2"]  # fmt: skip


def _tournament(rounds: int, seeds: int) -> TournamentConfig:
    return TournamentConfig(
        tuple(parse_entrants("ae-madm,ae,madm")),
        tuple(parse_entrants("epsilon-greedy,epsilon-decreasing,softmax")),
        rounds=rounds,
        seeds=seeds,
    )


def _backend(config: TournamentConfig, folder: Path, name: str, workers: int) -> tuple[dict[str, float], str]:
    db = folder / f"{name}-{workers}.sqlite"
    start = time.perf_counter()
    played, _ = run_tournament(config, db, workers=workers, backend=name, progress=False)
    wall = time.perf_counter() - start
    stored, _, rounds = read_store(db)
    measure = {
        "wall_s": wall,
        "matches": played,
        "rounds_per_s": played * config.rounds / wall,
        "matches_per_min": 60 * played / wall,
    }
    return measure, render(leaderboard(stored, rounds), "json")


def _timed(fn, *args, **kwargs) -> float:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    fn(*args, **kwargs)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=20, help="rounds per match (default: 20)")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    config = _tournament(args.rounds, seeds=2)
    results: dict[str, object] = {"machine": machine(), "tournament": {"matches": 18, "rounds_per_match": args.rounds}}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        boards = {}
        for name, workers in (("local", 1), ("local", 2), ("ray", 2)):
            try:
                results[f"{name}_{workers}"], boards[f"{name}_{workers}"] = _backend(config, folder, name, workers)
            except Exception as exc:  # Ray missing or unable to start: say so in the JSON
                results[f"{name}_{workers}"] = {"error": f"{type(exc).__name__}: {exc}"}
        results["leaderboards_equal"] = len(set(boards.values())) == 1
        results["demo_tournament_s"] = _timed(
            run_tournament, _tournament(10, seeds=2), folder / "demo.sqlite", workers=2, progress=False
        )
        # the README's main job as a user runs it (make demo's command, a fresh process): wall and CPU
        demo = [sys.executable, "-m", "aemadm_arena", *DEMO, "--db", str(folder / "d.sqlite")]
        results["demo_command"] = timed_run(demo)
    results["goals"] = {"demo_tournament_s": "< 120"}  # the quick reproductions: benchmarks/bench_quick.py
    emit(results, args.out)


if __name__ == "__main__":
    main()
