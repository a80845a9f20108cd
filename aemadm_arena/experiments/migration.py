"""Figs 2 and 3: convergence of Q_15 (4 layers) and Q_3 (10 layers) on the robot migration network.

Every method is a tabular Q-learner with Table 1's parameters (alpha 0.3, gamma 0.9, "exploring rate" 0.9,
annealing 0.9, temperatures 0.1 / 0.01, H_c 0.02) and its own exploration strategy. Each run walks the
tree for a fixed budget of env steps and records the tracked value after every step.

Steps to convergence: the first env step ``t`` (counted from 1) after which the tracked value stays within
``tolerance`` (5%) of its true optimal value until the end of the budget; the optimum is 1000 for
``Q_15 = Q(7, right)`` and ``1000 * 0.9**8 = 430.47`` for ``Q_3 = Q(1, right)``. A run that is not within
the band at the end of its budget did not converge and counts as infinitely slow (shown as "never").
Episodes to convergence count the walks started up to and including step ``t``.

Statistics (:mod:`aemadm_arena.experiments._stats`): runs of different methods are independent, so AE
(repaired) is compared with every other method, and each of the paper's claims is tested, by a two-sided
Mann-Whitney U test with a bootstrap CI of the difference of the medians; runs that did not converge are
censored at the budget; the p-values of one tree are Holm-adjusted together.

Besides the paper's methods: AE with one global epsilon (Algorithm 2 as printed, ``scope="global"``), the
ablation "AE with epsilon = 0" (greedy on the same table with random tie-breaking: does AE's exploration
help at all?), VDBE and UCB1. The mean epsilon each epsilon-based run used per episode is recorded and
plotted.
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena._figures import pyplot, save
from aemadm_arena.envs.migration import GOAL_REWARD, MigrationEnv
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.experiments._common import Experiment, Summary, job_seed, summarize
from aemadm_arena.experiments._stats import claim, smoke_banner, table
from aemadm_arena.jobs import run_jobs
from aemadm_arena.statistics import Comparison, compare_unpaired, holm
from aemadm_arena.training.loop import transitions

__all__ = ["METHODS", "PAPER", "Method", "MigrationConfig", "MigrationResult", "reproduce", "run"]

TABLE1: dict[str, Any] = {"alpha": 0.3, "gamma": 0.9}
PAPER = {
    4: {"ae": 12, "boltzmann": 23, "epsilon-greedy": 43},
    10: {"ae": 3746, "boltzmann": 3970, "epsilon-greedy": 5337},
}
TRACKED = {4: ("Q_15", 7, 1), 10: ("Q_3", 1, 1)}  # (label, node, action): the move into node 15 / node 3
BOLTZMANN = "Boltzmann + SA (repaired Eq 5)"
EPSILON_GREEDY_RANDOM = "epsilon-greedy, eps = 0.9 random"
EPSILON_GREEDY_GREEDY = "epsilon-greedy, eps = 0.1 (0.9 greedy)"


@dataclass(frozen=True)
class Method:
    """One row of the table: an agent of the registry with its parameters."""

    label: str
    agent: str
    params: tuple[tuple[str, Any], ...] = ()
    paper_row: str | None = None  # the paper's method this row stands for, if any


METHODS: tuple[Method, ...] = (
    Method("AE (repaired Eq 21)", "ae", (("h_c", 0.02),), "ae"),
    Method("AE (paper Eq 21)", "ae", (("h_c", 0.02), ("variant", "paper")), "ae"),
    Method("AE (global epsilon, Algorithm 2)", "ae", (("h_c", 0.02), ("scope", "global")), "ae"),
    Method("AE ablation: epsilon = 0 (greedy)", "epsilon-greedy", (("epsilon", 0.0),)),
    Method(
        "Boltzmann + SA (repaired Eq 5)", "softmax-sa", (("t_max", 0.1), ("t_min", 0.01), ("eta", 0.9)), "boltzmann"
    ),
    Method(
        "Boltzmann + SA (paper Eq 5)",
        "softmax-sa",
        (("t_max", 0.1), ("t_min", 0.01), ("eta", 0.9), ("variant", "paper")),
        "boltzmann",
    ),
    Method("Boltzmann, fixed T = 0.1", "softmax", (("temperature", 0.1),), "boltzmann"),
    Method("epsilon-greedy, eps = 0.9 random", "epsilon-greedy", (("epsilon", 0.9),), "epsilon-greedy"),
    Method("epsilon-greedy, eps = 0.1 (0.9 greedy)", "epsilon-greedy", (("epsilon", 0.1),), "epsilon-greedy"),
    Method("VDBE (sigma = 1)", "vdbe", (("sigma", 1.0),)),
    Method("UCB1 (c = 1)", "ucb", (("c", 1.0),)),
)


@dataclass(frozen=True)
class MigrationConfig:
    """What to run. ``smoke()`` is the `--quick` size."""

    seeds: int = 30
    base_seed: int = 2020
    budgets: dict[int, int] = field(default_factory=lambda: {4: 2000, 10: 60000})
    tolerance: float = 0.05
    curve_points: int = 200
    workers: int | None = None
    quick: bool = False

    @classmethod
    def smoke(cls, **overrides: Any) -> MigrationConfig:
        """The ``--quick`` size, a smoke run of under a minute: 3 seeds, a tenth of the budgets."""
        return replace(cls(seeds=3, budgets={4: 300, 10: 6000}, quick=True), **overrides)

    def __post_init__(self) -> None:
        if self.seeds < 1:
            raise ArgumentValueError(f"seeds must be >= 1; got {self.seeds}")
        if not 0 < self.tolerance < 1:
            raise ArgumentValueError(f"tolerance must lie in (0, 1); got {self.tolerance}")
        for layers, budget in self.budgets.items():
            if layers not in TRACKED or budget < self.curve_points:
                raise ArgumentValueError(
                    f"budgets must map 4 and/or 10 layers to >= {self.curve_points} steps; got {self.budgets}"
                )


def optimum(layers: int) -> float:
    """The true value of the tracked move: the goal reward discounted by the moves still to make after it."""
    _, node, _ = TRACKED[layers]
    depth_after = layers - 1 - int(np.log2(2 * node + 1))
    return GOAL_REWARD * TABLE1["gamma"] ** depth_after


def sampled_steps(budget: int, points: int) -> np.ndarray:
    """The env steps (1-based) at which curves are kept: log-spaced, so early learning is visible."""
    return np.unique(np.geomspace(1, budget, points).astype(np.int64))


@dataclass(frozen=True)
class MigrationRun:
    """One job: method ``METHODS[method]`` on the tree of ``layers`` layers with seed index ``seed``."""

    layers: int
    method: int
    seed: int


class MigrationRecord(TypedDict):
    """One method, one tree, one seed: where its tracked Q-value converged (steps, episodes; ``inf``: it did
    not within the budget), and that value and the mean epsilon at the curve's sampled steps."""

    steps: float
    episodes: float
    curve: np.ndarray
    epsilon: np.ndarray


