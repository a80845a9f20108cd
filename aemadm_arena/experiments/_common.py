"""What every reproduction shares: job seeding, the reproduce driver, bootstrap statistics."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.jobs import cache as jobcache
from aemadm_arena.outputs import check_output_folder, recover, write_folder
from aemadm_arena.report.page import reproduction_page
from aemadm_arena.seeding import derive
from aemadm_arena.statistics import SUMMARIES, median_interval

__all__ = ["Experiment", "Summary", "at_least_one", "job_seed", "summarize"]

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


def summarize(values: Sequence[float], *, seed: int = 0) -> Summary:
    """Median and 95% bootstrap CI (:data:`~aemadm_arena.statistics.SUMMARIES`); ``inf`` marks a run that
    never converged."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        raise ArgumentValueError("values must not be empty")
    interval = median_interval(x, seed=seed, bootstrap=SUMMARIES)
    low, high = interval.bounds()
    return Summary(interval.value, low, high, int(x.size), int(np.isfinite(x).sum()))


@dataclass(frozen=True)
class Experiment:
    """A figure's experiment: its name, its config type (with a ``smoke()`` for ``--quick``), how it runs, how
    its report and its figures are made from the result."""

    name: str
    config_type: Any
    run: Callable[[Any], Any]
    markdown: Callable[[Any, str], str]
    plot: Callable[[Any, Path], list[Path]]

    def reproduce(
        self,
        out_dir: str | Path,
        *,
        quick: bool = False,
        seeds: int | None = None,
        workers: int | None = None,
        extra: dict[str, Any] | None = None,
        flags: str = "",
    ) -> list[Path]:
        """Run the experiment and write ``NAME.json``, ``NAME.md`` and its figures (under ``figures/``) to
        ``out_dir``: check ``out_dir`` first, build the config (``config_type.smoke()`` or the full one, with
        the overrides and ``extra``), run, write into a staging folder beside ``out_dir``, and swap it in only
        when everything is written. Finished jobs are kept beside ``out_dir`` until then
        (:mod:`aemadm_arena.jobs.cache`): the same command after a stop resumes. ``flags``: the command's
        flags beyond ``--quick`` and ``--seeds``, for the report's provenance."""
        name, run, markdown, plot = self.name, self.run, self.markdown, self.plot
        out = check_output_folder(out_dir)
        recover(out)
        config = self.config_type.smoke() if quick else self.config_type()
        overrides = {k: v for k, v in {"seeds": seeds, "workers": workers}.items() if v is not None}
        config = replace(config, **overrides, **(extra or {}))
        with jobcache.resuming(out, name, config) as cache:
            result = run(config)
        command = f"aemadm-arena reproduce {name}" + (" --quick" if quick else "")
        command += (f" --seeds {seeds}" if seeds else "") + flags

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
