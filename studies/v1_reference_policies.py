"""The deep policies of the arena-v1 reference table: each v1 study's median training seed.

The table reports a deep baseline by one frozen policy, its seeds' median, not a lucky or unlucky seed: of
the study's training seeds, the one whose last score against ``tracker`` is the median (of an even count,
the lower of the two middle ones), with the seeds' range beside it. For each study folder (written by
``studies/v1_deep_baselines.py`` or ``studies/marl_baselines.py``, with ``policies/``) this copies that
seed's policy to
``OUT/ALGORITHM.npz`` and writes ``OUT/ALGORITHM.json``: how it was made, which seed, and the spread.

    python studies/v1_reference_policies.py docs/results/v1-deep-ppo docs/results/v1-deep-dqn \\
        --out docs/results/evaluation-v1/policies
    python -m aemadm_arena.evaluation.make table --suite arena-v1 --deep docs/results/evaluation-v1/policies
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path
from typing import Any

ALGORITHMS = {"PPO": "ppo", "MaskablePPO": "maskable-ppo", "DQN": "dqn", "IPPO": "ippo", "MAPPO": "mappo"}


def median_seed(runs: list[dict[str, Any]]) -> tuple[int, float, list[float]]:
    """``(seed, its last score, every seed's last score)``: the lower median of the seeds' last scores."""
    last = sorted((run["curve"][-1][1], run["seed"]) for run in runs)
    score, seed = last[(len(last) - 1) // 2]
    return seed, score, [s for s, _ in last]


def pick(study: Path, out: Path) -> list[Path]:
    single = study / "v1_deep.json"
    data = json.loads((single if single.exists() else study / "marl.json").read_text())
    written = []
    for label, runs in data["runs" if single.exists() else "marl"].items():
        name = ALGORITHMS[label]
        seed, score, scores = median_seed(runs)
        target = out / f"{name}.npz"
        shutil.copyfile(study / "policies" / f"{name}-seed{seed}.npz", target)
        made_by = (
            f"{data['command']}: training seed {seed}, the median of {len(scores)} seeds' last scores against "
            f"tracker ({score:.3f}; the seeds' range {scores[0]:.3f}-{scores[-1]:.3f})"
        )
        target.with_suffix(".json").write_text(json.dumps({"made_by": made_by, "seed": seed}, indent=2) + "\n")
        written.append(target)
    return written


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="+", type=Path, help="folders written by studies/v1_deep_baselines.py")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for study in args.studies:
        for path in pick(study, args.out):
            print(path)


if __name__ == "__main__":
    main()
