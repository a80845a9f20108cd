"""The baseline table: tabular, scripted and deep policies in one round robin (the package's own experiment).

Not a figure of the paper: how AE-MADM and the strategies it is compared with stand against stronger and
more common baselines. Per arena (1 v 1 line, 1 v 2 and 1 v 4 wedges) and training seed:

1. **Training.** Every learner trains in ``TankDuel-v0`` against the scripted ``tracker`` (one robot, or a
   formation of them). The tabular learners (Table 2's parameters, as in the confrontation; MADM and
   AE-MADM learn their sub-task tables online from the sub-task rewards, nothing pre-trained) train
   ``steps`` env steps (30,000: their curves are flat from the first checkpoint) on the paper's states and
   moves. The deep ones train ``deep_steps`` (90,000: PPO's median passes ``tracker``'s between 60,000 and
   90,000, docs/results/search/ppo-budget), in the arenas of ``deep_arenas`` only (1 v 1: deep training is
   most of the run's time, and 1 v 1 is where they must beat ``tracker``): PPO and DQN (Stable-Baselines3)
   on the vector observation with the paper's moves; MaskablePPO (sb3-contrib) on the vector observation
   with the full, masked action space (body, gun and fire power), its network also reading the angles from
   its gun to each enemy (``maskable_ppo_features="aim"``); ``dqn_normalize_reward=True`` trains DQN
   on normalized rewards (off: it did not move DQN past ``tracker``). Each is trained until its curve is flat,
   or as long as the time allows, so the budgets differ. At ``checkpoints``
   points of training the policy so far, frozen, fights ``tracker`` for ``eval_rounds`` rounds: its score
   ratio per robot is one point of the sample-efficiency curves. Training wall-clock leaves the
   evaluations out.
2. **Round robin.** The trained policies of that seed, all frozen (a deep policy cannot learn in a match;
   the tabular ones are frozen too, so the table compares what each learned), and the
   five scripted bots play every ordered pair for ``rounds`` rounds (a tournament of
   :mod:`aemadm_arena.tournament`: Elo ratings with a side term, score ratios with bootstrap CIs); red is a formation
   of copies of its entrant. A frozen tabular policy still explores as its strategy says.

The table ranks the entrants by the median over training seeds of their score ratio per robot (the paper's
measure, read per robot: an even fight is 0.5; with its 95% bootstrap CI over training seeds), and gives the
Elo rating (the tournament's order-free fit, its side term absorbing the formation's advantage), the win
rate and the training wall-clock per policy on this machine beside it.

Every comparison the report claims is a test over training seeds, Holm-adjusted within its arena (as in
the other reproductions; :mod:`aemadm_arena.experiments._stats`): the leader against the runner-up and the
best deep policy against the best tabular one (Wilcoxon signed-rank on the per-seed score ratios, paired
by seed: one round robin per seed), AE-MADM against an even fight, and each deep baseline's last
evaluation against ``tracker`` against an even fight (Wilcoxon signed-rank against 0.5). The curves get a
second family: each learner's last evaluation against its first (paired by seed), and where each stops
improving: the first checkpoint that no later median rises above the upper end of its 95% CI, or "not
within the budget". Against a formation the formation wins nearly every round whoever plays, so in 1 v 2
and 1 v 4 win rates say which side an entrant was on more than how well it played (every entrant is on each
side equally often): they are shown, not ranked by.
"""

from __future__ import annotations

import io
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any, TypedDict

import numpy as np
from numpy.typing import NDArray

import aemadm_arena.agents as agents
from aemadm_arena._figures import pyplot, save
from aemadm_arena.agents.features import check_features
from aemadm_arena.arena_spec import ArenaOptions, Formation
from aemadm_arena.envs.tank_duel import TankDuelEnv
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.experiments._arena import LEARNERS, TABLE2, fight
from aemadm_arena.experiments._common import Experiment, at_least_one, job_seed
from aemadm_arena.experiments._stats import smoke_banner
from aemadm_arena.experiments._stats import table as comparison_table
from aemadm_arena.jobs import run_jobs
from aemadm_arena.scoring import score_ratio
from aemadm_arena.seeding import words
from aemadm_arena.statistics import Comparison, TestRecord, compare_paired, compare_to_even, holm, median_interval
from aemadm_arena.tournament.entrants import Entrant
from aemadm_arena.tournament.leaderboard import leaderboard
from aemadm_arena.tournament.match import ArenaConfig
from aemadm_arena.tournament.runner import TournamentConfig, run_tournament
from aemadm_arena.tournament.store import read_store
from aemadm_arena.training.loop import transitions

__all__ = ["ARENAS", "DEEP", "TABULAR", "V1_DEEP", "BaselinesConfig", "reproduce", "run", "tracker_rows", "train_v1"]

#: the arenas the baselines play, by name (the round length is the config's ``max_cycles``)
ARENAS = {
    "1 v 1": ArenaOptions(),
    "1 v 2": ArenaOptions(team_sizes=(1, 2), formation=Formation.WEDGE),
    "1 v 4": ArenaOptions(team_sizes=(1, 4), formation=Formation.WEDGE),
}
TABULAR: dict[str, tuple[str, dict[str, Any]]] = {
    "AE-MADM": LEARNERS["AE-MADM"],
    "AE": LEARNERS["AE"],
    "MADM": LEARNERS["MADM"],
    "epsilon-greedy": ("epsilon-greedy", {"epsilon": 0.05}),
    "epsilon-decreasing": LEARNERS["epsilon-decreasing"],
    "softmax": ("softmax", {"temperature": 0.1}),
    "softmax-SA": LEARNERS["softmax-greedy"],
    "VDBE": LEARNERS["VDBE"],
    "UCB": LEARNERS["UCB"],
}
# label -> (algorithm, TankDuel obs_type, action_type)
DEEP: dict[str, tuple[str, str, str]] = {
    "PPO": ("ppo", "vector", "paper"),
    "DQN": ("dqn", "vector", "paper"),
    "MaskablePPO": ("maskable-ppo", "vector", "full"),
}
#: the multi-agent baselines (label -> algorithm of aemadm_arena.training.marl): parameter-shared PPO on the
#: batched tank_arena-v1, trained in ``marl_team_sizes`` against the pool, scored 1 v 1 against tracker
MARL: dict[str, str] = {"IPPO": "ippo", "MAPPO": "mappo"}
#: the single-agent deep baselines on TankDuel-v1 (label -> algorithm): vector observations, full actions with
#: the aimable gun, trained against tracker on ``v1_num_envs`` batched arenas with the batched settings
#: (:data:`~aemadm_arena.training.hyperparameters.MARL_HYPERPARAMETERS` for PPO and MaskablePPO,
#: :data:`~aemadm_arena.training.hyperparameters.BATCHED_DQN_HYPERPARAMETERS` for DQN); "v1" tells them from
#: the round robins' v0 PPO, DQN and MaskablePPO
V1_DEEP: dict[str, str] = {"PPO v1": "ppo", "MaskablePPO v1": "maskable-ppo", "DQN v1": "dqn"}
BOTS = ("sitting-duck", "spinner", "walls", "tracker", "rammer")


