"""Single-agent deep baselines on ``TankDuel-v1`` (the aimable gun), 10 training seeds on 64 batched arenas.

Each training seed trains one algorithm against ``tracker`` in ``TankDuel-v1`` (vector observations, full
actions: 5 moves x 9 gun turns x 4 fire powers, masked shots held) on 64 batched arenas, with the
multi-agent baselines' batched PPO settings (:data:`~aemadm_arena.training.hyperparameters.MARL_HYPERPARAMETERS`:
rollouts of 128 steps an arena, minibatches of 1,024, 4 epochs) in place of the one-env table's (512 steps,
minibatches of 64, 10 epochs: at 64 arenas that is 5,120 gradient steps a rollout); DQN with
:data:`~aemadm_arena.training.hyperparameters.BATCHED_DQN_HYPERPARAMETERS` (4 gradient steps of 256 samples a
vector step, a replay buffer of 500,000, SB3's target update interval and exploration schedule). At each checkpoint the
greedy policy so far plays ``--eval-rounds`` rounds against ``tracker`` (one per batched arena); the curves,
where each stops improving and the Holm-tested verdict against an even fight use the report code of
``reproduce baselines`` (:mod:`aemadm_arena.experiments.baselines`). The seeds are jobs of the package's
local pool, or Ray tasks with ``--backend ray`` (the same results).

    python studies/v1_deep_baselines.py [--algorithms ppo,maskable-ppo,dqn] [--seeds 10] [--steps 3000000]
                                        [--workers 2] [--backend local|ray] [--out docs/results/v1-deep]
    python studies/v1_deep_baselines.py --report docs/results/v1-deep   # the report and figure again, no training

Writes ``v1_deep.json`` (every seed's curve and wall-clock, and the rows), ``v1_deep.md``,
``figures/v1_deep.png`` and each seed's final policy, ``policies/ALGORITHM-seedN.npz`` (a checkpoint that
``aemadm-arena evaluate --suite arena-v1`` plays).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from aemadm_arena.experiments import baselines
from aemadm_arena.jobs import BACKENDS, backend, run_jobs

LABELS = {"ppo": "PPO", "maskable-ppo": "MaskablePPO", "dqn": "DQN"}
MAX_CYCLES = 1000  # as the multi-agent baselines' training and evaluation
ENV = baselines.v1_env(MAX_CYCLES)
BASE_SEED = 2020


@dataclass(frozen=True)
class Job:
    algorithm: str
    seed: int


def train(job: Job, steps: int, checkpoints: int, eval_rounds: int, num_envs: int) -> dict[str, Any]:
    return baselines.train_v1(job.algorithm, job.seed, base_seed=BASE_SEED, steps=steps, checkpoints=checkpoints,
                              eval_rounds=eval_rounds, num_envs=num_envs, max_cycles=MAX_CYCLES)  # fmt: skip


def _workers(n: int) -> str:
    return f"{n} worker" + ("" if n == 1 else "s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algorithms", default="ppo", help=f"comma-separated, of {', '.join(LABELS)} (default ppo)")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--steps", type=int, default=3_000_000)
    parser.add_argument("--checkpoints", type=int, default=10)
    parser.add_argument("--eval-rounds", type=int, default=64)
    parser.add_argument("--num-envs", type=int, default=64)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--backend", default="local", choices=BACKENDS, help="local processes or Ray")
    parser.add_argument("--out", default="docs/results/v1-deep")
    parser.add_argument("--report", default=None, help="a folder this script wrote: its report and figure again")
    args = parser.parse_args(argv)
    if args.report is not None:
        folder = Path(args.report)
        data = json.loads((folder / "v1_deep.json").read_text())
        return _write(folder, data["runs"], data)
    algorithms = [a for a in args.algorithms.split(",") if a]
    unknown = [a for a in algorithms if a not in LABELS]
    if unknown or not algorithms:
        parser.error(f"--algorithms: {', '.join(unknown) or 'none given'}; known: {', '.join(LABELS)}")
    jobs = [Job(a, s) for a in algorithms for s in range(args.seeds)]
    work = partial(train, steps=args.steps, checkpoints=args.checkpoints, eval_rounds=args.eval_rounds,
                   num_envs=args.num_envs)  # fmt: skip
    start = time.perf_counter()
    runs: dict[str, list[dict[str, Any]]] = {LABELS[a]: [] for a in algorithms}
    with backend(args.backend, workers=args.workers):
        done = run_jobs(work, jobs, workers=args.workers, desc="train v1")
    policies = Path(args.out) / "policies"
    policies.mkdir(parents=True, exist_ok=True)
    for job, out in done:
        runs[LABELS[job.algorithm]].append({"seed": job.seed, "curve": out["curve"], "wall_s": out["wall_s"]})
        (policies / f"{job.algorithm}-seed{job.seed}.npz").write_bytes(out["policy"])
    for label in runs:
        runs[label].sort(key=lambda run: run["seed"])
    command = "python studies/v1_deep_baselines.py " + " ".join(sys.argv[1:] if argv is None else argv)
    settings = {"command": command.strip(), "wall_s": time.perf_counter() - start, "steps": args.steps,
                "seeds": args.seeds, "workers": args.workers, "num_envs": args.num_envs,
                "eval_rounds": args.eval_rounds, "env": ENV}  # fmt: skip
    return _write(Path(args.out), runs, settings)


def _write(folder: Path, runs: dict[str, list[dict[str, Any]]], settings: dict[str, Any]) -> int:
    rows = baselines.tracker_rows(runs)
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    data = {**{k: v for k, v in settings.items() if k not in ("runs", "rows")}, "runs": runs, "rows": rows}
    (folder / "v1_deep.json").write_text(json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")
    baselines.plot_against_tracker(
        rows, folder / "figures" / "v1_deep.png", xlabel=f"env steps of training ({settings['num_envs']} arenas)",
        title=f"TankDuel-v1 against tracker: median, 95% CI over {settings['seeds']} seeds",
    )  # fmt: skip
    (folder / "v1_deep.md").write_text("\n".join(_lines(rows, data)) + "\n")
    print((folder / "v1_deep.md").read_text())
    return 0


def _lines(rows: list[dict[str, Any]], data: dict[str, Any]) -> list[str]:
    lines = [
        "## Single-agent deep baselines on TankDuel-v1",
        "",
        f"Made by `{data['command']}` in {data['wall_s'] / 60:.0f} min on this machine ({_workers(data['workers'])}). "
        f"Each of {data['seeds']} training seeds trained {data['steps']:,} env steps against `tracker` in "
        f"`{data['env']}` on {data['num_envs']} batched arenas with {_settings(data['runs'])}; its greedy policy "
        f"scored against `tracker` over {data['eval_rounds']} rounds at each checkpoint. Median over training "
        "seeds [95% CI]; range: the seeds' lowest and highest last score; against tracker: Wilcoxon signed-rank "
        "of the last scores against 0.5 (an even fight), Holm over these baselines.",
        "",
        *baselines.against_tracker_lines(rows),
    ]
    return [*lines, "", "![sample efficiency](figures/v1_deep.png)", ""]


def _settings(runs: dict[str, Any]) -> str:
    if LABELS["dqn"] in runs:
        return "the batched settings (PPO's `MARL_HYPERPARAMETERS`, DQN's `BATCHED_DQN_HYPERPARAMETERS`)"
    return "the batched PPO settings"


if __name__ == "__main__":
    raise SystemExit(main())
