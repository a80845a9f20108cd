"""A standard evaluation: an entrant scored on a fixed, versioned suite of tank-arena scenarios.

```python
from aemadm_arena.evaluation import evaluate

result = evaluate("ae-madm", "arena-v0", seed=0, quick=True)
print(result.to_json()["aggregates"]["iqm"])
```

The suites (:mod:`~aemadm_arena.evaluation.suite`), the run (:mod:`~aemadm_arena.evaluation.run`), the
aggregates after rliable (:mod:`~aemadm_arena.evaluation.aggregate`), the shipped reference table and
``--against`` (:mod:`~aemadm_arena.evaluation.reference`), and its report (:mod:`~aemadm_arena.evaluation.report`).
"""

from aemadm_arena.evaluation.reference import reference_table_path
from aemadm_arena.evaluation.run import SCHEMA, Evaluation, evaluate
from aemadm_arena.evaluation.suite import REFERENCE_POLICIES, SUITES, Protocol, Scenario, Suite, get_suite

__all__ = [
    "REFERENCE_POLICIES",
    "SCHEMA",
    "SUITES",
    "Evaluation",
    "Protocol",
    "Scenario",
    "Suite",
    "evaluate",
    "get_suite",
    "reference_table_path",
]
