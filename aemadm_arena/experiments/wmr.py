"""Table 3 and Fig 10: learn the IBVS mixture parameter in simulation, move the Q-tables to the "real" robot.

Each learner (AE-MADM with the three sub-tasks of Eq 29-31, Softmax-SA and epsilon-greedy, Table 3's
alpha 0.15, gamma 0.9, annealing 0.9, temperatures 0.1 / 0.01, lambda 1.5) trains for ``train_episodes``
episodes in ``WMRServo-v0`` (the nominal simulator). Its tables are then frozen and tested, acting with
its own strategy and no longer learning, from the same seeded start poses on both plants:
``WMRServo-v0`` and ``WMRServoReal-v0`` (the perturbed stand-in for the real robot). Fixed-beta IBVS
(beta = 0, 0.5, 1) runs on the same poses as the baselines.

Convergence time: the control period at which the mean corner error first falls under 5 px (the episode
terminates there); a run that loses a corner or reaches 400 periods did not converge ("never").
``seeds`` independent trainings per learner, ``tests_per_seed`` test runs each per plant (20 x 5: the
paper's 50 runs, doubled: with 30 Holm-adjusted comparisons per table, 10 trainings could never
show a difference). Table 3's "exploring rate 0.95" is run at both readings (``docs/ERRATA.md``, item 6):
epsilon = 0.05 (0.95 is the greedy probability) and epsilon = 0.95 (the random probability).
AE-MADM learns its three sub-task tables online from the same training episodes (no separate Algorithm 1
pre-training, which ``aemadm_arena.training.pretrain_subtasks`` offers), so every learner gets the same
experience. Its ``H_c`` is Table 1's 0.02: Table 3 gives none.

Besides the paper's rows: AE-MADM with the scale-only normalisation of the sub-task rewards instead of
the default running z-score (the evidence for the default, ``docs/ERRATA.md`` item 1), and the ablation "AE-MADM with
epsilon = 0" (greedy VOWA on the same tables: does AE explore usefully at all?). The mean epsilon of every
training episode is recorded.

Statistics (:mod:`aemadm_arena.experiments._stats`): every method is tested from the same start poses, so
comparisons are paired (pose by pose); runs of one training share a policy, so the unit is the training:
a Wilcoxon signed-rank test on the per-training medians of the paired differences and a cluster bootstrap
CI; runs that did not converge are censored at the episode limit; all p-values of the table are
Holm-adjusted together.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena._figures import pyplot, save
from aemadm_arena.envs.wmr.env import DEFAULT_BETAS, WMRServoEnv
from aemadm_arena.experiments._common import Experiment, at_least_one, job_seed, summarize
from aemadm_arena.experiments._stats import claim, smoke_banner, table
from aemadm_arena.jobs import run_jobs
from aemadm_arena.seeding import words
from aemadm_arena.statistics import Comparison, compare_paired, holm
from aemadm_arena.training.loop import run_episode

__all__ = ["LEARNERS", "PAPER", "WMRConfig", "reproduce", "run"]

TABLE3: dict[str, Any] = {"alpha": 0.15, "gamma": 0.9}
PAPER = {"AE-MADM": 148, "Softmax-SA": 181, "epsilon-greedy": 198}
PLANTS = ("nominal", "real")
AE_MADM, SCALE_ONLY, GREEDY_VOWA = "AE-MADM", "AE-MADM, scale-only rewards", "AE-MADM ablation: epsilon = 0"
SOFTMAX_SA = "Softmax-SA"
EG_GREEDY, EG_RANDOM = "epsilon-greedy, eps = 0.05 (0.95 greedy)", "epsilon-greedy, eps = 0.95 random"
LEARNERS: dict[str, tuple[str, dict[str, Any]]] = {
    AE_MADM: ("ae-madm", {"h_c": 0.02}),
    SCALE_ONLY: ("ae-madm", {"h_c": 0.02, "standardization": "scale"}),
    GREEDY_VOWA: ("madm", {"epsilon": 0.0}),
    SOFTMAX_SA: ("softmax-sa", {"t_max": 0.1, "t_min": 0.01, "eta": 0.9}),
    EG_GREEDY: ("epsilon-greedy", {"epsilon": 0.05}),
    EG_RANDOM: ("epsilon-greedy", {"epsilon": 0.95}),
}
PAPER_ROW = {AE_MADM: "AE-MADM", SOFTMAX_SA: "Softmax-SA", EG_GREEDY: "epsilon-greedy", EG_RANDOM: "epsilon-greedy"}
FIXED_BETAS = {"fixed beta = 0": 0.0, "fixed beta = 0.5": 0.5, "fixed beta = 1": 1.0}
METHODS = (*LEARNERS, *FIXED_BETAS)
DIAGONAL = (0, 2)  # the top-left and bottom-right corners, shown in Fig 10


@dataclass(frozen=True)
class WMRConfig:
    seeds: int = 20
    tests_per_seed: int = 5
    train_episodes: int = 200
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False

    @classmethod
    def smoke(cls, **overrides: Any) -> WMRConfig:
        """The ``--quick`` size, a smoke run of under a minute: 2 trainings of 20 episodes, 2 tests each."""
        return replace(cls(seeds=2, tests_per_seed=2, train_episodes=20, quick=True), **overrides)

    def __post_init__(self) -> None:
        at_least_one(self, "seeds", "tests_per_seed", "train_episodes")


class FixedBeta:
    """A policy that always picks the same beta: the paper-free baseline."""

    def __init__(self, beta: float) -> None:
        self.action = DEFAULT_BETAS.index(beta)

    def act(self, observation: Any, action_mask: Any = None) -> int:
        return self.action


def _train(method: str, seed: int, config: WMRConfig) -> tuple[Any, list[int], list[float | None]]:
    name, params = LEARNERS[method]
    env = WMRServoEnv(plant="nominal")
    agent = agents.make(name, env.observation_space, env.action_space, seed=seed, **TABLE3, **params)
    episode_seeds = words(seed, config.train_episodes)
    lengths, epsilons = [], []
    for episode_seed in episode_seeds:
        info = run_episode(env, agent, episode_seed).info
        lengths.append(env.steps if info["converged"] else -env.steps)
        epsilons.append(agent.mean_epsilon())  # type: ignore[attr-defined]
    return agent, lengths, epsilons


class ServoRun(TypedDict):
    """One test run on one plant: the steps to converge (``inf``: not within the episode) and the diagonal
    points' pixel errors at every step."""

    steps: float
    diagonal_error: np.ndarray