def run_one(job: MigrationRun, config: MigrationConfig) -> MigrationRecord:
    """Train one method on one tree with one seed; return its convergence point and a sampled curve."""
    layers, seed_index = job.layers, job.seed
    method = METHODS[job.method]
    env = MigrationEnv(layers)
    agent = agents.make(
        method.agent,
        env.observation_space,
        env.action_space,
        seed=job_seed(config.base_seed, (layers, seed_index)),
        **TABLE1,
        **dict(method.params),
    )
    _, node, action = TRACKED[layers]
    budget = config.budgets[layers]
    trace = np.empty(budget)
    epsilon = np.full(budget, np.nan)  # mean epsilon of the last finished episode
    episode_of_step = np.empty(budget, dtype=np.int64)
    q, row = agent.q, node - 1  # type: ignore[attr-defined]
    episode, last_epsilon = 1, np.nan
    steps = transitions(env, agent, itertools.repeat(None))  # the tree's start is fixed: no seed to give
    for t, step in enumerate(itertools.islice(steps, budget)):
        trace[t], episode_of_step[t] = q[row, action], episode
        if step.done:
            used = agent.mean_epsilon()  # type: ignore[attr-defined]
            last_epsilon = np.nan if used is None else used
            episode += 1
        epsilon[t] = last_epsilon
    target = optimum(layers)
    outside = np.flatnonzero(np.abs(trace - target) > config.tolerance * target)
    last_out = -1 if outside.size == 0 else int(outside[-1])
    converged = last_out + 1 < budget
    sample = sampled_steps(budget, config.curve_points) - 1
    return MigrationRecord(
        steps=last_out + 2 if converged else float("inf"),
        episodes=int(episode_of_step[last_out + 1]) if converged else float("inf"),
        curve=trace[sample],
        epsilon=epsilon[sample],
    )