class SeedRun(TypedDict):
    """One training seed of one learner: its score ratio against ``tracker`` at each checkpoint,
    ``[(env steps, ratio), ...]``, and its training wall-clock."""

    seed: int
    curve: list[tuple[int, float]]
    wall_s: float


Runs = dict[str, list[SeedRun]]  # learner label -> its training seeds, in seed order


class Trained(TypedDict):
    """A training job's output: its curve against ``tracker``, its wall-clock, and its final policy (an
    entrant for the round robins, or a checkpoint's bytes to keep)."""

    curve: list[tuple[int, float]]
    wall_s: float
    policy: Entrant | bytes


class Curve(TypedDict):
    """A sample-efficiency curve over training seeds: the median per checkpoint, its 95% CI, and where it
    stops improving."""

    steps: list[int]
    median: list[float]
    ci: list[list[float]]
    stops_improving_at: int | None


class CurveRow(Curve):
    label: str
    last_vs_first: TestRecord


class TrackerRow(Curve):
    label: str
    last_range: list[float]
    train_wall_s: float
    against_tracker: TestRecord


class TableRow(TypedDict):
    """An entrant's medians over training seeds in one arena's round robins."""

    label: str
    kind: str
    rating: float
    score_ratio: float
    score_ratio_ci: list[float]
    score_ratio_range: list[float]
    win_rate: float
    train_wall_s: float | None


class Board(TypedDict):
    """A round robin's output: its leaderboard's JSON and its wall-clock."""

    board: dict[str, Any]
    wall_s: float


TRAINER = Entrant("tracker", "tracker")


@dataclass(frozen=True)
class BaselinesConfig:
    seeds: int = 10
    steps: int = 30_000  # the tabular learners': their curves are flat from the first checkpoint
    deep_steps: int = 90_000  # the deep ones': PPO's median rises past tracker's between 60,000 and 90,000
    deep_arenas: tuple[str, ...] = ("1 v 1",)  # where the deep baselines train and play (the time budget)
    # MaskablePPO turns its own gun: without the gun-to-enemy angles it does not learn to aim
    # (docs/results/evaluation/maskable_ppo_probe.txt)
    maskable_ppo_features: str = "aim"
    # DQN on normalized rewards: above tracker in a 4-seed screen, even with it on 10 seeds (median 0.506,
    # docs/results/deep-fixes/dqn-budget): off, as the committed table trained it
    dqn_normalize_reward: bool = False
    checkpoints: int = 5
    eval_rounds: int = 10
    rounds: int = 1  # per ordered pair, so every pair meets twice a seed, once from each side
    max_cycles: int = 1000
    arenas: tuple[str, ...] = tuple(ARENAS)
    base_seed: int = 2020
    workers: int | None = None
    quick: bool = False
    # arenas a deep baseline trains on at once (the batched TankDuel, ``--num-envs``); 1: one env, as the
    # committed table trained; left out of the saved config at 1, so that table's JSON reruns unchanged
    deep_num_envs: int = 1
    # the multi-agent baselines (labels of MARL) on tank_arena-v1: none by default, as the committed table
    # (they play no v0 round robin; each is scored against tracker 1 v 1 at the checkpoints); the settings
    # below are left out of the saved config while marl is empty
    marl: tuple[str, ...] = ()
    marl_steps: int = 2_000_000
    marl_num_envs: int = 64
    marl_team_sizes: tuple[int, int] = (2, 2)
    # the single-agent deep baselines on TankDuel-v1 (labels of V1_DEEP): none by default, as the committed
    # table; scored against tracker at v1_checkpoints points of v1_eval_rounds rounds (one per batched arena);
    # the settings below are left out of the saved config while v1 is empty
    v1: tuple[str, ...] = ()
    v1_steps: int = 3_000_000
    v1_num_envs: int = 64
    v1_checkpoints: int = 10
    v1_eval_rounds: int = 64

    @classmethod
    def smoke(cls, **overrides: Any) -> BaselinesConfig:
        """The ``--quick`` size, a smoke run of about a minute: the 1 v 1 arena only, 1 seed, 600 steps of
        training, 2 evaluations, 1-round matches of at most 100 cycles."""
        config = cls(
            seeds=1, steps=600, deep_steps=600, checkpoints=2, eval_rounds=1, rounds=1, max_cycles=100,
            arenas=("1 v 1",), quick=True,
        )  # fmt: skip
        return replace(config, **overrides)

    def __post_init__(self) -> None:
        at_least_one(self, "seeds", "steps", "deep_steps", "checkpoints", "eval_rounds", "rounds", "max_cycles",
                     "deep_num_envs", "marl_steps", "marl_num_envs", "v1_steps", "v1_num_envs", "v1_checkpoints",
                     "v1_eval_rounds")  # fmt: skip
        object.__setattr__(self, "marl", tuple(self.marl))
        object.__setattr__(self, "v1", tuple(self.v1))
        object.__setattr__(self, "marl_team_sizes", tuple(self.marl_team_sizes))
        _distinct_names("v1", self.v1, V1_DEEP)
        _distinct_names("marl", self.marl, MARL)
        _distinct_names("arenas", self.arenas, ARENAS, empty=False)
        _distinct_names("deep_arenas", self.deep_arenas, ARENAS)
        check_features(self.maskable_ppo_features)
        if not isinstance(self.dqn_normalize_reward, bool):
            raise ArgumentValueError(f"dqn_normalize_reward must be True or False; got {self.dqn_normalize_reward!r}")

    def arena(self, name: str) -> ArenaConfig:
        return ArenaConfig.of_options(replace(ARENAS[name], max_cycles=self.max_cycles))

    def learners(self, arena: str) -> list[str]:
        """The learners trained in ``arena``: every tabular one, and the deep ones where ``deep_arenas`` says."""
        return [*TABULAR, *(DEEP if arena in self.deep_arenas else ())]

    def budget(self, label: str) -> int:
        """Env steps of training of learner ``label`` (a multi-agent one's: every learning robot's steps)."""
        return self.marl_steps if label in MARL else self.deep_steps if label in DEEP else self.steps

    def agent_params(self, label: str) -> tuple[tuple[str, Any], ...]:
        """The agent parameters deep learner ``label`` trains with (a search's points go on top)."""
        if label == "MaskablePPO":
            return (("features", self.maskable_ppo_features),)
        return (("normalize_reward", True),) if label == "DQN" and self.dqn_normalize_reward else ()

    def snapshots(self, label: str) -> list[int]:
        """The env steps at which ``label``'s policy so far is scored against ``tracker``."""
        return checkpoint_steps(self.budget(label), self.checkpoints)


