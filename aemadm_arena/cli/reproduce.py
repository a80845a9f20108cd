"""``aemadm-arena reproduce``: one command per figure of the paper."""

from __future__ import annotations

import argparse

from aemadm_arena.cli._args import UsageError, add_keep_other_files, positive_int
from aemadm_arena.experiments import EXPERIMENTS


def add_parser(sub: argparse._SubParsersAction) -> None:
    rep = sub.add_parser("reproduce", help="reproduce a figure of the paper")
    rep.add_argument("experiment", choices=[*EXPERIMENTS, "all"], help="the figure(s) to reproduce, or all of them")
    rep.add_argument("--quick", action="store_true", help="a smoke run: few seeds, short budgets")
    rep.add_argument(
        "--seeds",
        type=positive_int,
        default=None,
        help="seeds (trainings) per method; default: migration 30, wmr 20, confrontation 10, transfer 10, "
        "baselines 10 (--quick: 3, 2, 2, 2, 1); baselines needs the [sb3] extra",
    )
    rep.add_argument("--out", default="results", help="folder for JSON, markdown and PNGs (default: results)")
    add_keep_other_files(rep)
    rep.add_argument("--workers", type=positive_int, default=None, help="worker processes (default: all cores)")
    rep.add_argument(
        "--num-envs",
        type=positive_int,
        default=None,
        help="baselines: arenas each deep baseline trains on at once, batched (default: 1, as the committed table)",
    )


def run(args: argparse.Namespace) -> int:
    from aemadm_arena.outputs import check_output_folder

    names = list(EXPERIMENTS) if args.experiment == "all" else [args.experiment]
    for name in names:  # every output folder is checked before any work
        check_output_folder(f"{args.out}/{name}" if args.out else "")
    if "baselines" in names:
        import importlib.util

        missing = [m for m in ("stable_baselines3", "sb3_contrib", "torch") if importlib.util.find_spec(m) is None]
        if missing:
            raise UsageError(f"reproduce baselines trains SB3 policies: install the [sb3] extra (missing {missing[0]})")
    if args.num_envs is not None and names != ["baselines"]:
        raise UsageError("--num-envs is for reproduce baselines (the deep baselines' training)")
    for name in names:
        more = {"num_envs": args.num_envs} if args.num_envs is not None else {}
        paths = EXPERIMENTS[name](
            f"{args.out}/{name}", quick=args.quick, seeds=args.seeds, workers=args.workers, **more
        )
        report = next((p for p in paths if p.suffix == ".md"), None)
        if report is not None:
            print(report.read_text())
        print("written:")
        for path in paths:
            print(f"  {path}")
    return 0
