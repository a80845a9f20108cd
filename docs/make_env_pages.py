"""Write docs/envs/*.md from the envs' docstrings (their docs pages). ``--check`` fails if one is stale.

python docs/make_env_pages.py [--check]
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

PAGES = {
    "migration.md": ("aemadm_arena.envs.migration", "Migration-v0"),
    "tank_arena.md": ("aemadm_arena.envs.tank_arena_v0", "tank_arena_v0"),
    "tank_arena_v1.md": ("aemadm_arena.envs.tank_arena_v1", "tank_arena_v1"),
    "tank_duel.md": ("aemadm_arena.envs.tank_duel", "TankDuel-v0 and TankDuel-v1"),
    "wmr_servo.md": ("aemadm_arena.envs.wmr.env", "WMRServo-v0 and WMRServoReal-v0"),
}
HERE = Path(__file__).parent / "envs"


_LITERAL = re.compile(r"(?<!`)``(?!`)(.+?)(?<!`)``(?!`)")
_ROLE = re.compile(r":(?:mod|class|func|meth|attr|data|obj|exc):`~?([^`]+)`")


def markdown(doc: str) -> str:
    """reST inline markup of a docstring as Markdown: ``x`` and :role:`x` become `x`."""
    return _ROLE.sub(r"`\1`", _LITERAL.sub(r"`\1`", doc))


def page(module: str, title: str) -> str:
    doc = markdown(importlib.import_module(module).__doc__ or "")
    banner = f"<!-- made by docs/make_env_pages.py from {module}'s docstring; edit that instead -->"
    return f"{banner}\n# {title}\n\n{doc.strip()}\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    stale = []
    for name, (module, title) in PAGES.items():
        text, path = page(module, title), HERE / name
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
        else:
            path.parent.mkdir(exist_ok=True)
            path.write_text(text)
    if stale:
        print(f"stale env pages: {stale}; run python docs/make_env_pages.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
