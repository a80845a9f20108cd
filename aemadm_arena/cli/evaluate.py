"""``aemadm-arena evaluate``: score one entrant on a fixed scenario suite (``arena-v0``), as rliable recommends."""

from __future__ import annotations

import argparse
from pathlib import Path

from aemadm_arena.cli._args import add_keep_other_files, non_negative_int, positive_int

DEFAULT_OUT = "results/evaluation"


def add_parser(sub: argparse._SubParsersAction) -> None:
    e = sub.add_parser(
        "evaluate",
        help="score an entrant on the fixed scenario suite arena-v0 (per scenario, IQM, optimality gap)",
    )
    e.add_argument(
        "spec",
        metavar="SPEC",
        help="an entrant spec: name, name:key=value..., a checkpoint (.npz, :learn=false to freeze it), or an "
        "import path package.module:Name",
    )
    e.add_argument("--suite", default="arena-v0", help="the scenario suite (default: arena-v0; aemadm-arena list)")
    e.add_argument("--scenarios", default=None, help="comma-separated scenario names of the suite (default: all)")
    e.add_argument("--seed", type=non_negative_int, default=0, help="seed of the evaluation (default: 0)")
    e.add_argument("--quick", action="store_true", help="a smoke run: 2 runs of 2 short rounds per scenario")
    e.add_argument("--workers", type=positive_int, default=None, help="worker processes (default: all cores)")
    e.add_argument(
        "--against",
        default=None,
        help="an earlier evaluation.json or reference table, or 'reference' (the shipped table): adds the "
        "probability of improvement over each agent in it",
    )
    e.add_argument(
        "--out",
        default=DEFAULT_OUT,
        help=f"folder for evaluation.json, .md, .png and index.html (default: {DEFAULT_OUT})",
    )
    add_keep_other_files(e)


def run(args: argparse.Namespace) -> int:
    import json

    from aemadm_arena.cli._args import entrants_for
    from aemadm_arena.evaluation import evaluate
    from aemadm_arena.evaluation.report import markdown, plot
    from aemadm_arena.outputs import check_output_folder, write_folder
    from aemadm_arena.report import evaluation_page
    from aemadm_arena.tournament.entrants import parse_spec

    out = check_output_folder(args.out)
    entrant = entrants_for("SPEC", parse_spec, args.spec)
    scenarios = [s.strip() for s in args.scenarios.split(",")] if args.scenarios is not None else None
    result = evaluate(
        entrant,
        args.suite,
        seed=args.seed,
        quick=args.quick,
        scenarios=scenarios,
        workers=args.workers,
        against=args.against,
    )
    data = result.to_json()
    report = markdown(data)

    def fill(staged: Path) -> None:
        (staged / "evaluation.json").write_text(json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")
        (staged / "evaluation.md").write_text(report + "\n")
        plot(data, staged / "evaluation.png")
        evaluation_page(data, staged)

    write_folder(out, fill)
    print(report)
    print("written:")
    for name in ("evaluation.json", "evaluation.md", "evaluation.png", "index.html"):
        print(f"  {out / name}")
    return 0
