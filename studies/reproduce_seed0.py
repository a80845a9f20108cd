"""Does one training of the committed MaskablePPO probe reproduce on this machine?

Retrains seed 0 of `opponent-types/maskable-ppo-budget` (90,000 steps, as its command trained it) and prints
its five evaluations against `tracker` beside the committed ones:

    python studies/reproduce_seed0.py > docs/results/deep-fixes/reproduce_seed0.txt

About 5 minutes on one core. Made at fb745bf on another machine than the probe (both x86_64, 2 cores):
the first three evaluations (18,000-54,000 steps) are equal to every digit, the last two differ, so the
training's floating point drifts between machines and the drift shows after about 54,000 steps.
"""

from __future__ import annotations

import json
from pathlib import Path

from aemadm_arena.experiments import search

RESULTS = Path(__file__).parents[1] / "docs" / "results" / "deep-fixes"
PROBE = RESULTS / "opponent-types" / "maskable-ppo-budget" / "budget.json"

if __name__ == "__main__":
    config = search.SearchConfig("maskable-ppo", steps=90_000, seeds=10, eval_rounds=10, confirm=(1,), workers=1)
    now = search._run_trial(search.Trial(1, 0, True), config)
    committed = json.loads(PROBE.read_text())["trials"][0]["score_ratio_per_seed"][0]
    print("steps    ", [steps for steps, _ in now["curve"]])
    print("now      ", [round(x, 4) for _, x in now["curve"]])
    print("committed", [round(x, 4) for x in committed])