def checkpoint_steps(steps: int, checkpoints: int) -> list[int]:
    """``checkpoints`` points evenly spread over ``steps`` env steps of training, the last at ``steps``."""
    return [round(steps * (i + 1) / checkpoints) for i in range(checkpoints)]


def _distinct_names(name: str, values: Sequence[str], known: Any, *, empty: bool = True) -> None:
    """``values`` (the config field ``name``) are distinct keys of ``known``, and some unless ``empty``."""
    if any(v not in known for v in values) or len(set(values)) != len(values) or not (values or empty):
        none = " (or none)" if empty else ""
        raise ArgumentValueError(f"{name} must be distinct names of {list(known)}{none}; got {list(values)}")


def _score_ratio(policy: Entrant, arena: ArenaConfig, config: BaselinesConfig, seed: int) -> float:
    """The frozen policy against ``tracker``: blue's score over blue's plus red's per robot, all rounds."""
    rows, _ = fight(policy, TRAINER, arena, rounds=config.eval_rounds, seed=seed)
    blue = sum(r.total for r in rows if r.side == "blue")
    red = sum(r.total for r in rows if r.side == "red") / arena.team_sizes[1]
    return float(score_ratio(blue, red))


def _train_tabular(label: str, arena: ArenaConfig, config: BaselinesConfig, seed: int) -> Trained:
    name, params = TABULAR[label]
    env = TankDuelEnv(
        opponent="tracker",
        make_policy=agents.make,
        team_sizes=arena.team_sizes,
        formation=arena.formation,
        max_cycles=arena.max_cycles,
    )
    agent = agents.make(name, env.observation_space, env.action_space, seed=seed, **{**TABLE2, **params})
    curve, paused = [], 0.0
    pending = config.snapshots(label)
    start = time.perf_counter()
    for steps, _ in enumerate(transitions(env, agent, words(seed, config.steps)), start=1):
        if steps == pending[0]:
            stop = time.perf_counter()
            frozen = Entrant.from_agent(label, agent, learn=False)
            curve.append((steps, _score_ratio(frozen, arena, config, job_seed(seed, (steps,)))))
            pending.pop(0)
            paused += time.perf_counter() - stop
            if not pending:
                break
    return {"curve": curve, "wall_s": time.perf_counter() - start - paused, "policy": frozen}


def _train_deep(
    label: str, arena: ArenaConfig, config: BaselinesConfig, seed: int, params: tuple[tuple[str, Any], ...] = ()
) -> Trained:
    """Train ``DEEP[label]`` (SB3 hyperparameters ``params`` over the reviewed file's), scored at the snapshots."""
    from aemadm_arena.training.deep import DeepTrainConfig, train_deep

    algorithm, obs_type, action_type = DEEP[label]
    env = f"aemadm_arena/TankDuel-v0:obs_type={obs_type}:action_type={action_type}:max_cycles={arena.max_cycles}"
    env += f":formation={arena.formation}"
    curve: list[tuple[int, float]] = []

    def evaluate(steps: int, agent: Any) -> None:
        curve.append((steps, _score_ratio(Entrant.from_agent(label, agent, learn=False), arena, config,
                                          job_seed(seed, (steps,)))))  # fmt: skip

    run_config = DeepTrainConfig(
        algorithm, env, team_sizes=arena.team_sizes, steps=config.deep_steps, seed=seed % 2**31, eval_episodes=0,
        params=(*config.agent_params(label), *params), num_envs=config.deep_num_envs,
    )  # fmt: skip
    trained = train_deep(run_config, snapshots=config.snapshots(label), on_snapshot=evaluate)
    return {"curve": curve, "wall_s": trained.wall_s, "policy": Entrant.from_agent(label, trained.agent, learn=False)}


@dataclass(frozen=True)
class Training:
    """Stage 1: train one learner (``label``) in one arena with one training seed."""

    arena: str
    label: str
    seed: int


@dataclass(frozen=True)
class MarlTraining:
    """Stage 1 too: train one multi-agent baseline (``label`` of :data:`MARL`) with one training seed."""

    label: str
    seed: int


@dataclass(frozen=True)
class V1Training:
    """Stage 1 too: train one single-agent deep baseline on TankDuel-v1 (``label`` of :data:`V1_DEEP`)."""

    label: str
    seed: int


def _train_v1(job: V1Training, config: BaselinesConfig) -> Trained:
    return train_v1(
        V1_DEEP[job.label], job.seed, base_seed=config.base_seed, steps=config.v1_steps,
        checkpoints=config.v1_checkpoints, eval_rounds=config.v1_eval_rounds, num_envs=config.v1_num_envs,
        max_cycles=config.max_cycles,
    )  # fmt: skip


def train_v1(
    algorithm: str,
    seed: int,
    *,
    base_seed: int = 2020,
    steps: int = 3_000_000,
    checkpoints: int = 10,
    eval_rounds: int = 64,
    num_envs: int = 64,
    max_cycles: int = 1000,
) -> Trained:
    """Training seed ``seed`` of ``algorithm`` (a value of :data:`V1_DEEP`) on ``TankDuel-v1`` against
    ``tracker`` on ``num_envs`` batched arenas; at each of ``checkpoints`` points its greedy policy so far
    plays ``eval_rounds`` rounds against ``tracker``. Returns its curve ``[(steps, score ratio), ...]``, the
    training wall-clock and the final policy's checkpoint bytes (the package's safe format)."""
    from aemadm_arena.training.deep import DeepTrainConfig, train_deep
    from aemadm_arena.training.hyperparameters import BATCHED_DQN_HYPERPARAMETERS, MARL_HYPERPARAMETERS
    from aemadm_arena.training.marl import tracker_ratio

    run_seed = job_seed(base_seed, (4, list(V1_DEEP.values()).index(algorithm), seed))
    curve: list[tuple[int, float]] = []

    def evaluate(at: int, agent: Any) -> None:
        ratio = tracker_ratio(agent, eval_rounds, job_seed(run_seed, (at,)) % 2**31, max_cycles=max_cycles)
        curve.append((at, ratio))

    hyper = BATCHED_DQN_HYPERPARAMETERS if algorithm == "dqn" else MARL_HYPERPARAMETERS
    config = DeepTrainConfig(
        algorithm, v1_env(max_cycles), steps=steps, seed=run_seed % 2**31, eval_episodes=0, num_envs=num_envs,
        params=tuple(hyper.items()),
    )  # fmt: skip
    trained = train_deep(config, snapshots=checkpoint_steps(steps, checkpoints), on_snapshot=evaluate)
    return {"curve": curve, "wall_s": trained.wall_s, "policy": _checkpoint(trained.agent)}


