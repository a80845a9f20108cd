"""``aemadm-arena train``: train one learner (tabular in the arena by rounds, deep by env steps) and save it."""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from aemadm_arena.arena_spec import ArenaOptions
from aemadm_arena.cli._args import (
    ARENA_FLAGS,
    UsageError,
    add_arena_arguments,
    arena_options,
    entrants_for,
    non_negative_int,
    output_file,
    positive_int,
)

DEEP = ("ppo", "dqn", "maskable-ppo")
MARL = ("ippo", "mappo")
#: the arena flags' defaults, ArenaOptions' own (a tabular training fills in those not given)
ARENA_DEFAULTS = {name: ArenaOptions().kwargs()[name] for name in ARENA_FLAGS}
TABULAR_ONLY = {"rounds": 500, "subtasks": False, "workers": 1, **ARENA_DEFAULTS}
DEEP_ONLY = {"env": None, "steps": None, "num_envs": None}
MARL_ONLY = {"teammate": None, "reward": None, "pool_self_share": None, "pool_keep": None, "snapshot_every": None,
             "pool_bots": None, "pool_learners": None}  # fmt: skip


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser(
        "train",
        help="train a learner (tabular in the tank arena, ppo/dqn/maskable-ppo, or the multi-agent ippo/mappo on "
        "the batched tank_arena-v1) and save its checkpoint",
    )
    t.add_argument(
        "agent",
        help="an entrant spec: name, name:key=value..., or a checkpoint to train further; ppo, dqn and "
        "maskable-ppo (the [sb3] extra) take SB3 hyperparameters and net_arch=64x64, as do ippo and mappo "
        "(parameter-shared PPO for every blue robot; mappo with a centralised critic); an agent's parameters: "
        "aemadm-arena list --agent NAME",
    )
    t.add_argument(
        "--opponent",
        default=None,
        help="entrant spec for every red robot (default: tracker); ippo/mappo train against a pool instead (--pool-*)",
    )
    t.add_argument(
        "--env",
        default=None,
        help="deep agents: a Gymnasium id with key=value kwargs "
        "(default: aemadm_arena/TankDuel-v0:obs_type=vector; aemadm_arena/tank_arena-v0 is self-play)",
    )
    t.add_argument(
        "--steps", type=positive_int, default=None, help="deep agents: env steps of training (default: 20000)"
    )
    t.add_argument(
        "--num-envs",
        type=positive_int,
        default=None,
        help="deep agents: arenas trained on at once (default: 1); TankDuel steps them batched, other ids "
        "through SB3's DummyVecEnv",
    )
    add_arena_arguments(t)
    t.set_defaults(**dict.fromkeys(ARENA_DEFAULTS))  # None: not given (checked per kind)
    t.add_argument("--rounds", type=positive_int, default=None, help="tabular: rounds of training (default: 500)")
    t.add_argument("--seed", type=non_negative_int, default=0, help="seed of the training (default: 0)")
    t.add_argument(
        "--subtasks", action="store_true", default=None, help="madm/ae-madm: pre-train sub-task tables first (Alg. 1)"
    )
    t.add_argument("--workers", type=positive_int, default=None, help="processes for the sub-task pre-training")
    t.add_argument("--out", required=True, help="the checkpoint to write (.npz)")
    m = t.add_argument_group("ippo and mappo (steps count every learning robot's step; --num-envs is arenas)")
    m.add_argument(
        "--teammate", default=None, help="self (default: every blue robot learns) or an entrant spec for blue_1..."
    )
    m.add_argument(
        "--pool-self-share", type=_share, default=None, help="share of the arenas against past selves (default 0.5)"
    )
    m.add_argument(
        "--reward",
        choices=("own", "relative"),
        default=None,
        help="own: each robot's score gain (default); relative: minus the red robots' mean gain (zero-sum)",
    )
    m.add_argument("--pool-keep", type=positive_int, default=None, help="past selves kept (default: 5)")
    m.add_argument("--snapshot-every", type=positive_int, default=None, help="steps between snapshots (50000)")
    m.add_argument(
        "--pool-bots", type=_names, default=None, help="scripted bots, comma-separated (tracker,walls,spinner,rammer)"
    )
    m.add_argument(
        "--pool-learners",
        type=_names,
        default=None,
        help="frozen learners, comma-separated (reference:ae-madm,reference:epsilon-greedy; '' for none)",
    )


