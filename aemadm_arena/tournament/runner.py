"""Schedules and the tournament loop: play what the store lacks, on local processes or Ray, store each match.

Round robin (no ``opponents``): every ordered pair of distinct entrants, each side once, x ``seeds``.
With ``opponents``: every entrant on blue against every opponent on red, x ``seeds`` (the paper's design:
learners against a fixed set of robots).

Workers only play; the parent alone writes the store, one transaction per finished match, in whatever
order matches finish. Since every match's seed comes from its key, the store's contents, and so the
leaderboard, are the same for any backend and worker count.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from aemadm_arena._validate import integer
from aemadm_arena.tournament.entrants import Entrant, EntrantError, unique_labels
from aemadm_arena.tournament.match import ArenaConfig, MatchSpec, play_match
from aemadm_arena.tournament.store import Store

__all__ = ["BACKENDS", "DEFAULT_DB", "TournamentConfig", "run_tournament", "schedule"]

DEFAULT_DB = Path("results/tournament.sqlite")
BACKENDS = ("local", "ray")


@dataclass(frozen=True)
class TournamentConfig:
    """Everything that determines a tournament's results (backend and worker count do not)."""

    entrants: tuple[Entrant, ...]
    opponents: tuple[Entrant, ...] = ()
    arena: ArenaConfig = field(default_factory=ArenaConfig)
    rounds: int = 500
    seeds: int = 1
    seed: int = 0

    def __post_init__(self) -> None:
        integer(self.rounds, "rounds", minimum=1)
        integer(self.seeds, "seeds", minimum=1)
        integer(self.seed, "seed", minimum=0)
        if not self.entrants:
            raise EntrantError("a tournament needs at least one entrant")
        if not self.opponents and len(self.entrants) < 2:
            raise EntrantError("a round robin needs at least two entrants (or give --opponents)")
        unique_labels([*self.entrants, *self.opponents])

    def describe(self) -> dict[str, Any]:
        """The configuration a store is made for (compared on resume)."""
        return {
            "entrants": [e.describe() for e in self.entrants],
            "opponents": [e.describe() for e in self.opponents],
            "arena": self.arena.to_dict(),
            "rounds": self.rounds,
            "seeds": self.seeds,
            "seed": self.seed,
        }


def schedule(config: TournamentConfig) -> list[MatchSpec]:
    """Every match of the tournament, in key order."""
    if config.opponents:
        pairs = [(i, j) for i in range(len(config.entrants)) for j in range(len(config.opponents))]
        red_of = config.opponents
    else:
        n = len(config.entrants)
        pairs = [(i, j) for i in range(n) for j in range(n) if i != j]
        red_of = config.entrants
    return [
        MatchSpec((i, j, s), config.entrants[i], red_of[j], config.arena, config.rounds, config.seed)
        for i, j in pairs
        for s in range(config.seeds)
    ]


def check_entrants(config: TournamentConfig) -> None:
    """Build every entrant once for the arena's spaces, so a checkpoint made for another env or other
    shapes is refused before the store is touched, not in a worker."""
    sides = (("blue", config.entrants), ("red", config.opponents or config.entrants))
    for side, entrants in sides:
        agent = f"{side}_0"
        for entrant in entrants:
            env = config.arena.make(**{side: entrant})
            entrant.build(env.observation_space(agent), env.action_space(agent), seed=0)
            env.close()


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle: it keeps what finished


def _play_many(specs: Sequence[MatchSpec]) -> list[dict[str, Any]]:
    return [play_match(spec) for spec in specs]


def _local(specs: Sequence[MatchSpec], workers: int) -> Iterator[dict[str, Any]]:
    if workers == 1:
        for spec in specs:
            yield play_match(spec)
        return
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker)
    finished = False
    try:
        pending: set[Future[dict[str, Any]]] = {pool.submit(play_match, spec) for spec in specs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: f.result()["key"]):
                yield future.result()
        finished = True
    finally:
        if not finished:  # interrupted: the matches in flight are lost anyway, so do not wait for them
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()
        pool.shutdown(wait=finished, cancel_futures=True)


def _ray(specs: Sequence[MatchSpec], workers: int, address: str | None) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise EntrantError("--backend ray needs Ray: pip install 'aemadm-arena[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        import aemadm_arena

        address = address or os.environ.get("RAY_ADDRESS")
        ray.init(
            address=address,
            include_dashboard=False,
            log_to_driver=False,
            # other hosts get this package's code (the installed or the working copy) and one thread each
            runtime_env={"py_modules": [str(Path(aemadm_arena.__file__).parent)], "env_vars": {"OMP_NUM_THREADS": "1"}},
            num_cpus=None if address else workers,
        )
    remote = ray.remote(_play_many)
    chunk = max(1, len(specs) // (4 * workers))  # several short matches per task: Ray's per-task overhead
    refs = [remote.remote(list(specs[i : i + chunk])) for i in range(0, len(specs), chunk)]
    try:
        while refs:
            done, refs = ray.wait(refs, num_returns=1)
            yield from ray.get(done[0])
    finally:
        for ref in refs:
            ray.cancel(ref, force=True)
        if started_here:
            ray.shutdown()


def run_tournament(
    config: TournamentConfig,
    db: str | os.PathLike[str] = DEFAULT_DB,
    *,
    workers: int = 1,
    backend: str = "local",
    address: str | None = None,
    progress: bool = True,
    on_match: Callable[[dict[str, Any]], None] | None = None,
) -> tuple[int, int]:
    """Play every match the store at ``db`` lacks; returns ``(played now, total)``.

    A ``KeyboardInterrupt`` stops the run after closing the store: every finished match is kept, and
    rerunning the same call resumes.
    """
    workers = integer(workers, "workers", minimum=1)
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {', '.join(BACKENDS)}; got {backend!r}")
    matches = schedule(config)
    check_entrants(config)
    with Store(db, config.describe()) as store:
        done = store.finished()
        todo = [m for m in matches if m.key_text not in done]
        by_key = {m.key_text: m for m in todo}
        bar = tqdm(
            total=len(matches),
            initial=len(matches) - len(todo),
            desc="matches",
            unit="match",
            disable=not progress or None,
        )
        results = _local(todo, workers) if backend == "local" else _ray(todo, workers, address)
        played = 0
        try:
            for result in results:
                spec = by_key[result["key"]]
                store.add_match(
                    result["key"], spec.blue.label, spec.red.label, spec.key[2], result["wall_s"], result["rows"]
                )
                played += 1
                bar.update()
                if on_match is not None:
                    on_match(result)
        finally:
            bar.close()
            close = getattr(results, "close", None)
            if close is not None:
                close()
    return played, len(matches)
