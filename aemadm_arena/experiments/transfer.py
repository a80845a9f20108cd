"""Figs 11-12: AE-MADM with and without direct transfer against formations of 2 and 4 robots (Section VII).

Per seed: the sub-task tables are pre-trained (Algorithm 1, against ``tracker``) and an epsilon-greedy
robot is trained (500 rounds against ``tracker``, then frozen; epsilon = 0.05, Table 2's 0.95 read as the
greedy probability: the opposite reading makes the robot 95% random, which Fig 6's second reading already
covers). Then:

1. the source task: AE-MADM (with those sub-task tables) fights one robot for 500 rounds ("the robot
   trained using AE-MADM will fight for 500 rounds before the beginning of the experiment");
2. group 1: "with TF" is the source agent carried over by direct transfer (Eq 32, :func:`aemadm_arena.agents.
   transfer`: its tables, and its exploration counts unless ``keep_exploration=False``) and fights a
   formation of 2 robots for 500 rounds; "without TF" is a fresh AE-MADM with the same sub-task tables;
3. group 2: the same against 4 robots, "with TF" transferred from its group-1 agent (group 1 is the
   intermediate task), "without TF" fresh again.

Both formations are wedges, every robot its own copy of the seed's trained robot. The score ratio is
reported in both readings (DESIGN 4.9): Eq 28 as printed (red's team total: an even fight is 1 / (1 + k))
and per robot (blue against red's mean robot: an even fight is 0.5); the verdicts use the per-robot
reading. Comparisons are paired by seed (Wilcoxon signed-rank, bootstrap CI of the median difference),
Holm-adjusted within each figure.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, Literal, TypedDict, cast

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena._figures import pyplot, save
from aemadm_arena.arena_spec import Formation
from aemadm_arena.experiments._arena import Prepared, fight, first_stage, learner_entrant, ratios
from aemadm_arena.experiments._common import Experiment, at_least_one, job_seed
from aemadm_arena.experiments._stats import claim, smoke_banner, table
from aemadm_arena.jobs import run_jobs
from aemadm_arena.statistics import Comparison, compare_paired, holm
from aemadm_arena.tournament.entrants import Entrant
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.tournament.store import RoundRow
from aemadm_arena.training.algorithm1 import SubtaskReport

__all__ = ["PAPER", "TransferConfig", "reproduce", "run"]

PAPER = {"1 v 2": {"with TF": 0.7, "without TF": 0.6}}
GROUPS = {f"1 v {k}": ArenaConfig(team_sizes=(1, k), formation=Formation.WEDGE) for k in (2, 4)}
ROBOT = ("epsilon-greedy robot, eps = 0.05", "epsilon-greedy", {"epsilon": 0.05})
EARLY_ROUNDS = 220  # the paper: no gain from transfer against 4 robots in the first 220 rounds


@dataclass(frozen=True)
class TransferConfig:
    seeds: int = 10
    rounds: int = 500
    source_rounds: int = 500
    train_rounds: int = 500
    pretrain_blocks: int = 25
    keep_exploration: bool = True
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False

    @classmethod
    def smoke(cls, **overrides: Any) -> TransferConfig:
        """The ``--quick`` size, a smoke run of under a minute: 2 seeds, 10-round fights, 2 rounds of robot
        and source training, 1 pre-training block."""
        config = cls(seeds=2, rounds=10, source_rounds=2, train_rounds=2, pretrain_blocks=1, quick=True)
        return replace(config, **overrides)

    def __post_init__(self) -> None:
        at_least_one(self, "seeds", "rounds", "source_rounds", "train_rounds", "pretrain_blocks")


@dataclass(frozen=True)
class Chain:
    """Second stage: the source task, then group 1 and group 2 with transfer, one agent carried through."""

    seed_index: int


@dataclass(frozen=True)
class Fresh:
    """Second stage: AE-MADM without transfer in group ``group`` (0: 1 v 2, 1: 1 v 4), one seed."""

    group: int
    seed_index: int


class Phases(TypedDict):
    """One reading of a fight's score ratio: per session, and its mean over all, the early and the late
    sessions."""

    sessions: list[float]
    all: float
    early: float
    late: float


#: one fight: each reading of the score ratio (eq28, per_robot) and the share of rounds won
Measured = dict[str, Phases | float]
Phase = Literal["all", "early", "late"]
PHASES: tuple[Phase, ...] = ("all", "early", "late")


def _phases(run: Measured, reading: str) -> Phases:
    return cast(Phases, run[reading])


def _measure(rows: list[RoundRow], rounds: int) -> Measured:
    out: Measured = {}
    for reading, sessions in ratios(rows).items():
        early = EARLY_ROUNDS // 10
        out[reading] = Phases(
            sessions=[float(x) for x in sessions],
            all=float(np.mean(sessions)),
            early=float(np.mean(sessions[:early])) if sessions.size > early else float(np.mean(sessions)),
            late=float(np.mean(sessions[early:])) if sessions.size > early else float(np.mean(sessions)),
        )
    out["won"] = sum(1 for r in rows if r.side == "blue" and r.won) / rounds
    return out


def _chain(seed_index: int, config: TransferConfig, prepared: dict[int, Prepared]) -> dict[str, Measured]:
    """Source task, then group 1 and group 2 with transfer: one agent carried through."""
    tables, robot = prepared[seed_index].subtask_tables().tables, prepared[seed_index].robots[ROBOT[0]]
    seed = partial(job_seed, config.base_seed)
    _, agent = fight(
        learner_entrant("AE-MADM", tables),
        robot,
        ArenaConfig(),
        rounds=config.source_rounds,
        seed=seed((3, seed_index)),
    )
    out: dict[str, Measured] = {}
    for g, (group, arena) in enumerate(GROUPS.items()):
        carried = agents.transfer(agent, seed=seed((4, g, seed_index)), keep_exploration=config.keep_exploration)
        entrant = Entrant.from_agent("AE-MADM with TF", carried)
        rows, agent = fight(entrant, robot, arena, rounds=config.rounds, seed=seed((5, g, seed_index)))
        out[group] = _measure(rows, config.rounds)
    return out


def _fresh(job: Fresh, config: TransferConfig, prepared: dict[int, Prepared]) -> Measured:
    g, seed_index = job.group, job.seed_index
    arena = list(GROUPS.values())[g]
    entrant = learner_entrant("AE-MADM", prepared[seed_index].subtask_tables().tables)
    robot = prepared[seed_index].robots[ROBOT[0]]
    rows, _ = fight(entrant, robot, arena, rounds=config.rounds, seed=job_seed(config.base_seed, (6, g, seed_index)))
    return _measure(rows, config.rounds)


def _job(job: Chain | Fresh, config: TransferConfig, prepared: dict[int, Prepared]) -> dict[str, Measured] | Measured:
    if isinstance(job, Chain):
        return _chain(job.seed_index, config, prepared)
    return _fresh(job, config, prepared)


@dataclass
class TransferResult:
    config: TransferConfig
    runs: dict[str, dict[str, list[Measured]]]  # group -> "with TF" / "without TF" -> per seed
    pretraining: list[dict[str, SubtaskReport]]  # per seed: sub-task -> Algorithm 1's report

    @property
    def splits(self) -> bool:
        """Whether the fights are longer than the paper's early phase, so 'early' and 'late' differ."""
        return self.config.rounds > EARLY_ROUNDS

    def values(self, group: str, side: str, reading: str, what: Phase) -> np.ndarray:
        return np.array([_phases(r, reading)[what] for r in self.runs[group][side]], dtype=np.float64)

    def comparisons(self, group: str, reading: str = "per_robot") -> list[Comparison]:
        """With TF against without TF over all rounds, the first 220 and the rest; paired by seed, Holm.
        Fights of at most 220 rounds (a smoke run) have no late phase: only 'all' is tested."""
        phases = PHASES if self.splits else PHASES[:1]
        return holm(
            [
                compare_paired(
                    self.values(group, "with TF", reading, what),
                    self.values(group, "without TF", reading, what),
                    censor_at=np.inf,
                    labels=(f"with TF ({what})", f"without TF ({what})"),
                    seed=self.config.base_seed,
                )
                for what in phases
            ]
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "paper": PAPER,
            "pretraining": self.pretraining,
            "runs": self.runs,
            "comparisons": {g: [c.to_dict() for c in self.comparisons(g)] for g in GROUPS},
        }


