"""``aemadm-arena reproduce``: one command per figure of the paper."""

from __future__ import annotations

import argparse

from aemadm_arena.cli._args import UsageError, add_backend, add_keep_other_files, check_backend, positive_int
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
    add_backend(rep, "the jobs (trainings, matches)")
    rep.add_argument(
        "--num-envs",
        type=positive_int,
        default=None,
        help="baselines: arenas each deep baseline trains on at once, batched (default: 1, as the committed table)",
    )
    rep.add_argument(
        "--marl",
        type=_marl,
        default=None,
        help="baselines: also train the multi-agent baselines on the batched tank_arena-v1, comma-separated: "
        "ippo,mappo (default: none, as the committed table)",
    )
    rep.add_argument(
        "--marl-steps",
        type=positive_int,
        default=None,
        help="baselines: steps of each multi-agent training, every learning robot's (default: 2000000)",
    )
    rep.add_argument(
        "--v1",
        type=_v1,
        default=None,
        help="baselines: also train single-agent deep baselines on TankDuel-v1 (the aimable gun), 64 batched "
        "arenas, comma-separated: ppo,maskable-ppo,dqn (default: none, as the committed table)",
    )
    rep.add_argument(
        "--v1-steps",
        type=positive_int,
        default=None,
        help="baselines: env steps of each TankDuel-v1 training (default: 3000000)",
    )


def _chosen(text: str, labels: dict[str, str]) -> tuple[str, ...]:
    """The labels of the comma-separated names of ``text`` (``labels``: name -> label), each at most once."""
    chosen = [name.strip().lower() for name in text.split(",") if name.strip()]
    unknown = [name for name in chosen if name not in labels]
    if unknown or not chosen or len(set(chosen)) != len(chosen):
        raise argparse.ArgumentTypeError(f"must be distinct names of {', '.join(labels)}; got {text!r}")
    return tuple(labels[name] for name in chosen)


def _marl(text: str) -> tuple[str, ...]:
    from aemadm_arena.experiments.baselines import MARL

    return _chosen(text, {label.lower(): label for label in MARL})


def _v1(text: str) -> tuple[str, ...]:
    from aemadm_arena.experiments.baselines import V1_DEEP

    return _chosen(text, {algorithm: label for label, algorithm in V1_DEEP.items()})


def run(args: argparse.Namespace) -> int:
    from aemadm_arena.jobs import backend
    from aemadm_arena.outputs import check_output_folder

    check_backend(args)
    names = list(EXPERIMENTS) if args.experiment == "all" else [args.experiment]
    for name in names:  # every output folder is checked before any work
        check_output_folder(f"{args.out}/{name}" if args.out else "")
    if "baselines" in names:
        import importlib.util

        missing = [m for m in ("stable_baselines3", "sb3_contrib", "torch") if importlib.util.find_spec(m) is None]
        if missing:
            raise UsageError(f"reproduce baselines trains SB3 policies: install the [sb3] extra (missing {missing[0]})")
    flags = (("--num-envs", args.num_envs), ("--marl", args.marl), ("--marl-steps", args.marl_steps),
             ("--v1", args.v1), ("--v1-steps", args.v1_steps))  # fmt: skip
    for flag, value in flags:
        if value is not None and names != ["baselines"]:
            raise UsageError(f"{flag} is for reproduce baselines (its deep and multi-agent baselines' training)")
    if args.marl_steps is not None and args.marl is None:
        raise UsageError("--marl-steps needs --marl (the multi-agent baselines to train)")
    if args.v1_steps is not None and args.v1 is None:
        raise UsageError("--v1-steps needs --v1 (the TankDuel-v1 baselines to train)")
    with backend(args.backend, workers=args.workers, address=args.address):
        for name in names:
            _reproduce(name, args)
    return 0


def _reproduce(name: str, args: argparse.Namespace) -> None:
    more: dict[str, object] = {"num_envs": args.num_envs} if args.num_envs is not None else {}
    if args.marl is not None:
        more |= {"marl": args.marl, "marl_steps": args.marl_steps}
    if args.v1 is not None:
        more |= {"v1": args.v1, "v1_steps": args.v1_steps}
    paths = EXPERIMENTS[name](f"{args.out}/{name}", quick=args.quick, seeds=args.seeds, workers=args.workers, **more)
    report = next((p for p in paths if p.suffix == ".md"), None)
    if report is not None:
        print(report.read_text())
    print("written:")
    for path in paths:
        print(f"  {path}")
