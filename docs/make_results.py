"""Copy the reports that ``aemadm-arena reproduce`` wrote under docs/results/ into docs/RESULTS.md.

    aemadm-arena reproduce migration --out docs/results   # (and wmr, ...): writes docs/results/NAME/
    python docs/make_results.py

Each report sits between ``<!-- reproduce:NAME -->`` and ``<!-- /reproduce:NAME -->`` markers, its figure
links pointed at docs/results/NAME/figures/; nothing else is touched. Every number and verdict in those
sections is the reproduction's own output. Each committed result folder also gets the ``index.html`` that
``reproduce`` writes (for results made before it did).

The deep baselines' hyperparameter searches (``python -m aemadm_arena.experiments.search ALGORITHM --out
docs/results/search``) go between ``<!-- search:ALGORITHM -->`` markers when they have been run.

The evaluation suite's reference table (shipped in the package, made by ``python -m
aemadm_arena.evaluation.make table``) goes between ``<!-- reference-table -->`` markers, its figures into
docs/results/evaluation/figures/.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

DOCS = Path(__file__).parent
REPORTS = ("migration", "wmr", "confrontation", "transfer", "baselines")


def section(name: str) -> str | None:
    """The report of ``name`` as it appears in RESULTS.md, or None if it has not been run."""
    path = DOCS / "results" / name / f"{name}.md"
    if not path.exists():
        return None
    return path.read_text().strip().replace("](figures/", f"](results/{name}/figures/")


SEARCHES = ("ppo", "dqn", "maskable-ppo")
STAGES = (
    "search",
    "confirm",
    "budget",
)  # a screen in search/ALGORITHM; a confirmation, a budget probe in ALGORITHM-STAGE


def search_folder(algorithm: str, stage: str = "search") -> Path:
    return DOCS / "results" / "search" / (algorithm if stage == "search" else f"{algorithm}-{stage}")


def search_section(algorithm: str, stage: str = "search") -> str | None:
    """The hyperparameter screen (or its confirmation) of ``algorithm`` as it appears in RESULTS.md, or None
    if it has not been run."""
    path = search_folder(algorithm, stage) / f"{stage}.md"
    return path.read_text().strip().replace("## ", "### ", 1) if path.exists() else None


def reference_section() -> str:
    """The reference table as it appears in RESULTS.md (its figures are written by :func:`reference_figures`)."""
    from aemadm_arena.evaluation import reference_table_path
    from aemadm_arena.evaluation.report import table_markdown

    table = json.loads(reference_table_path("arena-v0").read_text())
    figures = "\n".join(
        f"![{alt}](results/evaluation/figures/{name}.png)"
        for name, alt in (
            ("aggregates", "IQM, mean and optimality gap of every agent with 95% intervals"),
            ("performance_profiles", "performance profiles: the fraction of runs scoring above each threshold"),
            ("probability_of_improvement", "P(row agent > column agent) for every pair"),
        )
    )
    return table_markdown(table) + "\n\n" + figures


def reference_figures() -> None:
    from aemadm_arena.evaluation import reference_table_path
    from aemadm_arena.evaluation.report import plot_table

    folder = DOCS / "results" / "evaluation" / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    plot_table(json.loads(reference_table_path("arena-v0").read_text()), folder)


def _pages() -> None:
    from aemadm_arena.report.page import reproduction_page

    for name in REPORTS:
        report = DOCS / "results" / name / f"{name}.md"
        if report.exists():
            reproduction_page(report.parent, name, report.read_text().strip())


def _replace(text: str, begin: str, end: str, body: str) -> str:
    if begin not in text:
        raise SystemExit(f"docs/RESULTS.md has no {begin} marker")
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.DOTALL)
    return pattern.sub(lambda _, r=f"{begin}\n{body}\n{end}": r, text)


def main() -> None:
    path = DOCS / "RESULTS.md"
    text = path.read_text()
    text = _replace(text, "<!-- reference-table -->", "<!-- /reference-table -->", reference_section())
    reference_figures()
    _pages()
    for name in REPORTS:
        body = section(name)
        if body is not None:
            text = _replace(text, f"<!-- reproduce:{name} -->", f"<!-- /reproduce:{name} -->", body)
    for algorithm in SEARCHES:
        for stage in STAGES:
            body = search_section(algorithm, stage)
            if body is not None:
                text = _replace(text, f"<!-- {stage}:{algorithm} -->", f"<!-- /{stage}:{algorithm} -->", body)
    path.write_text(text)


if __name__ == "__main__":
    main()
