"""Schedules and the tournament loop: play what the store lacks, on local processes or Ray, store each match.

Round robin (no ``opponents``): every ordered pair of distinct entrants, each side once, x ``seeds``.
With ``opponents``: every entrant on blue against every opponent on red, x ``seeds`` (the paper's design:
learners against a fixed set of robots).

With ``sprt`` (one entrant, one opponent): one match, played round by round until the sequential test
decides or ``rounds`` run out (:mod:`.sprt`).

Workers only play; the parent alone writes the store, one transaction per finished match, in whatever
order matches finish. Since every match's seed comes from its entrants' labels and seed index, the store's
contents, and so the leaderboard, are the same for any backend, worker count and order of the entrant list;
rerun with more entrants on the same store, the tournament plays only the new pairings (a ladder).
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
import os
import shutil
import signal
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from aemadm_arena import _ray as _ray_pool
from aemadm_arena._validate import integer
from aemadm_arena.envs.tank_arena.replay import save_replay
from aemadm_arena.errors import ArenaError, ArgumentValueError
from aemadm_arena.tournament.entrants import Entrant, EntrantError, EntrantPlayError, check_builds, unique_labels
from aemadm_arena.tournament.match import (
    INTERRUPTED,
    ArenaConfig,
    MatchResult,
    MatchSpec,
    TimeLimits,
    noting_interrupts,
    play_match,
)
from aemadm_arena.tournament.records import TournamentRecord
from aemadm_arena.tournament.sprt import SPRT
from aemadm_arena.tournament.store import Store

__all__ = ["BACKENDS", "DEFAULT_DB", "TournamentConfig", "WorkerError", "run_tournament", "schedule"]

from aemadm_arena.paths import DEFAULT_DB

BACKENDS = _ray_pool.BACKENDS


@dataclass(frozen=True)
class TournamentConfig:
    """Everything that determines a tournament's results (backend and worker count do not)."""

    entrants: tuple[Entrant, ...]
    opponents: tuple[Entrant, ...] = ()
    arena: ArenaConfig = field(default_factory=ArenaConfig)
    rounds: int = 500
    seeds: int = 1
    seed: int = 0
    sprt: SPRT | None = None

    def __post_init__(self) -> None:
        integer(self.rounds, "rounds", minimum=1)
        if self.rounds > MAX_ROUNDS:
            raise ArgumentValueError(
                f"rounds must be at most {MAX_ROUNDS:,} a match (a match's rounds are held in memory until it is "
                f"stored; the paper plays 500); got {self.rounds:,}"
            )
        integer(self.seeds, "seeds", minimum=1)
        integer(self.seed, "seed", minimum=0)
        if not self.entrants:
            raise EntrantError("a tournament needs at least one entrant")
        if not self.opponents and len(self.entrants) < 2:
            raise EntrantError("a round robin needs at least two entrants (or give --opponents)")
        unique_labels([*self.entrants, *self.opponents])
        if self.sprt is not None and (len(self.entrants), len(self.opponents), self.seeds) != (1, 1, 1):
            raise EntrantError(
                "--sprt plays one entrant against one opponent in one match: give one --entrants, one "
                f"--opponents and --seeds 1; got {len(self.entrants)}, {len(self.opponents)} and {self.seeds}"
            )

    def describe(self) -> TournamentRecord:
        """The configuration a store is made for (compared on resume); entrants sorted by label, so the
        order they were listed in does not matter."""
        record: TournamentRecord = {
            "entrants": sorted((e.describe() for e in self.entrants), key=lambda d: d["label"]),
            "opponents": sorted((e.describe() for e in self.opponents), key=lambda d: d["label"]),
            "arena": self.arena.to_dict(),
            "rounds": self.rounds,
            "seeds": self.seeds,
            "seed": self.seed,
        }
        if self.sprt is not None:
            sprt = self.sprt
            record["sprt"] = {"elo0": sprt.elo0, "elo1": sprt.elo1, "alpha": sprt.alpha, "beta": sprt.beta}
        return record


def replays_folder(db: str | os.PathLike[str]) -> Path:
    """Where a store's replays go: ``DB.replays/`` beside it."""
    return Path(f"{os.fspath(db)}.replays")