def v1_env(max_cycles: int) -> str:
    """The env spec the v1 deep baselines train in: TankDuel-v1, vector observations, full actions."""
    return f"aemadm_arena/TankDuel-v1:obs_type=vector:action_type=full:max_cycles={max_cycles}"


def _train_marl(job: MarlTraining, config: BaselinesConfig) -> Trained:
    """Train ``MARL[job.label]`` on tank_arena-v1 against the pool; score the actor against ``tracker``,
    1 v 1 in ``TankDuel-v1``, for ``eval_rounds`` rounds at each checkpoint. Returns the curve, the training
    wall-clock and the final actor's checkpoint bytes."""
    from aemadm_arena.training.marl import MarlTrainConfig, tracker_ratio, train_marl

    seed = job_seed(config.base_seed, (3, list(MARL).index(job.label), job.seed))
    curve: list[tuple[int, float]] = []

    def evaluate(steps: int, actor: Any) -> None:
        ratio = tracker_ratio(actor, config.eval_rounds, job_seed(seed, (steps,)) % 2**31, max_cycles=config.max_cycles)
        curve.append((steps, ratio))

    run_config = MarlTrainConfig(
        MARL[job.label], team_sizes=config.marl_team_sizes, steps=config.marl_steps, num_envs=config.marl_num_envs,
        seed=seed % 2**31, eval_rounds=0, max_cycles=config.max_cycles,
    )  # fmt: skip
    trained = train_marl(run_config, snapshots=config.snapshots(job.label), on_snapshot=evaluate)
    return {"curve": curve, "wall_s": trained.wall_s, "policy": _checkpoint(trained.agent)}


def _checkpoint(agent: Any) -> bytes:
    """``agent``'s checkpoint file, as bytes (the package's safe format)."""
    buffer = io.BytesIO()
    agent.save(buffer)
    return buffer.getvalue()


@dataclass(frozen=True)
class RoundRobin:
    """Stage 2: one arena's round robin of one training seed's policies and the bots."""

    arena: str
    seed: int


def _train(job: Training, config: BaselinesConfig) -> Trained:
    arena = config.arena(job.arena)
    seed = job_seed(config.base_seed, (1, list(ARENAS).index(job.arena), job.seed))
    return (_train_deep if job.label in DEEP else _train_tabular)(job.label, arena, config, seed)


def _round_robin(job: RoundRobin, config: BaselinesConfig, policies: dict[Any, Entrant]) -> Board:
    """One tournament: the seed's trained policies and the bots, every ordered pair; its leaderboard."""
    arena_name, seed_index = job.arena, job.seed
    entrants = [policies[arena_name, label, seed_index] for label in config.learners(arena_name)]
    entrants += [Entrant(bot, bot, (), None, False) for bot in BOTS]
    tournament = TournamentConfig(
        tuple(entrants),
        arena=config.arena(arena_name),
        rounds=config.rounds,
        seed=job_seed(config.base_seed, (2, list(ARENAS).index(arena_name), seed_index)),
    )
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        db = Path(folder) / "baselines.sqlite"
        run_tournament(tournament, db, progress=False)
        stored, _, rounds = read_store(db)
    board = leaderboard(stored, rounds).to_json()
    return {"board": board, "wall_s": time.perf_counter() - start}


