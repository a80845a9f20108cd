"""``aemadm-arena list``: the environments, agents, experiments and evaluation suites; ``list --agent NAME``:
one agent's declared parameters (type, default, help)."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("list", help="list environments, agents, experiments and evaluation suites")
    p.add_argument("--agent", default=None, help="show this agent's parameters: type, default and what each does")


def run(args: argparse.Namespace) -> int:
    if args.agent is not None:
        return _agent(args.agent)
    import gymnasium as gym

    import aemadm_arena.agents as agents
    from aemadm_arena.envs import ENV_IDS, PETTINGZOO_IDS
    from aemadm_arena.experiments import EXPERIMENTS

    print("environments:")
    for env_id in ENV_IDS:
        print(f"  {env_id}  (gymnasium: {gym.spec(env_id).entry_point})")
    for env_id in PETTINGZOO_IDS:
        print(f"  {env_id}  (pettingzoo: parallel and aec)")
    print("agents (name: kind, parameters with their defaults; set them as name:key=value):")
    broken = []
    for name in agents.names():
        try:
            info = agents.describe(name)
        except ValueError as exc:  # a plugin that does not load: the others are still listed
            broken.append(name)
            print(f"  {name}: BROKEN plugin, not usable: {str(exc).splitlines()[0]}")
            continue
        params = ", ".join(f"{k}={v!r}" for k, v in info["params"].items()) or "no parameters"
        print(f"  {name}: {info['kind']}; {params}")
    print("experiments:")
    for name in EXPERIMENTS:
        print(f"  {name}")
    _suites()
    if broken:
        print(f"aemadm-arena list: {len(broken)} plugin(s) failed to load: {', '.join(broken)}", file=sys.stderr)
    return 0


def _suites() -> None:
    from aemadm_arena.evaluation.suite import SUITES

    print("evaluation suites (aemadm-arena evaluate SPEC --suite NAME; docs/evaluation.md):")
    for suite in SUITES.values():
        full, quick = suite.protocol, suite.quick
        print(
            f"  {suite.name}: {len(suite.scenarios)} scenarios, {full.runs} runs of {full.rounds} rounds each "
            f"(--quick: {quick.runs} of {quick.rounds})"
        )
        for scenario in suite.scenarios:
            print(f"    {scenario.name}: {scenario.description}")


def _agent(name: str) -> int:
    import aemadm_arena.agents as agents
    from aemadm_arena.agents.params import table
    from aemadm_arena.cli._args import UsageError

    if name not in agents.names() and not agents.import_path(name):
        import difflib

        close = difflib.get_close_matches(name, agents.names(), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise UsageError(f"--agent: unknown agent {name!r}{hint} (known: {', '.join(agents.names())})")
    declared = agents.parameters(name)
    print(f"{name}: {agents.kind(name)}")
    if declared is None:
        params = agents.describe(name)["params"]
        print(
            "  parameters (undeclared; from its signature): "
            + (", ".join(f"{k}={v!r}" for k, v in params.items()) or "none")
        )
        return 0
    rows = table(declared)
    if not rows:
        print("  no parameters")
    for key, kind, default, text in rows:
        print(f"  {key}: {kind} = {default!r}\n      {text}")
    return 0
