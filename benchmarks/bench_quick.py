"""How long every ``reproduce NAME --quick`` takes: wall clock and CPU seconds, one fresh process each.

Goal (the loose-ends issue): every quick run is a smoke run of under a minute on this 2-core machine.
Each run is ``python -m aemadm_arena reproduce NAME --quick --workers 2`` into a temporary folder, timed
from outside (wall clock, and the CPU time of the process and its workers). Prints one JSON object.

    python benchmarks/bench_quick.py [--out docs/benchmarks/quick.json] [--only confrontation ...]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from _common import emit, timed_run

NAMES = ("migration", "wmr", "confrontation", "transfer", "baselines")
GOAL_S = 60.0


def _timed(name: str, folder: Path) -> dict[str, float]:
    command = [sys.executable, "-m", "aemadm_arena", "reproduce", name, "--quick", "--workers", "2"]
    return timed_run([*command, "--out", str(folder)])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None)
    parser.add_argument("--only", nargs="*", choices=NAMES, default=list(NAMES))
    parser.add_argument(
        "--conditions", default="Measured on this 2-core machine, nothing else running.", help="said under the table"
    )
    args = parser.parse_args()
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.only:
            runs[name] = _timed(name, Path(tmp) / name)
            print(name, runs[name], file=sys.stderr)
    result = {
        "benchmark": "quick reproductions",
        "runs": runs,
        "goal_wall_s": GOAL_S,
        "met": all(r["wall_s"] < GOAL_S for r in runs.values()),
        "load_average_at_end": round(os.getloadavg()[0], 2),
        "conditions": args.conditions,
    }
    emit(result, args.out)


if __name__ == "__main__":
    main()
