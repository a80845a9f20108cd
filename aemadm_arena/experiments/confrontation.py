"""Figs 5-8: robot confrontation in the tank arena, 1 v 1, the paper's protocol (Section VI).

Per seed: the sub-task tables are pre-trained (Algorithm 1); an "epsilon-decreasing" robot and an
"epsilon-greedy" robot are trained against the scripted ``tracker`` and frozen. Then each learner fights
500 rounds, learning online:

* Fig 5: AE-MADM, AE and MADM against the epsilon-decreasing robot;
* Fig 6: AE-MADM, AE, MADM, softmax-greedy and epsilon-decreasing, plus the baselines the paper omits (VDBE,
  UCB) and the ablation "AE-MADM with epsilon = 0" (greedy VOWA: does AE add anything to MADM?), against
  the epsilon-greedy robot. Table 2's "exploring rate 0.95" is run at both readings (ERRATA 6): a robot
  trained and playing with epsilon = 0.05 (the greedy probability is 0.95), against every learner, and one
  with epsilon = 0.95 (the random probability), against the paper's five;
* Figs 7-8: the fluctuation of the score ratio, its first difference from session to session.

Measures: the score ratio of Eq 28 (blue's score over both sides'; 1 v 1, so the per-robot reading is the
same) per session of 10 rounds, and over the whole fight; the fluctuation as the standard deviation of
the session-to-session differences. Statistics: fights of different learners share the seed's trained
robots and tables, so comparisons are paired by seed: Wilcoxon signed-rank with a bootstrap CI of the
median difference, Holm-adjusted within each figure. Protocol decisions: :mod:`aemadm_arena.experiments._arena`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena.experiments._arena import LEARNERS, fight, learner_entrant, prepare, ratios
from aemadm_arena.experiments._common import at_least_one, job_seed, reproduce_with, run_jobs
from aemadm_arena.experiments._stats import Comparison, claim, compare_paired, holm, smoke_banner, table
from aemadm_arena.tournament.match import ArenaConfig

__all__ = ["FIGHTS", "ConfrontationConfig", "reproduce", "run"]

PAPER_FIVE = ("AE-MADM", "AE", "MADM", "softmax-greedy", "epsilon-decreasing")
ROBOTS: dict[str, tuple[str, dict[str, Any]]] = {
    "epsilon-decreasing robot": ("epsilon-decreasing", {"epsilon": 0.95, "decay": 0.999, "min_epsilon": 0.01}),
    "epsilon-greedy robot, eps = 0.05 (0.95 greedy)": ("epsilon-greedy", {"epsilon": 0.05}),
    "epsilon-greedy robot, eps = 0.95 random": ("epsilon-greedy", {"epsilon": 0.95}),
}
EPS_DEC, EG_GREEDY, EG_RANDOM = ROBOTS
FIGURES = {
    "Fig 5": (EPS_DEC, ("AE-MADM", "AE", "MADM")),
    "Fig 6 (eps = 0.05)": (EG_GREEDY, tuple(LEARNERS)),
    "Fig 6 (eps = 0.95)": (EG_RANDOM, PAPER_FIVE),
}
FIGHTS: tuple[tuple[str, str], ...] = tuple((fig, learner) for fig, (_, ls) in FIGURES.items() for learner in ls)
STAGE1 = ("sub-task tables", *ROBOTS)


@dataclass(frozen=True)
class ConfrontationConfig:
    seeds: int = 10
    rounds: int = 500
    train_rounds: int = 500
    pretrain_blocks: int = 25  # at most 25 x 20 = 500 episodes per sub-task
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False

    @classmethod
    def smoke(cls, **overrides: Any) -> ConfrontationConfig:
        """The ``--quick`` size: 3 seeds, 30-round fights, robots trained 20 rounds, 2 pre-training blocks."""
        return replace(cls(seeds=3, rounds=30, train_rounds=20, pretrain_blocks=2, quick=True), **overrides)

    def __post_init__(self) -> None:
        at_least_one(self, "seeds", "rounds", "train_rounds", "pretrain_blocks")


def _stage1(job: tuple[int, int], config: ConfrontationConfig) -> Any:
    kind, seed_index = job
    robots = [(label, name, params) for label, (name, params) in ROBOTS.items()]
    seed = job_seed(config.base_seed, (1, kind, seed_index))
    return prepare(kind, robots, seed=seed, pretrain_blocks=config.pretrain_blocks, train_rounds=config.train_rounds)


def _stage2(job: tuple[int, int], config: ConfrontationConfig, prepared: dict[int, dict[str, Any]]) -> dict:
    fight_index, seed_index = job
    figure, label = FIGHTS[fight_index]
    robot = prepared[seed_index][FIGURES[figure][0]]
    learner = learner_entrant(label, prepared[seed_index]["sub-task tables"])
    rows, _ = fight(learner, robot, ArenaConfig(), rounds=config.rounds, seed=job_seed(config.base_seed, (2, *job)))
    sessions = ratios(rows)["eq28"]
    blue = sum(r["total"] for r in rows if r["side"] == "blue")
    red = sum(r["total"] for r in rows if r["side"] == "red")
    eps = [r["epsilon"] for r in rows if r["side"] == "blue" and r["epsilon"] is not None]
    return {
        "sessions": sessions,
        "ratio": blue / (blue + red) if blue + red else 0.5,
        "fluctuation": float(np.std(np.diff(sessions))) if sessions.size > 1 else 0.0,
        "won": sum(1 for r in rows if r["side"] == "blue" and r["won"]) / config.rounds,
        "epsilon_last_50": float(np.mean(eps[-50:])) if eps else None,
    }


@dataclass
class ConfrontationResult:
    config: ConfrontationConfig
    fights: dict[str, dict[str, list[dict[str, Any]]]]  # figure -> learner -> one result per seed

    def values(self, figure: str, learner: str, what: str) -> np.ndarray:
        return np.array([r[what] for r in self.fights[figure][learner]], dtype=np.float64)

    def comparisons(self, figure: str, what: str) -> list[Comparison]:
        """AE-MADM against every other learner of the figure, paired by seed, Holm-adjusted."""
        learners = FIGURES[figure][1]
        if what == "fluctuation":
            learners = tuple(x for x in learners if x in ("AE-MADM", "AE", "MADM"))
        tests = [
            compare_paired(
                self.values(figure, "AE-MADM", what),
                self.values(figure, other, what),
                censor_at=np.inf,
                labels=("AE-MADM", other),
                seed=self.config.base_seed,
            )
            for other in learners
            if other != "AE-MADM"
        ]
        return holm(tests)

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "fights": {
                fig: {
                    learner: [{**r, "sessions": [float(x) for x in r["sessions"]]} for r in runs]
                    for learner, runs in by.items()
                }
                for fig, by in self.fights.items()
            },
            "comparisons": {
                fig: {what: [c.to_dict() for c in self.comparisons(fig, what)] for what in ("ratio", "fluctuation")}
                for fig in FIGURES
            },
        }


def run(config: ConfrontationConfig | None = None) -> ConfrontationResult:
    config = config or ConfrontationConfig()
    stage1 = [(k, s) for s in range(config.seeds) for k in range(len(STAGE1))]
    prepared: dict[int, dict[str, Any]] = {s: {} for s in range(config.seeds)}
    for (kind, seed_index), out in run_jobs(
        partial(_stage1, config=config), stage1, workers=config.workers, desc="train"
    ):
        prepared[seed_index][STAGE1[kind]] = out
    stage2 = [(f, s) for s in range(config.seeds) for f in range(len(FIGHTS))]
    fn = partial(_stage2, config=config, prepared=prepared)
    fights: dict[str, dict[str, list[dict[str, Any]]]] = {fig: {} for fig in FIGURES}
    for (f, _), out in run_jobs(fn, stage2, workers=config.workers, desc="fights"):
        figure, learner = FIGHTS[f]
        fights[figure].setdefault(learner, []).append(out)
    return ConfrontationResult(config, fights)


def plot(result: ConfrontationResult, out_dir: Path) -> list[Path]:
    """Figs 5-6 (score ratio per session, median and IQR over seeds) and Figs 7-8 (its first difference)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    styles = ("-", "--", ":", "-.")
    for kind in ("score_ratio", "fluctuation"):
        fig, axes = plt.subplots(1, len(FIGURES), figsize=(6 * len(FIGURES), 4.5), sharey=True)
        for ax, (figure, (robot, learners)) in zip(axes, FIGURES.items(), strict=True):
            for index, learner in enumerate(learners):
                curves = np.stack([r["sessions"] for r in result.fights[figure][learner]])
                if kind == "fluctuation":
                    curves = np.diff(curves, axis=1)
                x = np.arange(1, curves.shape[1] + 1) + (1 if kind == "fluctuation" else 0)
                q25, q50, q75 = np.percentile(curves, [25, 50, 75], axis=0)
                (line,) = ax.plot(x, q50, ls=styles[index % 4], lw=1.3, label=learner)
                if kind == "score_ratio":
                    ax.fill_between(x, q25, q75, color=line.get_color(), alpha=0.08)
            ax.set_title(f"{figure}: against the {robot}", fontsize=9)
            ax.set_xlabel("session (10 rounds)")
            ax.axhline(0.5 if kind == "score_ratio" else 0.0, color="k", lw=0.7, ls=":")
            ax.legend(fontsize=7)
        axes[0].set_ylabel("score ratio (Eq 28)" if kind == "score_ratio" else "change of the score ratio")
        fig.suptitle(f"Median over {result.config.seeds} seeds" + (" and IQR" if kind == "score_ratio" else ""))
        fig.tight_layout()
        path = out_dir / f"confrontation_{kind}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def _median(values: np.ndarray) -> str:
    return f"{np.median(values):.3f}"


