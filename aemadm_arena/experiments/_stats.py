"""The reproductions' verdict text: a paper's claim judged, a table of comparisons, the smoke-run banner.

The numbers (the rank tests, the bootstrap intervals, Holm's correction) are :mod:`aemadm_arena.statistics`'s;
no verdict is typed by hand anywhere in the reports: each is made here or by
:meth:`~aemadm_arena.statistics.Comparison.verdict`.
"""

from __future__ import annotations

from collections.abc import Sequence

from aemadm_arena.statistics import Comparison

__all__ = ["claim", "smoke_banner", "table"]


def claim(
    text: str,
    comparison: Comparison,
    *,
    unit: str,
    quick: bool = False,
    higher_is_better: bool = False,
    digits: int = 1,
) -> str:
    """A paper's claim "``a`` is better than ``b``" judged by ``comparison``: reproduced, contradicted or not shown."""
    if not comparison.significant:
        head = "Too few runs to tell" if quick else "Not reproduced (no difference shown)"
    elif comparison.better(higher_is_better):
        head = "Reproduced"
    else:
        head = "Contradicted (the opposite holds)"
    return f"**{head}:** {text} ({comparison.evidence(unit, digits)})."


def table(
    comparisons: Sequence[Comparison],
    *,
    unit: str,
    quick: bool = False,
    lower: str = "faster",
    higher: str = "slower",
    digits: int = 1,
) -> list[str]:
    """Markdown rows: each comparison's difference, CI, p-values and outcome."""
    rows = [
        f"| comparison | difference ({unit}) [95% CI] | test | n | p | Holm p | outcome |",
        "|---|---|---|---|---|---|---|",
    ]
    d = f"+.{digits}f"
    for c in comparisons:
        holm_p = "-" if c.p_holm is None else f"{c.p_holm:.3g}"
        rows.append(
            f"| {c.a} vs {c.b} | {c.difference:{d}} [{c.low:{d}}, {c.high:{d}}] | {c.test} | {c.n} | "
            f"{c.p:.3g} | {holm_p} | {c.outcome(quick=quick, lower=lower, higher=higher)} |"
        )
    return rows


def smoke_banner(command: str) -> str:
    """The first line of every ``--quick`` report."""
    return (
        f"> **Smoke run** (`{command}`): few seeds and short budgets, to check that everything runs. Its numbers "
        "are shown, but a verdict is given only where a test is significant; otherwise it says "
        '"too few runs to tell". The full run\'s report is the one to read.'
    )
