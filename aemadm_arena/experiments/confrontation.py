"""Figs 5-8: robot confrontation in the tank arena, 1 v 1, the paper's protocol (Section VI).

Per seed: the sub-task tables are pre-trained (Algorithm 1); an "epsilon-decreasing" robot and an
"epsilon-greedy" robot are trained against the scripted ``tracker`` and frozen. Then each learner fights
500 rounds, learning online:

* Fig 5: AE-MADM, AE, MADM and epsilon-decreasing against the epsilon-decreasing robot (the paper: AE-MADM
  scores highest, epsilon-decreasing lowest);
* Fig 6: AE-MADM, AE, MADM, softmax-greedy and epsilon-decreasing, plus the baselines the paper omits (VDBE,
  UCB) and the ablation "AE-MADM with epsilon = 0" (greedy VOWA: does AE add anything to MADM?), against
  the epsilon-greedy robot. Table 2's "exploring rate 0.95" is run at both readings (ERRATA 6): a robot
  trained and playing with epsilon = 0.05 (the greedy probability is 0.95), against every learner, and one
  with epsilon = 0.95 (the random probability), against the paper's five;
* Figs 7-8: the fluctuation of the score ratio (its first difference from session to session) of AE-MADM
  against epsilon-decreasing (Fig 7) and softmax-greedy (Fig 8), in Fig 6's fights.

Every learner learns from the same reward: the sub-task rewards standardized over time and averaged (the
signal MADM's source table learns from, Eq 17 repaired; ``reward="subtasks"`` of
:class:`~aemadm_arena.agents.TabularAgent`). Two other readings of the protocol are run against the
epsilon-greedy robot (eps = 0.05) and reported beside the main one:

* "score reward": the single-table learners learn from the Robocode score gained instead (never negative:
  being hit costs nothing), AE-MADM's and MADM's fights are the main reading's;
* "robots learning": the epsilon-greedy robot keeps learning during the fight instead of being frozen. The
  paper's text ("we train a robot ... and then use the robot using the proposed ... to fight it for 500
  rounds") says neither; a robot "using the epsilon-decreasing method" reads more naturally as one whose
  method still runs, that is, keeps learning.

Measures: the score ratio of Eq 28 (blue's score over both sides'; 1 v 1, so the per-robot reading is the
same) per session of 10 rounds, and over the whole fight; the fluctuation as the standard deviation of
the session-to-session differences. Statistics: fights of different learners share the seed's trained
robots and tables, so comparisons are paired by seed: Wilcoxon signed-rank with a bootstrap CI of the
median difference. Holm's adjustment runs over families: the paper's claims of one figure (Fig 5, Fig 6,
Figs 7-8) are one family, the package's extra baselines, ablations and pairs of that figure another.
Protocol decisions: :mod:`aemadm_arena.experiments._arena`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, Literal, TypedDict

import numpy as np

from aemadm_arena._figures import pyplot, save
from aemadm_arena.experiments._arena import (
    LEARNERS,
    MADM_KINDS,
    Prepared,
    fight,
    first_stage,
    learner_entrant,
    ratios,
)
from aemadm_arena.experiments._common import Experiment, at_least_one, job_seed
from aemadm_arena.experiments._stats import claim, smoke_banner, table
from aemadm_arena.jobs import run_jobs
from aemadm_arena.scoring import fluctuation, fluctuation_spread, score_ratio
from aemadm_arena.statistics import Comparison, compare_paired, holm
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.training.algorithm1 import SubtaskReport

__all__ = ["FIGHTS", "FIGURES", "ConfrontationConfig", "claims", "reproduce", "run"]

PAPER_FIVE = ("AE-MADM", "AE", "MADM", "softmax-greedy", "epsilon-decreasing")
ROBOTS: dict[str, tuple[str, dict[str, Any]]] = {
    "epsilon-decreasing robot": ("epsilon-decreasing", {"epsilon": 0.95, "decay": 0.999, "min_epsilon": 0.01}),
    "epsilon-greedy robot, eps = 0.05 (0.95 greedy)": ("epsilon-greedy", {"epsilon": 0.05}),
    "epsilon-greedy robot, eps = 0.95 random": ("epsilon-greedy", {"epsilon": 0.95}),
}
EPS_DEC, EG_GREEDY, EG_RANDOM = ROBOTS
SINGLE_TABLE = tuple(label for label in LEARNERS if LEARNERS[label][0] not in MADM_KINDS)


@dataclass(frozen=True)
class Figure:
    """One set of fights: the robot, the learners, and the reading of the protocol they are played in.

    ``reward`` is what the single-table learners learn from (``"subtasks"``: the standardized sub-task
    rewards, as MADM's source table; ``"score"``: the Robocode score gained); ``robot_learns`` lets the
    robot go on learning in the fight; a learner of ``borrow`` is not fought again: its fights are those
    of the figure ``base`` (the reading does not change them)."""

    robot: str
    learners: tuple[str, ...]
    reading: str = "main"
    reward: str = "subtasks"
    robot_learns: bool = False
    base: str | None = None
    borrow: tuple[str, ...] = ()

    @property
    def fought(self) -> tuple[str, ...]:
        return tuple(x for x in self.learners if x not in self.borrow)


FIGURES: dict[str, Figure] = {
    "Fig 5": Figure(EPS_DEC, ("AE-MADM", "AE", "MADM", "epsilon-decreasing")),
    "Fig 6 (eps = 0.05)": Figure(EG_GREEDY, tuple(LEARNERS)),
    "Fig 6 (eps = 0.95)": Figure(EG_RANDOM, PAPER_FIVE),
    "Fig 6 (eps = 0.05), score reward": Figure(
        EG_GREEDY,
        ("AE-MADM", "MADM", "AE", "softmax-greedy", "epsilon-decreasing"),
        reading="score reward",
        reward="score",
        base="Fig 6 (eps = 0.05)",
        borrow=("AE-MADM", "MADM"),
    ),
    "Fig 6 (eps = 0.05), robots learning": Figure(EG_GREEDY, PAPER_FIVE, reading="robots learning", robot_learns=True),
}
FIGHTS: tuple[tuple[str, str], ...] = tuple((fig, learner) for fig, f in FIGURES.items() for learner in f.fought)
Measure = Literal["ratio", "fluctuation"]
MEASURES: tuple[Measure, ...] = ("ratio", "fluctuation")


class FightRecord(TypedDict):
    """One fight of a learner against its robot, one seed: the score ratio per session (Eq 28), over the
    whole fight, its fluctuation, the share of rounds won and the learner's mean epsilon over the last 50."""

    sessions: Any  # numpy's per-session ratios in memory, a list of floats in the JSON
    ratio: float
    fluctuation: float
    won: float
    epsilon_last_50: float | None


@dataclass(frozen=True)
class Claim:
    """A comparison the report makes: ``a`` against ``b`` on ``measure`` (``"ratio"``, higher is better, or
    ``"fluctuation"``, lower is better), in the paper's family or the package's extras."""

    a: str
    b: str
    measure: Measure
    paper: bool
    text: str


def claims(figure: str) -> list[Claim]:
    """What the report tests on ``figure``: the paper's claims first, then the extra rows."""
    f = FIGURES[figure]
    out: list[Claim] = []
    for other in f.learners:
        if other == "AE-MADM":
            continue
        if other == "AE-MADM ablation: epsilon = 0":
            out.append(
                Claim(
                    "AE-MADM",
                    other,
                    "ratio",
                    False,
                    "AE adds to MADM: AE-MADM scores higher than the same agent with epsilon = 0",
                )
            )
        else:
            paper = other in PAPER_FIVE
            text = f"AE-MADM has a higher score ratio than {other}" + ("" if paper else " (a baseline the paper omits)")
            out.append(Claim("AE-MADM", other, "ratio", paper, text))
    if figure == "Fig 5":
        out += [
            Claim("epsilon-decreasing", other, "ratio", True, f"epsilon-decreasing scores lower than {other}")
            for other in ("AE", "MADM")
        ]
    for other in ("epsilon-decreasing", "softmax-greedy", "AE", "MADM"):
        if other in f.learners:
            paper = figure.startswith("Fig 6") and other in ("epsilon-decreasing", "softmax-greedy")
            fig_no = {"epsilon-decreasing": "Fig 7", "softmax-greedy": "Fig 8"}.get(other, "")
            where = f" ({fig_no})" if paper else " (a pair the paper does not compare)"
            out.append(
                Claim(
                    "AE-MADM",
                    other,
                    "fluctuation",
                    paper,
                    f"AE-MADM's score ratio fluctuates less than {other}'s{where}",
                )
            )
    return out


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
        """The ``--quick`` size, a smoke run of under a minute: 2 seeds, 5-round fights (no session of 10:
        no fluctuation), robots trained 2 rounds, 1 pre-training block."""
        return replace(cls(seeds=2, rounds=5, train_rounds=2, pretrain_blocks=1, quick=True), **overrides)

    def __post_init__(self) -> None:
        at_least_one(self, "seeds", "rounds", "train_rounds", "pretrain_blocks")


@dataclass(frozen=True)
class Fight:
    """Second stage: fight ``index`` of :data:`FIGHTS` (a figure's learner against its robot), one seed."""

    index: int
    seed_index: int

    @property
    def seed_key(self) -> tuple[int, ...]:
        return (2, self.index, self.seed_index)


def _stage2(job: Fight, config: ConfrontationConfig, prepared: dict[int, Prepared]) -> FightRecord:
    seed_index = job.seed_index
    figure, label = FIGHTS[job.index]
    f = FIGURES[figure]
    robot = prepared[seed_index].robots[f.robot]
    if f.robot_learns:
        robot = replace(robot, learn=True)
    learner = learner_entrant(label, prepared[seed_index].subtask_tables().tables, reward=f.reward)
    rows, _ = fight(learner, robot, ArenaConfig(), rounds=config.rounds, seed=job_seed(config.base_seed, job.seed_key))
    sessions = ratios(rows)["eq28"]
    blue = sum(r.total for r in rows if r.side == "blue")
    red = sum(r.total for r in rows if r.side == "red")
    eps = [r.epsilon for r in rows if r.side == "blue" and r.epsilon is not None]
    return FightRecord(
        sessions=sessions,
        ratio=float(score_ratio(blue, red)),
        fluctuation=fluctuation_spread(sessions),
        won=sum(1 for r in rows if r.side == "blue" and r.won) / config.rounds,
        epsilon_last_50=float(np.mean(eps[-50:])) if eps else None,
    )


@dataclass
class ConfrontationResult:
    config: ConfrontationConfig
    fights: dict[str, dict[str, list[FightRecord]]]  # figure -> learner -> one result per seed
    pretraining: list[dict[str, SubtaskReport]]  # per seed: sub-task -> Algorithm 1's report

    def runs(self, figure: str, learner: str) -> list[FightRecord]:
        f = FIGURES[figure]
        return self.fights[f.base if learner in f.borrow and f.base else figure][learner]

    def values(self, figure: str, learner: str, what: Literal["ratio", "fluctuation", "won"]) -> np.ndarray:
        return np.array([r[what] for r in self.runs(figure, learner)], dtype=np.float64)

    def comparisons(self, figure: str, family: str = "paper") -> list[tuple[Claim, Comparison]]:
        """The claims of ``figure`` in ``family`` (``"paper"`` or ``"extra"``), paired by seed; Holm-adjusted
        within each figure's family and measure (Figs 5-6 for the ratio, Figs 7-8 for the fluctuation)."""
        out: list[tuple[Claim, Comparison]] = []
        for measure in MEASURES:
            picked = [c for c in claims(figure) if c.measure == measure and c.paper == (family == "paper")]
            tests = [
                compare_paired(
                    self.values(figure, c.a, measure),
                    self.values(figure, c.b, measure),
                    censor_at=np.inf,
                    labels=(c.a, c.b),
                    seed=self.config.base_seed,
                )
                for c in picked
            ]
            out += zip(picked, holm(tests), strict=True)
        return out

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "pretraining": self.pretraining,
            "fights": {
                fig: {
                    learner: [{**r, "sessions": [float(x) for x in r["sessions"]]} for r in runs]
                    for learner, runs in by.items()
                }
                for fig, by in self.fights.items()
            },
            "comparisons": {
                fig: {
                    family: [{"measure": c.measure, **t.to_dict()} for c, t in self.comparisons(fig, family)]
                    for family in ("paper", "extra")
                }
                for fig in FIGURES
            },
        }


