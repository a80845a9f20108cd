"""The deep baselines' Stable-Baselines3 hyperparameters: the one reviewed place they are kept.

rl-baselines3-zoo keeps one file per algorithm; this package has three algorithms and one task, so one
module holds them, each value with where it comes from. ``aemadm-arena train ALGO``, ``reproduce
baselines`` and the evaluation's reference policies start from these; an AGENT spec overrides any of them
(``ppo:learning_rate=0.001``). A change here changes every committed deep result: rerun them with it.

Two settings of the tank duel's training live beside the protocol that uses them,
:class:`~aemadm_arena.experiments.baselines.BaselinesConfig` (``reproduce baselines``, the search, and the
evaluation's reference policies, whose commands say so): MaskablePPO reads ``features="aim"`` (the
gun-to-enemy angles), and DQN can train with ``normalize_reward`` (SB3's ``VecNormalize`` of rewards only,
as the zoo's ``normalize``; off: it did not move DQN past ``tracker``). They are options of
``aemadm-arena train`` too (``dqn:normalize_reward=true``, ``maskable-ppo:features=aim``), off by default:
not every env has the arena's vector observation, and SB3's DQN cannot normalize a Discrete-observation
env's rewards. ``relative_reward`` (TankDuel's zero-sum training reward) is an option of training only:
tried on MaskablePPO it scored lower (docs/RESULTS.md, "Why MaskablePPO stays below tracker").

The search that tests them is ``python -m aemadm_arena.experiments.search ALGORITHM`` (its grid, budget and
results: ``docs/results/search/``). What it found, and whether these values are its winners, is said in
docs/RESULTS.md's search section.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Any

__all__ = ["BATCHED_DQN_HYPERPARAMETERS", "HYPERPARAMETERS", "MARL_HYPERPARAMETERS"]

# Set by hand when the baselines were added (before any search): SB3's defaults but where a comment says.
_PPO: dict[str, Any] = {
    "n_steps": 512,  # a 30,000-step search run is 59 rollouts of 512 (15 of SB3's 2048); 90,000 is 176
    "batch_size": 64,  # SB3's default
    "learning_rate": 3e-4,  # SB3's default
    "gamma": 0.99,  # SB3's default; a 1 v 1 round lasts up to max_cycles = 1000 steps
    "ent_coef": 0.01,  # SB3's default is 0
}

HYPERPARAMETERS: MappingProxyType[str, MappingProxyType[str, Any]] = MappingProxyType(
    {
        "ppo": MappingProxyType(_PPO),
        "maskable-ppo": MappingProxyType(dict(_PPO)),  # the same PPO, reading the env's action masks
        "dqn": MappingProxyType(
            {
                "learning_rate": 1e-4,  # SB3's default
                "buffer_size": 50_000,  # SB3's 1e6; every transition of a 30,000-step run, the last 55% of 90,000
                "learning_starts": 1_000,  # SB3's default is 100: a few rounds of random play first
                "train_freq": 4,  # SB3's default
                "target_update_interval": 1_000,  # SB3's 10,000 would update the target 3 times in 30,000 steps
                "exploration_fraction": 0.3,  # SB3's 0.1: epsilon reaches its floor after 9,000 steps
                "gamma": 0.99,  # SB3's default
            }
        ),
    }
)

#: ippo and mappo (:mod:`aemadm_arena.training.marl`): PPO over one slot per learning robot of 64 arenas or
#: more, set by hand: rollouts of 128 steps a slot (8,192 or more samples), minibatches of 1,024 (SB3's 64
#: would take 128 gradient steps an epoch), 4 epochs, SB3's learning rate, the duels' entropy bonus
MARL_HYPERPARAMETERS: MappingProxyType[str, Any] = MappingProxyType(
    {"n_steps": 128, "batch_size": 1024, "n_epochs": 4, "learning_rate": 3e-4, "gamma": 0.99, "ent_coef": 0.01}
)

#: DQN on 64 batched arenas or more (``studies/v1_deep_baselines.py``), set by hand: SB3 counts ``train_freq``
#: in vector steps (64 transitions at 64 arenas) and ``target_update_interval`` and ``learning_starts`` in
#: transitions, so the one-env table's values would take a gradient step every 256 transitions and update the
#: target every 16 vector steps; here 4 gradient steps of 256 samples a vector step (one sample in 16 replayed
#: 4 times on average), a target update every 10,000 transitions, epsilon at its floor after 10% of the run
BATCHED_DQN_HYPERPARAMETERS: MappingProxyType[str, Any] = MappingProxyType(
    {
        "learning_rate": 1e-4,  # SB3's default
        "buffer_size": 500_000,  # SB3's 1e6; about 400 MB of v1 vector transitions
        "learning_starts": 10_000,
        "batch_size": 256,
        "train_freq": 1,
        "gradient_steps": 4,
        "target_update_interval": 10_000,  # SB3's default
        "exploration_fraction": 0.1,  # SB3's default
        "gamma": 0.99,
    }
)
