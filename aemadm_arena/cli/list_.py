"""``aemadm-arena list``: the environments, agents and experiments."""

from __future__ import annotations

import argparse

import gymnasium as gym

import aemadm_arena.agents as agents
from aemadm_arena.envs import ENV_IDS, PETTINGZOO_IDS
from aemadm_arena.experiments import EXPERIMENTS


def add_parser(sub: argparse._SubParsersAction) -> None:
    sub.add_parser("list", help="list environments, agents and experiments")


def run(args: argparse.Namespace) -> int:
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
    return 0
