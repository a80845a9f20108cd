"""Jobs run in a process pool with a progress bar, results sorted by job key, finished jobs kept for resuming.

Below the experiments and the evaluation suite, which both run their jobs through :func:`run_jobs`; inside a
:func:`aemadm_arena.jobs.cache.resuming` block a stopped run resumes where it was. Inside a :func:`backend`
block (``reproduce --backend ray``) the jobs run as Ray tasks, on this machine or a cluster; a job's result
depends on the job alone, so the results are the same on either backend and for any worker count.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import signal
import sys
from collections.abc import Callable, Hashable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextvars import ContextVar
from dataclasses import astuple, is_dataclass
from typing import Any, TypeVar

from tqdm import tqdm

from aemadm_arena import _ray
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.jobs import cache

__all__ = ["BACKENDS", "backend", "run_jobs"]

BACKENDS = _ray.BACKENDS
_RAY: ContextVar[Any] = ContextVar("ray_backend", default=None)  # the ray module inside a backend("ray") block

J = TypeVar("J", bound=Hashable)
R = TypeVar("R")


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    torch = sys.modules.get("torch")
    if torch is not None:  # forked from a parent that ran torch: its OpenMP pool is not fork-safe, one thread is
        torch.set_num_threads(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the run in one line


@contextlib.contextmanager
def backend(name: str, *, workers: int | None = None, address: str | None = None) -> Iterator[None]:
    """Run every :func:`run_jobs` inside on ``name``: ``"local"`` processes (the default), or ``"ray"``, a
    local Ray of ``workers`` CPUs (default: all cores) or the cluster at ``address`` (or ``RAY_ADDRESS``),
    started once for the whole block."""
    if name not in BACKENDS:
        raise ArgumentValueError(f"backend must be one of {', '.join(BACKENDS)}; got {name!r}")
    if name == "local":
        if address is not None:
            raise ArgumentValueError("address is for the ray backend")
        yield
        return
    with _ray.session((os.cpu_count() or 1) if workers is None else workers, address) as ray:
        token = _RAY.set(ray)
        try:
            yield
        finally:
            _RAY.reset(token)


def run_jobs(
    fn: Callable[[J], R], jobs: Sequence[J], *, workers: int | None = None, desc: str = "jobs"
) -> list[tuple[J, R]]:
    """Run ``fn`` on every job (in a process pool when ``workers > 1``, as Ray tasks inside a
    :func:`backend` ``"ray"`` block); results sorted by job key.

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

    ray = _RAY.get()
    if ray is not None:  # the block's session decides how many run at once
        remote, shared = ray.remote(_call), ray.put(fn)  # fn is sent once, not with every task
        with contextlib.closing(_ray.finished(ray, [remote.remote(shared, job) for job in todo])) as done:
            for i, result in done:
                keep(todo[i], result)
    elif workers == 1:
        for job in todo:
            keep(job, fn(job))
    else:
        with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker) as pool:
            futures = {pool.submit(fn, job): job for job in todo}
            for future in as_completed(futures):
                keep(futures[future], future.result())
    bar.close()
    return sorted(results.items(), key=lambda item: _order(item[0]))


def _call(fn: Callable[[J], R], job: J) -> R:
    return fn(job)


def _order(job: Any) -> Any:
    """A job's place in the results: a tuple job by itself, a typed one by its kind, then its fields."""
    return (type(job).__name__, *astuple(job)) if is_dataclass(job) and not isinstance(job, type) else job
