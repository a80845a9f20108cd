"""Keep the results pages in step with the results: the reference table's section and figures, and the pages of
the committed reproductions.

    aemadm-arena reproduce migration --out docs/results   # (and wmr, ...): writes docs/results/NAME/
    python docs/make_results.py

The reports themselves are linked from docs/results/index.md, not copied: each is the markdown `reproduce`
wrote, beside its JSON and figures. The evaluation suite's reference table (shipped in the package, made by
``python -m aemadm_arena.evaluation.make table``) is generated into docs/evaluation.md between
``<!-- reference-table -->`` markers, its figures into docs/results/evaluation/figures/. Each committed result
folder also gets the ``index.html`` that ``reproduce`` writes (for results made before it did).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

DOCS = Path(__file__).parent
REPORTS = ("migration", "wmr", "confrontation", "transfer", "baselines")
SEARCHES = ("ppo", "dqn", "maskable-ppo")
STAGES = ("search", "confirm", "budget")  # a screen in search/ALGORITHM; a confirmation, a probe in ALGORITHM-STAGE
PAGE = DOCS / "evaluation.md"


def report(name: str) -> Path:
    """Where the report of ``name`` lies (linked from the results page)."""
    return DOCS / "results" / name / f"{name}.md"


def search_folder(algorithm: str, stage: str = "search") -> Path:
    return DOCS / "results" / "search" / (algorithm if stage == "search" else f"{algorithm}-{stage}")


#: each suite's table: its markers on the evaluation page and its figures' folder under docs/
TABLES = {
    "arena-v0": ("reference-table", "results/evaluation/figures"),
    "arena-v1": ("reference-table arena-v1", "results/evaluation-v1/figures"),
}


def reference_section(suite: str = "arena-v0") -> str:
    """The reference table as it appears on the evaluation page (its figures: :func:`reference_figures`)."""
    from aemadm_arena.evaluation import reference_table_path
    from aemadm_arena.evaluation.report import table_markdown

    table = json.loads(reference_table_path(suite).read_text())
    folder = TABLES[suite][1]
    figures = "\n".join(
        f"![{alt}]({folder}/{name}.png)"
        for name, alt in (
            ("aggregates", "IQM, mean and optimality gap of every agent with 95% intervals"),
            ("performance_profiles", "performance profiles: the fraction of runs scoring above each threshold"),
            ("probability_of_improvement", "P(row agent > column agent) for every pair"),
        )
    )
    return table_markdown(table) + "\n\n" + figures


def markers(suite: str) -> tuple[str, str]:
    name = TABLES[suite][0]
    return f"<!-- {name} -->", f"<!-- /{name} -->"


def reference_figures(suite: str = "arena-v0") -> None:
    from aemadm_arena.evaluation import reference_table_path
    from aemadm_arena.evaluation.report import plot_table

    folder = DOCS / TABLES[suite][1]
    folder.mkdir(parents=True, exist_ok=True)
    plot_table(json.loads(reference_table_path(suite).read_text()), folder)


def _pages() -> None:
    from aemadm_arena.report.page import reproduction_page

    for name in REPORTS:
        if report(name).exists():
            reproduction_page(report(name).parent, name, report(name).read_text().strip())


def main() -> None:
    from aemadm_arena.evaluation import reference_table_path

    text = PAGE.read_text()
    for suite in TABLES:
        if not reference_table_path(suite).exists():
            continue
        begin, end = markers(suite)
        if begin not in text:
            raise SystemExit(f"{PAGE} has no {begin} marker")
        body = f"{begin}\n{reference_section(suite)}\n{end}"
        text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _, body=body: body, text, flags=re.S)
        reference_figures(suite)
    PAGE.write_text(text)
    _pages()


if __name__ == "__main__":
    main()
