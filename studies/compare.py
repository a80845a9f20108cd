"""The tests that RESULTS' sections after the baseline table claim, recomputed from the committed JSONs.

Nothing is trained: each sample is the last score ratio against `tracker` of each training seed (10
rounds at 90,000 steps), from the baseline tables made at 2d7b29d (before both fixes) and at 3341bfc
(after them): ``table-2d7b29d.json`` and ``table-3341bfc.json`` hold their deep learners' last
evaluations, taken from `docs/results/baselines/baselines.json` of 5fcb0e0 and of 8b25376, so these tests
stay as they are when the table is rerun; and from the budget probes in this folder. A probe and the
table train on other seed streams (Mann-Whitney U); two probes of one algorithm share theirs (the search's
confirmation seeds), so they are paired by seed (Wilcoxon signed-rank). Holm's adjustment runs within
each family.

    python studies/compare.py > docs/results/deep-fixes/compare.md
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from aemadm_arena.experiments._stats import table
from aemadm_arena.statistics import compare_paired, compare_to_even, compare_unpaired, holm

HERE = Path(__file__).parents[1] / "docs" / "results" / "deep-fixes"  # the inputs and outputs
TABLES = {made: json.loads((HERE / f"table-{made}.json").read_text()) for made in ("2d7b29d", "3341bfc")}
LABELS = {"ppo": "PPO", "dqn": "DQN", "maskable-ppo": "MaskablePPO"}


def table_last(algorithm: str, made: str = "2d7b29d") -> np.ndarray:
    """A baseline table's last evaluation against `tracker`, one per training seed."""
    return np.array(TABLES[made]["last"][LABELS[algorithm]])


def probe_last(folder: str, algorithm: str) -> np.ndarray:
    """A budget probe's last evaluation against `tracker`, one per training seed (in seed order)."""
    probe = json.loads((HERE / folder / f"{algorithm}-budget" / "budget.json").read_text())
    (trial,) = probe["trials"]
    return np.array([seed[-1] for seed in trial["score_ratio_per_seed"]])


def unpaired(a: np.ndarray, b: np.ndarray, labels: tuple[str, str]):
    return compare_unpaired(a, b, censor_at=0.0, labels=labels)


def on_the_probes_seeds(sample: np.ndarray, probe: np.ndarray, label: str, probe_label: str) -> list:
    """A variant trained on the probe's seeds: paired against the probe by seed, and against an even fight."""
    return [
        compare_paired(sample, probe, censor_at=0.0, labels=(label, f"the same seeds {probe_label}")),
        compare_to_even(sample, label=f"{label}, against tracker"),
    ]


def families() -> dict[str, list]:
    fixes = [
        unpaired(probe_last(".", "dqn"), table_last("dqn"), ("DQN, normalized rewards", "DQN of the table")),
        unpaired(
            probe_last(".", "maskable-ppo"),
            table_last("maskable-ppo"),
            ("MaskablePPO, aim features", "MaskablePPO of the table (raw)"),
        ),
    ]
    fixed = {a: probe_last("opponent-types", a) for a in LABELS}
    opponent_types = [
        unpaired(fixed["ppo"], table_last("ppo"), ("PPO, after", "PPO of the table (before)")),
        unpaired(fixed["dqn"], table_last("dqn"), ("DQN, after", "DQN of the table (before)")),
        compare_paired(
            fixed["maskable-ppo"],
            probe_last(".", "maskable-ppo"),
            censor_at=0.0,
            labels=("MaskablePPO aim, after", "MaskablePPO aim, before (same seeds)"),
        ),
        *(compare_to_even(fixed[a], label=f"{LABELS[a]}, after, against tracker") for a in LABELS),
    ]
    rerun = [
        *(
            unpaired(table_last(a, "3341bfc"), table_last(a), (f"{LABELS[a]}, table of 3341bfc", "table of 2d7b29d"))
            for a in LABELS
        ),
        *(
            unpaired(table_last(a, "3341bfc"), fixed[a], (f"{LABELS[a]}, table of 3341bfc", "probe after d898213"))
            for a in LABELS
        ),
    ]
    longer = probe_last("opponent-types-120k", "maskable-ppo")
    budget = on_the_probes_seeds(longer, fixed["maskable-ppo"], "MaskablePPO aim, 120,000 steps", "at 90,000")
    relative = probe_last("relative-reward", "maskable-ppo")
    reward = [
        *on_the_probes_seeds(
            relative, fixed["maskable-ppo"], "MaskablePPO aim, relative reward", "on the env's reward"
        ),
        unpaired(
            relative, table_last("maskable-ppo", "3341bfc"), ("MaskablePPO aim, relative reward", "table of 3341bfc")
        ),
    ]
    return {
        "The two fixes of 4e504dc, against the table": fixes,
        "Training against the tracker that scores (d898213)": opponent_types,
        "The table rerun at 3341bfc, against the table before and the probes after the fix": rerun,
        "MaskablePPO's budget after the fix: 120,000 steps on the probe's seeds": budget,
        "MaskablePPO on a zero-sum reward (relative_reward=true, 90,000 steps, the probe's seeds)": reward,
    }


def report() -> str:
    """Every family's table, Holm-adjusted within it, as markdown."""
    lines = []
    for title, comparisons in families().items():
        rows = table(holm(comparisons), unit="score ratio", quick=False, lower="lower", higher="higher", digits=3)
        lines += [f"### {title}", "", *rows, ""]
    return "\n".join(lines)


if __name__ == "__main__":
    print(report(), end="")