def run(config: TransferConfig | None = None) -> TransferResult:
    config = config or TransferConfig()
    prepared = first_stage(config, [ROBOT])
    jobs: list[Chain | Fresh] = []
    for s in range(config.seeds):
        jobs += [Chain(s), *(Fresh(g, s) for g in range(len(GROUPS)))]
    fn = partial(_job, config=config, prepared=prepared)
    runs: dict[str, dict[str, list[Measured]]] = {g: {"with TF": [], "without TF": []} for g in GROUPS}
    for fought, out in run_jobs(fn, jobs, workers=config.workers, desc="fights"):
        if isinstance(fought, Chain):
            for group in GROUPS:
                runs[group]["with TF"].append(cast(dict[str, Measured], out)[group])
        else:
            runs[list(GROUPS)[fought.group]]["without TF"].append(cast(Measured, out))
    return TransferResult(config, runs, [prepared[s].subtask_tables().report() for s in range(config.seeds)])


def plot(result: TransferResult, out_dir: Path) -> list[Path]:
    """Figs 11-12: the score ratio per session with and without transfer, both readings."""
    plt = pyplot()

    fig, grid = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    for col, group in enumerate(GROUPS):
        k = GROUPS[group].team_sizes[1]
        for row, (reading, even) in enumerate((("per_robot", 0.5), ("eq28", 1 / (1 + k)))):
            ax = grid[row, col]
            for side, style in (("with TF", "-"), ("without TF", "--")):
                curves = np.stack([_phases(r, reading)["sessions"] for r in result.runs[group][side]])
                x = np.arange(1, curves.shape[1] + 1) * 10
                q25, q50, q75 = np.percentile(curves, [25, 50, 75], axis=0)
                (line,) = ax.plot(x, q50, style, label=f"AE-MADM {side}")
                ax.fill_between(x, q25, q75, color=line.get_color(), alpha=0.12)
            ax.axhline(even, color="k", lw=0.7, ls=":", label="an even fight")
            ax.axvline(EARLY_ROUNDS, color="grey", lw=0.7, ls="-.")
            name = "per robot" if reading == "per_robot" else "Eq 28 (red team total)"
            ax.set(title=f"{group} (wedge): score ratio, {name}", ylabel="score ratio")
            ax.title.set_fontsize(9)
            ax.legend(fontsize=7)
    for ax in grid[1]:
        ax.set_xlabel("round")
    path = save(fig, out_dir / "transfer_score_ratio.png", title=f"Median and IQR over {result.config.seeds} seeds")
    return [path]


