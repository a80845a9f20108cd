"""Digests of each reproduction's tiny test run, recorded when the committed results are regenerated.

    python tests/experiments/recorded.py   # rewrites recorded_results.json (only with new committed results)

The committed full results (docs/results) are too long to rerun in CI; the tests' tiny runs of the same
code are not. ``recorded_results.json`` holds the digest of each tiny run's JSON (wall-clock times and
the worker count left out) made by the code that made the committed results, and each experiment's test
compares its run with it: a change that moves results fails until the results are regenerated and the
digests recorded again, in the same change.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

PATH = Path(__file__).with_name("recorded_results.json")


def _strip(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in ("wall_s", "workers")}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def digest(result: Any) -> str:
    text = json.dumps(_strip(result.to_json()), sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def recorded(name: str) -> str:
    return json.loads(PATH.read_text())[name]


def _tiny_runs() -> dict[str, Any]:
    sys.path.insert(0, str(Path(__file__).parent))
    import test_confrontation
    import test_transfer

    from aemadm_arena.experiments import confrontation, transfer

    return {
        "confrontation": confrontation.run(confrontation.ConfrontationConfig.smoke(**test_confrontation.TINY)),
        "transfer": transfer.run(transfer.TransferConfig.smoke(**test_transfer.TINY)),
    }


if __name__ == "__main__":
    PATH.write_text(json.dumps({k: digest(v) for k, v in _tiny_runs().items()}, indent=2, sort_keys=True) + "\n")
    print(f"wrote {PATH}")
