"""Table 3 and Fig 10: learn the IBVS mixture parameter in simulation, move the Q-tables to the "real" robot.

Each learner (AE-MADM with the three sub-tasks of Eq 29-31, Softmax-SA and epsilon-greedy, Table 3's
alpha 0.15, gamma 0.9, annealing 0.9, temperatures 0.1 / 0.01, lambda 1.5) trains for ``train_episodes``
episodes in ``WMRServo-v0`` (the nominal simulator). Its tables are then frozen and tested, acting with
its own strategy and no longer learning, from the same seeded start poses on both plants:
``WMRServo-v0`` and ``WMRServoReal-v0`` (the perturbed stand-in for the real robot). Fixed-beta IBVS
(beta = 0, 0.5, 1) runs on the same poses as the baselines.

Convergence time: the control period at which the mean corner error first falls under 5 px (the episode
terminates there); a run that loses a corner or reaches 400 periods did not converge ("never").
``seeds`` independent trainings per learner, ``tests_per_seed`` test runs each per plant (5 x 10 = the
paper's 50 runs). The epsilon-greedy learner uses epsilon = 0.05, reading Table 3's "exploring rate 0.95"
as the greedy probability (``docs/ERRATA.md``, item 6).
AE-MADM learns its three sub-task tables online from the same training episodes (no separate Algorithm 1
pre-training, which ``aemadm_arena.agents.pretrain_subtasks`` offers), so every learner gets the same
experience.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

import aemadm_arena.agents as agents
from aemadm_arena.envs.wmr.env import DEFAULT_BETAS, WMRServoEnv
from aemadm_arena.experiments._common import job_seed, reproduce_with, run_jobs, summarize

__all__ = ["LEARNERS", "PAPER", "WMRConfig", "reproduce", "run"]

TABLE3: dict[str, Any] = {"alpha": 0.15, "gamma": 0.9}
PAPER = {"AE-MADM": 148, "Softmax-SA": 181, "epsilon-greedy": 198}
PLANTS = ("nominal", "real")
LEARNERS: dict[str, tuple[str, dict[str, Any]]] = {
    "AE-MADM": ("ae-madm", {}),
    "Softmax-SA": ("softmax-sa", {"t_max": 0.1, "t_min": 0.01, "eta": 0.9}),
    "epsilon-greedy": ("epsilon-greedy", {"epsilon": 0.05}),
}
FIXED_BETAS = {"fixed beta = 0": 0.0, "fixed beta = 0.5": 0.5, "fixed beta = 1": 1.0}
METHODS = (*LEARNERS, *FIXED_BETAS)
DIAGONAL = (0, 2)  # the top-left and bottom-right corners, shown in Fig 10


@dataclass(frozen=True)
class WMRConfig:
    seeds: int = 5
    tests_per_seed: int = 10
    train_episodes: int = 200
    base_seed: int = 2020
    workers: int | None = None

    @classmethod
    def quick(cls, **overrides: Any) -> WMRConfig:
        return replace(cls(seeds=2, tests_per_seed=5, train_episodes=30), **overrides)

    def __post_init__(self) -> None:
        for name in ("seeds", "tests_per_seed", "train_episodes"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")


class FixedBeta:
    """A policy that always picks the same beta: the paper-free baseline."""

    def __init__(self, beta: float) -> None:
        self.action = DEFAULT_BETAS.index(beta)

    def act(self, observation: Any, action_mask: Any = None) -> int:
        return self.action


def _train(method: str, seed: int, config: WMRConfig) -> tuple[Any, list[int]]:
    name, params = LEARNERS[method]
    env = WMRServoEnv(plant="nominal")
    agent = agents.make(name, env.observation_space, env.action_space, seed=seed, **TABLE3, **params)
    episode_seeds = np.random.SeedSequence(seed).generate_state(config.train_episodes)
    lengths = []
    for episode_seed in episode_seeds.tolist():
        obs, info = env.reset(seed=int(episode_seed))
        while True:
            action = agent.act(obs)
            next_obs, reward, terminated, truncated, info = env.step(action)
            agent.learn(obs, action, reward, next_obs, terminated, info)
            obs = next_obs
            if terminated or truncated:
                lengths.append(env.steps if info["converged"] else -env.steps)
                break
    return agent, lengths


def _test(policy: Any, plant: str, seed_index: int, config: WMRConfig) -> list[dict[str, Any]]:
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
        runs.append({"steps": env.steps if info["converged"] else float("inf"), "diagonal_error": np.array(diagonal)})
    return runs


def run_one(job: tuple[int, int], config: WMRConfig) -> dict[str, Any]:
    """Train (learners) and test on both plants: one method, one seed."""
    method_index, seed_index = job
    method = METHODS[method_index]
    if method in LEARNERS:
        policy, lengths = _train(method, job_seed(config.base_seed, (method_index, seed_index)), config)
    else:
        policy, lengths = FixedBeta(FIXED_BETAS[method]), []
    return {"train_lengths": lengths, **{plant: _test(policy, plant, seed_index, config) for plant in PLANTS}}


@dataclass
class WMRResult:
    config: WMRConfig
    steps: dict[str, dict[str, list[float]]]  # method -> plant -> convergence steps of every test run
    curves: dict[str, np.ndarray]  # method -> (runs, 401, 2) diagonal errors on the real plant, padded
    train_lengths: dict[str, list[list[int]]]

    def to_json(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "paper": PAPER,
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
    jobs = [(m, s) for m in range(len(METHODS)) for s in range(config.seeds)]
    results = run_jobs(partial(run_one, config=config), jobs, workers=config.workers, desc="wmr")
    steps: dict[str, dict[str, list[float]]] = {m: {p: [] for p in PLANTS} for m in METHODS}
    curves: dict[str, list[np.ndarray]] = {m: [] for m in METHODS}
    train: dict[str, list[list[int]]] = {m: [] for m in LEARNERS}
    length = WMRServoEnv().max_steps + 1
    for (m, _), out in results:
        method = METHODS[m]
        for plant in PLANTS:
            steps[method][plant] += [r["steps"] for r in out[plant]]
        curves[method] += [_pad(r["diagonal_error"], length) for r in out["real"]]
        if method in train:
            train[method].append(out["train_lengths"])
    return WMRResult(config, steps, {m: np.stack(c) for m, c in curves.items()}, train)


def plot(result: WMRResult, out_dir: Path) -> list[Path]:
    """Fig 10: the two diagonal corners' errors over time on the real plant, one panel per learner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(2, 3, figsize=(12, 6.6), sharey=True, sharex=True)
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
        ax.set(title=f"{method}: converged {s.n_finite}/{s.n}, median {s.format()}", xlim=(0, 250))
        ax.title.set_fontsize(9)
    for ax in grid[1]:
        ax.set_xlabel("time step (control period)")
    for ax in grid[:, 0]:
        ax.set_ylabel("corner error (px), real plant")
    axes[0].legend(fontsize=8)
    fig.suptitle(
        "Feature errors of two diagonal corners on WMRServoReal-v0 (median and IQR over the test runs)", fontsize=10
    )
    fig.tight_layout()
    path = out_dir / "wmr_feature_error.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [path]


