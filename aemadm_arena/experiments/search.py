"""A documented hyperparameter search for the deep baselines (issue 18, item 3).

    python -m aemadm_arena.experiments.search ALGORITHM [--steps 50000] [--seeds 2] [--eval-rounds 10]
        [--workers N] [--out docs/results/search] [--quick] [--confirm SEARCH.json [--top 1]] [--with KEY=VALUE]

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

**Confirmation.** ``--confirm SEARCH.json`` reruns the reviewed point and the ``--top`` best other points
of that screen with ``--seeds`` fresh training seeds (not the screen's: the screen picked its winners on
those, so they would favour them) and tests them on the last score ratio: each candidate against the
reviewed values (Mann-Whitney U, independent trainings) and each point against an even fight (Wilcoxon
signed-rank against 0.5), Holm-adjusted together. A candidate is to be adopted only if it scores
significantly higher than the reviewed values. ``--top 0`` reruns the reviewed values alone: with a larger
``--steps``, a probe of whether their curve still rises past the screen's budget. Writes
``OUT/ALGORITHM-confirm/confirm.json`` (schema ``aemadm-arena/search-confirm/1``) and ``confirm.md``
(with ``--top 0``: ``OUT/ALGORITHM-budget/budget.json`` and ``budget.md``).

**A setting off the grid.** ``--with KEY=VALUE`` (repeatable) trains every trial with that SB3
hyperparameter on top, one the grid does not vary (``dqn --confirm ... --top 0 --with n_steps=3``: the
reviewed values with 3-step returns, on the same confirmation seeds as the plain probe, so the two pair by
seed). The setting is in the result's ``settings`` and its report's first line.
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
from typing import Any, NotRequired, TypedDict, cast

import numpy as np

from aemadm_arena.errors import ArenaError, ArgumentValueError
from aemadm_arena.experiments._common import job_seed
from aemadm_arena.experiments._stats import table as comparison_table
from aemadm_arena.experiments.baselines import DEEP, BaselinesConfig, _train_deep
from aemadm_arena.jobs import cache as jobcache
from aemadm_arena.jobs import run_jobs
from aemadm_arena.outputs import check_output_folder, write_folder
from aemadm_arena.statistics import Comparison, TestRecord, compare_to_even, compare_unpaired, holm
from aemadm_arena.tournament.entrants import split_spec
from aemadm_arena.training.hyperparameters import HYPERPARAMETERS

__all__ = [
    "CONFIRM_SCHEMA",
    "GRIDS",
    "SCHEMA",
    "SearchConfig",
    "Trial",
    "adopted",
    "confirm_markdown",
    "confirm_points",
    "grid_points",
    "main",
    "markdown",
    "reviewed_point",
    "run",
]

SCHEMA = "aemadm-arena/search/1"
CONFIRM_SCHEMA = "aemadm-arena/search-confirm/1"
LABELS = {algorithm: label for label, (algorithm, _, _) in DEEP.items()}
Grid = dict[str, tuple[float, ...]]  # hyperparameter name -> the values it takes
_PPO_GRID: Grid = {
    "learning_rate": (3e-4, 1e-3),
    "n_steps": (512, 2048),
    "ent_coef": (0.0, 0.01),
}
GRIDS: dict[str, Grid] = {
    "ppo": _PPO_GRID,
    "maskable-ppo": _PPO_GRID,
    "dqn": {"learning_rate": (1e-4, 5e-4), "exploration_fraction": (0.1, 0.3), "target_update_interval": (1000, 5000)},
}


Point = dict[str, float]  # a grid point: hyperparameter name -> value


class TrialRow(TypedDict):
    """A grid point's trials: its values, the hyperparameters trained with, every seed's curve."""

    index: int
    point: Point
    hyperparameters: dict[str, Any]
    steps: list[int]
    score_ratio_per_seed: list[list[float]]
    median_curve: list[float]
    final_median: float
    train_wall_s: list[float]


class TrialRun(TypedDict):
    curve: list[tuple[int, float]]
    wall_s: float


class SearchResult(TypedDict):
    """A screen's or a confirmation's JSON."""

    schema: str
    config: dict[str, Any]
    grid: dict[str, list[float]]
    reviewed: dict[str, Any]
    settings: dict[str, Any]
    trials: list[TrialRow]
    ranking: list[int]
    wall_s: float
    tests: NotRequired[list[TestRecord]]  # a confirmation's Comparisons


def grid_points(algorithm: str) -> list[Point]:
    """Every combination of ``GRIDS[algorithm]``, in a fixed order."""
    grid = GRIDS[algorithm]
    return [dict(zip(grid, values, strict=True)) for values in itertools.product(*grid.values())]


def reviewed_point(algorithm: str) -> int:
    """The index of the grid point that holds the reviewed file's values."""
    reviewed = HYPERPARAMETERS[algorithm]
    return next(i for i, p in enumerate(grid_points(algorithm)) if all(reviewed[k] == v for k, v in p.items()))


