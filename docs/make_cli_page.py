"""Write docs/cli.md: every subcommand's help, as ``aemadm-arena SUBCOMMAND --help`` prints it.

    python docs/make_cli_page.py

Generated from the argparse parser itself (100 columns wide, whatever the terminal), so the page is the
command line's own word; a test fails when it is stale.
"""

from __future__ import annotations

import os
from pathlib import Path

PATH = Path(__file__).parent / "cli.md"


def page() -> str:
    before = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal: a fixed width, the same page everywhere
    try:
        return _page()
    finally:
        if before is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = before


def _page() -> str:
    from aemadm_arena.cli import _parser

    parser, subcommands = _parser()
    parts = [
        "# Command line",
        "",
        "`aemadm-arena` (also `python -m aemadm_arena`). Every bad argument is answered with the usage line and one "
        "line naming the flag and what is allowed (exit status 2); a failure while something plays, or of the "
        "machine (no space, no permission), is one line naming it (exit status 2); Ctrl-C says what was kept "
        "(exit status 130). This page is generated from the parser (`python docs/make_cli_page.py`).",
        "",
        "```text",
        parser.format_help().rstrip(),
        "```",
    ]
    for name, sub in subcommands.items():
        parts += ["", f"## {name}", "", "```text", sub.format_help().rstrip(), "```"]
    return "\n".join(parts) + "\n"


if __name__ == "__main__":
    PATH.write_text(page())
    print(f"wrote {PATH}")