def _test(policy: Any, plant: str, seed_index: int, config: WMRConfig) -> list[ServoRun]:
    env = WMRServoEnv(plant=plant)
    runs = []
    for k in range(config.tests_per_seed):
        obs, info = env.reset(seed=job_seed(config.base_seed, (7, seed_index, k)))  # same poses for every method
        diagonal = [np.linalg.norm(info["pixels"][list(DIAGONAL)] - env.desired_pixels[list(DIAGONAL)], axis=1)]
        while True:
            obs, _, terminated, truncated, info = env.step(policy.act(obs))
            diagonal.append(np.linalg.norm(info["pixels"][list(DIAGONAL)] - env.desired_pixels[list(DIAGONAL)], axis=1))
            if terminated or truncated:
                break
        steps = env.steps if info["converged"] else float("inf")
        runs.append(ServoRun(steps=steps, diagonal_error=np.array(diagonal)))
    return runs


@dataclass(frozen=True)
class WMRRun:
    """One job: train (a learner) and test method ``METHODS[method]`` with seed index ``seed``; its key
    ``(method, seed)`` seeds it."""

    method: int
    seed: int


def run_one(job: WMRRun, config: WMRConfig) -> dict[str, Any]:
    """Train (learners) and test on both plants: one method, one seed."""
    method = METHODS[job.method]
    if method in LEARNERS:
        policy, lengths, epsilons = _train(method, job_seed(config.base_seed, (job.method, job.seed)), config)
    else:
        policy, lengths, epsilons = FixedBeta(FIXED_BETAS[method]), [], []
    return {
        "train_lengths": lengths,
        "train_epsilons": epsilons,
        **{plant: _test(policy, plant, job.seed, config) for plant in PLANTS},
    }


@dataclass
class WMRResult:
    config: WMRConfig
    steps: dict[str, dict[str, list[float]]]  # method -> plant -> convergence steps of every test run
    curves: dict[str, np.ndarray]  # method -> (runs, 401, 2) diagonal errors on the real plant, padded
    train_lengths: dict[str, list[list[int]]]
    train_epsilons: dict[str, list[list[float | None]]]  # learner -> training -> mean epsilon per episode

    @property
    def clusters(self) -> list[int]:
        """The training (seed index) each test run belongs to, in the order of ``steps``."""
        return [s for s in range(self.config.seeds) for _ in range(self.config.tests_per_seed)]

    def comparisons(self) -> list[Comparison]:
        """AE-MADM against every other method and Softmax-SA against epsilon-greedy, on both plants, Holm-adjusted."""
        censor_at = WMRServoEnv().max_steps + 1
        pairs = [(AE_MADM, m) for m in METHODS if m != AE_MADM] + [(SOFTMAX_SA, EG_GREEDY), (SOFTMAX_SA, EG_RANDOM)]
        tests = [
            compare_paired(
                self.steps[a][plant],
                self.steps[b][plant],
                censor_at=censor_at,
                labels=(f"{a} ({plant})", f"{b} ({plant})"),
                clusters=self.clusters,
                seed=self.config.base_seed,
            )
            for plant in PLANTS
            for a, b in pairs
        ]
        return holm(tests)

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "paper": PAPER,
            "comparisons": [c.to_dict() for c in self.comparisons()],
            "train_epsilons": self.train_epsilons,
            "results": {
                m: {
                    p: {
                        "steps": summarize(self.steps[m][p], seed=self.config.base_seed).to_dict(),
                        "per_run": [None if not np.isfinite(x) else x for x in self.steps[m][p]],
                    }
                    for p in PLANTS
                }
                for m in METHODS
            },
            "train_episode_lengths": self.train_lengths,
        }


