"""The ``aemadm-arena`` command (also ``python -m aemadm_arena``)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import gymnasium as gym

import aemadm_arena
import aemadm_arena.agents as agents
from aemadm_arena.envs import ENV_IDS, PETTINGZOO_IDS
from aemadm_arena.experiments import EXPERIMENTS

__all__ = ["main"]


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {value}")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="aemadm-arena", description=__doc__)
    parser.add_argument("--version", action="version", version=f"aemadm-arena {aemadm_arena.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list environments, agents and experiments")
    rep = sub.add_parser("reproduce", help="reproduce a figure of the paper")
    rep.add_argument("experiment", choices=[*EXPERIMENTS, "all"])
    rep.add_argument("--quick", action="store_true", help="a small run that finishes in well under a minute")
    rep.add_argument("--seeds", type=_positive_int, default=None, help="seeds per method (default: 30, quick: 5)")
    rep.add_argument("--out", default="results", help="folder for JSON, markdown and PNGs (default: results)")
    rep.add_argument("--workers", type=_positive_int, default=None, help="worker processes (default: all cores)")
    watch = sub.add_parser("watch", help="play one tank-arena round between registry agents and show or record it")
    watch.add_argument("--blue", default="tracker", help="agent name for every blue robot (default: tracker)")
    watch.add_argument("--red", default="rammer", help="agent name for every red robot (default: rammer)")
    watch.add_argument("--team-sizes", type=_team_sizes, default=(1, 1), help="blue,red (default: 1,1)")
    watch.add_argument("--formation", default="line")
    watch.add_argument("--obs-type", default="vector", choices=["paper", "vector"])
    watch.add_argument("--action-type", default="full", choices=["paper", "full"])
    watch.add_argument("--max-cycles", type=_positive_int, default=2000)
    watch.add_argument("--seed", type=int, default=0)
    watch.add_argument("--out", default=None, help="write an animated GIF here instead of opening a window")
    watch.add_argument("--every", type=_positive_int, default=2, help="keep every Nth frame in the GIF (default: 2)")
    return parser


def _team_sizes(text: str) -> tuple[int, int]:
    parts = text.split(",")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise argparse.ArgumentTypeError(f"expected two integers 'blue,red' such as 1,4; got {text!r}")
    return int(parts[0]), int(parts[1])


def _list() -> None:
    print("environments:")
    for env_id in ENV_IDS:
        print(f"  {env_id}  (gymnasium: {gym.spec(env_id).entry_point})")
    for env_id in PETTINGZOO_IDS:
        print(f"  {env_id}  (pettingzoo: parallel and aec)")
    print("agents:")
    for name in agents.names():
        print(f"  {name}")
    print("experiments:")
    for name in EXPERIMENTS:
        print(f"  {name}")


def _watch(args: argparse.Namespace) -> None:
    from tqdm import tqdm

    from aemadm_arena.envs import tank_arena_v0

    if args.out is not None and not args.out.lower().endswith(".gif"):
        raise SystemExit(f"aemadm-arena watch: --out must name a .gif file; got {args.out!r}")
    env = tank_arena_v0.parallel_env(
        team_sizes=args.team_sizes,
        formation=args.formation,
        obs_type=args.obs_type,
        action_type=args.action_type,
        max_cycles=args.max_cycles,
        render_mode="rgb_array" if args.out else "human",
    )
    observations, _ = env.reset(seed=args.seed)
    policies = {
        a: agents.make(
            args.blue if a.startswith("blue") else args.red,
            env.observation_space(a),
            env.action_space(a),
            seed=args.seed,
        )
        for a in env.possible_agents
    }
    frames = [env.render()] if args.out else []
    with tqdm(total=args.max_cycles, desc="watch", unit="step", leave=False, disable=None) as bar:
        while env.agents:
            observations, *_ = env.step({a: policies[a].act(observations[a]) for a in env.agents})
            if args.out and env.cycles % args.every == 0:
                frames.append(env.render())
            bar.update()
    assert env.world is not None
    scores = ", ".join(f"{a} {r.stats.total:.1f}" for a, r in zip(env.possible_agents, env.world.robots, strict=True))
    print(f"round over after {env.cycles} steps: {scores}")
    if args.out:
        from PIL import Image

        images = [Image.fromarray(frame) for frame in frames if frame is not None]
        duration = round(1000 * args.every / env.metadata["render_fps"])
        images[0].save(args.out, save_all=True, append_images=images[1:], duration=duration, loop=0)
        print(args.out)
    env.close()


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "list":
        _list()
    elif args.command == "reproduce":
        names = list(EXPERIMENTS) if args.experiment == "all" else [args.experiment]
        for name in names:
            paths = EXPERIMENTS[name](f"{args.out}/{name}", quick=args.quick, seeds=args.seeds, workers=args.workers)
            report = next((p for p in paths if p.suffix == ".md"), None)
            if report is not None:
                print(report.read_text())
            print("written:")
            for path in paths:
                print(f"  {path}")
    elif args.command == "watch":
        _watch(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
