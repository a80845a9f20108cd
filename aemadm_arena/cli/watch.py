"""``aemadm-arena watch``: play one tank-arena round and show it, or record it as a GIF."""

from __future__ import annotations

import argparse

from aemadm_arena.cli._args import add_arena_arguments, non_negative_int, output_file, positive_int
from aemadm_arena.tournament.entrants import parse_spec


def add_parser(sub: argparse._SubParsersAction) -> None:
    watch = sub.add_parser("watch", help="play one tank-arena round between entrants and show or record it")
    watch.add_argument("--blue", default="tracker", help="entrant spec for every blue robot (default: tracker)")
    watch.add_argument("--red", default="rammer", help="entrant spec for every red robot (default: rammer)")
    add_arena_arguments(watch, obs_type="vector", action_type="full")
    watch.add_argument("--seed", type=non_negative_int, default=0)
    watch.add_argument("--out", default=None, help="write an animated GIF here instead of opening a window")
    watch.add_argument("--every", type=positive_int, default=2, help="keep every Nth frame in the GIF (default: 2)")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from aemadm_arena.envs import tank_arena_v0

    if args.out is not None:
        output_file(args.out, "--out", (".gif",))
    blue, red = parse_spec(args.blue), parse_spec(args.red)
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
        a: (blue if a.startswith("blue") else red).build(env.observation_space(a), env.action_space(a), seed=args.seed)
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
    return 0
