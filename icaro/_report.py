"""Pieces every icaro report shares: PNG bytes of a figure, the HTML pages' style sheet and the
table cells' colours (:mod:`icaro._document` builds the pages), a monospace text table for the
terminal. Matplotlib without pyplot (no global state).
"""

from __future__ import annotations

import io
import string
from typing import Sequence

import matplotlib

matplotlib.use("Agg")  # before anything imports pyplot: no display, fast raster

from matplotlib.figure import Figure  # noqa: E402

PNG_DPI = 80


def png_bytes(fig: Figure, dpi: int = PNG_DPI) -> bytes:
    """The figure as PNG bytes (for a file and for a base64 ``<img>`` in a self-contained page)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


CELL_COLORS = {"head": "#dde4ee", "pass": "#d9f2d9", "fail": "#f8d7d7", "ungated": "#fff2cc"}
"""Table cell backgrounds of the HTML style sheet, for the PDF tables too: header, pass, fail, ungated."""

CSS = string.Template("""
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1150px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:0.85em;margin:1em 0}
th,td{border:1px solid #bbb;padding:4px 8px;text-align:center}th{background:$head}
td.pass{background:$pass}td.fail{background:$fail}td.ungated{background:$ungated}
figure{margin:1em 0}figure img{max-width:100%}figcaption{font-size:0.85em;color:#555}
code{background:#f3f3f3;padding:0 3px}
""").substitute(CELL_COLORS)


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