@dataclass
class BaselinesResult:
    config: BaselinesConfig
    training: dict[str, Runs]  # arena -> label -> its training seeds
    boards: dict[str, list[dict[str, Any]]]  # arena -> per seed leaderboard
    marl: Runs = field(default_factory=dict)
    v1: Runs = field(default_factory=dict)

    def ratios(self, arena: str, label: str) -> NDArray[np.float64]:
        """``label``'s score ratio per robot in each training seed's round robin."""
        entries = [next(e for e in b["entrants"] if e["label"] == label) for b in self.boards[arena]]
        return np.array([e["score_ratio_per_robot"]["mean"] for e in entries])

    def evaluations(self, arena: str, label: str) -> NDArray[np.float64]:
        """``label``'s score ratio against ``tracker`` at each checkpoint: one row per training seed."""
        return np.array([[ratio for _, ratio in run["curve"]] for run in self.training[arena][label]])

    def table(self, arena: str) -> list[TableRow]:
        """Per entrant, medians over training seeds: score ratio per robot (the ranking), rating, win rate."""
        rows: list[TableRow] = []
        for index, label in enumerate([*self.config.learners(arena), *BOTS]):
            entries = [next(e for e in b["entrants"] if e["label"] == label) for b in self.boards[arena]]
            elo = [e["rating"]["elo"] for e in entries]
            ratio = self.ratios(arena, label)
            walls = [run["wall_s"] for run in self.training[arena].get(label, [])]
            rows.append(
                {
                    "label": label,
                    "kind": "tabular" if label in TABULAR else "deep" if label in DEEP else "scripted",
                    "rating": float(np.median(elo)),
                    "score_ratio": float(np.median(ratio)),
                    "score_ratio_ci": median_interval(ratio, seed=index).bounds(),
                    "score_ratio_range": [float(min(ratio)), float(max(ratio))],
                    "win_rate": float(np.median([e["win_rate"] for e in entries])),
                    "train_wall_s": float(np.median(walls)) if walls else None,
                }
            )
        rows.sort(key=lambda r: (-r["score_ratio"], r["label"]))
        return rows

    def claims(self, arena: str) -> list[Comparison]:
        """The report's claims for ``arena`` as tests over training seeds, Holm-adjusted together."""
        table = self.table(arena)
        leader, runner = table[0]["label"], table[1]["label"]
        tests = [compare_paired(self.ratios(arena, leader), self.ratios(arena, runner), censor_at=0.0,
                                labels=(leader, runner), seed=1)]  # fmt: skip
        deep_learners = [label for label in self.config.learners(arena) if label in DEEP]
        if deep_learners:
            deep, tabular = (next(r["label"] for r in table if r["kind"] == kind) for kind in ("deep", "tabular"))
            tests.append(compare_paired(self.ratios(arena, deep), self.ratios(arena, tabular), censor_at=0.0,
                                        labels=(deep, tabular), seed=2))  # fmt: skip
        tests.append(compare_to_even(self.ratios(arena, "AE-MADM"), label="AE-MADM", seed=3))
        tests += [
            compare_to_even(self.evaluations(arena, label)[:, -1], label=f"{label} against tracker", seed=4 + i)
            for i, label in enumerate(deep_learners)
        ]
        return holm(tests)

    def curves(self, arena: str) -> list[CurveRow]:
        """Per learner: the median curve with its 95% CI per checkpoint, where it stops improving, and the
        test of its last evaluation against its first (paired by seed; Holm over the arena's learners)."""
        evaluations = {label: self.evaluations(arena, label) for label in self.config.learners(arena)}
        tests = holm(
            [
                compare_paired(y[:, -1], y[:, 0], censor_at=0.0, labels=(label, "its first evaluation"), seed=i)
                for i, (label, y) in enumerate(evaluations.items())
            ]
        )
        rows: list[CurveRow] = []
        for (label, y), test in zip(evaluations.items(), tests, strict=True):
            steps = [steps for steps, _ in self.training[arena][label][0]["curve"]]
            rows.append({"label": label, **_curve(steps, y), "last_vs_first": test.to_dict()})
        return rows

    def marl_rows(self) -> list[TrackerRow]:
        """:func:`tracker_rows` of the multi-agent baselines."""
        return tracker_rows(self.marl)

    def v1_rows(self) -> list[TrackerRow]:
        """:func:`tracker_rows` of the single-agent deep baselines on TankDuel-v1."""
        return tracker_rows(self.v1)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> BaselinesResult:
        """The result a ``baselines.json`` holds, so its report and figure can be made again without a rerun."""
        saved = data["config"]
        arenas = tuple(saved["arenas"])
        # a result saved before deep_steps and deep_arenas: its deep learners trained as long, in every arena
        settings = {"deep_steps": saved["steps"], **saved, "deep_arenas": tuple(saved.get("deep_arenas", arenas))}
        settings.setdefault("maskable_ppo_features", "raw")  # saved before MaskablePPO read the aim features
        settings.setdefault("dqn_normalize_reward", False)  # and before DQN's rewards were normalized
        config = BaselinesConfig(**{**settings, "arenas": arenas})
        return cls(config, data["training"], data["boards"], data.get("marl", {}), data.get("v1", {}))

    def to_json(self) -> dict[str, Any]:
        arenas = self.config.arenas
        out: dict[str, Any] = {
            "config": _saved_config(self.config),
            "training": self.training,
            "boards": self.boards,
            "tables": {arena: self.table(arena) for arena in arenas},
            "claims": {arena: [c.to_dict() for c in self.claims(arena)] for arena in arenas},
            "curves": {arena: self.curves(arena) for arena in arenas},
        }
        if self.marl:  # a run without the multi-agent baselines saves what the committed table saved
            out |= {"marl": self.marl, "marl_rows": self.marl_rows()}
        if self.v1:
            out |= {"v1": self.v1, "v1_rows": self.v1_rows()}
        return out


def tracker_rows(runs: Runs) -> list[TrackerRow]:
    """Per baseline of ``runs`` (label -> per seed ``{curve: [(steps, ratio against tracker)], wall_s}``): its
    median curve over training seeds with 95% CIs, the seeds' spread at the end, where it stops improving, and
    the test of its last evaluation against an even fight with ``tracker`` (Wilcoxon signed-rank against 0.5
    over seeds, Holm over the baselines of ``runs``)."""
    evaluations = {
        label: np.array([[ratio for _, ratio in run["curve"]] for run in seeds]) for label, seeds in runs.items()
    }
    tests = holm([compare_to_even(y[:, -1], label=f"{label} against tracker", seed=20 + i)
                  for i, (label, y) in enumerate(evaluations.items())])  # fmt: skip
    rows: list[TrackerRow] = []
    for (label, y), test in zip(evaluations.items(), tests, strict=True):
        steps = [steps for steps, _ in runs[label][0]["curve"]]
        rows.append(
            {
                "label": label,
                **_curve(steps, y),
                "last_range": [float(y[:, -1].min()), float(y[:, -1].max())],
                "train_wall_s": float(np.median([run["wall_s"] for run in runs[label]])),
                "against_tracker": test.to_dict(),
            }
        )
    return rows


def _saved_config(config: BaselinesConfig) -> dict[str, Any]:
    """The config as saved: ``deep_num_envs`` left out at 1 and the multi-agent settings while ``marl`` is
    empty, so a run as the committed table's saves the same JSON."""
    saved = asdict(config)
    if saved["deep_num_envs"] == 1:
        del saved["deep_num_envs"]
    if not config.marl:
        for key in ("marl", "marl_steps", "marl_num_envs", "marl_team_sizes"):
            del saved[key]
    if not config.v1:
        for key in ("v1", "v1_steps", "v1_num_envs", "v1_checkpoints", "v1_eval_rounds"):
            del saved[key]
    return saved


def _curve(steps: list[int], y: NDArray[np.float64]) -> Curve:
    """A sample-efficiency curve from its evaluations ``y`` (a row per training seed): the median per
    checkpoint, its 95% CI, and where it stops improving."""
    median = np.median(y, axis=0)
    ci = [median_interval(y[:, j], seed=j).bounds() for j in range(y.shape[1])]
    flat = stops_improving(median, [high for _, high in ci])
    return {
        "steps": steps,
        "median": median.tolist(),
        "ci": ci,
        "stops_improving_at": None if flat is None else steps[flat],
    }


def stops_improving(median: Any, upper: list[float]) -> int | None:
    """The first checkpoint (index) that no later median rises above the upper end of its 95% CI, the last
    one excepted (nothing comes after it to tell); None if the curve still rose at the end of the budget."""
    for k in range(len(upper) - 1):
        if all(later <= upper[k] for later in median[k + 1 :]):
            return k
    return None


