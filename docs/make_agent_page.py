"""Write docs/agents.md: every registered agent, its kind and its parameters with their defaults.

python docs/make_agent_page.py
"""

from __future__ import annotations

from pathlib import Path

import aemadm_arena.agents as agents
from aemadm_arena.agents.params import table

PATH = Path(__file__).parent / "agents.md"


def page() -> str:
    lines = [
        "<!-- made by docs/make_agent_page.py from the agent registry; edit the agents instead -->",
        "# Agents",
        "",
        "Every name of the registry (`aemadm_arena.agents.make(name, ...)`, the CLI's entrant specs), what it is,",
        "and its parameters with their defaults. Set a parameter as `name:key=value` in an entrant spec, or as a",
        "keyword of `make`. Strategy parameters (epsilon, temperatures, `h_c`, ...) are documented in",
        "`aemadm_arena.exploration`, the MADM ones in `aemadm_arena.agents.MADMAgent`.",
        "",
        "| name | kind | class | parameters (defaults) |",
        "|---|---|---|---|",
    ]
    for name in agents.names():
        info = agents.describe(name)
        params = ", ".join(f"`{k}={v!r}`" for k, v in info["params"].items()) or "-"
        lines.append(f"| `{name}` | {info['kind']} | `{info['class']}` | {params} |")
    lines += ["", "## Parameters", "", "Each agent declares them (`aemadm_arena.agents.parameters(name)`; "
              "`aemadm-arena list --agent NAME` prints the same).", ""]  # fmt: skip
    for name in agents.names():
        declared = agents.parameters(name)
        rows = table(declared) if declared is not None else []
        if not rows:
            continue
        lines += [f"### `{name}`", "", "| parameter | type | default | what it does |", "|---|---|---|---|"]
        lines += [f"| `{k}` | `{t}` | `{d!r}` | {h} |" for k, t, d, h in rows]
        lines.append("")
    return "\n".join(lines).rstrip("\n") + "\n"


if __name__ == "__main__":
    PATH.write_text(page())
