"""What the tank-arena reproductions share: Table 2's learners, trained robots, fights and score ratios.

Decisions of the protocol the paper leaves open (each also a line of the reports):

* Table 2's alpha 0.1 and gamma 0.9 for every learner; H_c = 0.025 for AE and AE-MADM; temperatures
  0.1 / 0.01 with the repaired annealing (eta 0.9, Table 1's) for "softmax-greedy"; the epsilon-decreasing
  schedule starts at Table 2's 0.95 and decays by 0.999 per learning step (the paper gives no rate) to 0.01;
  MADM explores with epsilon = 0.05 (Table 2's 0.95 read as the greedy probability).
* The sub-task tables of MADM and AE-MADM are pre-trained first (Algorithm 1, one Q-learner per sub-task)
  against the scripted ``tracker`` bot, to the convergence criterion of :mod:`aemadm_arena.training.algorithm1`,
  at most 500 episodes each; per seed.
* The paper's "epsilon-decreasing" and "epsilon-greedy" robots are trained first, 500 rounds each against
  ``tracker`` on the Robocode score gained, then frozen: they are the fixed robots the learners fight, and
  do not learn during a fight (the confrontation also runs a reading where they keep learning).
* In the confrontation every learner learns from the sub-task rewards, standardized and averaged (MADM's
  source-table signal; a single-table learner's ``reward="subtasks"``); the reading where single-table
  learners learn from the score gained is reported beside it.
* Algorithm 1's convergence criterion (:mod:`aemadm_arena.training.algorithm1`) is strict (no entry of a
  table moves by more than 1% of its largest value over a block of 20 episodes); Q-learning with a
  constant step size in a stochastic arena rarely meets it, so the reports give, per seed and sub-task,
  whether it converged and the last block's largest change.
* A fight is 500 rounds, the learner on blue learning online; every robot of a formation is its own copy
  of the trained robot.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.experiments._common import job_seed
from aemadm_arena.jobs import run_jobs
from aemadm_arena.scoring import SESSION, ratio_readings
from aemadm_arena.seeding import derive_many
from aemadm_arena.tournament.entrants import Entrant
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.tournament.match import fight as play
from aemadm_arena.tournament.store import RoundRow
from aemadm_arena.training import Pretrained, pretrain_until_converged, train_agent
from aemadm_arena.training.arena import MADM_AGENTS

__all__ = [
    "LEARNERS",
    "TABLE2",
    "Learner",
    "Prepared",
    "Pretrain",
    "TrainRobot",
    "fight",
    "first_stage",
    "prepare",
    "pretrain",
    "ratios",
    "stage1_jobs",
    "trained_robot",
]

TABLE2: dict[str, Any] = {"alpha": 0.1, "gamma": 0.9}
H_C = 0.025
SCRIPTED_TRAINER = Entrant("tracker", "tracker")
MADM_KINDS = MADM_AGENTS  # the learners that start from pre-trained sub-task tables

# label -> (registry name, parameters); MADM kinds get the pre-trained sub-task tables
LEARNERS: dict[str, tuple[str, dict[str, Any]]] = {
    "AE-MADM": ("ae-madm", {"h_c": H_C}),
    "AE": ("ae", {"h_c": H_C}),
    "MADM": ("madm", {"epsilon": 0.05}),
    "softmax-greedy": ("softmax-sa", {"t_max": 0.1, "t_min": 0.01, "eta": 0.9}),
    "epsilon-decreasing": ("epsilon-decreasing", {"epsilon": 0.95, "decay": 0.999, "min_epsilon": 0.01}),
    "VDBE": ("vdbe", {"sigma": 1.0}),
    "UCB": ("ucb", {"c": 1.0}),
    "AE-MADM ablation: epsilon = 0": ("madm", {"epsilon": 0.0}),
}
Learner = tuple[str, dict[str, Any]]


def learner_entrant(label: str, tables: dict[str, np.ndarray] | None, *, reward: str = "score") -> Entrant:
    """The learner ``label`` of :data:`LEARNERS` as an entrant, MADM kinds with the sub-task ``tables``.

    ``reward`` is what a single-table learner learns from: ``"score"`` (the env's reward, the Robocode
    score gained) or ``"subtasks"`` (the sub-task rewards standardized and averaged, as MADM's source table
    learns); MADM kinds always learn from the sub-task rewards."""
    if reward not in ("score", "subtasks"):
        raise ArgumentValueError(f"reward must be 'score' or 'subtasks'; got {reward!r}")
    name, params = LEARNERS[label]
    params = {**TABLE2, **params}
    if name in MADM_KINDS:
        assert tables is not None
        params["subtask_tables"] = tables
    elif reward == "subtasks":
        params["reward"] = "subtasks"
    return Entrant(label, name, tuple(sorted(params.items())))


def pretrain(seed: int, *, max_blocks: int) -> Pretrained:
    """Algorithm 1 against ``tracker`` in the 1 v 1 paper arena: a table per sub-task, and the report."""
    return pretrain_until_converged(ArenaConfig(), SCRIPTED_TRAINER, seed=seed, max_blocks=max_blocks)


def trained_robot(label: str, name: str, params: dict[str, Any], *, rounds: int, seed: int) -> Entrant:
    """A robot trained ``rounds`` rounds against ``tracker``, then frozen: an entrant holding its checkpoint."""
    entrant = Entrant(label, name, tuple(sorted({**TABLE2, **params}.items())))
    agent, _ = train_agent(entrant, SCRIPTED_TRAINER, ArenaConfig(), rounds=rounds, seed=seed)
    return Entrant.from_agent(label, agent, learn=False)


def fight(blue: Entrant, red: Entrant, arena: ArenaConfig, *, rounds: int, seed: int) -> tuple[list[RoundRow], Any]:
    """``blue`` (learning unless frozen) against ``red`` for ``rounds`` rounds: the round rows and blue_0's agent."""
    env_seed, *robot_seeds = derive_many(seed, 1 + sum(arena.team_sizes))
    rows, policies = play(blue, red, arena, rounds=rounds, env_seed=env_seed, robot_seeds=robot_seeds)
    return rows, policies["blue_0"]


