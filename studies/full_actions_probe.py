"""What do the full actions cost a robot that already knows where to aim? The scripted tracker on both.

MaskablePPO is the one deep baseline on the arena's ``full`` actions: it drives its own gun, which holds or
turns at the gun's full rate (20 degrees a turn), while a robot on the paper's actions has the shared
scripted gunner, which turns by exactly the angle to the enemy. This probe plays the same bot, ``tracker``,
with the same observations (``vector``) on either action type, through the evaluation suite (``arena-v0``,
the 1 v 1 scenarios against the scripted bots, 10 runs of 10 rounds, seed 0). The suite's runs draw the
same rounds for every entrant, so the two are paired by run (Wilcoxon signed-rank, Holm over the family).

    python studies/full_actions_probe.py > docs/results/deep-fixes/full_actions_probe.md

About a minute on 2 cores. Nothing is trained.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import gymnasium as gym
import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena.evaluation import evaluate
from aemadm_arena.evaluation.reference import reference_table_path
from aemadm_arena.experiments._stats import table
from aemadm_arena.statistics import compare_paired, compare_to_even, holm

HERE = Path(__file__).parents[1] / "docs" / "results" / "deep-fixes"  # the inputs and outputs
DUELS = ["duel-sitting-duck", "duel-spinner", "duel-walls", "duel-tracker", "duel-rammer"]
TABLE = json.loads((HERE / "table-3341bfc.json").read_text())["last"]["MaskablePPO"]


def tracker_scores(action_type: str, folder: Path) -> np.ndarray:
    """``scores[run, duel]`` of a tracker checkpoint made for vector observations and ``action_type``."""
    env = gym.make("aemadm_arena/TankDuel-v0", obs_type="vector", action_type=action_type)
    path = folder / f"tracker-vector-{action_type}.npz"
    agents.make("tracker", env.observation_space, env.action_space, seed=0).save(path)
    return evaluate(str(path), scenarios=DUELS, workers=2).scores


def reference_duel_tracker(label: str) -> float:
    entries = json.loads(reference_table_path().read_text())["entries"]
    (entry,) = (e for e in entries if e["entrant"]["label"] == label)
    (scenario,) = (s for s in entry["scenarios"] if s["name"] == "duel-tracker")
    return float(scenario["score_ratio"]["value"])


def report() -> str:
    with tempfile.TemporaryDirectory() as folder:
        paper, full = (tracker_scores(action, Path(folder)) for action in ("paper", "full"))
    lines = [
        "### The scripted tracker on the paper's actions and on the full actions (vector observations)",
        "",
        "| scenario | paper actions: mean score ratio | full actions |",
        "|---|---|---|",
        *(f"| {name} | {paper[:, k].mean():.3f} | {full[:, k].mean():.3f} |" for k, name in enumerate(DUELS)),
        f"| mean over the duels | {paper.mean():.3f} | {full.mean():.3f} |",
        "",
    ]
    comparisons = [
        compare_paired(full[:, k], paper[:, k], censor_at=0.0, labels=(f"{name}, full actions", "paper actions"))
        for k, name in enumerate(DUELS)
    ]
    tracker = DUELS.index("duel-tracker")
    comparisons.append(compare_to_even(full[:, tracker], label="duel-tracker, full actions, against tracker"))
    rows = table(holm(comparisons), unit="score ratio", quick=False, lower="lower", higher="higher", digits=3)
    lines += [*rows, ""]
    lines += [
        "For comparison, against `tracker` on the full actions (aim features): MaskablePPO's last evaluations "
        f"in the baseline table of 3341bfc, median {np.median(TABLE):.3f} over 10 training seeds "
        f"(min {min(TABLE):.3f}, max {max(TABLE):.3f}); the shipped reference policy "
        f"{reference_duel_tracker('maskable-ppo'):.3f}; the paper-typed tracker itself "
        f"{reference_duel_tracker('tracker'):.3f}.",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    print(report(), end="")
