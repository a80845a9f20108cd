"""What every reproduction shares: job seeding, a process pool with a progress bar, bootstrap statistics."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import sys
from collections.abc import Callable, Hashable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import astuple, dataclass, is_dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from tqdm import tqdm

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.experiments import _jobcache
from aemadm_arena.outputs import check_output_folder, recover, write_folder
from aemadm_arena.report.page import reproduction_page
from aemadm_arena.seeding import derive

__all__ = ["Summary", "at_least_one", "check_output_folder", "job_seed", "reproduce_with", "run_jobs", "summarize"]

J = TypeVar("J", bound=Hashable)
R = TypeVar("R")


def at_least_one(config: Any, *names: str) -> None:
    """Raise a ``ValueError`` naming the first of ``config``'s fields ``names`` that is below 1."""
    for name in names:
        if getattr(config, name) < 1:
            raise ArgumentValueError(f"{name} must be >= 1; got {getattr(config, name)}")


def job_seed(base_seed: int, job_key: Sequence[int]) -> int:
    """The seed of one job: ``SeedSequence(base_seed, spawn_key=job_key)``, never the worker or the order."""
    return derive(base_seed, job_key)


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the run in one line


def run_jobs(
    fn: Callable[[J], R], jobs: Sequence[J], *, workers: int | None = None, desc: str = "jobs"
) -> list[tuple[J, R]]:
    """Run ``fn`` on every job (in a process pool when ``workers > 1``); results sorted by job key.

    Inside a :func:`~aemadm_arena.experiments._jobcache.job_cache` block (every ``reproduce`` run), a job
    already finished by an earlier, stopped run is read back instead of run, and each job is kept as it
    finishes."""
    workers = (os.cpu_count() or 1) if workers is None else workers
    if workers < 1:
        raise ArgumentValueError(f"workers must be >= 1; got {workers}")
    folder = _jobcache.CURRENT.get()
    path = (
        (lambda job: folder / f"{desc}-{hashlib.sha256(repr(job).encode()).hexdigest()[:16]}.npz") if folder else None
    )
    kept = {job: _jobcache.load_kept(path(job)) for job in jobs} if path else {}
    results = {job: value for job, (found, value) in kept.items() if found}
    todo = [job for job in jobs if job not in results]
    bar = tqdm(total=len(jobs), initial=len(results), desc=desc, unit="run", leave=False, disable=None)

    def keep(job: J, result: R) -> None:
        nonlocal path
        results[job] = result
        if path:
            try:
                _jobcache.save(path(job), result)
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


@dataclass(frozen=True)
class Summary:
    """Median of a sample with a 95% percentile-bootstrap interval; ``inf`` marks runs that never converged."""

    median: float
    low: float
    high: float
    n: int
    n_finite: int

    def to_dict(self) -> dict[str, Any]:
        return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in self.__dict__.items()}

    def format(self, fmt: str = "{:.0f}") -> str:
        def show(x: float) -> str:
            return fmt.format(x) if np.isfinite(x) else "never"

        return f"{show(self.median)} [{show(self.low)}, {show(self.high)}]"


def summarize(values: Sequence[float], *, seed: int = 0, resamples: int = 2000) -> Summary:
    """Median and 95% bootstrap CI (percentile method, ``resamples`` draws from a seeded Generator)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        raise ArgumentValueError("values must not be empty")
    rng = np.random.default_rng(seed)
    medians = np.median(x[rng.integers(0, x.size, size=(resamples, x.size))], axis=1)
    low = np.quantile(medians, 0.025, method="lower")
    high = np.quantile(medians, 0.975, method="higher")
    return Summary(float(np.median(x)), float(low), float(high), int(x.size), int(np.isfinite(x).sum()))


def reproduce_with(
    name: str,
    config_type: Any,
    run: Callable[[Any], Any],
    markdown: Callable[[Any, str], str],
    plot: Callable[[Any, Path], list[Path]],
    out_dir: str | Path,
    *,
    quick: bool,
    seeds: int | None,
    workers: int | None,
) -> list[Path]:
    """What every ``reproduce`` does: check ``out_dir`` first, build the config (``config_type.smoke()`` or the
    full one, with the overrides), run, write ``NAME.json``, ``NAME.md`` and the plots (under ``figures/``)
    into a staging folder beside ``out_dir``, and swap it in only when everything is written. Finished
    jobs are kept beside ``out_dir`` until then (:mod:`aemadm_arena.experiments._jobcache`): the same
    command after a stop resumes."""
    out = check_output_folder(out_dir)
    recover(out)
    config = config_type.smoke() if quick else config_type()
    overrides = {k: v for k, v in {"seeds": seeds, "workers": workers}.items() if v is not None}
    config = replace(config, **overrides)
    with _jobcache.resuming(out, name, config) as cache:
        result = run(config)
    command = f"aemadm-arena reproduce {name}" + (" --quick" if quick else "") + (f" --seeds {seeds}" if seeds else "")

    def fill(staged: Path) -> list[str]:
        (staged / "figures").mkdir()
        data = json.dumps(result.to_json(), indent=2, sort_keys=True, allow_nan=False) + "\n"
        (staged / f"{name}.json").write_text(data)
        report = markdown(result, command)
        (staged / f"{name}.md").write_text(report + "\n")
        figures = [p.name for p in plot(result, staged / "figures")]
        reproduction_page(staged, name, report)
        return figures

    figures = write_folder(out, fill)
    shutil.rmtree(cache, ignore_errors=True)
    return [out / f"{name}.json", out / f"{name}.md", out / "index.html", *(out / "figures" / f for f in figures)]
