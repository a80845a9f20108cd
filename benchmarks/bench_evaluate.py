"""How long ``aemadm-arena evaluate`` takes: a tabular learner over the whole suite, and ``--quick``.

Goals (the evaluation-suite issue): the whole ``arena-v0`` suite for a tabular learner under 2 minutes on
this 2-core machine, ``--quick`` under 20 s. Each is ``python -m aemadm_arena evaluate SPEC --workers 2``
into a temporary folder, one fresh process each, timed from outside (wall clock, and the CPU time of the
process and its workers). Prints one JSON object.

    python benchmarks/bench_evaluate.py [--out docs/benchmarks/evaluate.json] [--spec ae-madm]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from _common import emit, timed_run

GOALS_S = {"full": 120.0, "quick": 20.0}


def _timed(spec: str, quick: bool, folder: Path) -> dict[str, float]:
    command = [sys.executable, "-m", "aemadm_arena", "evaluate", spec, "--workers", "2", "--out", str(folder)]
    return timed_run([*command, *(["--quick"] if quick else [])])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None)
    parser.add_argument("--spec", nargs="*", default=["ae-madm", "epsilon-greedy"])
    parser.add_argument(
        "--conditions", default="Measured on this 2-core machine, nothing else running.", help="said under the table"
    )
    args = parser.parse_args()
    runs: dict[str, dict[str, dict[str, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for spec in args.spec:
            for size in GOALS_S:
                runs.setdefault(spec, {})[size] = _timed(spec, size == "quick", Path(tmp) / f"{spec}-{size}")
                print(spec, size, runs[spec][size], file=sys.stderr)
    result = {
        "benchmark": "evaluate on arena-v0",
        "runs": runs,
        "goal_wall_s": GOALS_S,
        "met": all(r[size]["wall_s"] < goal for r in runs.values() for size, goal in GOALS_S.items()),
        "load_average_at_end": round(os.getloadavg()[0], 2),
        "conditions": args.conditions,
    }
    emit(result, args.out)


if __name__ == "__main__":
    main()