def _intro(c: TransferConfig, command: str) -> list[str]:
    """The report's heading and what was run."""
    return [
        "## Transfer learning against formations (Figs 11 and 12)",
        "",
        f"Made by `{command}`: {c.seeds} seeds; per seed the sub-task tables pre-trained against `tracker`, "
        f"an epsilon-greedy robot (epsilon 0.05) trained {c.train_rounds} rounds against `tracker` and frozen, "
        f"AE-MADM's source task {c.source_rounds} rounds against one robot; then {c.rounds} rounds against a "
        "wedge of 2, and of 4, with transfer (Eq 32: tables"
        + (" and exploration counts" if c.keep_exploration else " only")
        + " carried over; the 2-robot task is the intermediate one) and without (a fresh AE-MADM with the "
        "same sub-task tables). Score ratio: mean over sessions of 10 rounds; 'early' is the first "
        f"{EARLY_ROUNDS} rounds, 'late' the rest. The verdicts use the per-robot reading (an even fight is "
        "0.5); Eq 28 as printed (red's team total, an even fight is 1/(1+k)) is shown beside it. Tests: paired "
        "by seed, Wilcoxon signed-rank, Holm-adjusted within each group.",
        "",
    ]


def _score_row(result: TransferResult, group: str, side: str) -> str:
    """One group and side: the median score ratios of both readings, rounds won, the paper's number."""
    cell = {
        (reading, what): f"{np.median(result.values(group, side, reading, what)):.3f}"
        if result.splits or what == "all"
        else "-"
        for reading in ("per_robot", "eq28")
        for what in PHASES
    }
    won = np.median([r["won"] for r in result.runs[group][side]])
    paper = PAPER.get(group, {}).get(side, "-")
    return (
        f"| {group} | {side} | {cell['per_robot', 'all']} | {cell['per_robot', 'early']} | "
        f"{cell['per_robot', 'late']} | {cell['eq28', 'all']} | {cell['eq28', 'late']} | {won:.3f} | "
        f"{paper} |"
    )