def markdown(result: ConfrontationResult, command: str) -> str:
    c, quick = result.config, result.config.quick
    lines = [smoke_banner(command), ""] if quick else []
    lines += [
        "## Robot confrontation, 1 v 1 (Figs 5-8)",
        "",
        f"Made by `{command}`: {c.seeds} seeds; per seed the sub-task tables pre-trained against `tracker` "
        f"(at most {20 * c.pretrain_blocks} episodes per sub-task), the epsilon-decreasing and epsilon-greedy "
        f"robots trained {c.train_rounds} rounds against `tracker` and frozen; then every fight is {c.rounds} "
        "rounds, the learner learning online. Score ratio: Eq 28 over the whole fight (1 v 1: the per-robot "
        "reading is the same); fluctuation: the standard deviation of its session-to-session change; "
        "medians over seeds. Tests: paired by seed (Wilcoxon signed-rank, bootstrap CI of the median "
        "difference), Holm-adjusted within each figure. Table 2's parameters; the decisions the paper leaves "
        "open are listed in `aemadm_arena/experiments/_arena.py`.",
        "",
    ]
    for figure, (robot, learners) in FIGURES.items():
        lines += [
            f"### {figure}: against the {robot}",
            "",
            "| learner | score ratio | rounds won | fluctuation | epsilon used (last 50 rounds) |",
            "|---|---|---|---|---|",
        ]
        for learner in learners:
            eps = [r["epsilon_last_50"] for r in result.fights[figure][learner] if r["epsilon_last_50"] is not None]
            cells = [
                _median(result.values(figure, learner, "ratio")),
                _median(result.values(figure, learner, "won")),
                _median(result.values(figure, learner, "fluctuation")),
                f"{np.median(eps):.3f}" if eps else "-",
            ]
            lines.append(f"| {learner} | " + " | ".join(cells) + " |")
        ratio_tests = result.comparisons(figure, "ratio")
        lines += [
            "",
            *table(ratio_tests, unit="score ratio", quick=quick, lower="lower", higher="higher", digits=3),
            "",
        ]
        by = {t.b: t for t in ratio_tests}
        lines.append("The paper's claims:")
        lines.append("")
        for other in learners:
            if other == "AE-MADM":
                continue
            text = f"AE-MADM has a higher score ratio than {other}"
            if other == "AE-MADM ablation: epsilon = 0":
                text = "AE adds to MADM: AE-MADM scores higher than the same agent with epsilon = 0"
            elif other not in PAPER_FIVE:
                text += " (a baseline the paper omits)"
            lines.append("- " + claim(text, by[other], unit="", quick=quick, higher_is_better=True, digits=3))
        for t in result.comparisons(figure, "fluctuation"):
            lines.append(
                "- "
                + claim(
                    f"AE-MADM's score ratio fluctuates less than {t.b}'s (Figs 7-8)", t, unit="", quick=quick, digits=3
                )
            )
        lines.append("")
    lines += [
        "![score ratio per session](figures/confrontation_score_ratio.png)",
        "",
        "![fluctuation](figures/confrontation_fluctuation.png)",
        "",
    ]
    return "\n".join(lines)


def reproduce(
    out_dir: str | Path, *, quick: bool = False, seeds: int | None = None, workers: int | None = None
) -> list[Path]:
    """Run the experiment and write ``confrontation.json``, ``confrontation.md`` and the PNGs to ``out_dir``."""
    return reproduce_with(
        "confrontation", ConfrontationConfig, run, markdown, plot, out_dir, quick=quick, seeds=seeds, workers=workers
    )
