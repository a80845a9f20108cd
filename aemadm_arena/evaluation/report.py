"""An evaluation's report: a markdown table and a figure; the reference table's markdown and figures.

Everything here reads the evaluation's JSON (``Evaluation.to_json()`` or a file), so the numbers shown are
the file's.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena._figures import pyplot, save
from aemadm_arena.evaluation.records import (
    EvaluationRecord,
    IntervalRecord,
    RankedRecord,
    ReferenceTable,
    StandingRecord,
)
from aemadm_arena.evaluation.reference import duel_aggregates, duel_names, scores_on, separation
from aemadm_arena.statistics import Interval

__all__ = ["markdown", "plot", "plot_table", "table_markdown"]


def _ci(interval: IntervalRecord, digits: int = 2) -> str:
    if interval["high"] - interval["low"] < 10**-digits / 2:  # an interval of no width says nothing: say why
        return f"{interval['value']:.{digits}f} (every resample gives it: no spread for an interval)"
    return Interval(interval["value"], interval["low"], interval["high"]).format(digits)


def markdown(data: EvaluationRecord) -> str:
    """The evaluation as markdown: per scenario and over the suite, and against earlier agents if asked."""
    protocol = data["protocol"]
    lines = [
        f"# {data['entrant']['label']} on {data['suite']}",
        "",
    ]
    if data["quick"]:
        lines += [
            "**Smoke run (`--quick`)**: too few runs and rounds to measure anything; not comparable with a full run.",
            "",
        ]
    lines += [
        f"{protocol['runs']} runs of {protocol['rounds']} rounds per scenario (rounds cut at {protocol['max_cycles']} "
        f"steps), seed {data['seed']}. Score: the agent's per-robot score ratio over a run (0.5 = an even fight), "
        "mean over runs with a 95% stratified-bootstrap interval.",
        "",
        "| scenario | arena | score ratio [95% CI] | rounds won |",
        "|---|---|---|---|",
    ]
    for s in data["scenarios"]:
        blue, red = s["team_sizes"]
        mate = f" + {s['teammate']}" if s["teammate"] else ""
        arena = f"{blue} v {red} {s['formation']}: {s['opponent']}{mate}"
        lines.append(f"| {s['name']} | {arena} | {_ci(s['score_ratio'])} | {s['win_rate']:.0%} |")
    agg = data["aggregates"]
    lines += [
        "",
        "Over the suite (rliable's aggregates; the optimality gap is the mean shortfall below an even fight, 0.5):",
        "",
        "| IQM | mean | median | optimality gap |",
        "|---|---|---|---|",
        f"| {_ci(agg['iqm'])} | {_ci(agg['mean'])} | {_ci(agg['median'])} | {_ci(agg['optimality_gap'])} |",
    ]
    if data["against"]:
        lines += [
            "",
            "Probability of improvement over each earlier agent, P(this > it) [95% CI], over the scenarios both "
            "played (a deep policy of the reference table plays the 1 v 1 scenarios only: its vector observation "
            "has one block per enemy):",
            "",
        ]
        lines += ["| agent | scenarios both played | P(improvement) |", "|---|---|---|"]
        for row in data["against"]:
            lines.append(f"| {row['label']} | {row['scenarios']} | {_ci(row['probability_of_improvement'])} |")
    if data["standing"] is not None:
        lines += ["", _standing(data["standing"])]
    return "\n".join(lines)


def _standing(standing: StandingRecord) -> str:
    """Where the agent lands in the table, by the table's own column, with its neighbours."""

    def who(row: RankedRecord | None, where: str) -> str:
        return f"{where}: {row['label']} ({_ci(row['iqm'])})" if row else f"nobody {where}"

    return (
        f"**Where it lands:** rank {standing['rank']} of {standing['of']} in the reference table, ranked as the "
        f"table is, by the IQM over its {standing['scenarios']} 1 v 1 scenarios (every agent of the table plays "
        f"them): {_ci(standing['iqm'])}; {who(standing['above'], 'above it')}; {who(standing['below'], 'below it')}."
    )