def replay_path(db: str | os.PathLike[str], key_text: str) -> Path:
    """The replay file of one match (named by its key's digest; the key itself is inside)."""
    return replays_folder(db) / f"{hashlib.sha256(key_text.encode()).hexdigest()[:16]}.json"


def schedule(config: TournamentConfig) -> list[MatchSpec]:
    """Every match of the tournament, in key order (blue label, red label, seed index)."""
    reds = config.opponents or config.entrants
    pairs = [(blue, red) for blue in config.entrants for red in reds if blue.label != red.label]
    matches = [
        MatchSpec(s, blue, red, config.arena, config.rounds, config.seed, config.sprt)
        for blue, red in pairs
        for s in range(config.seeds)
    ]
    return sorted(matches, key=lambda m: m.key)


def check_entrants(config: TournamentConfig) -> None:
    """Build every entrant once for the arena's spaces, so a checkpoint made for another env or other
    shapes is refused before the store is touched, not in a worker."""
    sides = (("blue", config.entrants), ("red", config.opponents or config.entrants))
    for side, entrants in sides:
        agent = f"{side}_0"
        for entrant in entrants:
            check_builds(entrant, config.arena.spaces(agent, **{side: entrant}))


class WorkerError(ArenaError, RuntimeError):
    """A worker process died (killed, or out of memory); the matches finished before it are kept."""


def _init_worker(parent: int, inherited: tuple[int, ...]) -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle: it keeps what finished
    for fd in inherited:  # the store's lock: a worker outliving its parent must not keep the store locked
        with contextlib.suppress(OSError):
            os.close(fd)
    _die_with(parent)


