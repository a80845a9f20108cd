"""mkdocs hooks of the documentation site (mkdocs.yml: hooks)."""

from __future__ import annotations

import re
from typing import Any

# The docstrings are reStructuredText-flavoured: ``name`` renders as code in markdown too, but a Sphinx role
# in front of it (:func:`name`) would show as text. The API page drops the role and keeps the code.
_ROLE = re.compile(r":(?:func|class|mod|data|meth|attr|exc|obj):(?=<code>)")


def on_page_content(html: str, **_: Any) -> str:
    return _ROLE.sub("", html)
