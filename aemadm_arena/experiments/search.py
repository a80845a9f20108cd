"""A documented hyperparameter search for the deep baselines (issue 18, item 3).

    python -m aemadm_arena.experiments.search ALGORITHM [--steps 50000] [--seeds 2] [--eval-rounds 10]
        [--workers N] [--out docs/results/search] [--quick]

Each trial is one point of :data:`GRIDS` ``[ALGORITHM]`` laid over the reviewed values of
:mod:`aemadm_arena.training.hyperparameters`, trained exactly as ``reproduce baselines`` trains that
algorithm in 1 v 1 (TankDuel-v0 against ``tracker``, vector observation; paper actions for PPO and DQN,
full masked ones for MaskablePPO; rounds of at most 1000 steps), for ``--steps`` env steps and ``--seeds``
training seeds. Its frozen policy is scored against ``tracker`` (the score ratio per robot over
``--eval-rounds`` rounds; 0.5 is an even fight) at 5 points of training, so every trial has a
sample-efficiency curve. Points are ranked by the median over seeds of the last score ratio.

This is a screening search: two seeds a point tell which settings are worth a longer, many-seed run, not
that one point is better than another (no test is made or claimed from it). Finished trials are kept
beside the output folder until the search is done, so the same command after a stop resumes (as
``reproduce`` does). Writes ``OUT/ALGORITHM/search.json`` (schema ``aemadm-arena/search/1``) and
``search.md``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import shutil
import sys
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from aemadm_arena.errors import ArenaError, ArgumentValueError
from aemadm_arena.experiments import _jobcache
from aemadm_arena.experiments._common import job_seed, run_jobs
from aemadm_arena.experiments.baselines import DEEP, BaselinesConfig, _train_deep
from aemadm_arena.outputs import check_output_folder, write_folder
from aemadm_arena.training.hyperparameters import HYPERPARAMETERS

__all__ = ["GRIDS", "SCHEMA", "SearchConfig", "Trial", "grid_points", "main", "markdown", "run"]

SCHEMA = "aemadm-arena/search/1"
LABELS = {algorithm: label for label, (algorithm, _, _) in DEEP.items()}
_PPO_GRID = {"learning_rate": (3e-4, 1e-3), "n_steps": (512, 2048), "ent_coef": (0.0, 0.01)}
GRIDS: dict[str, dict[str, tuple[Any, ...]]] = {
    "ppo": _PPO_GRID,
    "maskable-ppo": _PPO_GRID,
    "dqn": {"learning_rate": (1e-4, 5e-4), "exploration_fraction": (0.1, 0.3), "target_update_interval": (1000, 5000)},
}


def grid_points(algorithm: str) -> list[dict[str, Any]]:
    """Every combination of ``GRIDS[algorithm]``, in a fixed order."""
    grid = GRIDS[algorithm]
    return [dict(zip(grid, values, strict=True)) for values in itertools.product(*grid.values())]


@dataclass(frozen=True)
class SearchConfig:
    algorithm: str
    steps: int = 50_000
    seeds: int = 2
    eval_rounds: int = 10
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False

    def __post_init__(self) -> None:
        if self.algorithm not in GRIDS:
            raise ArgumentValueError(f"algorithm must be one of {sorted(GRIDS)}; got {self.algorithm!r}")
        for name in ("steps", "seeds", "eval_rounds"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ArgumentValueError(f"{name} must be an int >= 1; got {value!r}")

    def baselines(self) -> BaselinesConfig:
        """The baselines' 1 v 1 training and scoring at this budget."""
        return BaselinesConfig(seeds=self.seeds, steps=self.steps, eval_rounds=self.eval_rounds, arenas=("1 v 1",))


@dataclass(frozen=True)
class Trial:
    """One grid point (its index in :func:`grid_points`) trained with one seed."""

    point: int
    seed: int


def _run_trial(trial: Trial, config: SearchConfig) -> dict[str, Any]:
    baselines = config.baselines()
    params = tuple(sorted(grid_points(config.algorithm)[trial.point].items()))
    seed = job_seed(config.base_seed, (3, trial.point, trial.seed))
    out = _train_deep(LABELS[config.algorithm], baselines.arena("1 v 1"), baselines, seed, params)
    return {"curve": out["curve"], "wall_s": out["wall_s"]}


