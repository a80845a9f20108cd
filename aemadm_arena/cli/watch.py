"""``aemadm-arena watch``: play one tank-arena round and show it, or record it as a GIF or an mp4."""

from __future__ import annotations

import argparse
import importlib.util
from typing import TYPE_CHECKING, Any

from aemadm_arena.cli._args import (
    UsageError,
    add_arena_arguments,
    entrants_for,
    non_negative_int,
    output_file,
    positive_int,
)

if TYPE_CHECKING:
    from aemadm_arena.tournament.entrants import Entrant


def add_parser(sub: argparse._SubParsersAction) -> None:
    watch = sub.add_parser("watch", help="play one tank-arena round between entrants and show or record it")
    watch.add_argument("--blue", default="tracker", help="entrant spec for every blue robot (default: tracker)")
    watch.add_argument("--red", default="rammer", help="entrant spec for every red robot (default: rammer)")
    add_arena_arguments(watch, obs_type=None, action_type=None)  # default: what the entrants need
    watch.add_argument("--seed", type=non_negative_int, default=0, help="seed of the round and the robots (default: 0)")
    watch.add_argument(
        "--out",
        default=None,
        help="write an animated .gif, or an .mp4 (the [video] extra), instead of opening a window",
    )
    watch.add_argument("--every", type=positive_int, default=2, help="keep every Nth frame in the video (default: 2)")
    watch.add_argument(
        "--record", default=None, help="also write the round as a replay file (.json; aemadm-arena report shows it)"
    )


def _check_outputs(args: argparse.Namespace) -> None:
    """--out and --record can be written, and a window can open where there is no --out."""
    if args.out is not None:
        output_file(args.out, "--out", (".gif", ".mp4"))
        if args.out.lower().endswith(".mp4") and importlib.util.find_spec("imageio_ffmpeg") is None:
            raise UsageError(f"--out {args.out!r}: an mp4 needs imageio-ffmpeg: pip install 'aemadm-arena[video]'")
    if args.record is not None:
        output_file(args.record, "--record", (".json",))


def _outcome(env: Any) -> str:
    """The round's end in one line: who won with whom alive, and every robot's score."""
    result = env.round_result()
    scores = ", ".join(f"{r.robot} {r.total:.1f}" for r in result.robots)
    alive = [r.robot for r in result.robots if r.survived]
    if result.winner is not None:
        outcome = f"{result.winner} wins with {', '.join(alive)} alive"
    else:
        outcome = f"no winner: cut off after {env.cycles} steps with {', '.join(alive) or 'nobody'} alive"
    return f"round over after {env.cycles} steps: {outcome}; scores: {scores}"


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from aemadm_arena.envs import tank_arena_v0
    from aemadm_arena.envs.tank_arena.replay import Recorder, save_replay
    from aemadm_arena.tournament.entrants import parse_spec

    blue, red = entrants_for("--blue", parse_spec, args.blue), entrants_for("--red", parse_spec, args.red)
    _check_outputs(args)
    if args.out is None and not _has_display():
        raise UsageError(
            "watch opens a window and there is no display here (no DISPLAY or WAYLAND_DISPLAY, or "
            "SDL_VIDEODRIVER=dummy); write the match to a file instead: --out match.gif"
        )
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
    entrant_of = {a: blue if a.startswith("blue") else red for a in env.possible_agents}
    policies = {
        a: e.build(env.observation_space(a), env.action_space(a), seed=args.seed) for a, e in entrant_of.items()
    }
    frames = [env.render()] if args.out else []
    recorder = Recorder("watch") if args.record else None
    if recorder is not None:
        recorder.start(env, [e.label for e in entrant_of.values()])
    with tqdm(total=args.max_cycles, desc="watch", unit="step", leave=False, disable=None) as bar:
        while env.agents:
            observations, *_ = env.step({a: policies[a].act(observations[a]) for a in env.agents})
            if recorder is not None:
                recorder.step()
            if args.out and env.cycles % args.every == 0:
                frames.append(env.render())
            bar.update()
    if args.out and env.cycles % args.every != 0:
        frames.append(env.render())  # the last frame shows the final scores printed below
    print(_outcome(env))
    if recorder is not None:
        recorder.finish(0)
        print(save_replay(args.record, [recorder.replay()]))
    if args.out:
        _write_video(args.out, [f for f in frames if f is not None], env.metadata["render_fps"] / args.every)
        print(args.out)
    env.close()
    return 0


def _arena_types(args: argparse.Namespace, blue: Entrant, red: Entrant) -> tuple[Any, Any]:
    """--obs-type / --action-type as given (every entrant with its own needs must agree), else each side's
    needs; a side that needs none (a bot) plays with the arena's defaults, as in a tournament and in the
    evaluation, so a watched bot is the one that scores: one type, or a (blue, red) pair where they differ."""
    for flag, given, index in (("--obs-type", args.obs_type, 0), ("--action-type", args.action_type, 1)):
        needs = {side: e.needs()[index] for side, e in (("--blue", blue), ("--red", red))}
        clash = [side for side, v in needs.items() if given is not None and v is not None and v != given]
        if clash:
            raise UsageError(f"{clash[0]} needs {flag} {needs[clash[0]]}; got {flag} {given}")
    from aemadm_arena.arena_spec import DEFAULT_TYPES, side_types

    given = (args.obs_type or DEFAULT_TYPES[0], args.action_type or DEFAULT_TYPES[1])
    return side_types(given, blue.needs(), red.needs())


def _write_video(path: str, frames: list[Any], fps: float) -> None:
    """An animated GIF (Pillow) or an H.264 mp4 (imageio-ffmpeg, the ``[video]`` extra)."""
    if path.lower().endswith(".gif"):
        from PIL import Image

        images = [Image.fromarray(frame) for frame in frames]
        images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
        return
    import imageio_ffmpeg

    height, width = frames[0].shape[:2]
    writer = imageio_ffmpeg.write_frames(
        path,
        (width, height),
        fps=fps,
        codec="libx264",
        pix_fmt_out="yuv420p",
        macro_block_size=1,
        ffmpeg_log_level="error",
    )
    import numpy as np

    writer.send(None)
    for frame in frames:
        writer.send(np.ascontiguousarray(frame))
    writer.close()


def _has_display() -> bool:
    """Whether a window can open: a display server to talk to (macOS and Windows always have one)."""
    import os
    import sys

    if os.environ.get("SDL_VIDEODRIVER", "").lower() in ("dummy", "offscreen"):
        return False
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
