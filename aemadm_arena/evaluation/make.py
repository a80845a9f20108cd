"""Make what the evaluation ships: the frozen reference policies and the reference table.

``python -m aemadm_arena.evaluation.make policies`` trains each reference policy of
:data:`~aemadm_arena.evaluation.suite.REFERENCE_POLICIES` (300 rounds against ``tracker``, seed 0, in the
1 v 1 arena with the paper's states and moves) and writes ``aemadm_arena/evaluation/data/reference-NAME.npz``.
A changed reference policy changes every evaluation that plays it: it comes with a new suite version.

``python -m aemadm_arena.evaluation.make table --deep DIR [--suite arena-v0] [--work DIR] [--workers N]``
evaluates every registered learner and scripted bot, and the deep policies ``DIR/ppo.npz``, ``DIR/dqn.npz``
and ``DIR/maskable-ppo.npz`` (made with ``aemadm-arena train``: the command is recorded in the table), on
``arena-v0`` and writes ``aemadm_arena/evaluation/data/arena-v0-reference.json``. With ``--suite arena-v1``
the deep policies are every ``DIR/NAME.npz`` (a v1 checkpoint: it plays every scenario) beside a
``DIR/NAME.json`` that says how it was made (``{"made_by": ...}``: the study's command and which training
seed), and the table is ``arena-v1-reference.json``. Each agent's evaluation is kept in ``--work`` as it
finishes, so a stopped run resumes.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

import aemadm_arena.agents as agents
from aemadm_arena.evaluation.reference import reference_table, reference_table_path
from aemadm_arena.evaluation.run import evaluate
from aemadm_arena.evaluation.suite import REFERENCE_POLICIES, get_suite, reference_path
from aemadm_arena.experiments.baselines import DEEP, BaselinesConfig
from aemadm_arena.tournament.entrants import Entrant, parse_spec
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.training.arena import train_agent

__all__ = ["DEEP_TRAINING", "main", "make_policies", "make_table"]

POLICY_ROUNDS = 300


def _training_command(label: str) -> str:
    """How the table's deep policy ``label`` is trained: as ``reproduce baselines`` trains it (its budget,
    round length and agent settings), with one training seed."""
    algorithm, obs_type, action_type = DEEP[label]
    config = BaselinesConfig()
    spec = ":".join([algorithm, *(f"{key}={value}" for key, value in config.agent_params(label))])
    env = f"aemadm_arena/TankDuel-v0:obs_type={obs_type}:action_type={action_type}:max_cycles={config.max_cycles}"
    return (
        f"aemadm-arena train {spec} --env {env} --opponent tracker --steps {config.deep_steps} --seed 0 "
        f"--out DIR/{algorithm}.npz"
    )


#: how each deep policy of the table was trained (run from the repository root)
DEEP_TRAINING = {algorithm: _training_command(label) for label, (algorithm, _, _) in DEEP.items()}


def make_policies() -> list[Path]:
    """Train and write every reference policy."""
    written = []
    for name in REFERENCE_POLICIES:
        agent, _ = train_agent(
            Entrant(name, name), Entrant("tracker", "tracker"), ArenaConfig(), rounds=POLICY_ROUNDS, seed=0
        )
        path = reference_path(name)
        agent.save(path)
        written.append(path)
        print(path)
    return written


Entries = list[tuple[Entrant, str, list[str] | None]]


def table_entrants(deep: Path, suite: str = "arena-v0") -> Entries:
    """Every registered learner and bot (registry defaults), and the deep policies, with how each was made and
    the scenarios it plays (None: all). In ``arena-v0`` a deep policy's vector observation has one robot per
    enemy, so a policy trained 1 v 1 plays the 1 v 1 scenarios only; in ``arena-v1`` one plays them all."""
    out: Entries = [
        (parse_spec(name), f"registry defaults of {name!r}", None)
        for name in agents.names()
        if agents.kind(name) in ("learner", "scripted bot")
    ]
    if suite == "arena-v0":
        duels = [s.name for s in get_suite("arena-v0").scenarios if s.team_sizes == (1, 1)]
        for name, command in DEEP_TRAINING.items():
            path = deep / f"{name}.npz"
            out.append((replace(parse_spec(str(path)), label=name), command, duels))
        return out
    for path in sorted(deep.glob("*.npz")):
        made_by = json.loads(path.with_suffix(".json").read_text())["made_by"]
        out.append((replace(parse_spec(str(path)), label=path.stem), str(made_by), None))
    return out


def make_table(deep: Path, work: Path, *, suite: str = "arena-v0", workers: int | None = None) -> Path:
    """Evaluate every entrant of :func:`table_entrants` (resuming from ``work``) and write the shipped table."""
    get_suite(suite)  # an unknown suite is refused before anything runs
    work.mkdir(parents=True, exist_ok=True)
    entries = []
    for entrant, made_by, scenarios in table_entrants(deep, suite):
        kept = work / f"{entrant.label}.json"
        if not kept.exists():
            print(f"evaluating {entrant.label}", file=sys.stderr)
            data = evaluate(entrant, suite, seed=0, scenarios=scenarios, workers=workers).to_json()
            kept.write_text(json.dumps({**data, "made_by": made_by}, indent=2, sort_keys=True) + "\n")
        entries.append(json.loads(kept.read_text()))
    made = "python -m aemadm_arena.evaluation.make table" + ("" if suite == "arena-v0" else f" --suite {suite}")
    table = reference_table(entries, suite=suite, made_by=made)
    path = reference_table_path(suite)
    path.write_text(json.dumps(table, indent=2, sort_keys=True, allow_nan=False) + "\n")
    print(path)
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m aemadm_arena.evaluation.make", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="what", required=True)
    sub.add_parser("policies", help="train the reference policies into the package")
    t = sub.add_parser("table", help="evaluate every registered agent and the deep policies into the package")
    t.add_argument("--deep", type=Path, required=True, help="folder with ppo.npz, dqn.npz, maskable-ppo.npz (v0)")
    t.add_argument("--suite", default="arena-v0", help="arena-v0 (default) or arena-v1")
    t.add_argument("--work", type=Path, default=Path("results/reference-table"), help="kept evaluations (resume)")
    t.add_argument("--workers", type=int, default=None)
    args = parser.parse_args(argv)
    if args.what == "policies":
        make_policies()
    else:
        make_table(args.deep, args.work, suite=args.suite, workers=args.workers)
    return 0


if __name__ == "__main__":
    sys.exit(main())