def run(config: BaselinesConfig | None = None) -> BaselinesResult:
    config = config or BaselinesConfig()
    jobs = [  # the long ones first, so neither worker is left with one at the end
        Training(a, label, s) for a in config.arenas for label in config.learners(a)[::-1] for s in range(config.seeds)
    ]
    training: dict[str, Runs] = {a: {label: [] for label in config.learners(a)} for a in config.arenas}
    policies: dict[Any, Entrant] = {}
    for job, out in run_jobs(partial(_train, config=config), jobs, workers=config.workers, desc="train"):
        policy = out["policy"]
        assert isinstance(policy, Entrant)  # a tabular or v0 deep training: its frozen entrant
        policies[job.arena, job.label, job.seed] = policy
        training[job.arena][job.label].append({"seed": job.seed, "curve": out["curve"], "wall_s": out["wall_s"]})
    for arena in training:
        for label in training[arena]:
            training[arena][label].sort(key=lambda run: run["seed"])
    marl: Runs = {label: [] for label in config.marl}
    marl_jobs = [MarlTraining(label, s) for label in config.marl for s in range(config.seeds)]
    for marl_job, out in run_jobs(partial(_train_marl, config=config), marl_jobs, workers=config.workers,
                                  desc="train multi-agent"):  # fmt: skip
        marl[marl_job.label].append({"seed": marl_job.seed, "curve": out["curve"], "wall_s": out["wall_s"]})
    for runs in marl.values():
        runs.sort(key=lambda run: run["seed"])
    v1: Runs = {label: [] for label in config.v1}
    v1_jobs = [V1Training(label, s) for label in config.v1 for s in range(config.seeds)]
    for v1_job, out in run_jobs(partial(_train_v1, config=config), v1_jobs, workers=config.workers, desc="train v1"):
        v1[v1_job.label].append({"seed": v1_job.seed, "curve": out["curve"], "wall_s": out["wall_s"]})
    for runs in v1.values():
        runs.sort(key=lambda run: run["seed"])
    boards: dict[str, list[dict[str, Any]]] = {a: [] for a in config.arenas}
    tournaments = [RoundRobin(a, s) for a in config.arenas for s in range(config.seeds)]
    fn = partial(_round_robin, config=config, policies=policies)
    results = dict(run_jobs(fn, tournaments, workers=config.workers, desc="round robins"))
    for robin in tournaments:
        boards[robin.arena].append({**results[robin]["board"], "wall_s": results[robin]["wall_s"]})
    return BaselinesResult(config, training, boards, marl, v1)


def plot(result: BaselinesResult, out_dir: Path) -> list[Path]:
    """Sample-efficiency curves: score ratio per robot against tracker by env steps of training."""
    plt = pyplot()

    arenas = result.config.arenas
    curves = {arena: {row["label"]: row for row in result.curves(arena)} for arena in arenas}
    rows = 2 if any(a in result.config.deep_arenas for a in arenas) else 1
    size = (5 * len(arenas), 4 * rows)
    fig, grid = plt.subplots(rows, len(arenas), figsize=size, sharex="row", sharey=True, squeeze=False)
    for col, arena in enumerate(arenas):
        groups = [[label for label in group if label in curves[arena]] for group in (TABULAR, DEEP)][:rows]
        for row, group in enumerate(groups):
            ax = grid[row, col]
            if not group:
                ax.text(0.5, 0.5, f"no deep baselines in {arena}", ha="center", va="center", transform=ax.transAxes)
                ax.set_axis_off()
                continue
            for label in group:
                curve = curves[arena][label]
                x, (low, high) = curve["steps"], zip(*curve["ci"], strict=True)
                (line,) = ax.plot(x, curve["median"], marker=".", label=label)
                ax.fill_between(x, low, high, color=line.get_color(), alpha=0.1)
            ax.axhline(0.5, color="k", lw=0.7, ls=":")
            ax.set(title=f"{arena}: {'tabular' if row == 0 else 'deep'} learners against tracker")
            ax.title.set_fontsize(9)
            ax.legend(fontsize=7, ncol=2)
            if col == 0:
                ax.set_ylabel("score ratio per robot")
            if row == rows - 1 or not groups[-1]:
                ax.set_xlabel("env steps of training")
    path = save(
        fig,
        out_dir / "baselines_sample_efficiency.png",
        title=f"Median and its 95% bootstrap CI over {result.config.seeds} training seeds",
    )
    return [
        path,
        *([_plot_marl(result, out_dir)] if result.marl else []),
        *([_plot_v1(result, out_dir)] if result.v1 else []),
    ]


def _plot_v1(result: BaselinesResult, out_dir: Path) -> Path:
    """The single-agent deep baselines' curves on TankDuel-v1 against tracker, by env steps."""
    return plot_against_tracker(
        result.v1_rows(),
        out_dir / "baselines_v1.png",
        xlabel=f"env steps of training ({result.config.v1_num_envs} arenas)",
        title=f"TankDuel-v1 against tracker: median, 95% CI over {result.config.seeds} seeds",
    )


def _plot_marl(result: BaselinesResult, out_dir: Path) -> Path:
    """The multi-agent baselines' curves: score ratio per robot against tracker, 1 v 1, by steps."""
    sizes = "v".join(map(str, result.config.marl_team_sizes))
    return plot_against_tracker(
        result.marl_rows(),
        out_dir / "baselines_marl.png",
        xlabel=f"steps of training (every learning robot's, {sizes})",
        title=f"tank_arena-v1, against tracker 1 v 1: median, 95% CI over {result.config.seeds} seeds",
    )