def _pad(curve: np.ndarray, length: int) -> np.ndarray:
    return np.concatenate([curve, np.repeat(curve[-1:], length - len(curve), axis=0)])[:length]


def run(config: WMRConfig | None = None) -> WMRResult:
    config = config or WMRConfig()
    jobs = [WMRRun(m, s) for m in range(len(METHODS)) for s in range(config.seeds)]
    results = run_jobs(partial(run_one, config=config), jobs, workers=config.workers, desc="wmr")
    steps: dict[str, dict[str, list[float]]] = {m: {p: [] for p in PLANTS} for m in METHODS}
    curves: dict[str, list[np.ndarray]] = {m: [] for m in METHODS}
    train: dict[str, list[list[int]]] = {m: [] for m in LEARNERS}
    train_eps: dict[str, list[list[float | None]]] = {m: [] for m in LEARNERS}
    length = WMRServoEnv().max_steps + 1
    for job, out in results:
        method = METHODS[job.method]
        for plant in PLANTS:
            steps[method][plant] += [r["steps"] for r in out[plant]]
        curves[method] += [_pad(r["diagonal_error"], length) for r in out["real"]]
        if method in train:
            train[method].append(out["train_lengths"])
            train_eps[method].append(out["train_epsilons"])
    return WMRResult(config, steps, {m: np.stack(c) for m, c in curves.items()}, train, train_eps)


