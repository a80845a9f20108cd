"""Copy the reports that ``aemadm-arena reproduce`` wrote under docs/results/ into docs/RESULTS.md.

    aemadm-arena reproduce migration --out docs/results   # (and wmr, ...): writes docs/results/NAME/
    python docs/make_results.py

Each report sits between ``<!-- reproduce:NAME -->`` and ``<!-- /reproduce:NAME -->`` markers, its figure
links pointed at docs/results/NAME/figures/; nothing else is touched. Every number and verdict in those
sections is the reproduction's own output.
"""

from __future__ import annotations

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


def main() -> None:
    path = DOCS / "RESULTS.md"
    text = path.read_text()
    for name in REPORTS:
        body = section(name)
        if body is None:
            continue
        begin, end = f"<!-- reproduce:{name} -->", f"<!-- /reproduce:{name} -->"
        if begin not in text:
            raise SystemExit(f"docs/RESULTS.md has no {begin} marker")
        pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.DOTALL)
        replacement = f"{begin}\n{body}\n{end}"
        text = pattern.sub(lambda _, r=replacement: r, text)
    path.write_text(text)


if __name__ == "__main__":
    main()