def run(config: SearchConfig) -> dict[str, Any]:
    """Every trial; the result as the JSON that :func:`markdown` lays out."""
    points = grid_points(config.algorithm)
    jobs = [Trial(p, s) for p in range(len(points)) for s in range(config.seeds)]
    start = time.perf_counter()
    done = dict(run_jobs(partial(_run_trial, config=config), jobs, workers=config.workers, desc="trials"))
    rows = []
    for index, point in enumerate(points):
        runs = [done[Trial(index, s)] for s in range(config.seeds)]
        curves = np.array([[ratio for _, ratio in r["curve"]] for r in runs])
        rows.append(
            {
                "point": point,
                "hyperparameters": {**HYPERPARAMETERS[config.algorithm], **point},
                "steps": [steps for steps, _ in runs[0]["curve"]],
                "score_ratio_per_seed": curves.tolist(),
                "median_curve": np.median(curves, axis=0).tolist(),
                "final_median": float(np.median(curves[:, -1])),
                "train_wall_s": [r["wall_s"] for r in runs],
            }
        )
    order = sorted(range(len(rows)), key=lambda i: (-rows[i]["final_median"], i))
    return {
        "schema": SCHEMA,
        "config": {k: v for k, v in vars(config).items() if k != "workers"},
        "grid": {k: list(v) for k, v in GRIDS[config.algorithm].items()},
        "reviewed": dict(HYPERPARAMETERS[config.algorithm]),
        "trials": rows,
        "ranking": order,
        "wall_s": time.perf_counter() - start,
    }


def markdown(result: dict[str, Any], command: str) -> str:
    c = result["config"]
    label = LABELS[c["algorithm"]]
    checkpoints = " / ".join(f"{s:,}" for s in result["trials"][0]["steps"])
    lines = [
        *(["**Smoke run** (`--quick`): too short to choose anything from.", ""] if c["quick"] else []),
        f"## Hyperparameter search: {label}",
        "",
        f"Made by `{command}`: {len(result['trials'])} grid points x {c['seeds']} training seed(s), each trained "
        f"{c['steps']:,} env steps in TankDuel 1 v 1 against `tracker` as `reproduce baselines` trains {label}; "
        f"the frozen policy's score ratio per robot against `tracker` over {c['eval_rounds']} round(s) at 5 points "
        "of training (0.5 is an even fight). Ranked by the median over seeds of the last one. A screening "
        "search: no point is claimed better than another from it.",
        "",
        f"| rank | {' | '.join(result['grid'])} | score ratio at {checkpoints} (median) | last, per seed |",
        "|---|" + "---|" * (len(result["grid"]) + 2),
    ]
    reviewed = result["reviewed"]
    for rank, index in enumerate(result["ranking"], start=1):
        row = result["trials"][index]
        values = [f"**{v:g}**" if reviewed.get(k) == v else f"{v:g}" for k, v in row["point"].items()]
        curve = " / ".join(f"{x:.3f}" for x in row["median_curve"])
        last = ", ".join(f"{seed[-1]:.3f}" for seed in row["score_ratio_per_seed"])
        lines.append(f"| {rank} | " + " | ".join(values) + f" | {curve} | {last} |")
    best = result["trials"][result["ranking"][0]]
    beats = "above" if best["final_median"] > 0.5 else "not above"
    lines += [
        "",
        f"Bold: the reviewed file's value. The best point's median last score ratio is {best['final_median']:.3f}, "
        f"{beats} an even fight with `tracker`. Wall clock: {result['wall_s'] / 60:.0f} min.",
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m aemadm_arena.experiments.search", description=__doc__.splitlines()[0]
    )
    parser.add_argument("algorithm", choices=sorted(GRIDS))
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--eval-rounds", type=int, default=10)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", default="search")
    parser.add_argument("--quick", action="store_true", help="600 steps, 1 seed, 1 round: a smoke run that says so")
    args = parser.parse_args(argv)
    sizes = {"steps": 600, "seeds": 1, "eval_rounds": 1} if args.quick else {
        "steps": args.steps, "seeds": args.seeds, "eval_rounds": args.eval_rounds}  # fmt: skip
    try:
        config = SearchConfig(args.algorithm, workers=args.workers, quick=args.quick, **sizes)
        out = check_output_folder(Path(args.out) / args.algorithm)
    except ArenaError as error:
        parser.exit(2, f"usage error: {error}\n")
    with _jobcache.resuming(out, "search", config) as cache:  # a stopped search resumes where it was
        result = run(config)
    command = "python -m aemadm_arena.experiments.search " + " ".join(sys.argv[1:] if argv is None else argv)
    report = markdown(result, command)

    def fill(folder: Path) -> None:
        (folder / "search.json").write_text(json.dumps(result, indent=2) + "\n")
        (folder / "search.md").write_text(report)

    write_folder(out, fill)
    shutil.rmtree(cache, ignore_errors=True)
    print(report)


if __name__ == "__main__":
    main()
