"""RLlib PPO on the tank arena's parallel env, one shared policy for every robot.

    pip install 'ray[rllib]'      # in its own environment: RLlib pins its own gymnasium
    python examples/rllib_ppo_arena.py [--iterations 2]

RLlib's remote workers build the env by name in processes that have not imported this package; the
``"aemadm_arena:aemadm_arena/..."`` form of a Gymnasium id, or an env creator that imports the package
itself (as here), makes that work. Vector observations and paper actions: RLlib's default model takes
them as they are.
"""

from __future__ import annotations

import argparse
from typing import Any


def env_creator(config: dict[str, Any]) -> Any:
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    from aemadm_arena.envs import tank_arena_v0  # imported in every worker process

    return ParallelPettingZooEnv(
        tank_arena_v0.parallel_env(obs_type="vector", action_type="paper", max_cycles=config.get("max_cycles", 300))
    )


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=2)
    args = parser.parse_args(argv)
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.tune.registry import register_env

    ray.init(include_dashboard=False, num_cpus=2, ignore_reinit_error=True)
    register_env("tank_arena", env_creator)
    probe = env_creator({})
    config = (
        PPOConfig()
        .environment("tank_arena", env_config={"max_cycles": 300})
        .env_runners(num_env_runners=0)
        .training(train_batch_size=1000, minibatch_size=250, num_epochs=2)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda agent_id, *args, **kwargs: "shared")
    )
    del probe
    algorithm = config.build_algo()
    result: dict[str, Any] = {}
    for _ in range(args.iterations):
        result = algorithm.train()
    algorithm.stop()
    ray.shutdown()
    return result


if __name__ == "__main__":
    main()
