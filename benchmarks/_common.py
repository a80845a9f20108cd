"""What the benchmark scripts share: the machine description and the JSON output."""

from __future__ import annotations

import json
import os
import platform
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