def run(config: ConfrontationConfig | None = None) -> ConfrontationResult:
    config = config or ConfrontationConfig()
    prepared = first_stage(config, [(label, name, params) for label, (name, params) in ROBOTS.items()])
    stage2 = [Fight(f, s) for s in range(config.seeds) for f in range(len(FIGHTS))]
    fn = partial(_stage2, config=config, prepared=prepared)
    fights: dict[str, dict[str, list[FightRecord]]] = {fig: {} for fig in FIGURES}
    for fought, out in run_jobs(fn, stage2, workers=config.workers, desc="fights"):
        figure, learner = FIGHTS[fought.index]
        fights[figure].setdefault(learner, []).append(out)
    pretraining = [prepared[s].subtask_tables().report() for s in range(config.seeds)]
    return ConfrontationResult(config, fights, pretraining)


def plot(result: ConfrontationResult, out_dir: Path) -> list[Path]:
    """Figs 5-6 (score ratio per session, median and IQR over seeds) and Figs 7-8 (its first difference)."""
    plt = pyplot()

    paths = []
    styles = ("-", "--", ":", "-.")
    for kind in ("score_ratio", "fluctuation"):
        fig, grid = plt.subplots(2, 3, figsize=(17, 9), sharey=True)
        axes = grid.ravel()
        for ax, (figure, f) in zip(axes, FIGURES.items(), strict=False):
            for index, learner in enumerate(f.learners):
                curves = np.stack([r["sessions"] for r in result.runs(figure, learner)])
                if kind == "fluctuation":
                    curves = fluctuation(curves)
                x = np.arange(1, curves.shape[1] + 1) + (1 if kind == "fluctuation" else 0)
                q25, q50, q75 = np.percentile(curves, [25, 50, 75], axis=0)
                (line,) = ax.plot(x, q50, ls=styles[index % 4], lw=1.3, label=learner)
                if kind == "score_ratio":
                    ax.fill_between(x, q25, q75, color=line.get_color(), alpha=0.08)
            ax.set_title(f"{figure}: against the {f.robot}", fontsize=9)
            ax.set_xlabel("session (10 rounds)")
            ax.axhline(0.5 if kind == "score_ratio" else 0.0, color="k", lw=0.7, ls=":")
            ax.legend(fontsize=7)
        for ax in axes[len(FIGURES) :]:
            ax.set_visible(False)
        for ax in grid[:, 0]:
            ax.set_ylabel("score ratio (Eq 28)" if kind == "score_ratio" else "change of the score ratio")
        fig.suptitle(f"Median over {result.config.seeds} seeds" + (" and IQR" if kind == "score_ratio" else ""))
        path = save(fig, out_dir / f"confrontation_{kind}.png")
        paths.append(path)
    return paths