def _die_with(parent: int) -> None:
    """End this process when ``parent`` dies, even by SIGKILL (Linux: PR_SET_PDEATHSIG; elsewhere a thread
    that polls the parent's pid)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(1, signal.SIGKILL, 0, 0, 0) != 0:  # 1 = PR_SET_PDEATHSIG
            raise OSError(ctypes.get_errno(), "prctl")
    except (OSError, AttributeError):
        import threading

        def watch() -> None:
            while os.getppid() == parent:
                time.sleep(0.5)
            os._exit(1)

        threading.Thread(target=watch, daemon=True).start()
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _play_many(specs: Sequence[MatchSpec]) -> list[MatchResult]:
    return [play_match(spec) for spec in specs]


def _local(specs: Sequence[MatchSpec], workers: int, inherited: tuple[int, ...] = ()) -> Iterator[MatchResult]:
    if workers == 1:
        for spec in specs:
            yield play_match(spec)
        return
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker, initargs=(os.getpid(), inherited))
    finished = False
    waiting = iter(specs)
    key_of: dict[Future[MatchResult], tuple[str, str, int]] = {}
    pending: set[Future[MatchResult]] = set()

    def submit() -> None:  # a few matches ahead of the workers, not the whole schedule at once
        for spec in itertools.islice(waiting, max(0, 4 * workers - len(pending))):
            future = pool.submit(play_match, spec)
            key_of[future] = spec.key
            pending.add(future)

    try:
        submit()
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            failed = None
            for future in sorted(done, key=lambda f: key_of[f]):
                if isinstance(future.exception(), BrokenProcessPool):
                    raise WorkerError(
                        "a worker process died (killed, or out of memory); every finished match is kept in the "
                        "store: rerun the same command to resume"
                    ) from None
                if future.exception() is None:
                    yield future.result()  # the good ones are stored before a failure stops the run
                elif failed is None:
                    failed = future.exception()
            if failed is not None:
                raise failed
            submit()
        finished = True
    finally:
        if not finished:  # interrupted: the matches in flight are lost anyway, so do not wait for them
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()
        pool.shutdown(wait=finished, cancel_futures=True)


def _ray(specs: Sequence[MatchSpec], workers: int, address: str | None) -> Iterator[MatchResult]:
    with _ray_pool.session(workers, address) as ray:
        remote = ray.remote(_play_many)
        chunk = max(1, len(specs) // (4 * workers))  # several short matches per task: Ray's per-task overhead
        refs = [remote.remote(list(specs[i : i + chunk])) for i in range(0, len(specs), chunk)]
        with contextlib.closing(_ray_pool.finished(ray, refs)) as finished:
            for _, results in finished:
                yield from results


#: the most rounds one match may have: its rows are held in memory until the match is stored
MAX_ROUNDS = 100_000
#: a rough speed for the plan's estimate: robot-rounds per worker-second of tabular learners in 1 v 1 matches
#: of 500-step rounds (benchmarks/bench_tournament.py measured 22 rounds/s of two robots on one worker; deep
#: policies and larger formations are slower, so the estimate is a floor)
ROBOT_ROUNDS_PER_WORKER_S = 40.0
#: the store's size per robot-round (its round row and its share of the match row), rounded up from the 132-166
#: bytes measured on synthetic stores (benchmarks/bench_leaderboard.py)
STORE_BYTES_PER_ROBOT_ROUND = 180


@dataclass(frozen=True)
class Plan:
    """What a tournament will play, known before anything is scheduled: matches, rounds, and rough cost."""

    matches: int
    rounds: int
    robots: int
    workers: int

    @classmethod
    def of(cls, config: TournamentConfig, workers: int) -> Plan:
        n, m = len(config.entrants), len(config.opponents)
        pairings = n * m if m else n * (n - 1)
        return cls(pairings * config.seeds, config.rounds, sum(config.arena.team_sizes), workers)

    @property
    def robot_rounds(self) -> int:
        return self.matches * self.rounds * self.robots

    def seconds(self) -> float:
        return self.robot_rounds / (ROBOT_ROUNDS_PER_WORKER_S * self.workers)

    def line(self) -> str:
        return (
            f"plan: {self.matches:,} matches of {self.rounds:,} rounds ({self.matches * self.rounds:,} rounds); "
            f"at least about {_duration(self.seconds())} on {self.workers} worker(s), a store of about "
            f"{_size(self.robot_rounds * STORE_BYTES_PER_ROBOT_ROUND)}"
        )

    def check_room(self, db: Path) -> None:
        """Refuse a plan whose store cannot fit on the disk that holds ``db`` (it could never finish)."""
        folder = db.parent
        while not folder.exists():
            folder = folder.parent
        needed, free = self.robot_rounds * STORE_BYTES_PER_ROBOT_ROUND, shutil.disk_usage(folder).free
        if needed > free:
            raise ArgumentValueError(
                f"this tournament cannot finish on this disk: its store needs about {_size(needed)}, "
                f"{_size(free)} are free at {str(folder)!r}; play fewer matches, rounds or seeds, or use another --db"
            )


def _size(n: float) -> str:
    for unit in ("bytes", "KB", "MB", "GB", "TB"):
        if n < 1000 or unit == "TB":
            return f"{n:,.0f} {unit}" if unit == "bytes" else f"{n:,.1f} {unit}"
        n /= 1000
    raise AssertionError


def run_tournament(
    config: TournamentConfig,
    db: str | os.PathLike[str] = DEFAULT_DB,
    *,
    workers: int = 1,
    backend: str = "local",
    address: str | None = None,
    progress: bool = True,
    on_match: Callable[[MatchResult], None] | None = None,
    log: Callable[[str], None] | None = None,
    record: int = 0,
    limits: TimeLimits | None = None,
    drop: Sequence[str] = (),
) -> tuple[int, int]:
    """Play every match the store at ``db`` lacks; returns ``(played now, total)``.

    ``log`` gets a line on a ladder (the entrants this run adds, the matches already played). Progress is a
    bar on a terminal, else a line on stderr every tenth of the run (or minute) with the time left.
    A ``KeyboardInterrupt`` stops the run after closing the store: every finished match is kept, and
    rerunning the same call resumes. A failing entrant stops it with an :class:`EntrantError` naming the
    entrant; every match finished before is kept.

    ``record`` keeps the first ``record`` rounds of every match played now as a replay file in
    :func:`replays_folder` (one per match); recording changes no result. ``limits``: the moves' and matches'
    time limits (:class:`~aemadm_arena.tournament.match.TimeLimits`; default 10 s a move of an outside
    entrant, 60 s a round of a match); a limit changes no result, it only stops a match that passes it.
    ``drop``: stored entrants to remove first, with their matches (the way on after a broken entrant).
    """
    workers = integer(workers, "workers", minimum=1)
    record = integer(record, "record", minimum=0)
    if backend not in BACKENDS:
        raise ArgumentValueError(f"backend must be one of {', '.join(BACKENDS)}; got {backend!r}")
    plan = Plan.of(config, workers)
    if log is not None:
        log(plan.line())  # at once, before the schedule of a large tournament is built
    plan.check_room(Path(db))
    matches = schedule(config)
    check_entrants(config)
    with Store(db, config.describe(), drop=drop) as store, noting_interrupts():
        if drop and log is not None:
            log(
                f"dropped {', '.join(repr(d) for d in drop)} from {str(db)!r} with the {store.dropped} match(es) played"
            )
        done = store.finished()
        limits = limits if limits is not None else TimeLimits()
        todo = [replace(m, record=record, limits=limits) for m in matches if m.key_text not in done]
        by_key = {m.key_text: m for m in todo}
        if store.replayed and log is not None:
            key, what = next(iter(sorted(store.replayed.items())))
            log(f"{len(store.replayed)} stored match(es) failed their check and are played again (match {key} {what})")
        if store.added and log is not None:
            log(
                f"ladder: {', '.join(repr(a) for a in store.added)} added to {str(db)!r}; "
                f"{len(matches) - len(todo)} of {len(matches)} matches were already played, {len(todo)} to play"
            )
        bar = _progress(len(matches), len(matches) - len(todo), progress)
        results = _local(todo, workers, store.inherited_fds) if backend == "local" else _ray(todo, workers, address)
        played = 0
        try:
            for result in _saying_what_is_kept(results, lambda: len(store.finished()), db):
                spec = by_key[result["key"]]
                if "replay" in result:
                    save_replay(replay_path(db, result["key"]), [result["replay"]])
                store.add_match(
                    result["key"], spec.blue.label, spec.red.label, spec.seed_index, result["wall_s"], result["rows"]
                )
                played += 1
                bar.update()
                if on_match is not None:
                    on_match(result)
                if INTERRUPTED.is_set():  # swallowed by a C callback during the match just kept
                    raise KeyboardInterrupt
        finally:
            bar.close()
            close = getattr(results, "close", None)
            if close is not None:
                close()
    return played, len(matches)


def _saying_what_is_kept(results: Iterator[MatchResult], kept: Callable[[], int], db: Any) -> Iterator[MatchResult]:
    """The results; an entrant's failure is told again with what the store keeps and the way on."""
    try:
        yield from results
    except EntrantPlayError as failure:
        way_on = (
            f"; to go on without it, rerun without {failure.label!r} and add --drop {failure.label}"
            if failure.label is not None
            else ""
        )
        raise type(failure)(
            f"{failure}; {kept()} finished match(es) are kept in {str(db)!r}{way_on}", failure.label
        ) from None


