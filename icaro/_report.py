"""Pieces every icaro report shares: PNG bytes of a figure, a wrapped text page for a PDF, the
HTML page's style sheet and shell, a base64 figure. Matplotlib without pyplot (no global state).
"""

from __future__ import annotations

import base64
import html
import io
import string
import textwrap
from typing import Callable, Sequence

import matplotlib

matplotlib.use("Agg")  # before anything imports pyplot: no display, fast raster

from matplotlib.figure import Figure  # noqa: E402

PNG_DPI = 80


def png_bytes(fig: Figure, dpi: int = PNG_DPI) -> bytes:
    """The figure as PNG bytes (for a file and for a base64 ``<img>`` in a self-contained page)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def text_page(title: str, blocks: Sequence[tuple[str, Sequence[str]]], *, size=(11.69, 8.27)) -> Figure:
    """A text page for the PDF: a title, then (heading, paragraphs) blocks, wrapped."""
    fig = Figure(figsize=size)
    fig.text(0.05, 0.95, title, fontsize=14, weight="bold", va="top")
    y = 0.90
    for head, paragraphs in blocks:
        fig.text(0.05, y, head, fontsize=9, weight="bold", va="top")
        y -= 0.026
        for body in paragraphs:
            for line in textwrap.wrap(body, 160, subsequent_indent="    "):
                fig.text(0.07, y, line, fontsize=7.2, va="top", family="monospace")
                y -= 0.019
        y -= 0.012
    return fig


CELL_COLORS = {"head": "#dde4ee", "pass": "#d9f2d9", "fail": "#f8d7d7", "ungated": "#fff2cc"}
"""Table cell backgrounds of the HTML style sheet, for the PDF tables too: header, pass, fail, ungated."""

CSS = string.Template("""
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1150px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:0.85em;margin:1em 0}
th,td{border:1px solid #bbb;padding:4px 8px;text-align:center}th{background:$head}
td.pass{background:$pass}td.fail{background:$fail}td.ungated{background:$ungated}
table.find td{text-align:left;vertical-align:top;width:50%}
figure{margin:1em 0}figure img{max-width:100%}figcaption{font-size:0.85em;color:#555}
.verdict-pass{color:#1a7f1a;font-weight:bold}.verdict-fail{color:#b00;font-weight:bold}
code{background:#f3f3f3;padding:0 3px}
""").substitute(CELL_COLORS)




def html_page(title: str, body: str) -> str:
    """A self-contained HTML document: ``title``, the shared style sheet, ``body`` (already markup)."""
    return ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>\n{body}\n</body></html>\n")


def img_figure(png: bytes, caption: str, alt: str = "") -> str:
    """A ``<figure>`` embedding ``png`` as base64 (no file, no network) with its caption."""
    b64 = base64.b64encode(png).decode("ascii")
    return (f"<figure><img alt='{html.escape(alt or caption)}' src='data:image/png;base64,{b64}'>"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def text_table(header: Sequence[str], rows: Sequence[Sequence[str]], *, right_from: int | None = None) -> list[str]:
    """A table as lines of monospace text: columns padded to their widest cell, a rule under the
    header; the columns from ``right_from`` on are right-aligned (numbers)."""
    table = [list(map(str, header))] + [list(map(str, r)) for r in rows]
    widths = [max(len(r[k]) for r in table) for k in range(len(header))]

    def cell(k: int, v: str, w: int) -> str:
        return v.rjust(w) if right_from is not None and k >= right_from else v.ljust(w)

    lines = ["  ".join(cell(k, v, w) for k, (v, w) in enumerate(zip(r, widths))).rstrip() for r in table]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return lines


def html_table(header: Sequence[str], rows: Sequence[Sequence[str]], *, cls: str = "",
               cell_class: Callable[[Sequence[str], int], str | None] | None = None) -> str:
    """A ``<table>`` of escaped text cells; ``cell_class(row, column)`` may give a cell its CSS class."""
    e = html.escape
    out = [f"<table class='{e(cls)}'><tr>" if cls else "<table><tr>"]
    out[0] += "".join(f"<th>{e(str(h))}</th>" for h in header) + "</tr>"
    for r in rows:
        cells = []
        for k, v in enumerate(r):
            c = cell_class(r, k) if cell_class is not None else None
            cells.append(f"<td class='{e(c)}'>{e(str(v))}</td>" if c else f"<td>{e(str(v))}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)
