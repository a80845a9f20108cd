"""RLlib PPO on batched TankDuel: each env runner steps its arenas in one call through ``gymnasium.make_vec``.

    pip install 'ray[rllib]'      # in its own environment: RLlib pins its own gymnasium
    python examples/rllib_ppo_duel_batched.py [--iterations 2] [--num-envs 64]

RLlib's single-agent env runners build their envs with ``gymnasium.make_vec(id, num_envs_per_env_runner,
vectorization_mode=gym_env_vectorize_mode)``. With ``gym_env_vectorize_mode="vector_entry_point"``,
TankDuel's vector entry point gives each runner the batched arena (one compiled step for all its
arenas, the scripted opponent batched too) instead of ``num_envs`` Python envs. The id is written
``"aemadm_arena:aemadm_arena/TankDuel-v0"`` so that a runner process imports the package (which registers
the id) before making it. The recipe prints the mean episode return after its first and last iteration.
"""

from __future__ import annotations

import argparse
from typing import Any

ENV_ID = "aemadm_arena:aemadm_arena/TankDuel-v0"


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=2)
    parser.add_argument("--num-envs", type=int, default=64, help="arenas per env runner (default 64)")
    parser.add_argument("--max-cycles", type=int, default=300, help="steps a round at most (default 300)")
    args = parser.parse_args(argv)
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig

    ray.init(include_dashboard=False, num_cpus=2, ignore_reinit_error=True)
    config = (
        PPOConfig()
        .environment(ENV_ID, env_config={"opponent": "tracker", "obs_type": "vector", "max_cycles": args.max_cycles})
        .env_runners(
            num_env_runners=1,  # remote: a process that has not imported the package
            num_envs_per_env_runner=args.num_envs,
            gym_env_vectorize_mode="vector_entry_point",
            sample_timeout_s=600,
        )
        .training(train_batch_size=4 * args.num_envs * 16, minibatch_size=512, num_epochs=2)
    )
    algorithm = config.build_algo()
    returns: list[float] = []
    result: dict[str, Any] = {}
    for _ in range(args.iterations):
        result = algorithm.train()
        returns.append(float(result.get("env_runners", {}).get("episode_return_mean", float("nan"))))
    algorithm.stop()
    ray.shutdown()
    print(f"RLlib PPO on {args.num_envs} batched TankDuel arenas per runner, {args.iterations} iterations: mean "
          f"episode return {returns[0]:.1f} after the first, {returns[-1]:.1f} after the last")  # fmt: skip
    result["returns"] = returns
    return result


if __name__ == "__main__":
    main()
