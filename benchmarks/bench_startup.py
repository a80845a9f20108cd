"""Start-up cost of the command line: CPU seconds of ``aemadm-arena --help`` and of a rejected argument.

Goal (the loose-ends issue): both answer in well under a second of CPU (the interpreter's start included),
so a typo costs nothing. Each command runs 5 times in a fresh process; the median CPU time (user + system
of the child) is reported. Prints one JSON object.

    python benchmarks/bench_startup.py [--out docs/benchmarks/startup.json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
from pathlib import Path

COMMANDS = {
    "help": ["--help"],
    "bad_argument": ["tournament", "--rounds", "0"],
    "import_only": None,
}


def _cpu(argv: list[str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    results: dict[str, object] = {"benchmark": "startup", "goal_cpu_s": 1.0, "python": sys.version.split()[0]}
    for name, command in COMMANDS.items():
        argv = [sys.executable, "-c", "import aemadm_arena.cli"] if command is None else [
            sys.executable, "-m", "aemadm_arena", *command]  # fmt: skip
        results[f"{name}_cpu_s"] = round(statistics.median(_cpu(argv) for _ in range(5)), 3)
    results["met"] = max(results["help_cpu_s"], results["bad_argument_cpu_s"]) < 1.0  # type: ignore[type-var]
    text = json.dumps(results, indent=2)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")


if __name__ == "__main__":
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    main()
