"""Leaderboard speed: a store of 100,000 rounds (synthetic scores, 10 entrants, 1 v 2), read and rated.

Goal (the ratings issue): the whole leaderboard (read the store, fit the ratings with their bootstrap, the
cross table, the JSON) in under 2 s on this 2-core machine. Timed three times in a fresh process, as the
``leaderboard`` command would run: the first call also pays for importing scipy.optimize (about 1 s here,
once per process), the goal is judged on the others. The store is made by the current code (schema 3:
packed numbers per match). Prints one JSON object.

    python benchmarks/bench_leaderboard.py [--rounds 100000] [--out docs/benchmarks/leaderboard.json]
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
import json, sys, time
from aemadm_arena.tournament import leaderboard, read_store, render
from aemadm_arena.tournament.leaderboard import NEEDED
timings = []
for _ in range(3):
    start = time.perf_counter()
    config, _, rounds = read_store(sys.argv[1], columns=NEEDED)
    read_s = time.perf_counter() - start
    text = render(leaderboard(config, rounds), "json")
    timings.append((read_s, time.perf_counter() - start, len(text)))
print(json.dumps(timings))
"""


def _config(rounds_per_match: int) -> dict:
    entrant = {"agent": "walls", "checkpoint_sha256": None, "learn": False, "params": {}}
    return {
        "entrants": [{**entrant, "label": label} for label in ENTRANTS],
        "opponents": [],
        "arena": {"team_sizes": [1, 2], "formation": "wedge", "obs_type": "paper", "action_type": "paper",
                  "max_cycles": 2000},
        "rounds": rounds_per_match,
        "seeds": 2,
        "seed": 0,
    }  # fmt: skip


def _rows(rng: np.random.Generator, blue: str, red: str, rounds: int, strength: dict[str, float]) -> list[RoundRow]:
    rows = []
    for r in range(rounds):
        share = 1 / (1 + np.exp(-(strength[blue] - strength[red] - 0.4)))
        blue_total = float(rng.gamma(4.0, 30 * share))
        for robot, side, entrant, total in (
            ("blue_0", "blue", blue, blue_total),
            ("red_0", "red", red, float(rng.gamma(4.0, 30 * (1 - share)))),
            ("red_1", "red", red, float(rng.gamma(4.0, 30 * (1 - share)))),
        ):
            rows.append(RoundRow(**{"round": r, "robot": robot, "side": side, "entrant": entrant, "survival": 0.0,
                         "last_survivor": 0.0, "bullet_damage": total, "bullet_kill": 0.0, "ram_damage": 0.0,
                         "ram_kill": 0.0, "total": total, "damage_dealt": total, "survived": True,
                         "won": bool(side == "red"), "length": 100, "epsilon": None}))  # fmt: skip
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=100_000)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    pairs = [(b, r) for b in ENTRANTS for r in ENTRANTS if b != r]
    per_match = -(-args.rounds // (2 * len(pairs)))
    rng = np.random.default_rng(0)
    strength = {label: float(x) for label, x in zip(ENTRANTS, np.linspace(-1, 1, len(ENTRANTS)), strict=True)}
    with tempfile.TemporaryDirectory() as folder:
        db = Path(folder) / "big.sqlite"
        with Store(db, _config(per_match)) as store:
            for blue, red in pairs:
                for s in range(2):
                    key = json.dumps([blue, red, s])
                    store.add_match(key, blue, red, s, 1.0, _rows(rng, blue, red, per_match, strength))
        timings = json.loads(
            subprocess.run([sys.executable, "-c", TIMER, str(db)], check=True, capture_output=True, text=True).stdout
        )
        rows = len(read_store(db, columns=NEEDED)[2])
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
    }
    print(json.dumps(result, indent=2))
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