def _median(values: np.ndarray) -> str:
    return f"{np.median(values):.3f}"


def _protocol(result: ConfrontationResult, command: str) -> list[str]:
    c = result.config
    return [
        "## Robot confrontation, 1 v 1 (Figs 5-8)",
        "",
        f"Made by `{command}`: {c.seeds} seeds; per seed the sub-task tables pre-trained against `tracker` "
        f"(at most {20 * c.pretrain_blocks} episodes per sub-task), the epsilon-decreasing and epsilon-greedy "
        f"robots trained {c.train_rounds} rounds against `tracker` and frozen; then every fight is {c.rounds} "
        "rounds, the learner learning online. Every learner learns from the same reward, the sub-task rewards "
        "standardized over time and averaged (MADM's source-table signal); two other readings are run against "
        "the epsilon-greedy robot (eps = 0.05): single-table learners on the Robocode score gained "
        '("score reward"), and the robot learning during the fight ("robots learning"; the paper\'s text '
        'does not say which, and "a robot using the epsilon-decreasing method" reads more naturally as one '
        "that keeps learning). Score ratio: Eq 28 over the whole fight (1 v 1: the per-robot reading is the "
        "same); fluctuation: the standard deviation of its session-to-session change; medians over seeds. "
        "Tests: paired by seed (Wilcoxon signed-rank, bootstrap CI of the median difference; the direction "
        "is the signed-rank statistic's). Holm's adjustment runs within families: the paper's claims of a "
        "figure (Figs 5-6: score ratio; Figs 7-8: fluctuation) are one family, the package's extra "
        "baselines, ablations and pairs of that figure another. Table 2's parameters; the decisions the "
        "paper leaves open are listed in `aemadm_arena/experiments/_arena.py`.",
        "",
    ]


