"""``report.html``: the whole report on one self-contained page (figures embedded as
base64 PNG, inline style, no script, nothing fetched from anywhere), the verdict first,
then the tables and the figures, sized for a laptop screen."""
from __future__ import annotations

import base64
from html import escape
from pathlib import Path
from typing import Any

from .report import heading, result_sentences
from .tables import Table

_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 0 auto; max-width: 66rem;
       padding: 1rem 1.5rem 3rem; color: #1d1d1f; line-height: 1.45; }
h1 { font-size: 1.6rem; margin-bottom: 0.2rem; }
h2 { font-size: 1.2rem; margin-top: 2rem; border-bottom: 1px solid #ddd; padding-bottom: 0.2rem; }
.what { color: #555; margin-top: 0; }
.verdict { background: #f3f6fa; border-left: 4px solid #2f6db5; padding: 0.6rem 1rem; }
.verdict p { margin: 0.3rem 0; }
.verdict p.note { color: #8a4b00; }
table { border-collapse: collapse; margin: 0.5rem 0; font-size: 0.92rem; }
th, td { border: 1px solid #d0d0d0; padding: 0.25rem 0.6rem; text-align: right; }
th { background: #f5f5f5; }
td:first-child, th:first-child { text-align: left; }
.note-under { color: #555; font-size: 0.88rem; max-width: 60rem; }
figure { margin: 1.2rem 0 2rem; }
figure img { max-width: 100%; height: auto; display: block; border: 1px solid #eee; }
figcaption { color: #333; font-size: 0.9rem; max-width: 60rem; margin-top: 0.4rem; }
"""


def _table(table: Table) -> str:
    head = "".join(f"<th>{escape(cell)}</th>" for cell in table.header)
    body = "".join("<tr>" + "".join(f"<td>{escape(cell)}</td>" for cell in row) + "</tr>" for row in table.rows)
    note = f'<p class="note-under">{escape(table.note)}</p>' if table.note else ""
    return f"<h2>{escape(table.title)}</h2>\n<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>{note}"


def _figure(figure: Any) -> str:
    data = base64.b64encode(Path(figure.path).read_bytes()).decode("ascii")
    return (f'<figure><img alt="{escape(figure.title)}" src="data:image/png;base64,{data}">'
            f"<figcaption><strong>{escape(figure.title)}.</strong> {escape(figure.caption)}</figcaption></figure>")


def html_page(summary: dict[str, Any], tables: list[Table], figures: list[Any]) -> str:
    title, line = heading(summary)
    verdict, *notes = result_sentences(summary)
    result = f"<p><strong>Result.</strong> {escape(verdict)}</p>" + "".join(
        f'<p class="note">{escape(note)}</p>' for note in notes)
    parts = ["<!doctype html>", '<html lang="en"><head><meta charset="utf-8">',
             '<meta name="viewport" content="width=device-width, initial-scale=1">',
             f"<title>{escape(title)}: pi2kcca report</title><style>{_STYLE}</style></head><body>",
             f"<h1>{escape(title)}</h1>", f'<p class="what">{escape(line)}</p>',
             f'<section class="verdict">{result}</section>']
    parts += [_table(table) for table in tables]
    parts += ["<h2>Figures</h2>"] + [_figure(figure) for figure in figures]
    parts += ["</body></html>"]
    return "\n".join(parts) + "\n"
