"""``aemadm-arena list``: the environments, agents and experiments."""

from __future__ import annotations

import argparse


def add_parser(sub: argparse._SubParsersAction) -> None:
    sub.add_parser("list", help="list environments, agents and experiments")


def run(args: argparse.Namespace) -> int:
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
    for name in agents.names():
        info = agents.describe(name)
        params = ", ".join(f"{k}={v!r}" for k, v in info["params"].items()) or "no parameters"
        print(f"  {name}: {info['kind']}; {params}")
    print("experiments:")
    for name in EXPERIMENTS:
        print(f"  {name}")
    return 0
