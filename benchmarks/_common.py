"""What the benchmark scripts share: the machine description and the JSON output."""

from __future__ import annotations

import json
import os
import platform
import resource
import subprocess
import time
from typing import Any

import numpy as np


def machine() -> dict[str, Any]:
    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
    }


def emit(result: dict[str, Any], out: str | None) -> None:
    """Print ``result`` as sorted JSON, and write it to ``out`` too when given."""
    text = json.dumps(result, indent=2, sort_keys=True)
    print(text)
    if out:
        with open(out, "w") as fh:
            fh.write(text + "\n")


def timed_run(command: list[str]) -> dict[str, float]:
    """Run ``command`` (progress bars off, output captured): its wall clock and its CPU time, both in seconds."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True, env=os.environ | {"TQDM_DISABLE": "1"})
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": round(wall, 1), "cpu_s": round(cpu, 1)}