def plot(data: EvaluationRecord, path: Path) -> Path:
    """Each scenario's score ratio with its interval, and the suite's aggregates, in one figure."""
    plt = pyplot()

    names = [s["name"] for s in data["scenarios"]]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 0.4 * len(names) + 1.6), width_ratios=(3, 2))
    _bars(left, names, [s["score_ratio"] for s in data["scenarios"]], "score ratio per robot (0.5 = even)")
    agg = data["aggregates"]
    _bars(right, ["IQM", "mean", "median"], [agg["iqm"], agg["mean"], agg["median"]], "over the suite")
    title = f"{data['entrant']['label']} on {data['suite']}" + (" (smoke run)" if data["quick"] else "")
    fig.suptitle(title)
    save(fig, path)
    return path


def _bars(ax: Any, names: Sequence[str], intervals: Sequence[IntervalRecord], xlabel: str) -> None:
    values = np.array([i["value"] for i in intervals])
    errors = np.array([[i["value"] - i["low"] for i in intervals], [i["high"] - i["value"] for i in intervals]])
    y = np.arange(len(names))[::-1]
    ax.barh(y, values, xerr=errors, color="#0072B2", alpha=0.8, capsize=3)
    ax.axvline(0.5, color="#555555", linestyle="--", linewidth=1)
    ax.set_yticks(y, names)
    ax.set_xlim(0, 1)
    ax.set_xlabel(xlabel)


def table_markdown(table: ReferenceTable) -> str:
    """The reference table as markdown: agents by IQM over the 1 v 1 scenarios, with the suite's aggregates
    where an agent played every scenario, and the per-scenario means."""
    duel = duel_aggregates(table)
    names = [s["name"] for s in max(table["entries"], key=lambda e: len(e["scenarios"]))["scenarios"]]
    short = [n.replace("duel-reference-", "ref-").replace("duel-", "") for n in names]
    protocol = table["protocol"]
    if all(len(e["scenarios"]) == len(names) for e in table["entries"]):  # every agent plays every scenario
        entries = sorted(table["entries"], key=lambda e: -e["aggregates"]["iqm"]["value"])
        ranked = f"Ranked by the IQM over all {len(names)} scenarios, which every agent plays here."
    else:
        entries = sorted(table["entries"], key=lambda e: -duel[e["entrant"]["label"]]["iqm"]["value"])
        ranked = (
            f"Ranked by the IQM over the {len(duel_names(table))} 1 v 1 scenarios, which every agent plays (a deep "
            "policy's vector observation has one block per enemy: the 1 v 1 policies cannot play 1 v 2, 1 v 4 or "
            "2 v 2)."
        )
    lines = [
        f"Suite `{table['suite']}`: {protocol['runs']} runs of {protocol['rounds']} rounds per scenario, seed "
        f"{table['entries'][0]['seed']}; made by `{table['made_by']}`. {ranked} IQM and optimality gap (to "
        "0.5) with 95% stratified-bootstrap intervals; per scenario, the mean score ratio per robot over runs.",
        "",
        "| agent | IQM, 1 v 1 | IQM, all | optimality gap, all | " + " | ".join(short) + " |",
        "|---|---|---|---|" + "---|" * len(short),
    ]
    for e in entries:
        label, agg = e["entrant"]["label"], e["aggregates"]
        full = len(e["scenarios"]) == len(names)
        by_name = {s["name"]: s["score_ratio"]["value"] for s in e["scenarios"]}
        cells = " | ".join(f"{by_name[n]:.2f}" if n in by_name else "-" for n in names)
        whole = f"{_ci(agg['iqm'])} | {_ci(agg['optimality_gap'])}" if full else "- | -"
        lines.append(f"| {label} | {_ci(duel[label]['iqm'])} | {whole} | {cells} |")
    return "\n".join([*lines, "", *_separation_lines(table)])