def _pretraining(result: ConfrontationResult) -> list[str]:
    reports = [r for seed in result.pretraining for r in seed.values()]
    converged = sum(r["converged"] for r in reports)
    changes = [r["change"] for r in reports if r["change"] is not None]
    episodes = [r["episodes"] for r in reports]
    text = (
        f"Algorithm 1 converged for {converged} of {len(reports)} sub-task tables ({len(result.pretraining)} "
        f"seeds x {len(result.pretraining[0])} sub-tasks), after {min(episodes)}-{max(episodes)} episodes"
    )
    if changes:
        text += (
            f"; over the last block of 20 episodes the largest change of an entry was {np.median(changes):.1%} "
            f"of the table's largest value (median; range {min(changes):.1%}-{max(changes):.1%}; the criterion "
            "is 1%)"
        )
    if converged < len(reports):
        text += (
            ". The tables that did not converge are used as they are: Q-learning with a constant step size "
            "in a stochastic arena keeps moving, and a larger budget would not meet this criterion either"
        )
    return ["### Sub-task pre-training (Algorithm 1)", "", text + ".", ""]


def _figure_table(result: ConfrontationResult, figure: str) -> list[str]:
    f = FIGURES[figure]
    reading = "" if f.reading == "main" else f" ({f.reading})"
    lines = [
        f"### {figure}: against the {f.robot}{reading}",
        "",
        "| learner | score ratio | rounds won | fluctuation | epsilon used (last 50 rounds) |",
        "|---|---|---|---|---|",
    ]
    for learner in f.learners:
        eps = [r["epsilon_last_50"] for r in result.runs(figure, learner) if r["epsilon_last_50"] is not None]
        cells = [
            _median(result.values(figure, learner, "ratio")),
            _median(result.values(figure, learner, "won")),
            _median(result.values(figure, learner, "fluctuation")),
            f"{np.median(eps):.3f}" if eps else "-",
        ]
        borrowed = " (the main reading's fights)" if learner in f.borrow else ""
        lines.append(f"| {learner}{borrowed} | " + " | ".join(cells) + " |")
    return lines