def confirm_points(screen: SearchResult, top: int) -> tuple[int, ...]:
    """The reviewed point, then the ``top`` best other points of a screen's ranking."""
    reviewed = reviewed_point(screen["config"]["algorithm"])
    return (reviewed, *[i for i in screen["ranking"] if i != reviewed][:top])


def point_name(point: Point) -> str:
    return ", ".join(f"{k}={v:g}" for k, v in point.items())


@dataclass(frozen=True)
class SearchConfig:
    algorithm: str
    steps: int = 50_000
    seeds: int = 2
    eval_rounds: int = 10
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False
    confirm: tuple[int, ...] = ()  # a confirmation of these grid points (reviewed first); empty: a screen
    extra: tuple[tuple[str, Any], ...] = ()  # SB3 hyperparameters off the grid, on top of every trial (--with)

    def __post_init__(self) -> None:
        if self.algorithm not in GRIDS:
            raise ArgumentValueError(f"algorithm must be one of {sorted(GRIDS)}; got {self.algorithm!r}")
        for name in ("steps", "seeds", "eval_rounds"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ArgumentValueError(f"{name} must be an int >= 1; got {value!r}")
        count = len(grid_points(self.algorithm))
        if any(not 0 <= p < count for p in self.confirm) or len(set(self.confirm)) != len(self.confirm):
            raise ArgumentValueError(f"confirm must be distinct grid points 0..{count - 1}; got {list(self.confirm)}")
        keys = [key for key, _ in self.extra]
        on_grid = sorted(set(keys) & set(GRIDS[self.algorithm]))
        if on_grid or len(set(keys)) != len(keys):
            raise ArgumentValueError(
                f"--with sets each hyperparameter once and none the grid varies ({', '.join(GRIDS[self.algorithm])}); "
                f"got {keys}"
            )
        if self.extra:
            from aemadm_arena.training.deep import _agent_and_hyperparameters

            _agent_and_hyperparameters(self.algorithm, dict(self.extra))  # an unknown name fails here, not in a worker

    def settings(self) -> dict[str, Any]:
        """What every trial trains with beyond its grid point: the baselines' settings, then ``--with``'s."""
        return {**dict(self.baselines().agent_params(LABELS[self.algorithm])), **dict(self.extra)}

    def baselines(self) -> BaselinesConfig:
        """The baselines' 1 v 1 training and scoring at this budget."""
        return BaselinesConfig(
            seeds=self.seeds, steps=self.steps, deep_steps=self.steps, eval_rounds=self.eval_rounds, arenas=("1 v 1",)
        )


@dataclass(frozen=True)
class Trial:
    """One grid point (its index in :func:`grid_points`) trained with one seed."""

    point: int
    seed: int
    confirm: bool = False  # a confirmation's trial: another seed stream than the screen's


def _run_trial(trial: Trial, config: SearchConfig) -> TrialRun:
    baselines = config.baselines()
    params = tuple(sorted({**grid_points(config.algorithm)[trial.point], **dict(config.extra)}.items()))
    seed = job_seed(config.base_seed, (4 if trial.confirm else 3, trial.point, trial.seed))
    out = _train_deep(LABELS[config.algorithm], baselines.arena("1 v 1"), baselines, seed, params)
    return {"curve": out["curve"], "wall_s": out["wall_s"]}


def run(config: SearchConfig) -> SearchResult:
    """Every trial; the result as the JSON that :func:`markdown` (or :func:`confirm_markdown`) lays out."""
    points = grid_points(config.algorithm)
    indices = list(config.confirm) or list(range(len(points)))
    jobs = [Trial(p, s, bool(config.confirm)) for p in indices for s in range(config.seeds)]
    settings = config.settings()
    start = time.perf_counter()
    done = dict(run_jobs(partial(_run_trial, config=config), jobs, workers=config.workers, desc="trials"))
    rows: list[TrialRow] = []
    for index in indices:
        point = points[index]
        runs = [done[Trial(index, s, bool(config.confirm))] for s in range(config.seeds)]
        curves = np.array([[ratio for _, ratio in r["curve"]] for r in runs])
        rows.append(
            {
                "index": index,
                "point": point,
                "hyperparameters": {**HYPERPARAMETERS[config.algorithm], **settings, **point},
                "steps": [steps for steps, _ in runs[0]["curve"]],
                "score_ratio_per_seed": curves.tolist(),
                "median_curve": np.median(curves, axis=0).tolist(),
                "final_median": float(np.median(curves[:, -1])),
                "train_wall_s": [r["wall_s"] for r in runs],
            }
        )
    order = sorted(range(len(rows)), key=lambda i: (-rows[i]["final_median"], i))
    result: SearchResult = {
        "schema": CONFIRM_SCHEMA if config.confirm else SCHEMA,
        "config": {k: _plain(v) for k, v in vars(config).items() if k != "workers"},
        "grid": {k: list(v) for k, v in GRIDS[config.algorithm].items()},
        "reviewed": dict(HYPERPARAMETERS[config.algorithm]),
        "settings": settings,  # the baselines' settings of this algorithm (BaselinesConfig.agent_params), --with's
        "trials": rows,
        "ranking": order,
        "wall_s": time.perf_counter() - start,
    }
    if config.confirm:
        result["tests"] = [c.to_dict() for c in _confirmation_tests(rows)]
    return result


def _plain(value: Any) -> Any:
    """A config value as JSON has it: tuples as lists."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value


def _confirmation_tests(rows: list[TrialRow]) -> list[Comparison]:
    """Each candidate against the reviewed point (rows[0]), each point against 0.5; Holm over them all."""
    finals = [np.array([seed[-1] for seed in row["score_ratio_per_seed"]]) for row in rows]
    names = [point_name(row["point"]) for row in rows]
    names[0] = f"reviewed ({names[0]})"
    tests = [
        compare_unpaired(finals[i], finals[0], censor_at=0.0, labels=(names[i], "reviewed"), seed=i)
        for i in range(1, len(rows))
    ]
    tests += [
        compare_to_even(x, label=name, seed=len(rows) + i)
        for i, (name, x) in enumerate(zip(names, finals, strict=True))
    ]
    return holm(tests)


def adopted(result: SearchResult) -> TrialRow | None:
    """The confirmed point to adopt: the highest-scoring candidate significantly above the reviewed values."""
    better = [
        row
        for row, test in zip(result["trials"][1:], result["tests"], strict=False)
        if Comparison(**test).better(higher_is_better=True)
    ]
    return max(better, key=lambda row: row["final_median"], default=None)


def _opening(result: SearchResult, too_short_to: str) -> tuple[dict[str, Any], str, str, list[str]]:
    """A report's config, learner label, checkpoint list and (in a smoke run) the line saying so."""
    c = result["config"]
    checkpoints = " / ".join(f"{s:,}" for s in result["trials"][0]["steps"])
    smoke = [f"**Smoke run** (`--quick`): too short to {too_short_to}.", ""] if c["quick"] else []
    return c, LABELS[c["algorithm"]], checkpoints, smoke


def markdown(result: SearchResult, command: str) -> str:
    """A screen's report: every grid point's curve, ranked by its median last score ratio."""
    c, label, checkpoints, smoke = _opening(result, "choose anything from")
    lines = [
        *smoke,
        f"## Hyperparameter search: {label}",
        "",
        f"Made by `{command}`: {len(result['trials'])} grid points x {c['seeds']} training seed(s), each trained "
        f"{c['steps']:,} env steps in TankDuel 1 v 1 against `tracker` as `reproduce baselines` trains {label}"
        f"{_with_settings(result)}; "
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


def _with_settings(result: SearchResult) -> str:
    """The baselines' settings the trials trained with (none in a result saved before there were any)."""
    settings = result.get("settings") or {}
    return f" (with {', '.join(f'{k}={v}' for k, v in settings.items())})" if settings else ""


def confirm_markdown(result: SearchResult, command: str) -> str:
    """A confirmation's report: every point's curve, the Holm-adjusted tests, and what to adopt."""
    c, label, checkpoints, smoke = _opening(result, "adopt anything from")
    lines = [
        *smoke,
        f"## {'Budget probe' if len(result['trials']) == 1 else 'Hyperparameter confirmation'}: {label}",
        "",
        f"Made by `{command}`: the reviewed values"
        + (f" and the screen's best {len(result['trials']) - 1} other point(s)" if len(result["trials"]) > 1 else "")
        + f", each trained with {c['seeds']} fresh training seeds (not the screen's) for {c['steps']:,} env "
        f"steps as `reproduce baselines` trains {label} in 1 v 1{_with_settings(result)}; the frozen policy's "
        f"score ratio per robot against `tracker` over {c['eval_rounds']} round(s) at 5 points (0.5 is an even "
        "fight). The tests are on the last score ratio of each training seed, Holm-adjusted together.",
        "",
        f"| point | score ratio at {checkpoints} (median) | last: median [min, max] | training s (median) |",
        "|---|---|---|---|",
    ]
    for index, row in enumerate(result["trials"]):
        name = point_name(row["point"]) + (" (reviewed)" if index == 0 else "")
        last = [seed[-1] for seed in row["score_ratio_per_seed"]]
        curve = " / ".join(f"{x:.3f}" for x in row["median_curve"])
        lines.append(
            f"| {name} | {curve} | {np.median(last):.3f} [{min(last):.3f}, {max(last):.3f}] | "
            f"{np.median(row['train_wall_s']):.0f} |"
        )
    tests = [Comparison(**t) for t in result["tests"]]
    lines += ["", *comparison_table(tests, unit="score ratio", quick=c["quick"], lower="lower", higher="higher",
                                    digits=3), ""]  # fmt: skip
    winner = adopted(result)
    if c["quick"]:
        lines.append("- A smoke run adopts nothing.")
    elif len(result["trials"]) == 1:
        lines.append("- The reviewed values alone (`--top 0`): no candidate to adopt.")
    elif winner is None:
        lines.append("- **Keep the reviewed values**: no candidate scores significantly higher than them.")
    else:
        lines.append(
            f"- **Adopt {point_name(winner['point'])}**: it scores significantly higher than the reviewed values."
        )
    return "\n".join(lines) + "\n"


def _read_screen(path: str, algorithm: str) -> SearchResult:
    """The screen ``--confirm`` names, or an ``ArgumentValueError`` saying why it cannot be confirmed."""
    try:
        screen = json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise ArgumentValueError(f"--confirm {path!r}: not a readable search.json ({error})") from None
    if not isinstance(screen, dict) or screen.get("schema") != SCHEMA:
        raise ArgumentValueError(f"--confirm {path!r}: not a screen of schema {SCHEMA}")
    if screen["config"]["algorithm"] != algorithm:
        raise ArgumentValueError(f"--confirm {path!r} screened {screen['config']['algorithm']}, not {algorithm}")
    if screen["grid"] != {k: list(v) for k, v in GRIDS[algorithm].items()}:
        raise ArgumentValueError(f"--confirm {path!r} screened another grid than GRIDS[{algorithm!r}]")
    return cast(SearchResult, screen)  # its schema, algorithm and grid checked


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
    parser.add_argument("--confirm", metavar="SEARCH.json", help="confirm this screen's best points with new seeds")
    parser.add_argument(
        "--top",
        type=int,
        default=1,
        help="with --confirm: how many of its best points (default 1; 0: the reviewed values alone)",
    )
    parser.add_argument(
        "--with",
        dest="extra",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="an SB3 hyperparameter the grid does not vary, on top of every trial (repeatable)",
    )
    args = parser.parse_args(argv)
    sizes = {"steps": 600, "seeds": 1, "eval_rounds": 1} if args.quick else {
        "steps": args.steps, "seeds": args.seeds, "eval_rounds": args.eval_rounds}  # fmt: skip
    stage = ("budget" if args.top == 0 else "confirm") if args.confirm else "search"
    try:
        if args.top < 0:
            raise ArgumentValueError(f"--top must be an int >= 0; got {args.top}")
        points = confirm_points(_read_screen(args.confirm, args.algorithm), args.top) if args.confirm else ()
        extra = tuple(item for text in args.extra for item in split_spec(f"--with:{text}", "--with")[1].items())
        config = SearchConfig(
            args.algorithm, workers=args.workers, quick=args.quick, confirm=points, extra=extra, **sizes
        )
        out = check_output_folder(
            Path(args.out) / (args.algorithm if stage == "search" else f"{args.algorithm}-{stage}")
        )
    except ArenaError as error:
        parser.exit(2, f"usage error: {error}\n")
    with jobcache.resuming(out, stage, config) as cache:  # a stopped search resumes where it was
        result = run(config)
    command = "python -m aemadm_arena.experiments.search " + " ".join(sys.argv[1:] if argv is None else argv)
    report = (confirm_markdown if args.confirm else markdown)(result, command)

    def fill(folder: Path) -> None:
        (folder / f"{stage}.json").write_text(json.dumps(result, indent=2) + "\n")
        (folder / f"{stage}.md").write_text(report)

    write_folder(out, fill)
    shutil.rmtree(cache, ignore_errors=True)
    print(report)


if __name__ == "__main__":
    main()
