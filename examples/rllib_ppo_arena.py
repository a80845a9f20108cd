"""RLlib PPO on the tank arena's parallel env, one shared policy for every robot.

    pip install 'ray[rllib]'      # in its own environment: RLlib pins its own gymnasium
    python examples/rllib_ppo_arena.py [--iterations 2]

RLlib's remote env runners build the env by name in processes that have not imported this package; the
``"aemadm_arena:aemadm_arena/..."`` form of a Gymnasium id, or an env creator that imports the package
itself (as here, with one remote env runner), makes that work. The recipe prints the mean episode return
of the shared policy after its first and its last training iteration.

Where RLlib and the arena meet awkwardly, and what to do:

* observations: RLlib's default encoders take a ``Box``; the paper's ``Discrete(320)`` states need its
  ``FlattenObservations`` connector (one-hot), so this recipe uses ``obs_type="vector"``;
* action masks: RLlib's action-masking RLModule example reads a Dict observation with the keys
  ``"action_mask"`` and ``"observations"`` (plural), PettingZoo's placement is ``"observation"``: rename the
  key in an observation wrapper, or keep ``action_type="paper"`` (no mask), as here;
* rendering: ``ParallelPettingZooEnv.render()`` calls the env's ``render(self.render_mode)``, and a PettingZoo
  env's ``render()`` takes no argument (the mode is fixed at construction), so it raises ``TypeError``:
  build the env with ``render_mode="rgb_array"`` and call ``wrapper.par_env.render()``.
"""

from __future__ import annotations

import argparse
import sys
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
    if __name__ != "__main__":  # imported (as the tests do): send the creator by value, its module is not importable
        from ray import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    register_env("tank_arena", env_creator)
    probe = env_creator({})
    config = (
        PPOConfig()
        .environment("tank_arena", env_config={"max_cycles": 300})
        .env_runners(num_env_runners=1, sample_timeout_s=600)  # remote: a process that has not imported the package
        .training(train_batch_size=1000, minibatch_size=250, num_epochs=2)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda agent_id, *args, **kwargs: "shared")
    )
    del probe
    algorithm = config.build_algo()
    returns: list[float] = []
    result: dict[str, Any] = {}
    for _ in range(args.iterations):
        result = algorithm.train()
        returns.append(float(result.get("env_runners", {}).get("episode_return_mean", float("nan"))))
    algorithm.stop()
    ray.shutdown()
    print(f"RLlib PPO, one shared policy, {args.iterations} iterations: mean episode return {returns[0]:.1f} after the "
          f"first, {returns[-1]:.1f} after the last (nan: no episode finished yet)")  # fmt: skip
    result["returns"] = returns
    return result


if __name__ == "__main__":
    main()
