"""The multi-agent baselines alone, on 10 training seeds: where IPPO and MAPPO stand against ``tracker``.

``reproduce baselines --marl ippo,mappo`` trains them beside the whole table (hours); this runs their part of
it only, with the same jobs, seeds and report section (:mod:`aemadm_arena.experiments.baselines`):

    python studies/marl_baselines.py [--seeds 10] [--steps 1000000] [--team-sizes 2,2] [--algorithms ippo,mappo]
                                     [--checkpoints 5] [--eval-rounds 10] [--workers 2] [--out docs/results/marl]
    python studies/marl_baselines.py --report docs/results/marl   # the report and figure again, no training

Writes ``marl.json`` (every seed's curve and wall-clock, and the rows), ``marl.md`` (the report's section),
``figures/baselines_marl.png`` and each seed's final actor, ``policies/ALGORITHM-seedN.npz`` (a ``ppo``
checkpoint of tank_arena-v1 that ``aemadm-arena evaluate --suite arena-v1`` plays).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from functools import partial
from pathlib import Path

from aemadm_arena.experiments import baselines
from aemadm_arena.jobs import run_jobs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--team-sizes", default="2,2", help="where they train, blue,red (default 2,2)")
    parser.add_argument("--algorithms", default="ippo,mappo", help="comma-separated, of ippo, mappo")
    parser.add_argument("--checkpoints", type=int, default=5, help="points scored against tracker (default 5)")
    parser.add_argument("--eval-rounds", type=int, default=10, help="rounds at each point (default 10)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default="docs/results/marl")
    parser.add_argument("--report", default=None, help="a folder this script wrote: its report and figure again")
    args = parser.parse_args(argv)
    if args.report is not None:
        folder = Path(args.report)
        data = json.loads((folder / "marl.json").read_text())
        seeds = len(next(iter(data["marl"].values())))
        sizes = tuple(data.get("team_sizes", (2, 2)))
        config = _config(seeds, data["steps"], data["workers"], sizes, tuple(data["marl"]),
                         data.get("checkpoints", 5), data.get("eval_rounds", 10))  # fmt: skip
        return _write(folder, config, data["marl"], data["command"], data["wall_s"])
    labels = {algorithm: label for label, algorithm in baselines.MARL.items()}
    chosen = [a.strip().lower() for a in args.algorithms.split(",") if a.strip()]
    if not chosen or any(a not in labels for a in chosen):
        parser.error(f"--algorithms: of {', '.join(labels)}; got {args.algorithms!r}")
    sizes = tuple(int(n) for n in args.team_sizes.split(","))
    config = _config(args.seeds, args.steps, args.workers, sizes, tuple(labels[a] for a in chosen),
                     args.checkpoints, args.eval_rounds)  # fmt: skip
    jobs = [baselines.MarlTraining(label, s) for label in config.marl for s in range(config.seeds)]
    start = time.perf_counter()
    marl: dict[str, list[dict[str, object]]] = {label: [] for label in config.marl}
    policies = Path(args.out) / "policies"
    policies.mkdir(parents=True, exist_ok=True)
    for job, out in run_jobs(partial(baselines._train_marl, config=config), jobs, workers=config.workers,
                             desc="train multi-agent"):  # fmt: skip
        marl[job.label].append({"seed": job.seed, "curve": out["curve"], "wall_s": out["wall_s"]})
        (policies / f"{baselines.MARL[job.label]}-seed{job.seed}.npz").write_bytes(out["policy"])
    command = "python studies/marl_baselines.py " + " ".join(sys.argv[1:] if argv is None else argv)
    return _write(Path(args.out), config, marl, command.strip(), time.perf_counter() - start)


def _config(seeds: int, steps: int, workers: int, sizes: tuple[int, ...], labels: tuple[str, ...], checkpoints: int,
            eval_rounds: int) -> baselines.BaselinesConfig:  # fmt: skip
    return baselines.BaselinesConfig(seeds=seeds, marl=labels, marl_steps=steps, workers=workers, marl_team_sizes=sizes,
                                     checkpoints=checkpoints, eval_rounds=eval_rounds)  # fmt: skip


def _write(folder: Path, config: baselines.BaselinesConfig, marl: dict[str, list[dict[str, object]]], command: str,
           wall: float) -> int:  # fmt: skip
    result = baselines.BaselinesResult(config, {}, {}, marl)
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    data = {"command": command, "wall_s": wall, "steps": config.marl_steps, "workers": config.workers, "marl": marl,
            "rows": result.marl_rows()}  # fmt: skip
    if config.marl_team_sizes != (2, 2):  # the committed 2 v 2 report's JSON stays as it was
        data["team_sizes"] = list(config.marl_team_sizes)
    if (config.checkpoints, config.eval_rounds) != (5, 10):
        data |= {"checkpoints": config.checkpoints, "eval_rounds": config.eval_rounds}
    (folder / "marl.json").write_text(json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")
    workers = f"{config.workers} worker" + ("" if config.workers == 1 else "s")
    text = [f"Made by `{command}` in {wall / 60:.0f} min on this machine ({workers}).", ""]
    (folder / "marl.md").write_text("\n".join([*text, *baselines._marl_lines(result)]) + "\n")
    baselines._plot_marl(result, folder / "figures")
    print((folder / "marl.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
