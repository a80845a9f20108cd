"""Digests of each reproduction's tiny test run, recorded when the committed results are regenerated.

    python tests/_support/recorded.py   # rewrites recorded_results.json (only with new committed results)

The committed full results (docs/results) are too long to rerun in CI; the tests' tiny runs of the same
code are not. ``recorded_results.json`` holds the digest of each tiny run's JSON (wall-clock times and
the worker count left out) made by the code that made the committed results, and each experiment's test
compares its run with it: a change that moves results fails until the results are regenerated and the
digests recorded again, in the same change.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

PATH = Path(__file__).parents[1] / "experiments" / "recorded_results.json"
#: the tiny runs whose digests are recorded (the experiments' tests run the same)
TINY = {
    "confrontation": {"seeds": 2, "rounds": 5, "train_rounds": 2, "pretrain_blocks": 1, "workers": 1},
    "transfer": {"seeds": 2, "rounds": 10, "source_rounds": 2, "train_rounds": 2, "pretrain_blocks": 1, "workers": 1},
}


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
    from aemadm_arena.experiments import confrontation, transfer

    return {
        "confrontation": confrontation.run(confrontation.ConfrontationConfig.smoke(**TINY["confrontation"])),
        "transfer": transfer.run(transfer.TransferConfig.smoke(**TINY["transfer"])),
    }


if __name__ == "__main__":
    PATH.write_text(json.dumps({k: digest(v) for k, v in _tiny_runs().items()}, indent=2, sort_keys=True) + "\n")
    print(f"wrote {PATH}")