def plot_against_tracker(rows: Sequence[TrackerRow], path: Path, *, xlabel: str, title: str) -> Path:
    """Curves of score ratio per robot against tracker (rows of :meth:`BaselinesResult.marl_rows`' shape):
    each median with its 95% CI band, a dashed line where it stops improving, and the even fight."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for row in rows:
        low, high = zip(*row["ci"], strict=True)
        (line,) = ax.plot(row["steps"], row["median"], marker=".", label=row["label"])
        ax.fill_between(row["steps"], low, high, color=line.get_color(), alpha=0.15)
        if row["stops_improving_at"] is not None:
            ax.axvline(row["stops_improving_at"], color=line.get_color(), lw=0.7, ls="--")
    ax.axhline(0.5, color="k", lw=0.7, ls=":")
    ax.set(xlabel=xlabel, ylabel="score ratio per robot", title=title)
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    save(fig, path)
    return path


def markdown(result: BaselinesResult, command: str) -> str:
    c = result.config
    lines = [smoke_banner(command), ""] if c.quick else []
    lines += [
        "## Baselines: tabular, scripted and deep policies in one round robin (the package's own experiment)",
        "",
        f"Made by `{command}`: {c.seeds} training seed{'s' if c.seeds > 1 else ''}; every learner trained in "
        f"TankDuel against `tracker`, the tabular ones {c.steps:,} env steps, the deep ones {c.deep_steps:,} "
        f"env steps {_deep_where(c)}in rounds of at most {c.max_cycles} steps, its frozen policy scored against "
        f"`tracker` ({c.eval_rounds} rounds) at {c.checkpoints} points; then per seed a round robin of the "
        f"frozen policies and the 5 scripted bots, every ordered pair, {c.rounds} round{'s' * (c.rounds > 1)} "
        "a match. Tabular learners see the paper's states and moves (MADM kinds learn their sub-task tables "
        "online); PPO and "
        f"DQN the vector observation with the paper's moves (the shared gunner shoots){_dqn(c)}; MaskablePPO "
        f"the vector observation{_aim(c)} with full, masked actions. Ranked by score ratio per robot (an even fight is "
        "0.5; median "
        "over training seeds, its 95% bootstrap CI in brackets); rating: the tournament's Elo (a Bradley-Terry fit of "
        "every round's score share with a side term; median over training seeds). Against a formation the "
        "formation wins nearly every round, whoever plays, so in 1 v 2 and 1 v 4 the win rates mostly say "
        "which side an entrant was on: shown, not ranked by. Training wall-clock: seconds per "
        "policy on this machine, evaluations left out.",
        "",
    ]
    for arena in c.arenas:
        formation = ARENAS[arena].formation
        lines += [
            f"### {arena} ({formation})",
            "",
            "| rank | entrant | kind | score ratio per robot | rating | win rate | training s |",
            "|---|---|---|---|---|---|---|",
        ]
        table = result.table(arena)
        for rank, row in enumerate(table, 1):
            low, high = row["score_ratio_ci"]
            wall = "-" if row["train_wall_s"] is None else f"{row['train_wall_s']:.1f}"
            lines.append(
                f"| {rank} | {row['label']} | {row['kind']} | {row['score_ratio']:.3f} [{low:.3f}, {high:.3f}] | "
                f"{row['rating']:.1f} | {row['win_rate']:.3f} | {wall} |"
            )
        lines += [""]
        lines += _smoke_verdict(c, arena) if c.quick else _verdicts(result, arena)
        lines += ["", *_curve_lines(result, arena), ""]
    lines += ["![sample efficiency](figures/baselines_sample_efficiency.png)", ""]
    if result.marl:
        lines += _marl_lines(result)
    if result.v1:
        lines += _v1_lines(result)
    return "\n".join(lines)


def _v1_lines(result: BaselinesResult) -> list[str]:
    """The single-agent deep baselines on TankDuel-v1: their table and whether each beats tracker."""
    c = result.config
    lines = [
        "### Single-agent deep baselines on TankDuel-v1",
        "",
        f"Each trained {c.v1_steps:,} env steps against `tracker` in `{v1_env(c.max_cycles)}` on {c.v1_num_envs} "
        "batched arenas with the batched settings (PPO and MaskablePPO: `MARL_HYPERPARAMETERS`; DQN: "
        f"`BATCHED_DQN_HYPERPARAMETERS`); its greedy policy scored against `tracker` over {c.v1_eval_rounds} "
        f"rounds at {c.v1_checkpoints} points. They play no round robin above: those are v0 arenas. Median over "
        "training seeds [95% CI]; range: the seeds' lowest and highest last score; against tracker: Wilcoxon "
        "signed-rank of the last scores against 0.5, Holm over these baselines.",
        "",
        *against_tracker_lines(result.v1_rows(), quick=c.quick),
    ]
    return [*lines, "", "![TankDuel-v1 sample efficiency](figures/baselines_v1.png)", ""]


def _marl_lines(result: BaselinesResult) -> list[str]:
    """The multi-agent baselines: their table, where each stops improving, and whether each beats tracker."""
    c = result.config
    sizes = " v ".join(map(str, c.marl_team_sizes))
    rows = result.marl_rows()
    lines = [
        "### Multi-agent baselines (tank_arena-v1)",
        "",
        f"Parameter-shared PPO for every blue robot (IPPO; MAPPO with a critic on the arena's state), trained "
        f"{c.marl_steps:,} steps (every learning robot's) in {sizes} on {c.marl_num_envs} batched arenas of "
        "`tank_arena-v1` (vector observations, full actions with the aimable gun) against the pool (past "
        "selves, the scripted bots, the frozen reference learners); the actor scored against `tracker`, 1 v 1 "
        f"in `TankDuel-v1`, {c.eval_rounds} rounds at {c.checkpoints} points. They play no round robin above: "
        "those are v0 arenas. Median over training seeds [95% CI]; range: the seeds' lowest and highest last "
        "score; against tracker: Wilcoxon signed-rank of the last scores against 0.5, Holm over these baselines.",
        "",
        *against_tracker_lines(rows, quick=c.quick),
    ]
    return [*lines, "", "![multi-agent sample efficiency](figures/baselines_marl.png)", ""]


def against_tracker_lines(rows: Sequence[TrackerRow], *, quick: bool = False) -> list[str]:
    """The table of curves against tracker (rows of :meth:`BaselinesResult.marl_rows`' shape): first and last
    score, the seeds' range, where each stops improving, the test against an even fight; then each verdict."""
    lines = [
        "| learner | first | last | seeds' range | stops improving at | training s | against tracker | Holm p |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        (low0, high0), (low1, high1) = row["ci"][0], row["ci"][-1]
        test = Comparison(**row["against_tracker"])
        flat = "not within the budget" if row["stops_improving_at"] is None else f"{row['stops_improving_at']:,}"
        lines.append(
            f"| {row['label']} | {row['median'][0]:.3f} [{low0:.3f}, {high0:.3f}] | {row['median'][-1]:.3f} "
            f"[{low1:.3f}, {high1:.3f}] | {row['last_range'][0]:.3f}-{row['last_range'][1]:.3f} | {flat} | "
            f"{row['train_wall_s']:.0f} | {test.outcome(quick=quick, lower='lower', higher='higher')} | "
            f"{test.p_holm:.3g} |"
        )
    lines.append("")
    for row in rows:
        test = Comparison(**row["against_tracker"])
        if quick:
            verdict = "not tested in a smoke run"
        else:
            verdict = (
                "yes" if test.better(higher_is_better=True) else "no, it loses" if test.significant else "not shown"
            )
        lines.append(f"- {row['label']} beats `tracker` 1 v 1 at the end of training: {verdict} "
                     f"({test.evidence('', 3)}).")  # fmt: skip
    return lines


def _dqn(config: BaselinesConfig) -> str:
    return ", DQN on normalized rewards (`normalize_reward=true`)" if config.dqn_normalize_reward else ""


def _aim(config: BaselinesConfig) -> str:
    return " and its gun-to-enemy angles (`features=aim`)" if config.maskable_ppo_features == "aim" else ""


def _deep_where(config: BaselinesConfig) -> str:
    """Where the deep baselines train and play, and why only there."""
    where = [a for a in config.arenas if a in config.deep_arenas]
    if where == list(config.arenas):
        return ""
    if not where:
        return "(in no arena of this run), "
    return (f"in {' and '.join(where)} only (deep training is most of the run's time, so they train where "
            "they are asked to beat `tracker`), ")  # fmt: skip


def _curve_lines(result: BaselinesResult, arena: str) -> list[str]:
    """The sample-efficiency table: first and last evaluation, where the curve stops improving, the test."""
    quick = result.config.quick
    lines = [
        f"Sample efficiency in {arena} (score ratio per robot against `tracker`, median over training seeds "
        "[95% CI]; stops improving: the first checkpoint that no later median rises above the upper end of its "
        "CI; last vs first: Wilcoxon signed-rank paired by seed, Holm-adjusted over this arena's learners):",
        "",
        "| learner | first | last | stops improving at | last vs first | Holm p |",
        "|---|---|---|---|---|---|",
    ]
    for row in result.curves(arena):
        (low0, high0), (low1, high1) = row["ci"][0], row["ci"][-1]
        test = Comparison(**row["last_vs_first"])
        flat = "not within the budget" if row["stops_improving_at"] is None else f"{row['stops_improving_at']:,}"
        outcome = test.outcome(quick=quick, lower="fell", higher="rose").replace(" than its first evaluation", "")
        lines.append(
            f"| {row['label']} | {row['median'][0]:.3f} [{low0:.3f}, {high0:.3f}] | {row['median'][-1]:.3f} "
            f"[{low1:.3f}, {high1:.3f}] | {flat} | {outcome} | {test.p_holm:.3g} |"
        )
    return lines


def _smoke_verdict(config: BaselinesConfig, arena: str) -> list[str]:
    """A smoke run ranks nothing: its policies are barely trained and its matches too short to order them."""
    return [
        f"- {arena}: who leads, and where AE-MADM and the best deep policy stand, is not tested in a smoke run "
        f"({config.seeds} training seed(s) of {config.steps:,} / {config.deep_steps:,} steps, {config.rounds}-round "
        "matches); the table "
        "shows that every entrant ran."
    ]


def _verdicts(result: BaselinesResult, arena: str) -> list[str]:
    """The arena's claims, Holm-adjusted together: a table of the tests and one plain sentence each."""
    table = result.table(arena)
    rank = {row["label"]: i + 1 for i, row in enumerate(table)}
    bot = next(r["label"] for r in table if r["kind"] == "scripted")
    claims = result.claims(arena)
    leader = claims[0]
    deep = [claims[1]] if arena in result.config.deep_arenas else []
    ae_madm, *against_tracker = claims[1 + len(deep) :]
    return [
        *comparison_table(claims, unit="score ratio", lower="lower", higher="higher", digits=3),
        "",
        f"- {arena}: {table[0]['label']} ({table[0]['kind']}) ranks first; {_said(leader)}.",
        *(
            f"- The best deep policy ({test.a}, rank {rank[test.a]}) against the best tabular one ({test.b}, rank "
            f"{rank[test.b]}): {_said(test)}."
            for test in deep
        ),
        f"- AE-MADM ranks {rank['AE-MADM']} of {len(table)}: {_said(ae_madm)}. The best scripted bot is {bot} "
        f"(rank {rank[bot]}).",
        *(
            f"- {test.a.replace(' against tracker', '')} beats `tracker` ({arena}) at the end of training"
            + (
                ": yes"
                if test.better(higher_is_better=True)
                else ": not shown"
                if not test.significant
                else ": no, it loses"
            )
            + f" ({test.evidence('', 3)})."
            for test in against_tracker
        ),
    ]


def _said(test: Comparison) -> str:
    """``a`` scores higher / lower than ``b``, or no difference shown, with the evidence."""
    if not test.significant:
        return f"no difference from {test.b} shown ({test.evidence('', 3)})"
    return f"{test.a} scores {'lower' if test.a_is_lower else 'higher'} than {test.b} ({test.evidence('', 3)})"


def reproduce(
    out_dir: str | Path,
    *,
    quick: bool = False,
    seeds: int | None = None,
    workers: int | None = None,
    num_envs: int | None = None,
    marl: tuple[str, ...] = (),
    marl_steps: int | None = None,
    v1: tuple[str, ...] = (),
    v1_steps: int | None = None,
) -> list[Path]:
    """Run the experiment and write ``baselines.json``, ``baselines.md`` and the PNGs to ``out_dir``;
    ``num_envs``: arenas each deep baseline trains on at once (default 1); ``marl``: the multi-agent
    baselines to train too (labels of :data:`MARL`; ``--quick``: 2,048 steps on 16 arenas, 1 v 1); ``v1``: the
    single-agent deep baselines on TankDuel-v1 to train too (labels of :data:`V1_DEEP`; ``--quick``: 2,048
    steps on 16 arenas, 2 points of 2 rounds)."""
    extra: dict[str, Any] = {"deep_num_envs": num_envs} if num_envs is not None else {}
    flags = f" --num-envs {num_envs}" if num_envs is not None else ""
    if marl:
        extra["marl"] = tuple(marl)
        flags += f" --marl {','.join(label.lower() for label in marl)}"
        if quick:
            extra |= {"marl_steps": 2048, "marl_num_envs": 16, "marl_team_sizes": (1, 1)}
        if marl_steps is not None:
            extra["marl_steps"] = marl_steps
            flags += f" --marl-steps {marl_steps}"
    if v1:
        extra["v1"] = tuple(v1)
        flags += f" --v1 {','.join(V1_DEEP[label] for label in v1)}"
        if quick:
            extra |= {"v1_steps": 2048, "v1_num_envs": 16, "v1_checkpoints": 2, "v1_eval_rounds": 2}
        if v1_steps is not None:
            extra["v1_steps"] = v1_steps
            flags += f" --v1-steps {v1_steps}"
    experiment = Experiment("baselines", BaselinesConfig, run, markdown, plot)
    return experiment.reproduce(out_dir, quick=quick, seeds=seeds, workers=workers, extra=extra, flags=flags)
