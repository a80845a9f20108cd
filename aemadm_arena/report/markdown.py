"""The reports' markdown as HTML: the subset the package writes (headings, paragraphs, quotes, pipe
tables, bullet lists, bold, inline code, links and images), every character of the text escaped first."""

from __future__ import annotations

import html
import re

__all__ = ["to_html"]

#: a link or image target the pages keep: a relative path or an http(s) address, nothing with another scheme
_SAFE_URL = re.compile(r"(https?://[^\s\"'<>]+|[\w.][\w./#%-]*)")


def _url(target: str) -> str:
    return target if _SAFE_URL.fullmatch(target) else "#"


_INLINE = [
    (
        re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)"),
        lambda m: f'<img src="{_url(m[2])}" alt="{m[1]}" style="max-width:100%">',
    ),
    (re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)"), lambda m: f'<a href="{_url(m[2])}">{m[1]}</a>'),
    (re.compile(r"`([^`]+)`"), lambda m: f"<code>{m[1]}</code>"),
    (re.compile(r"\*\*([^*]+)\*\*"), lambda m: f"<strong>{m[1]}</strong>"),
]


def _inline(text: str) -> str:
    out = html.escape(text, quote=True)
    for pattern, replacement in _INLINE:
        out = pattern.sub(replacement, out)
    return out


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(lines: list[str]) -> str:
    head, rows = _cells(lines[0]), [_cells(line) for line in lines[2:]]
    out = ['<div class="scroll"><table>', "<thead><tr>" + "".join(f'<th scope="col">{_inline(c)}</th>' for c in head)]
    out.append("</tr></thead><tbody>")
    for row in rows:
        out.append("<tr>" + "".join(f'<td class="label">{_inline(c)}</td>' for c in row) + "</tr>")
    out.append("</tbody></table></div>")
    return "\n".join(out)


def to_html(markdown: str) -> str:
    """``markdown`` (the package's reports) as an HTML fragment."""
    blocks: list[str] = []
    lines = markdown.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("#"):
            level = min(len(line) - len(line.lstrip("#")), 6)
            blocks.append(f"<h{level}>{_inline(line[level:].strip())}</h{level}>")
            i += 1
        elif line.startswith(">"):
            quoted = []
            while i < len(lines) and lines[i].startswith(">"):
                quoted.append(lines[i][1:].strip())
                i += 1
            blocks.append(f"<blockquote><p>{_inline(' '.join(quoted))}</p></blockquote>")
        elif line.lstrip().startswith("|"):
            j = i
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                j += 1
            blocks.append(_table(lines[i:j]))
            i = j
        elif line.lstrip().startswith(("- ", "* ")):
            items = []
            while i < len(lines) and lines[i].strip():
                if lines[i].lstrip().startswith(("- ", "* ")):
                    items.append(lines[i].lstrip()[2:])
                elif items:
                    items[-1] += " " + lines[i].strip()
                i += 1
            blocks.append("<ul>" + "".join(f"<li>{_inline(item)}</li>" for item in items) + "</ul>")
        else:
            paragraph = []
            while i < len(lines) and lines[i].strip() and not lines[i].lstrip().startswith(("|", "#", ">", "- ", "* ")):
                paragraph.append(lines[i].strip())
                i += 1
            blocks.append(f"<p>{_inline(' '.join(paragraph))}</p>")
    return "\n".join(blocks)
