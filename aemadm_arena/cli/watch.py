"""``aemadm-arena watch``: play one tank-arena round and show it, or record it as a GIF."""

from __future__ import annotations

import argparse

import aemadm_arena.agents as agents
from aemadm_arena.arena_spec import N_FULL_ACTIONS
from aemadm_arena.cli._args import (
    UsageError,
    add_arena_arguments,
    entrants_for,
    non_negative_int,
    output_file,
    positive_int,
)
from aemadm_arena.tournament.entrants import Entrant, checkpoint_spaces, parse_spec


def add_parser(sub: argparse._SubParsersAction) -> None:
    watch = sub.add_parser("watch", help="play one tank-arena round between entrants and show or record it")
    watch.add_argument("--blue", default="tracker", help="entrant spec for every blue robot (default: tracker)")
    watch.add_argument("--red", default="rammer", help="entrant spec for every red robot (default: rammer)")
    add_arena_arguments(watch, obs_type=None, action_type=None)  # default: what the entrants need
    watch.add_argument("--seed", type=non_negative_int, default=0, help="seed of the round and the robots (default: 0)")
    watch.add_argument("--out", default=None, help="write an animated GIF here instead of opening a window")
    watch.add_argument("--every", type=positive_int, default=2, help="keep every Nth frame in the GIF (default: 2)")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from aemadm_arena.envs import tank_arena_v0

    if args.out is not None:
        output_file(args.out, "--out", (".gif",))
    blue, red = entrants_for("--blue", parse_spec, args.blue), entrants_for("--red", parse_spec, args.red)
    args.obs_type, args.action_type = _arena_types(args, blue, red)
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
    if args.out and env.cycles % args.every != 0:
        frames.append(env.render())  # the last frame shows the final scores printed below
    robots = list(zip(env.possible_agents, env.world.robots, strict=True))
    scores = ", ".join(f"{a} {r.stats.total:.1f}" for a, r in robots)
    alive = [a for a, r in robots if r.alive]
    teams = sorted({a.split("_")[0] for a in alive})
    if env.world.over and len(teams) == 1:
        result = f"{teams[0]} wins with {', '.join(alive)} alive"
    else:
        result = f"no winner: cut off after {env.cycles} steps with {', '.join(alive) or 'nobody'} alive"
    print(f"round over after {env.cycles} steps: {result}; scores: {scores}")
    if args.out:
        from PIL import Image

        images = [Image.fromarray(frame) for frame in frames if frame is not None]
        duration = round(1000 * args.every / env.metadata["render_fps"])
        images[0].save(args.out, save_all=True, append_images=images[1:], duration=duration, loop=0)
        print(args.out)
    env.close()
    return 0


def _needs(entrant: Entrant) -> tuple[str | None, str | None]:
    """The (obs_type, action_type) an entrant can play with; None where any will do."""
    from gymnasium import spaces

    if entrant.checkpoint is not None:
        obs, act = checkpoint_spaces(entrant)
        inner = obs["observation"] if isinstance(obs, spaces.Dict) else obs
        obs_type = "paper" if isinstance(inner, spaces.Discrete) else "vector"
        return obs_type, "full" if int(act.n) == N_FULL_ACTIONS else "paper"
    if agents.describe(entrant.agent)["kind"] == "learner":
        return "paper", "paper"  # tabular: Discrete states
    return None, None


def _arena_types(args: argparse.Namespace, blue: Entrant, red: Entrant) -> tuple[str, str]:
    """--obs-type / --action-type as given, else what both entrants can play with (vector/full for bots)."""
    chosen = []
    for flag, given, index, fallback in (
        ("--obs-type", args.obs_type, 0, "vector"),
        ("--action-type", args.action_type, 1, "full"),
    ):
        needs = {side: _needs(e)[index] for side, e in (("--blue", blue), ("--red", red))}
        wanted = {v for v in needs.values() if v is not None}
        if given is not None:
            clash = [side for side, v in needs.items() if v is not None and v != given]
            if clash:
                raise UsageError(f"{clash[0]} needs {flag} {needs[clash[0]]}; got {flag} {given}")
            chosen.append(given)
        elif len(wanted) > 1:
            raise UsageError(f"--blue needs {flag} {needs['--blue']} but --red needs {needs['--red']}")
        else:
            chosen.append(wanted.pop() if wanted else fallback)
    return chosen[0], chosen[1]