def _group_section(result: TransferResult, group: str, quick: bool) -> list[str]:
    """One group's tests and the paper's claims about it."""
    tests = result.comparisons(group)
    lines = [
        "",
        f"### {group}",
        "",
        *table(tests, unit="score ratio", quick=quick, lower="lower", higher="higher", digits=3),
        "",
        "- "
        + claim(
            f"Against {group[-1]} robots AE-MADM scores higher with transfer",
            tests[0],
            unit="",
            quick=quick,
            higher_is_better=True,
            digits=3,
        ),
    ]
    if group == "1 v 4":
        lines += _phase_claims(result, tests)
    return lines


def markdown(result: TransferResult, command: str) -> str:
    quick = result.config.quick
    lines = [smoke_banner(command), ""] if quick else []
    lines += [
        *_intro(result.config, command),
        *_pretraining(result),
        "| group | AE-MADM | per robot: all | early | late | Eq 28: all | late | rounds won | paper (late) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [_score_row(result, group, side) for group in GROUPS for side in ("with TF", "without TF")]
    for group in GROUPS:
        lines += _group_section(result, group, quick)
    lines += ["", "![score ratios](figures/transfer_score_ratio.png)", ""]
    return "\n".join(lines)


def _phase_claims(result: TransferResult, tests: list[Comparison]) -> list[str]:
    """The paper's two claims about the phases of the 1 v 4 fight: none before round 220, a gain after."""
    no_gain = f"No gain from transfer in the first {EARLY_ROUNDS} rounds against 4 robots"
    gain = f"After round {EARLY_ROUNDS} AE-MADM with transfer scores higher against 4 robots"
    if not result.splits:
        why = f"not tested in a smoke run: its fights are {result.config.rounds} rounds, no later phase"
        return [f"- {no_gain}: {why}.", f"- {gain}: {why}."]
    _, early, late = tests
    if early.significant:
        what = "not reproduced: transfer already " + ("helps" if early.better(True) else "hurts")
    elif result.config.quick:
        what = "too few runs to tell"
    else:
        what = "not shown either way (no difference shown; a non-significant test is not evidence of none)"
    claim_late = claim(gain, late, unit="", quick=result.config.quick, higher_is_better=True, digits=3)
    return [f"- {no_gain}: {what} ({early.evidence('', 3)}).", "- " + claim_late]


def _pretraining(result: TransferResult) -> list[str]:
    reports = [r for seed in result.pretraining for r in seed.values()]
    converged = sum(r["converged"] for r in reports)
    changes = [r["change"] for r in reports if r["change"] is not None]
    text = f"Sub-task pre-training (Algorithm 1) converged for {converged} of {len(reports)} tables"
    if changes:
        text += f"; the last block's largest change of an entry was {np.median(changes):.1%} of the table's "
        text += "largest value (median; the criterion is 1%)"
    return [text + ".", ""]


reproduce = Experiment("transfer", TransferConfig, run, markdown, plot).reproduce