@dataclass
class MigrationResult:
    """Per tree size and method: convergence steps and episodes of every seed, and the value curves."""

    config: MigrationConfig
    steps: dict[int, dict[str, list[float]]]
    episodes: dict[int, dict[str, list[float]]]
    curves: dict[int, dict[str, np.ndarray]]
    epsilons: dict[int, dict[str, np.ndarray]]

    def summary(self, layers: int, label: str, what: str = "steps") -> Summary:
        data = self.steps if what == "steps" else self.episodes
        return summarize(data[layers][label], seed=self.config.base_seed)

    def comparisons(self, layers: int) -> list[Comparison]:
        """AE (repaired) against every other method, then the paper's other claims; Holm-adjusted per tree."""
        budget = self.config.budgets[layers] + 1
        pairs = [(METHODS[0].label, m.label) for m in METHODS[1:]] + [
            (BOLTZMANN, EPSILON_GREEDY_RANDOM),
            (BOLTZMANN, EPSILON_GREEDY_GREEDY),
        ]
        tests = [
            compare_unpaired(
                self.steps[layers][a],
                self.steps[layers][b],
                censor_at=budget,
                labels=(a, b),
                seed=self.config.base_seed,
            )
            for a, b in pairs
        ]
        return holm(tests)

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "optimum": {layers: optimum(layers) for layers in self.steps},
            "paper": PAPER,
            "comparisons": {layers: [c.to_dict() for c in self.comparisons(layers)] for layers in self.steps},
            "median_epsilon_at_end": {
                layers: {k: _final_epsilon(v) for k, v in by.items()} for layers, by in self.epsilons.items()
            },
            "results": {
                layers: {
                    label: {
                        "steps": self.summary(layers, label).to_dict(),
                        "episodes": self.summary(layers, label, "episodes").to_dict(),
                        "steps_per_seed": [None if not np.isfinite(x) else x for x in self.steps[layers][label]],
                    }
                    for label in self.steps[layers]
                }
                for layers in self.steps
            },
        }


def _final_epsilon(epsilons: np.ndarray) -> float | None:
    last = epsilons[:, -1]
    return float(np.median(last)) if np.isfinite(last).all() else None


def run(config: MigrationConfig | None = None) -> MigrationResult:
    """Run every method on every configured tree for every seed."""
    config = config or MigrationConfig()
    jobs = [
        MigrationRun(layers, m, s)
        for layers in sorted(config.budgets)
        for m in range(len(METHODS))
        for s in range(config.seeds)
    ]
    results = run_jobs(partial(run_one, config=config), jobs, workers=config.workers, desc="migration")
    steps: dict[int, dict[str, list[float]]] = {layers: {} for layers in config.budgets}
    episodes: dict[int, dict[str, list[float]]] = {layers: {} for layers in config.budgets}
    curves_raw: dict[int, dict[str, list[np.ndarray]]] = {layers: {} for layers in config.budgets}
    epsilons_raw: dict[int, dict[str, list[np.ndarray]]] = {layers: {} for layers in config.budgets}
    for job, out in results:
        layers, label = job.layers, METHODS[job.method].label
        steps[layers].setdefault(label, []).append(out["steps"])
        episodes[layers].setdefault(label, []).append(out["episodes"])
        curves_raw[layers].setdefault(label, []).append(out["curve"])
        epsilons_raw[layers].setdefault(label, []).append(out["epsilon"])
    curves = {layers: {k: np.stack(v) for k, v in by.items()} for layers, by in curves_raw.items()}
    epsilons = {layers: {k: np.stack(v) for k, v in by.items()} for layers, by in epsilons_raw.items()}
    return MigrationResult(config, steps, episodes, curves, epsilons)


STYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "v", "D", "x", "+", "*", "P", "h", "<")


def _style(index: int) -> dict[str, Any]:
    """Line style and marker per method, so that curves that coincide can both be seen."""
    return {"ls": STYLES[index % len(STYLES)], "marker": MARKERS[index % len(MARKERS)], "markevery": 0.1, "ms": 4}


def plot(result: MigrationResult, out_dir: Path) -> list[Path]:
    """One PNG per tree: the median tracked value (IQR band), the share of runs converged, the epsilon used."""
    plt = pyplot()

    paths = []
    for layers, by_label in result.curves.items():
        name, _, _ = TRACKED[layers]
        budget = result.config.budgets[layers]
        x = sampled_steps(budget, result.config.curve_points)
        fig, (ax, ax_done, ax_eps) = plt.subplots(1, 3, figsize=(17, 4.8), width_ratios=(3, 2, 2))
        for index, (label, curves) in enumerate(by_label.items()):
            style = _style(index)
            q25, q50, q75 = np.percentile(curves, [25, 50, 75], axis=0)
            (line,) = ax.plot(x, q50, label=label, lw=1.4, **style)
            ax.fill_between(x, q25, q75, color=line.get_color(), alpha=0.12)
            done = np.sort(np.asarray(result.steps[layers][label]))
            ax_done.step(
                np.r_[1, done[np.isfinite(done)], budget],
                np.r_[0, np.arange(1, np.isfinite(done).sum() + 1), np.isfinite(done).sum()] / done.size,
                where="post",
                color=line.get_color(),
                lw=1.4,
                ls=style["ls"],
            )
            eps = result.epsilons[layers][label]
            seen = np.isfinite(eps).any(axis=0)
            if seen.any():
                ax_eps.plot(x[seen], np.nanmedian(eps[:, seen], axis=0), color=line.get_color(), lw=1.4, **style)
        target = optimum(layers)
        ax.axhline(target, color="k", ls=":", lw=1)
        ax.axhspan(
            target * (1 - result.config.tolerance), target * (1 + result.config.tolerance), color="k", alpha=0.05
        )
        ax.set(xscale="log", xlabel="env steps", ylabel=name, title=f"{name}, {layers} layers: median and IQR")
        ax_done.set(
            xscale="log",
            xlabel="env steps",
            ylabel="share of runs converged",
            ylim=(0, 1.02),
            title=f"converged within {result.config.tolerance:.0%} ({result.config.seeds} seeds)",
        )
        ax_eps.set(
            xscale="log",
            xlabel="env steps",
            ylabel="mean epsilon of the last episode",
            ylim=(-0.02, 1.02),
            title="exploration used (median over seeds)",
        )
        ax.legend(fontsize=7, loc="upper left")
        path = save(fig, out_dir / f"migration_{layers}_layers_{name.lower()}.png")
        paths.append(path)
    return paths