def _figure_verdicts(result: ConfrontationResult, figure: str) -> list[str]:
    quick, lines = result.config.quick, []
    for family, title in (("paper", "The paper's claims"), ("extra", "The package's extra rows")):
        tested = result.comparisons(figure, family)
        for measure, unit in (("ratio", "score ratio"), ("fluctuation", "fluctuation")):
            rows = [(c, t) for c, t in tested if c.measure == measure]
            if not rows:
                continue
            lines += ["", f"{title}, {unit} (Holm-adjusted as one family):", ""]
            lines += table([t for _, t in rows], unit=unit, quick=quick, lower="lower", higher="higher", digits=3)
            lines.append("")
            for c, t in rows:
                higher = measure == "ratio" and c.a == "AE-MADM"  # "epsilon-decreasing scores lower" wants lower
                lines.append("- " + claim(c.text, t, unit="", quick=quick, higher_is_better=higher, digits=3))
    return lines


def markdown(result: ConfrontationResult, command: str) -> str:
    lines = [smoke_banner(command), ""] if result.config.quick else []
    lines += _protocol(result, command) + _pretraining(result)
    for figure in FIGURES:
        lines += _figure_table(result, figure) + _figure_verdicts(result, figure) + [""]
    lines += [
        "![score ratio per session](figures/confrontation_score_ratio.png)",
        "",
        "![fluctuation](figures/confrontation_fluctuation.png)",
        "",
    ]
    return "\n".join(lines)


reproduce = Experiment("confrontation", ConfrontationConfig, run, markdown, plot).reproduce