@dataclass(frozen=True)
class Pretrain:
    """First stage: Algorithm 1's sub-task tables for one seed."""

    seed_index: int

    @property
    def seed_key(self) -> tuple[int, ...]:
        return (1, 0, self.seed_index)


@dataclass(frozen=True)
class TrainRobot:
    """First stage: robot ``robot`` (an index into the experiment's robots) trained and frozen, one seed."""

    robot: int
    seed_index: int

    @property
    def seed_key(self) -> tuple[int, ...]:
        return (1, self.robot + 1, self.seed_index)


def prepare(
    job: Pretrain | TrainRobot,
    robots: list[tuple[str, str, dict[str, Any]]],
    *,
    base_seed: int,
    pretrain_blocks: int,
    train_rounds: int,
) -> Pretrained | Entrant:
    """A reproduction's first stage: the sub-task tables (:class:`Pretrain`) or a trained, frozen robot
    (:class:`TrainRobot`, ``robots[k]`` as label, registry name, parameters), seeded by the job's key."""
    seed = job_seed(base_seed, job.seed_key)
    if isinstance(job, Pretrain):
        return pretrain(seed, max_blocks=pretrain_blocks)
    label, name, params = robots[job.robot]
    return trained_robot(label, name, params, rounds=train_rounds, seed=seed)


@dataclass
class Prepared:
    """One seed's first stage: Algorithm 1's sub-task tables and the trained, frozen robots by label."""

    tables: Pretrained | None = None
    robots: dict[str, Entrant] = field(default_factory=dict)

    def keep(self, done: Pretrained | Entrant) -> None:
        """Keep what a first-stage job made: the tables, or the robot under its label."""
        if isinstance(done, Pretrained):
            self.tables = done
        else:
            self.robots[done.label] = done

    def subtask_tables(self) -> Pretrained:
        if self.tables is None:
            raise RuntimeError("the sub-task tables of this seed were not trained")  # a bug: stage 1 runs first
        return self.tables


def first_stage(config: Any, robots: list[tuple[str, str, dict[str, Any]]]) -> dict[int, Prepared]:
    """Every seed's first stage (the sub-task tables, and each of ``robots`` trained and frozen), on the
    config's workers: ``config`` has ``seeds``, ``base_seed``, ``pretrain_blocks``, ``train_rounds`` and
    ``workers``."""
    job = partial(prepare, robots=robots, base_seed=config.base_seed, pretrain_blocks=config.pretrain_blocks,
                  train_rounds=config.train_rounds)  # fmt: skip
    prepared = {s: Prepared() for s in range(config.seeds)}
    for done, made in run_jobs(job, stage1_jobs(config.seeds, len(robots)), workers=config.workers, desc="train"):
        prepared[done.seed_index].keep(made)
    return prepared


def stage1_jobs(seeds: int, robots: int) -> list[Pretrain | TrainRobot]:
    """Every first-stage job of a reproduction: per seed, the tables and each robot."""
    jobs: list[Pretrain | TrainRobot] = []
    for s in range(seeds):
        jobs += [Pretrain(s), *(TrainRobot(k, s) for k in range(robots))]
    return jobs


def ratios(rows: list[RoundRow], *, session: int = SESSION) -> dict[str, np.ndarray]:
    """Blue's score ratio per session: Eq 28 as printed (red's team total) and per robot (red's mean robot)."""
    rounds = max(r.round for r in rows) + 1
    blue, red = np.zeros(rounds), np.zeros(rounds)
    n_red = len({r.robot for r in rows if r.side == "red"})
    for r in rows:
        (blue if r.side == "blue" else red)[r.round] += r.total
    return ratio_readings(blue, red, n_red, session)