def plot(result: WMRResult, out_dir: Path) -> list[Path]:
    """Fig 10: the two diagonal corners' errors over time on the real plant, one panel per method; and the
    mean epsilon of every training episode of the epsilon-based learners."""
    plt = pyplot()

    fig, grid = plt.subplots(3, 3, figsize=(13, 9.6), sharey=True, sharex=True)
    axes = grid.ravel()
    x = np.arange(next(iter(result.curves.values())).shape[1])
    for ax, method in zip(axes, METHODS, strict=True):
        curves = result.curves[method]
        for corner, style in zip(DIAGONAL, ("-", "--"), strict=True):
            k = DIAGONAL.index(corner)
            q25, q50, q75 = np.percentile(curves[:, :, k], [25, 50, 75], axis=0)
            (line,) = ax.plot(x, q50, style, label=f"corner {corner + 1}")
            ax.fill_between(x, q25, q75, color=line.get_color(), alpha=0.15)
        s = summarize(result.steps[method]["real"], seed=result.config.base_seed)
        ax.axhline(5.0, color="k", lw=0.8, ls=":")
        ax.set(title=f"{method}\nconverged {s.n_finite}/{s.n}, median {s.format()}", xlim=(0, 250))
        ax.title.set_fontsize(8)
    for ax in grid[-1]:
        ax.set_xlabel("time step (control period)")
    for ax in grid[:, 0]:
        ax.set_ylabel("corner error (px), real plant")
    axes[0].legend(fontsize=8)
    fig.suptitle(
        "Feature errors of two diagonal corners on WMRServoReal-v0 (median and IQR over the test runs)", fontsize=10
    )
    path = save(fig, out_dir / "wmr_feature_error.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    for index, (method, trainings) in enumerate(result.train_epsilons.items()):
        eps = np.array([[np.nan if e is None else e for e in run] for run in trainings], dtype=np.float64)
        if np.isfinite(eps).any():
            ax.plot(
                np.arange(1, eps.shape[1] + 1),
                np.median(eps, axis=0),
                label=method,
                ls=("-", "--", ":", "-.")[index % 4],
            )
    ax.set(xlabel="training episode", ylabel="mean epsilon used (median over trainings)", ylim=(-0.02, 1.02))
    ax.set_title("How much each epsilon-based learner explored while training", fontsize=10)
    ax.legend(fontsize=7)
    eps_path = save(fig, out_dir / "wmr_epsilon.png")
    return [path, eps_path]


def _median_epsilon(trainings: list[list[float | None]], last: int) -> str:
    values = [e for run in trainings for e in run[-last:] if e is not None]
    return f"{np.median(values):.3f}" if values else "-"


def _intro(config: WMRConfig, command: str) -> list[str]:
    """The report's heading, what was run and the results table's header."""
    n = config.seeds * config.tests_per_seed
    return [
        "## WMR visual servoing, sim to real (Table 3, Fig 10)",
        "",
        f"Made by `{command}`: {config.seeds} trainings of {config.train_episodes} episodes per learner in "
        f"WMRServo-v0, each tested {config.tests_per_seed} times per plant from shared seeded start poses ({n} runs "
        "per cell). Convergence time: control periods until the mean corner error is under 5 px; median [95% "
        "bootstrap CI over the runs]; 'never' counts runs that lost a corner or hit 400 periods. H_c = 0.02 "
        "(Table 1's; Table 3 gives none). Mean epsilon: the median over trainings of the epsilon used in the last "
        "20 training episodes.",
        "",
        '| method | WMRServo-v0 (sim) | converged | WMRServoReal-v0 ("real") | converged | mean epsilon | '
        "paper (real robot) |",
        "|---|---|---|---|---|---|---|",
    ]


def _method_row(result: WMRResult, method: str) -> str:
    seed = result.config.base_seed
    sim = summarize(result.steps[method]["nominal"], seed=seed)
    real = summarize(result.steps[method]["real"], seed=seed)
    paper = PAPER.get(PAPER_ROW.get(method, ""), "-")
    eps = _median_epsilon(result.train_epsilons.get(method, []), 20)
    cells = [sim.format(), f"{sim.n_finite}/{sim.n}", real.format(), f"{real.n_finite}/{real.n}", eps, paper]
    return f"| {method} | " + " | ".join(str(x) for x in cells) + " |"


def _claims(test: Any, quick: bool) -> list[str]:
    """The paper's claims (Table 3), each a test on the real (perturbed) plant."""
    pairs = [("AE-MADM converges faster than Softmax-SA", AE_MADM, SOFTMAX_SA)]
    for eg, reading in ((EG_GREEDY, "0.95 greedy"), (EG_RANDOM, "0.95 random")):
        pairs += [
            (f"AE-MADM converges faster than epsilon-greedy ({reading})", AE_MADM, eg),
            (f"Softmax-SA converges faster than epsilon-greedy ({reading})", SOFTMAX_SA, eg),
        ]
    pairs += [
        ("AE's exploration helps: AE-MADM converges faster than greedy VOWA (epsilon = 0)", AE_MADM, GREEDY_VOWA),
        ("AE-MADM beats the best fixed gain (beta = 1)", AE_MADM, "fixed beta = 1"),
    ]
    return ["- " + claim(text, test(a, b), unit="periods", quick=quick) for text, a, b in pairs]


def _normalisation(test: Any, quick: bool) -> list[str]:
    """AE-MADM with z-score rewards (the default) against scale-only, on both plants (ERRATA 1)."""
    lines = []
    for plant in PLANTS:
        t = test(AE_MADM, SCALE_ONLY, plant)
        outcome = f"{t.outcome(quick=quick)} ({t.evidence('periods')})"
        lines.append(f"- {plant}: AE-MADM with z-score rewards (the default) vs scale-only: {outcome}.")
    return lines


def markdown(result: WMRResult, command: str) -> str:
    quick = result.config.quick
    lines = [smoke_banner(command), ""] if quick else []
    lines += _intro(result.config, command)
    lines += [_method_row(result, method) for method in METHODS]
    tests = result.comparisons()
    by_pair = {(t.a, t.b): t for t in tests}

    def test(a: str, b: str, plant: str = "real") -> Comparison:
        return by_pair[f"{a} ({plant})", f"{b} ({plant})"]

    lines += [
        "",
        "Paired comparisons on the same start poses, per training (differences in control periods, a - b):",
        "",
        *table(tests, unit="periods", quick=quick),
        "",
        "The paper's claims (Table 3, on the real robot; here the perturbed plant):",
        "",
        *_claims(test, quick),
        "",
        "Reward normalisation (the evidence for MADM's default, ERRATA 1), on both plants:",
        "",
        *_normalisation(test, quick),
        "",
        "![feature errors](figures/wmr_feature_error.png)",
        "",
        "![epsilon used](figures/wmr_epsilon.png)",
        "",
    ]
    return "\n".join(lines)


reproduce = Experiment("wmr", WMRConfig, run, markdown, plot).reproduce
