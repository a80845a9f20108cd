"""Issue 12's speed goals, as same-run ratios. Prints one JSON object and writes a profile summary.

    python benchmarks/bench_speed.py [--seconds 2] [--repeat 3] [--out FILE] [--profile FILE]

1. Agent decisions: ``act`` + ``learn`` per second of every registered agent on the tank arena's paper
   space (320 states, 4 actions; learners get 3 sub-task rewards in ``info``), beside ``epsilon-greedy``.
   Goals: ``madm`` (the MADMAgent) at least half epsilon-greedy's rate (issue 12), ``ae-madm`` at least 0.6x
   (issue 18).
2. The arena: agent-steps per second of ``tank_arena_v0`` (paper observations and actions) for 1v1, 1v2
   and 1v4, beside PettingZoo's ``pistonball_v6``, both stepped with actions drawn beforehand. Goals:
   1v1 at least 30x pistonball, 1v4 at least 25x.
3. A full match: rounds per second of AE-MADM against epsilon-decreasing, both learning (the tournament's
   ``fight``), beside the same match with random actions (the arena alone).

Every rate is the best of ``--repeat`` blocks of about ``--seconds`` (the least disturbed one); the goals
compare rates measured in the same run, so they hold whatever the machine's speed. ``--profile`` writes
the top functions of a cProfile of the match, for whoever works on speed next.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from _common import emit, machine
from gymnasium import spaces
from pettingzoo.butterfly import pistonball_v6

import aemadm_arena.agents as agents
from aemadm_arena.agents.deep import ALGORITHMS
from aemadm_arena.envs import tank_arena_v0
from aemadm_arena.tournament.entrants import Entrant, parse_spec
from aemadm_arena.tournament.match import ArenaConfig, fight

SUBTASKS = ("attack", "evade", "avoid_collision")
ROBOT = "epsilon-decreasing:epsilon=0.95:decay=0.999:min_epsilon=0.01"


def best_rate(block: Callable[[], int], seconds: float, repeat: int) -> float:
    """Items per second: the best of ``repeat`` runs of ``block`` (which returns how many it did),
    each repeated until about ``seconds`` have passed."""
    rates = []
    for _ in range(repeat):
        done, start = 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds:
            done += block()
        rates.append(done / elapsed)
    return max(rates)


def decision_block(name: str, n: int = 2000) -> Callable[[], int]:
    """``n`` act + learn steps on random paper states with random sub-task rewards."""
    rng = np.random.default_rng(0)
    agent = agents.make(name, spaces.Discrete(320), spaces.Discrete(4), seed=0)
    states = rng.integers(0, 320, n + 1).tolist()
    rewards = rng.choice([0.0, 0.0, 3.0, -3.0, -2.0], size=(n, 3)).tolist()
    infos = [{"reward_components": dict(zip(SUBTASKS, r, strict=True))} for r in rewards]
    rewards_total = [sum(r) for r in rewards]
    agent.learn(states[0], agent.act(states[0]), 0.0, states[1], False, infos[0])  # compiles what compiles

    def block() -> int:
        for i in range(n):
            s = states[i]
            action = agent.act(s)
            agent.learn(s, action, rewards_total[i], states[i + 1], False, infos[i])
        return n

    return block


def interleaved_rates(blocks: dict[str, Callable[[], int]], seconds: float, repeat: int) -> dict[str, float]:
    """Each block's best of ``repeat`` runs, the runs interleaved (a, b, c, a, b, c, ...), so a slow spell
    of the machine falls on all of them alike."""
    rates: dict[str, float] = dict.fromkeys(blocks, 0.0)
    for _ in range(repeat):
        for name, block in blocks.items():
            rates[name] = max(rates[name], best_rate(block, seconds, 1))
    return rates


def bench_decisions(seconds: float, repeat: int) -> dict[str, Any]:
    """Every registered agent's act + learn rate, measured interleaved, beside epsilon-greedy's."""
    blocks = {name: decision_block(name) for name in agents.names() if name not in ALGORITHMS}
    rates = interleaved_rates(blocks, seconds, repeat)
    anchor = rates["epsilon-greedy"]
    return {
        "act_learn_per_s": rates,
        "ratio_to_epsilon_greedy": {name: rate / anchor for name, rate in rates.items()},
    }


def env_block(env: Any, seed: int, steps: int = 500) -> Callable[[], int]:
    """``steps`` env steps with actions drawn beforehand; returns agent-steps (resets count as work)."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    agent_names = list(env.possible_agents)
    space = env.action_space(agent_names[0])
    if isinstance(space, spaces.Discrete):
        pool = rng.integers(0, int(space.n), size=(steps, len(agent_names))).tolist()
    else:
        pool = rng.uniform(space.low, space.high, size=(steps, len(agent_names), *space.shape)).astype(space.dtype)

    def block() -> int:
        agent_steps = 0
        for t in range(steps):
            row = pool[t]
            live = env.agents
            env.step({a: row[k] for k, a in enumerate(agent_names) if a in live})
            agent_steps += len(live)
            if not env.agents:
                env.reset()
        return agent_steps

    return block


