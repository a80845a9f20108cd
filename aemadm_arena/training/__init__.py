"""Training: the single-agent loop, Algorithm 1, learners trained in the arena, and deep baselines.

* :mod:`.loop`: :func:`transitions` and :func:`run_episode`, the act/step/learn loop every trainer uses;
* :mod:`.algorithm1`: :func:`pretrain_subtasks`, one table per sub-task until converged (any env with
  ``info["reward_components"]``);
* :mod:`.arena`: :func:`train_agent` and :func:`pretrain_until_converged` in the tank arena;
* :mod:`.deep`: ``train_deep``, Stable-Baselines3 baselines (imported on use: it needs the ``[sb3]`` extra).

```python
from aemadm_arena.tournament import parse_spec
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.training import train_agent

agent, pretrained = train_agent(parse_spec("ae-madm"), parse_spec("tracker"), ArenaConfig(), rounds=50, seed=0,
                                subtasks=True)
agent.save("ae-madm.npz")
```
"""

from aemadm_arena.training.algorithm1 import SUBTASKS, Pretrained, pretrain_subtasks
from aemadm_arena.training.arena import pretrain_until_converged, train_agent
from aemadm_arena.training.loop import Episode, Transition, run_episode, subtask_reward, transitions

__all__ = [
    "SUBTASKS",
    "Episode",
    "Pretrained",
    "Transition",
    "pretrain_subtasks",
    "pretrain_until_converged",
    "run_episode",
    "subtask_reward",
    "train_agent",
    "transitions",
]