class _Lines:
    """Progress for a redirected stderr: a line every tenth of the run or every minute, with the time left."""

    def __init__(self, total: int, initial: int) -> None:
        self.total, self.n, self.start_n = total, initial, initial
        self.start = self.last = time.monotonic()
        self.every = max(1, (total - initial) // 10)

    def update(self) -> None:
        self.n += 1
        now = time.monotonic()
        if (self.n - self.start_n) % self.every and now - self.last < 60 and self.n < self.total:
            return
        self.last = now
        rate = (self.n - self.start_n) / max(now - self.start, 1e-9)
        left = (self.total - self.n) / rate if rate > 0 else float("inf")
        print(
            f"matches: {self.n}/{self.total} ({100 * self.n / self.total:.0f}%), {now - self.start:.0f} s elapsed, "
            f"about {_duration(left)} left",
            file=sys.stderr,
            flush=True,
        )

    def close(self) -> None:
        pass


def _duration(seconds: float) -> str:
    if seconds == float("inf"):
        return "? s"
    if seconds >= 86_400:
        days = seconds / 86_400
        return f"{days / 365.25:,.1f} years" if days >= 365.25 else f"{days:,.1f} days"
    hours, rest = divmod(round(seconds), 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours} h {minutes} min"
    return f"{minutes} min {secs} s" if minutes else f"{secs} s"


def _progress(total: int, initial: int, enabled: bool) -> Any:
    if not enabled:
        return tqdm(total=total, initial=initial, disable=True)
    if sys.stderr.isatty():
        return tqdm(total=total, initial=initial, desc="matches", unit="match")
    return _Lines(total, initial)