def bench_arena(seconds: float, repeat: int) -> dict[str, Any]:
    """Each env's best of ``repeat`` blocks, interleaved with pistonball's (:func:`interleaved_rates`)."""
    blocks = {"pistonball": env_block(pistonball_v6.parallel_env(), 0, steps=100)}
    for sizes in ((1, 1), (1, 2), (1, 4)):
        env = tank_arena_v0.parallel_env(team_sizes=sizes, formation="wedge" if sizes[1] > 1 else "line")
        blocks[f"{sizes[0]}v{sizes[1]}"] = env_block(env, 0)
    rates = interleaved_rates(blocks, seconds, repeat)
    piston = rates.pop("pistonball")
    arena = rates
    return {
        "pistonball_v6_agent_steps_per_s": piston,
        "tank_arena_paper_agent_steps_per_s": arena,
        "ratio_to_pistonball": {k: v / piston for k, v in arena.items()},
    }


def match_block(blue: Entrant, red: Entrant, rounds: int = 3, *, count_steps: bool = False) -> Callable[[], int]:
    """One fresh match of ``rounds`` rounds a call (a new arena seed each time); counts its rounds, or with
    ``count_steps`` its env steps."""
    seeds = iter(range(10**9))

    def block() -> int:
        rows, _ = fight(blue, red, ArenaConfig(), rounds=rounds, env_seed=next(seeds), robot_seeds=[1, 2])
        return sum(r.length for r in rows if r.robot == "blue_0") if count_steps else rounds

    return block


def bench_match(seconds: float, repeat: int) -> dict[str, Any]:
    ae_madm, robot = parse_spec("ae-madm:h_c=0.025"), parse_spec(ROBOT)
    random_bot = Entrant("random", "epsilon-greedy", (("epsilon", 1.0),), None, False)
    learning = best_rate(match_block(ae_madm, robot), seconds, repeat)
    random_actions = best_rate(match_block(random_bot, random_bot), seconds, repeat)
    return {
        "ae_madm_vs_epsilon_decreasing_rounds_per_s": learning,
        "random_actions_rounds_per_s": random_actions,
        "ratio_to_random_actions": learning / random_actions,
        "note": "a round's length depends on the play: random robots rarely kill each other, so their rounds "
        "run longer; compare env steps per second (below) for the per-step cost",
        "env_steps_per_s": {
            "ae_madm_vs_epsilon_decreasing": best_rate(
                match_block(ae_madm, robot, 2, count_steps=True), seconds, repeat
            ),
            "random_actions": best_rate(match_block(random_bot, random_bot, 2, count_steps=True), seconds, repeat),
        },
    }


def profile_match(path: str, top: int = 25) -> None:
    blue, red = parse_spec("ae-madm:h_c=0.025"), parse_spec(ROBOT)
    fight(blue, red, ArenaConfig(), rounds=1, env_seed=0, robot_seeds=[1, 2])  # warm: compile, caches
    profiler = cProfile.Profile()
    profiler.enable()
    fight(blue, red, ArenaConfig(), rounds=20, env_seed=1, robot_seeds=[1, 2])
    profiler.disable()
    text = io.StringIO()
    print("# cProfile of 20 rounds of AE-MADM against epsilon-decreasing (1 v 1), both learning", file=text)
    print("# python benchmarks/bench_speed.py --profile " + path, file=text)
    pstats.Stats(profiler, stream=text).strip_dirs().sort_stats("tottime").print_stats(top)
    with open(path, "w") as fh:
        fh.write(text.getvalue())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default=None)
    parser.add_argument("--profile", default=None)
    args = parser.parse_args()
    decisions = bench_decisions(args.seconds, args.repeat)
    arena = bench_arena(args.seconds, args.repeat)
    match = bench_match(args.seconds, args.repeat)
    ratio = arena["ratio_to_pistonball"]
    out = {
        "benchmark": "speed",
        "machine": machine(),
        "seconds_per_measure": args.seconds,
        "repeat": args.repeat,
        "decisions": decisions,
        "arena": arena,
        "match": match,
        "goals": {
            "madm_at_least_half_epsilon_greedy": decisions["ratio_to_epsilon_greedy"]["madm"] >= 0.5,
            "ae_madm_at_least_0.6x_epsilon_greedy": decisions["ratio_to_epsilon_greedy"]["ae-madm"] >= 0.6,
            "arena_1v1_at_least_30x_pistonball": ratio["1v1"] >= 30,
            "arena_1v4_at_least_25x_pistonball": ratio["1v4"] >= 25,
        },
    }
    emit(out, args.out)
    if args.profile:
        profile_match(args.profile)


if __name__ == "__main__":
    main()