def _paper_value(layers: int, method: Method) -> str:
    return str(PAPER[layers][method.paper_row]) if method.paper_row else "-"


def _intro(config: MigrationConfig, command: str) -> list[str]:
    """The report's heading and what was run."""
    return [
        "## Robot migration (Figs 2 and 3)",
        "",
        f"Made by `{command}` ({config.seeds} seeds per method; budgets "
        + ", ".join(f"{k} layers: {v} steps" for k, v in sorted(config.budgets.items()))
        + "). Steps to convergence: the first env step after which the tracked Q stays within "
        f"{config.tolerance:.0%} of its optimum; median [95% bootstrap CI]. The paper's numbers "
        '("time steps") are single curves with no stated seeds or definition. Tests: two-sided Mann-Whitney U '
        "on the steps (runs that never converged censored at the budget), Holm-adjusted over the "
        "comparisons of each tree; the difference is of the medians, with its 95% bootstrap CI.",
        "",
    ]


def _methods_table(result: MigrationResult, layers: int) -> list[str]:
    """One tree's steps and episodes to converge per method, beside the paper's number."""
    name, _, _ = TRACKED[layers]
    lines = [
        f"### {name}, {layers} layers (optimum {optimum(layers):.2f})",
        "",
        "| method | steps to converge | episodes to converge | converged | paper |",
        "|---|---|---|---|---|",
    ]
    for method in METHODS:
        st, ep = result.summary(layers, method.label), result.summary(layers, method.label, "episodes")
        paper = _paper_value(layers, method)
        lines.append(f"| {method.label} | {st.format()} | {ep.format()} | {st.n_finite}/{st.n} | {paper} |")
    return lines


def _claims(by_pair: dict[tuple[str, str], Comparison], quick: bool) -> list[str]:
    """The paper's claims on one tree, each a test."""
    ae = METHODS[0].label
    claims = [("AE converges faster than Boltzmann + SA", ae, BOLTZMANN)]
    for eg, reading in ((EPSILON_GREEDY_RANDOM, "0.9 random"), (EPSILON_GREEDY_GREEDY, "0.9 greedy")):
        claims += [
            (f"AE converges faster than epsilon-greedy (exploring rate read as {reading})", ae, eg),
            (f"Boltzmann + SA converges faster than epsilon-greedy ({reading})", BOLTZMANN, eg),
        ]
    claims.append(
        (
            "AE's exploration helps: AE converges faster than the same learner with epsilon = 0",
            ae,
            "AE ablation: epsilon = 0 (greedy)",
        )
    )
    return ["- " + claim(text, by_pair[a, b], unit="steps", quick=quick) for text, a, b in claims]


def markdown(result: MigrationResult, command: str) -> str:
    """The RESULTS.md section: tables with the paper's numbers beside ours, tests, and verdicts made from them."""
    config, quick = result.config, result.config.quick
    lines = [smoke_banner(command), ""] if quick else []
    lines += _intro(config, command)
    for layers in sorted(result.steps):
        name, _, _ = TRACKED[layers]
        tests = result.comparisons(layers)
        by_pair = {(c.a, c.b): c for c in tests}
        lines += _methods_table(result, layers)
        lines += ["", *table(tests, unit="steps", quick=quick)]
        lines += ["", f"The paper's claims on {layers} layers:", "", *_claims(by_pair, quick)]
        lines += ["", f"![{name}](figures/migration_{layers}_layers_{name.lower()}.png)", ""]
    return "\n".join(lines)


reproduce = Experiment("migration", MigrationConfig, run, markdown, plot).reproduce