def _share(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number in [0, 1]; got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be a number in [0, 1]; got {text!r}")
    return value


def _names(text: str) -> tuple[str, ...]:
    return tuple(name.strip() for name in text.split(",") if name.strip())


def _given(args: argparse.Namespace, names: Mapping[str, object]) -> list[str]:
    return ["--" + k.replace("_", "-") for k in names if getattr(args, k) is not None]


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from aemadm_arena.tournament import ArenaConfig, parse_spec
    from aemadm_arena.training import train_agent

    out = output_file(args.out, "--out", (".npz",))
    kind = args.agent.split(":")[0]
    if kind in MARL:
        return _run_marl(args, out)
    wrong = _given(args, MARL_ONLY)
    if wrong:
        raise UsageError(f"{wrong[0]} is for ippo and mappo; {args.agent!r} trains against --opponent")
    args.opponent = args.opponent or "tracker"
    if kind in DEEP:
        return _run_deep(args, out)
    wrong = _given(args, DEEP_ONLY)
    if wrong:
        raise UsageError(f"{wrong[0]} is for ppo, dqn and maskable-ppo; {args.agent!r} trains by --rounds in the arena")
    for key, default in TABULAR_ONLY.items():
        if getattr(args, key) is None:
            setattr(args, key, default)
    if args.team_sizes[0] != 1:
        raise UsageError(f"--team-sizes must be 1,k for train (one learner on blue); got {args.team_sizes}")
    entrant = entrants_for("AGENT", parse_spec, args.agent)
    opponent = entrants_for("--opponent", parse_spec, args.opponent)
    if entrant.checkpoint is None and not entrant.external:
        import aemadm_arena.agents as agents

        kind = agents.describe(entrant.agent)["kind"]
        if kind != "learner":
            learners = [n for n in agents.names() if _is_learner(n)]
            raise UsageError(f"AGENT {args.agent!r} is a {kind}: it does not learn (learners: {', '.join(learners)})")
    if not entrant.learn:
        raise UsageError(f"{args.agent!r} is frozen (learn=false): nothing to train")
    arena = ArenaConfig(**arena_options(args))
    rows: list[Any] = []
    with tqdm(total=args.rounds, desc="train", unit="round", disable=None) as bar:
        agent, pretrained = train_agent(
            entrant,
            opponent,
            arena,
            rounds=args.rounds,
            seed=args.seed,
            subtasks=args.subtasks,
            workers=args.workers,
            progress=bar.update,
            rows=rows,
        )
    if pretrained is not None:
        for name in pretrained.tables:
            state = "converged" if pretrained.converged[name] else "NOT converged"
            change = pretrained.change[name]
            print(
                f"sub-task {name}: {pretrained.episodes[name]} episodes, {state} (last block's largest change: "
                f"{change:.1%} of the table's largest value)"
            )
    print(_summary(args.agent, args.opponent, rows, agent))
    agent.save(out)
    print(out)
    return 0


def _summary(learner: str, opponent: str, rows: list[Any], agent: Any) -> str:
    """What the training did: the learner's score ratio per robot early and late, the states it visited."""
    import numpy as np

    from aemadm_arena.tournament.match import round_shares

    shares = round_shares(rows)
    tenth = max(1, len(shares) // 10)
    first, last = float(np.mean(shares[:tenth])), float(np.mean(shares[-tenth:]))
    text = (
        f"trained {learner} for {len(shares)} rounds against {opponent}: score ratio per robot {first:.3f} in the "
        f"first {tenth} round(s), {last:.3f} in the last {tenth} (0.5 is an even fight)"
    )
    q = getattr(agent, "q", None)
    if isinstance(q, np.ndarray) and q.ndim == 2:
        text += f"; {int(np.any(q != 0, axis=1).sum())} of {q.shape[0]} states have learned values"
    return text


def _run_deep(args: argparse.Namespace, out: Path) -> int:
    from aemadm_arena.tournament.entrants import parse_spec, split_spec
    from aemadm_arena.training.deep import DeepTrainConfig, train_deep

    wrong = [flag for flag in _given(args, TABULAR_ONLY) if flag != "--team-sizes"]
    if wrong:
        raise UsageError(f"{wrong[0]} is for tabular agents; give a deep agent's env kwargs in --env (ID:key=value)")
    if (
        args.team_sizes is not None
        and args.team_sizes[0] != 1
        and not (args.env or "").startswith("aemadm_arena/tank_arena-v0")
    ):
        raise UsageError(f"--team-sizes must be 1,k for TankDuel (one learner on blue); got {args.team_sizes}")
    algorithm, params = split_spec(args.agent, f"AGENT {args.agent!r}")
    entrants_for("--opponent", parse_spec, args.opponent)
    config = DeepTrainConfig(
        algorithm=algorithm,
        env=args.env or DeepTrainConfig.env,
        opponent=args.opponent,
        team_sizes=args.team_sizes,
        steps=args.steps or DeepTrainConfig.steps,
        seed=args.seed,
        params=tuple(sorted(params.items())),
        num_envs=args.num_envs or 1,
    )
    trained = train_deep(config)
    for note in trained.notes:
        print(f"note: {note}")
    for steps, mean in trained.evaluations:
        print(f"evaluation at {steps} steps: mean return {mean:.2f}")
    trained.agent.save(out)
    steps = trained.steps or config.steps
    rate = steps / trained.wall_s if trained.wall_s > 0 else float("inf")
    print(f"trained {config.algorithm} for {steps} steps on {config.num_envs} env(s) in {trained.wall_s:.1f} s "
          f"({rate:,.0f} steps/s)")  # fmt: skip
    print(out)
    return 0


def _run_marl(args: argparse.Namespace, out: Path) -> int:
    from aemadm_arena.tournament.entrants import split_spec
    from aemadm_arena.training.marl import MarlTrainConfig, PoolConfig, train_marl

    wrong = [flag for flag in _given(args, {**TABULAR_ONLY, "env": None, "opponent": None}) if flag != "--team-sizes"]
    if wrong:
        raise UsageError(f"{wrong[0]} is not for ippo/mappo: they train on tank_arena-v1 against a pool (--pool-*)")
    algorithm, params = split_spec(args.agent, f"AGENT {args.agent!r}")
    defaults = PoolConfig()
    pool = PoolConfig(
        self_share=defaults.self_share if args.pool_self_share is None else args.pool_self_share,
        keep=args.pool_keep or defaults.keep,
        snapshot_every=args.snapshot_every or defaults.snapshot_every,
        bots=defaults.bots if args.pool_bots is None else args.pool_bots,
        learners=defaults.learners if args.pool_learners is None else args.pool_learners,
    )
    for name in pool.others() + (() if args.teammate in (None, "self") else (args.teammate,)):
        _check_member(name)
    config = MarlTrainConfig(
        algorithm,
        team_sizes=args.team_sizes or (2, 2),
        teammate=args.teammate or "self",
        steps=args.steps or MarlTrainConfig.steps,
        num_envs=args.num_envs or MarlTrainConfig.num_envs,
        seed=args.seed,
        pool=pool,
        params=tuple(sorted(params.items())),
        reward=args.reward or "own",
    )
    trained = train_marl(config)
    rate = trained.steps / trained.wall_s if trained.wall_s > 0 else float("inf")
    print(f"trained {algorithm} for {trained.steps} steps on {config.num_envs} arenas against "
          f"{', '.join(trained.members)} in {trained.wall_s:.1f} s ({rate:,.0f} steps/s)")  # fmt: skip
    if trained.tracker_ratio is not None:
        print(f"score ratio per robot against tracker, 1 v 1, {config.eval_rounds} rounds: {trained.tracker_ratio:.3f}")
    trained.agent.save(out)
    print(out)
    return 0


def _check_member(name: str) -> None:
    from aemadm_arena.tournament.entrants import resolve_spec

    try:
        resolve_spec(name)
    except ValueError as error:
        raise UsageError(f"pool member {name!r}: {error}") from None


def _is_learner(name: str) -> bool:
    import aemadm_arena.agents as agents

    try:
        return bool(agents.describe(name)["kind"] == "learner")
    except (ValueError, ImportError):
        return False