def markdown(result: WMRResult, command: str) -> str:
    c = result.config
    n = c.seeds * c.tests_per_seed
    lines = [
        "## WMR visual servoing, sim to real (Table 3, Fig 10)",
        "",
        f"Made by `{command}`: {c.seeds} trainings of {c.train_episodes} episodes per learner in WMRServo-v0, "
        f"each tested {c.tests_per_seed} times per plant from shared seeded start poses ({n} runs per cell). "
        "Convergence time: control periods until the mean corner error is under 5 px; median [95% bootstrap "
        "CI over the runs]; 'never' counts runs that lost a corner or hit 400 periods.",
        "",
        '| method | WMRServo-v0 (sim) | converged | WMRServoReal-v0 ("real") | converged | paper (real robot) |',
        "|---|---|---|---|---|---|",
    ]
    for method in METHODS:
        sim = summarize(result.steps[method]["nominal"], seed=c.base_seed)
        real = summarize(result.steps[method]["real"], seed=c.base_seed)
        cells = [
            sim.format(),
            f"{sim.n_finite}/{sim.n}",
            real.format(),
            f"{real.n_finite}/{real.n}",
            PAPER.get(method, "-"),
        ]
        lines.append(f"| {method} | " + " | ".join(str(x) for x in cells) + " |")
    lines += [
        "",
        "Paired comparisons on the same start poses (median of the per-run differences in periods, 95% CI):",
        "",
    ]
    for plant in PLANTS:
        for other in METHODS[1:]:
            lines.append(f"- {plant}: AE-MADM vs {other}: {_paired(result, plant, 'AE-MADM', other)}")
    lines += ["", "![feature errors](figures/wmr_feature_error.png)", ""]
    return "\n".join(lines)


def _paired(result: WMRResult, plant: str, a: str, b: str) -> str:
    """Median of ``a - b`` over the runs both converged in, with its CI, and what it says."""
    x, y = np.array(result.steps[a][plant]), np.array(result.steps[b][plant])
    both = np.isfinite(x) & np.isfinite(y)
    if both.sum() < 2:
        return "too few runs converged in both to compare"
    s = summarize(x[both] - y[both], seed=result.config.base_seed)
    verdict = "faster" if s.high < 0 else "slower" if s.low > 0 else "no difference shown"
    return f"{s.median:+.1f} [{s.low:+.1f}, {s.high:+.1f}] over {s.n} runs: {verdict}"


def reproduce(
    out_dir: str | Path, *, quick: bool = False, seeds: int | None = None, workers: int | None = None
) -> list[Path]:
    """Run the experiment and write ``wmr.json``, ``wmr.md`` and the PNG to ``out_dir``."""
    return reproduce_with("wmr", WMRConfig, run, markdown, plot, out_dir, quick=quick, seeds=seeds, workers=workers)
