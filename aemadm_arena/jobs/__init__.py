"""Jobs run in a process pool with a progress bar, results sorted by job key, finished jobs kept for resuming.

Below the experiments and the evaluation suite, which both run their jobs through :func:`run_jobs`; inside a
:func:`aemadm_arena.jobs.cache.resuming` block a stopped run resumes where it was.
"""

from __future__ import annotations

import hashlib
import os
import signal
import sys
from collections.abc import Callable, Hashable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import astuple, is_dataclass
from typing import Any, TypeVar

from tqdm import tqdm

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.jobs import cache

__all__ = ["run_jobs"]

J = TypeVar("J", bound=Hashable)
R = TypeVar("R")


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    torch = sys.modules.get("torch")
    if torch is not None:  # forked from a parent that ran torch: its OpenMP pool is not fork-safe, one thread is
        torch.set_num_threads(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the run in one line


def run_jobs(
    fn: Callable[[J], R], jobs: Sequence[J], *, workers: int | None = None, desc: str = "jobs"
) -> list[tuple[J, R]]:
    """Run ``fn`` on every job (in a process pool when ``workers > 1``); results sorted by job key.

    Inside a :func:`~aemadm_arena.jobs.cache.job_cache` block (every ``reproduce`` run), a job
    already finished by an earlier, stopped run is read back instead of run, and each job is kept as it
    finishes."""
    workers = (os.cpu_count() or 1) if workers is None else workers
    if workers < 1:
        raise ArgumentValueError(f"workers must be >= 1; got {workers}")
    folder = cache.CURRENT.get()
    path = (
        (lambda job: folder / f"{desc}-{hashlib.sha256(repr(job).encode()).hexdigest()[:16]}.npz") if folder else None
    )
    kept = {job: cache.load_kept(path(job)) for job in jobs} if path else {}
    results = {job: value for job, (found, value) in kept.items() if found}
    todo = [job for job in jobs if job not in results]
    bar = tqdm(total=len(jobs), initial=len(results), desc=desc, unit="run", leave=False, disable=None)

    def keep(job: J, result: R) -> None:
        nonlocal path
        results[job] = result
        if path:
            try:
                cache.save(path(job), result)
            except TypeError as error:  # said once, and the run goes on: only resuming is lost
                tqdm.write(f"{desc}: finished jobs are not kept for resuming ({error})", file=sys.stderr)
                path = None
        bar.update()

    if workers == 1:
        for job in todo:
            keep(job, fn(job))
    else:
        with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker) as pool:
            futures = {pool.submit(fn, job): job for job in todo}
            for future in as_completed(futures):
                keep(futures[future], future.result())
    bar.close()
    return sorted(results.items(), key=lambda item: _order(item[0]))


def _order(job: Any) -> Any:
    """A job's place in the results: a tuple job by itself, a typed one by its kind, then its fields."""
    return (type(job).__name__, *astuple(job)) if is_dataclass(job) and not isinstance(job, type) else job
