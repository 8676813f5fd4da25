"""A tiny document model rendered to Markdown and to self-contained HTML.

The paper report is built once as a list of blocks and written in both formats, so the
two can never disagree. HTML embeds the figures as base64 data, so it opens offline.
"""

from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Figure", "Heading", "Paragraph", "Table", "to_html", "to_markdown"]


@dataclass(frozen=True)
class Heading:
    text: str
    level: int = 2


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Figure:
    file: str
    caption: str


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


Block = Heading | Paragraph | Figure | Table


def to_markdown(blocks: list[Block]) -> str:
    """Markdown with relative image links."""
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            out.append(f"{'#' * b.level} {b.text}\n")
        elif isinstance(b, Paragraph):
            out.append(f"{b.text}\n")
        elif isinstance(b, Figure):
            out.append(f"![{b.file}]({b.file})\n\n*{b.caption}*\n")
        else:
            out.append("| " + " | ".join(b.header) + " |")
            out.append("|" + "---|" * len(b.header))
            out.extend("| " + " | ".join(c.replace("|", "\\|") for c in row) + " |"
                       for row in b.rows)
            out.append("")
    return "\n".join(out) + "\n"


_CSS = """
body { font-family: system-ui, sans-serif; max-width: 72rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.45; color: #222; }
img { max-width: 100%; border: 1px solid #ddd; }
figure { margin: 1.5rem 0; }
figcaption { font-style: italic; color: #444; }
table { border-collapse: collapse; font-size: 0.9rem; }
th, td { border: 1px solid #bbb; padding: 0.3rem 0.5rem; vertical-align: top; }
th { background: #f0f0f0; }
code { background: #f4f4f4; padding: 0 0.2rem; }
"""


_EMPHASIS = re.compile(r"\*([^*\s][^*]*?)\*")


def _inline(text: str) -> str:
    """Escape, then render `code` spans and *emphasis* (the inline markup the report
    uses; a lone asterisk, as in Pa*s, stays as it is)."""
    parts = html.escape(text).split("`")
    return "".join(f"<code>{p}</code>" if i % 2 else _EMPHASIS.sub(r"<em>\1</em>", p)
                   for i, p in enumerate(parts))


def to_html(blocks: list[Block], title: str, directory: Path) -> str:
    """One self-contained HTML page; figures are read from ``directory`` and embedded."""
    body: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            body.append(f"<h{b.level}>{_inline(b.text)}</h{b.level}>")
        elif isinstance(b, Paragraph):
            body.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Figure):
            data = base64.b64encode((directory / b.file).read_bytes()).decode()
            body.append(f'<figure><img alt="{html.escape(b.file)}" '
                        f'src="data:image/png;base64,{data}"><figcaption>'
                        f"{_inline(b.caption)}</figcaption></figure>")
        else:
            head = "".join(f"<th>{_inline(h)}</th>" for h in b.header)
            rows = "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>"
                           for row in b.rows)
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head>\n<body>\n"
            + "\n".join(body) + "\n</body></html>\n")
