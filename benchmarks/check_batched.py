"""The batched arena against the pymunk env over many rounds: every team size, formation and type.

    python benchmarks/check_batched.py [--rounds 10000] [--seed 0] [--out docs/benchmarks/batched_check.json]

Each case draws a set of options (team sizes 1-8 a side, a formation, per-team observation and action
types, how masked actions, dead agents and masks are handled, friendly fire, ``action_ticks`` and
``max_cycles``), plays 4 arenas both ways with the same random allowed actions until each has ended a
round (:func:`aemadm_arena.envs.tank_arena.equivalence.compare`), and records any mismatch; a round
that parts at the one documented difference (a double ram) is counted apart and not as compared. The cases
cycle through every team size pair and formation first, so a sweep of at least 320 cases covers them all;
after that, team sizes are drawn with small teams more often (:data:`SIZE_WEIGHTS`).
The committed result is ``docs/benchmarks/batched_check.json``; CI runs a sample
(``tests/envs/tank_arena/test_batched.py``).
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from collections import Counter
from typing import Any

import numpy as np
from _common import emit, machine
from tqdm import tqdm

from aemadm_arena import arena_spec as spec
from aemadm_arena.envs.tank_arena.equivalence import MismatchError, compare

ARENAS_PER_CASE = 4
SIZE_WEIGHTS = [0.3, 0.25, 0.15, 0.1, 0.08, 0.05, 0.04, 0.03]  # team sizes 1-8 after the grid


def cases(seed: int) -> Any:
    """An endless stream of (options, action_ticks): all 64 team-size pairs x 5 formations first."""
    rng = np.random.default_rng(seed)
    grid = itertools.product(range(1, spec.MAX_TEAM + 1), range(1, spec.MAX_TEAM + 1), spec.FORMATIONS)
    for k in itertools.count():
        if k < 64 * 5:
            blue, red, formation = next(grid)
        else:  # after the grid, small teams more often: their rounds are the quick ones
            blue, red = rng.choice(np.arange(1, spec.MAX_TEAM + 1), size=2, p=SIZE_WEIGHTS)
            formation = rng.choice(spec.FORMATIONS)

        def pick(values: tuple[str, ...]) -> Any:
            return str(rng.choice(values)) if rng.random() < 0.6 else tuple(str(v) for v in rng.choice(values, 2))

        options = spec.ArenaOptions(
            team_sizes=(int(blue), int(red)),
            formation=str(formation),
            obs_type=pick(spec.ObsType.values()),
            action_type=pick(spec.ActionType.values()),
            friendly_fire=bool(rng.random() < 0.3),
            max_cycles=int(rng.choice([100, 200, 400, 2000], p=[0.4, 0.3, 0.2, 0.1])),
            masked_actions=str(rng.choice(spec.MaskedActions.values())),
            dead_agents=str(rng.choice(spec.DeadAgents.values())),
            action_mask_in=str(rng.choice(spec.MaskIn.values())),
        )
        yield options, int(rng.choice([1, 1, 2, 4]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=10_000, help="rounds to compare, at least (default 10000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None, help="also write the JSON here")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    rounds = steps = agent_steps = n_cases = diverged = 0
    mismatches: list[str] = []
    coverage: Counter[str] = Counter()
    with tqdm(total=args.rounds, unit="round", desc="batched vs pymunk") as bar:
        for index, (options, ticks) in enumerate(cases(args.seed)):
            if rounds >= args.rounds:
                break
            try:
                done = compare(
                    options, ARENAS_PER_CASE, rounds=1, seed=args.seed * 1_000_003 + index, action_ticks=ticks
                )
            except MismatchError as error:
                mismatches.append(f"case {index} ({options}, action_ticks={ticks}): {error}")
                continue
            n_cases += 1
            rounds += done.rounds
            diverged += done.diverged
            steps += done.steps
            agent_steps += done.agent_steps
            bar.update(done.rounds)
            coverage[f"team_sizes={options.team_sizes[0]}v{options.team_sizes[1]}"] += done.rounds
            coverage[f"formation={options.formation}"] += done.rounds
            for team in (0, 1):
                obs, act = options.side(team)
                coverage[f"obs_type={obs}"] += done.rounds
                coverage[f"action_type={act}"] += done.rounds
            coverage[f"action_ticks={ticks}"] += done.rounds
    result = {
        "command": "python benchmarks/check_batched.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "machine": machine(),
        "cases": n_cases,
        "rounds": rounds,
        "env_steps": steps,
        "agent_steps": agent_steps,
        "mismatches": mismatches,
        "diverged_at_double_ram": diverged,
        "coverage": dict(sorted(coverage.items())),
        "exact": not mismatches,
        "tolerance": 0.0,
        "wall_s": round(time.perf_counter() - start, 1),
    }
    emit(result, args.out)
    return 0 if not mismatches else 1


if __name__ == "__main__":
    sys.exit(main())