#: left out of the separation check: as the evaluated agent it never moves (and in tank_arena_v1 never fires),
#: so it is the worst agent everywhere and would make any scenario look as if it told the agents apart
NOT_SEPARATING = ("sitting-duck",)


def _separation_lines(table: ReferenceTable) -> list[str]:
    rows = separation(table, without=NOT_SEPARATING)
    apart = [row.scenario for row in rows if not row.separates]
    verdict = (
        f"every one of the {len(rows)} scenarios tells the agents apart"
        if not apart
        else f"{len(apart)} of the {len(rows)} scenarios do not tell the agents apart: {', '.join(apart)}"
    )
    lines = [
        f"Which scenarios tell the agents apart: {verdict} (the spread between the best and the worst agent's mean "
        "score ratio must exceed the widest 95% interval of any agent there; `sitting-duck` is left out: as the "
        "evaluated agent it never moves, so it is the worst everywhere and would make any scenario pass).",
        "",
        "| scenario | agents | best | worst | spread | widest interval | separates |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row.scenario} | {row.agents} | {row.best} | {row.worst} | {row.spread:.3f} | {row.widest:.3f} | "
            f"{'yes' if row.separates else 'no'} |"
        )
    return lines


def plot_table(table: ReferenceTable, folder: Path, *, seed: int = 0) -> list[Path]:
    """The reference table's figures: aggregate intervals, performance profiles, probability of improvement."""
    plt = pyplot()

    from aemadm_arena.evaluation import aggregate

    duel = duel_aggregates(table)
    entries = sorted(table["entries"], key=lambda e: -duel[e["entrant"]["label"]]["iqm"]["value"])
    labels = [e["entrant"]["label"] for e in entries]
    names = duel_names(table)
    paths = []

    fig, axes = plt.subplots(1, 3, figsize=(13, 0.35 * len(labels) + 1.5), sharey=True)
    for ax, name in zip(axes, ("iqm", "mean", "optimality_gap"), strict=True):
        _bars(ax, labels, [duel[label][name] for label in labels], name.replace("_", " ") + f" ({len(names)} 1 v 1)")
    paths.append(save(fig, folder / "aggregates.png"))

    taus = np.linspace(0, 1, 41)
    scores = {e["entrant"]["label"]: scores_on(e, names, "reference table") for e in entries}
    profiles = aggregate.profiles(scores, taus, seed=seed)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = plt.get_cmap("tab20")(np.linspace(0, 1, len(labels)))
    for label, colour in zip(labels, colours, strict=True):
        p = profiles[label]
        ax.plot(taus, p["value"], label=label, color=colour)
        ax.fill_between(taus, p["low"], p["high"], color=colour, alpha=0.15)
    ax.set_xlabel("score ratio per robot (tau)")
    ax.set_ylabel(f"fraction of runs with score > tau ({len(names)} 1 v 1 scenarios)")
    ax.axvline(0.5, color="#555555", linestyle="--", linewidth=1)
    ax.legend(fontsize=7, ncol=2)
    paths.append(save(fig, folder / "performance_profiles.png"))

    poi = table["probability_of_improvement"]
    order = [poi["labels"].index(label) for label in labels]
    matrix = np.array(poi["matrix"])[np.ix_(order, order)]
    fig, ax = plt.subplots(figsize=(0.45 * len(labels) + 3, 0.45 * len(labels) + 2))
    image = ax.imshow(matrix, cmap="cividis", vmin=0, vmax=1)
    ax.set_xticks(range(len(labels)), labels, rotation=90)
    ax.set_yticks(range(len(labels)), labels)
    ax.set_xlabel("Y")
    ax.set_ylabel("X")
    fig.colorbar(image, ax=ax, label="P(X > Y)")
    paths.append(save(fig, folder / "probability_of_improvement.png"))
    return paths
