"""Leaderboard speed: a store of 100,000 rounds (synthetic scores, 10 entrants, 1 v 2), read and rated; and a
store of 1,000 entrants (each plays the next two in a ring, 10 rounds a match, 1 v 1).

Goals: the whole leaderboard (read the store, fit the ratings with their bootstrap, the cross table, the JSON)
of the 100,000 rounds in under 2 s on this 2-core machine (the ratings issue), and of the 1,000 entrants in
under 5 s and 1 GB of memory, imports included (the reliability issue: it took 75-89 s and 9.1 GB). Timed
three times in a fresh process, as the ``leaderboard`` command would run: the first call also pays for
importing scipy.optimize (about 1 s here, once per process), the 100,000 rounds' goal is judged on the others.
The stores are made by the current code (schema 4: each round stored once, a digest per column). Prints one JSON object.

    python benchmarks/bench_leaderboard.py [--rounds 100000] [--entrants 1000] [--out docs/benchmarks/leaderboard.json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from aemadm_arena.tournament import Store, read_store
from aemadm_arena.tournament.leaderboard import NEEDED
from aemadm_arena.tournament.store import RoundRow

ENTRANTS = [f"bot-{i}" for i in range(10)]
TIMER = """
import json, resource, sys, time
began = time.perf_counter()
from aemadm_arena.tournament import leaderboard, read_store, render
from aemadm_arena.tournament.leaderboard import NEEDED
timings = []
for _ in range(int(sys.argv[2])):
    start = time.perf_counter()
    config, _, rounds = read_store(sys.argv[1], columns=NEEDED)
    read_s = time.perf_counter() - start
    text = render(leaderboard(config, rounds), "json")
    timings.append((read_s, time.perf_counter() - start, len(text)))
peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"timings": timings, "first_with_imports_s": time.perf_counter() - began, "peak_mb": peak_mb}))
"""


def _config(labels: list[str], rounds_per_match: int, reds: int, seeds: int) -> dict:
    entrant = {"agent": "walls", "checkpoint_sha256": None, "learn": False, "params": {}}
    return {
        "entrants": [{**entrant, "label": label} for label in labels],
        "opponents": [],
        "arena": {"team_sizes": [1, reds], "formation": "wedge" if reds > 1 else "line", "obs_type": "paper",
                  "action_type": "paper", "max_cycles": 2000},
        "rounds": rounds_per_match,
        "seeds": seeds,
        "seed": 0,
    }  # fmt: skip


def _rows(
    rng: np.random.Generator, blue: str, red: str, rounds: int, strength: dict[str, float], reds: int
) -> list[RoundRow]:
    rows = []
    for r in range(rounds):
        share = 1 / (1 + np.exp(-(strength[blue] - strength[red] - 0.4)))
        blue_total = float(rng.gamma(4.0, 30 * share))
        red_totals = [float(rng.gamma(4.0, 30 * (1 - share))) for _ in range(reds)]
        for robot, side, entrant, total in (
            ("blue_0", "blue", blue, blue_total),
            *((f"red_{i}", "red", red, t) for i, t in enumerate(red_totals)),
        ):
            rows.append(RoundRow(**{"round": r, "robot": robot, "side": side, "entrant": entrant, "survival": 0.0,
                         "last_survivor": 0.0, "bullet_damage": total, "bullet_kill": 0.0, "ram_damage": 0.0,
                         "ram_kill": 0.0, "total": total, "damage_dealt": total, "survived": True,
                         "won": bool(side == "red"), "length": 100, "epsilon": None}))  # fmt: skip
    return rows


def _store(db: Path, labels: list[str], pairs: list[tuple[str, str]], per_match: int, reds: int, seeds: int) -> None:
    rng = np.random.default_rng(0)
    strength = {label: float(x) for label, x in zip(labels, np.linspace(-1, 1, len(labels)), strict=True)}
    with Store(db, _config(labels, per_match, reds, seeds)) as store:
        for blue, red in pairs:
            for s in range(seeds):
                key = json.dumps([blue, red, s])
                store.add_match(key, blue, red, s, 1.0, _rows(rng, blue, red, per_match, strength, reds))


def _time(db: Path, repeats: int) -> dict:
    done = subprocess.run([sys.executable, "-c", TIMER, str(db), str(repeats)], check=True, capture_output=True,
                          text=True)  # fmt: skip
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=100_000)
    parser.add_argument("--entrants", type=int, default=1000)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    pairs = [(b, r) for b in ENTRANTS for r in ENTRANTS if b != r]
    per_match = -(-args.rounds // (2 * len(pairs)))
    many = [f"bot-{i:04d}" for i in range(args.entrants)]
    ring = [(many[i], many[(i + d) % len(many)]) for i in range(len(many)) for d in (1, 2)]
    with tempfile.TemporaryDirectory() as folder:
        db, wide = Path(folder) / "big.sqlite", Path(folder) / "wide.sqlite"
        _store(db, ENTRANTS, pairs, per_match, reds=2, seeds=2)
        _store(wide, many, ring, 10, reds=1, seeds=1)
        timed, timed_wide = _time(db, 3), _time(wide, 1)
        rows = len(read_store(db, columns=NEEDED)[2])
        wide_bytes = wide.stat().st_size
    timings = timed["timings"]
    wide_s = timed_wide["first_with_imports_s"]
    result = {
        "benchmark": "leaderboard",
        "rounds": per_match * 2 * len(pairs),
        "round_rows": rows,
        "entrants": len(ENTRANTS),
        "first_read_store_s": round(timings[0][0], 3),
        "first_leaderboard_s": round(timings[0][1], 3),
        "warm_leaderboard_s": round(min(t for _, t, _ in timings[1:]), 3),
        "goal_s": 2.0,
        "met": min(t for _, t, _ in timings[1:]) < 2.0,
        "json_bytes": timings[0][2],
        "many_entrants": {
            "entrants": len(many),
            "matches": len(ring),
            "store_bytes": wide_bytes,
            "leaderboard_with_imports_s": round(wide_s, 3),
            "peak_mb": round(timed_wide["peak_mb"]),
            "goal": "under 5 s and 1024 MB",
            "met": wide_s < 5.0 and timed_wide["peak_mb"] < 1024,
        },
    }
    print(json.dumps(result, indent=2))
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
