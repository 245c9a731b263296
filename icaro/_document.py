"""A report as a list of blocks, rendered twice: a self-contained HTML page and a typeset A4 PDF.

The same blocks make both files, so the HTML and the PDF say the same things in the same order:

- :class:`Heading` (numbered into the table of contents of both), :class:`Para` (a paragraph of
  markup), :class:`Table` (header and rows of markup, cells coloured by class: pass, fail,
  ungated), :class:`Plot` (a matplotlib figure: an interactive plotly fragment in the HTML when
  given one, the figure itself in the PDF), :class:`Verdicts` (the coloured verdict lines a
  report opens with).
- Markup is the small subset both renderers read: ``<b> <i> <sub> <sup> <br/>``, ``<code>``,
  ``<a href='#id'>`` and ``<span class='pass|fail|ungated'>``; text is escaped with :func:`esc`.
  Symbols are Unicode (ε, τ, µm, kg m²), typeset in DejaVu Sans (the font matplotlib ships) in
  the PDF.

Why reportlab for the PDF: its platypus layer flows paragraphs, real tables (with coloured cells,
repeated headers, page breaks) and images over A4 pages with a table of contents and bookmarks,
which matplotlib's PdfPages (one drawn figure per page) cannot do; it is a long-lived, widely used
toolkit (BSD) with no system dependency. Figures go into the PDF as 120 dpi PNG, scaled to the text
width and to at most half a page, so two share a page where they fit.
"""

from __future__ import annotations

import os

import html
import io
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from ._report import CELL_COLORS, CSS, png_bytes
from ._plotly import plotly_script

from matplotlib import get_data_path
from matplotlib.figure import Figure

FIGURE_DPI = 120
"""Resolution of a figure's one raster (the PDF's image, the PNG file, the HTML's fallback image)."""

VERDICT_COLORS = {"pass": "#1a7f1a", "fail": "#b00000", "ungated": "#9a6a00"}


def esc(text: object) -> str:
    """Plain text as markup (escapes &, <, >)."""
    return html.escape(str(text), quote=False)


_SUBSCRIPTED = re.compile(r"\b(tau|share|eps)_(\{[^}]*\}|[A-Za-z0-9',]+)")
_GREEK = {"tau": "τ", "eps": "ε", "lambda": "λ", "share": "share"}


def typeset(text: object) -> str:
    """Plain text in the code's ASCII notation as markup in the reports' one notation: ``tau_M,i``
    -> τ<sub>M,i</sub>, ``eps_i`` -> ε<sub>i</sub>, ``lambda`` -> λ, ``S^T`` -> Sᵀ, ``um`` -> µm,
    ``m/s^2`` -> m/s², ``(um)`` -> (µm), ``us/sample`` (step, call) -> µs/sample, ``->`` -> →, ``eps'`` -> ε′, ``<=`` -> ≤, `` ~ `` -> ≈, ``max|x|`` and ``max_t``
    kept readable. Escapes first."""
    s = esc(text)
    s = _SUBSCRIPTED.sub(lambda m: f"{_GREEK[m.group(1)]}<sub>{m.group(2).strip('{}')}</sub>", s)
    s = re.sub(r"\btau\b", "τ", s)
    s = re.sub(r"\b([a-zA-Z])_(max|min|ref|a|t|r|m|i)\b", r"\1<sub>\2</sub>", s)
    s = re.sub(r"\blambda\b", "λ", s)
    s = re.sub(r"\b([A-Za-z])_([a-z])\^T\b", r"\1<sub>\2</sub>ᵀ", s)
    s = re.sub(r"\^T\b", "ᵀ", s)
    s = re.sub(r"(?<=\d) um\b", " µm", s).replace("[um]", "(µm)").replace("(um)", "(µm)").replace(" um ", " µm ")
    s = re.sub(r"\bus/(sample|step|call)\b", r"µs/\1", s)
    s = re.sub(r"\bomega_n\b", "ω<sub>n</sub>", s)
    s = re.sub(r"\bzeta\b", "ζ", s)
    s = re.sub(r"\bK([pd])_i\b", r"K<sub>\1,i</sub>", s)
    s = re.sub(r"\bM_ii\b", "M<sub>ii</sub>", s)
    s = re.sub(r"\bqdd\b", "q̈", s)
    s = re.sub(r"\beps'", "ε′", s)
    s = re.sub(r"\beps\b", "ε", s)
    s = s.replace("&lt;=", "≤").replace("&gt;=", "≥").replace(" ~ ", " ≈ ")
    s = s.replace("^-1", "⁻¹").replace("^2", "²")  # m/s^2, kg m^2 among them
    s = s.replace("-&gt;", "→").replace("max_t", "max<sub>t</sub>")
    return s


def verdict(passed: bool | None, text: str | None = None) -> str:
    """A coloured PASSED / FAILED (or ``text``) span; None: the ungated colour."""
    cls = "ungated" if passed is None else "pass" if passed else "fail"
    return f"<span class='{cls}'><b>{esc(text or ('PASSED' if passed else 'FAILED'))}</b></span>"


@dataclass
class Heading:
    text: str  # markup
    level: int = 1
    anchor: str | None = None


@dataclass
class Para:
    markup: str
    small: bool = False


@dataclass
class Table:
    header: Sequence[str]  # markup
    rows: Sequence[Sequence[str]]  # markup
    cell_class: Callable[[int, int], str | None] | None = None  # (row, column) -> pass / fail / ungated
    caption: str | None = None
    align_left: Sequence[int] = ()  # columns aligned left (text); the rest centred
    col_widths: Sequence[float] | None = None  # PDF: relative widths

    @classmethod
    def of_text(cls, header: Sequence[object], rows: Sequence[Sequence[object]], *,
                header_markup: Callable[[object], str] = esc, **options) -> "Table":
        """A table of plain-text cells (each escaped, :func:`esc`), its header through
        ``header_markup`` (:func:`esc`, or :func:`typeset` for the code's notation); ``options``:
        the other fields."""
        return cls([header_markup(h) for h in header], [[esc(v) for v in r] for r in rows], **options)


@dataclass
class Plot:
    figure: Figure | None  # the PDF's (and the HTML's, without ``html``); None: HTML only
    caption: str  # markup
    html: str | None = None  # the interactive fragment in place of the PNG
    png_name: str | None = None  # also written as figures/<png_name>.png
    _png: bytes | None = field(default=None, repr=False)

    def png(self) -> bytes:
        """The figure rasterised once, at :data:`FIGURE_DPI`."""
        if self._png is None:
            self._png = png_bytes(self.figure, FIGURE_DPI)
        return self._png


def _rasterise(fig: Figure) -> bytes:
    return png_bytes(fig, FIGURE_DPI)


def rasterise(doc: "Document", *, jobs: int | None = None) -> None:
    """Rasterise every figure of ``doc`` once, the figures shared among ``jobs`` worker processes
    (default: the machine's cores, at most 4; one process for fewer than 4 figures). Each worker
    receives a pickled figure and returns its PNG bytes, so the result is the figure's own
    :meth:`Plot.png`; with many figures (a validation report has some 30) this halves the wall time
    on two cores."""
    todo = [b for b in doc.blocks if isinstance(b, Plot) and b.figure is not None and b._png is None]
    jobs = min(4, os.cpu_count() or 1) if jobs is None else jobs
    if jobs < 2 or len(todo) < 4:
        for b in todo:
            b.png()
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: a fresh interpreter per worker (no fork of a process holding the engines' threads)
    with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        for b, png in zip(todo, pool.map(_rasterise, [b.figure for b in todo])):
            b._png = png


def write_document(doc: "Document", folder: str | Path) -> None:
    """``folder``/report.pdf, report.html and, for every figure with a ``png_name``,
    ``folder``/figures/<png_name>.png: each figure rasterised once (:func:`rasterise`)."""
    folder = Path(folder)
    rasterise(doc)
    named = [b for b in doc.blocks if isinstance(b, Plot) and b.png_name and b.figure is not None]
    if named:
        (folder / "figures").mkdir(exist_ok=True)
    for b in named:
        (folder / "figures" / f"{b.png_name}.png").write_bytes(b.png())
    render_pdf(doc, folder / "report.pdf")
    (folder / "report.html").write_text(render_html(doc), encoding="utf-8")


@dataclass
class Verdicts:
    lines: Sequence[str]  # markup, each a verdict sentence


@dataclass
class Raw:
    """HTML-only markup (not in the PDF), e.g. an interactive widget with a PDF counterpart beside it."""
    html: str


Block = Heading | Para | Table | Plot | Verdicts | Raw


@dataclass
class Document:
    title: str
    subtitle: str = ""
    blocks: list[Block] = field(default_factory=list)

    def add(self, *blocks: Block) -> None:
        self.blocks.extend(blocks)


# -- HTML ----------------------------------------------------------------------------------------

_HTML_CSS = CSS + """
span.pass{color:#1a7f1a}span.fail{color:#b00}span.ungated{color:#9a6a00}
nav.toc{background:#f6f8fb;border:1px solid #dde;padding:0.5em 1.2em;margin:1em 0;font-size:0.92em}
nav.toc ol{margin:0.2em 0;padding-left:1.2em;list-style:none}nav.toc a{text-decoration:none}
nav.toc li.sub{display:inline;font-size:0.92em}nav.toc li.sub+li.sub:before{content:" · ";color:#888}
p.small{font-size:0.85em;color:#555}div.verdicts p{font-size:1.08em;margin:0.3em 0}
td.left,th.left{text-align:left}figcaption{margin-top:0.2em}
div.plot,div.robot-view{border:1px solid #e3e6ea;margin-top:0.5em}
"""


def _slug(text: str, used: set[str]) -> str:
    base = re.sub(r"[^a-z0-9]+", "-", re.sub(r"<[^>]+>", "", text).lower()).strip("-") or "section"
    s, k = base, 2
    while s in used:
        s, k = f"{base}-{k}", k + 1
    used.add(s)
    return s


def _anchors(doc: Document) -> dict[int, str]:
    used: set[str] = set()
    out = {}
    for k, b in enumerate(doc.blocks):
        if isinstance(b, Heading):
            out[k] = b.anchor if b.anchor else _slug(b.text, used)
            used.add(out[k])
    return out


def _numbers(doc: Document) -> dict[int, str]:
    """Section numbers "1", "1.2" of the headings of levels 1 and 2."""
    out, n1, n2 = {}, 0, 0
    for k, b in enumerate(doc.blocks):
        if isinstance(b, Heading):
            if b.level == 1:
                n1, n2 = n1 + 1, 0
                out[k] = f"{n1}"
            elif b.level == 2:
                n2 += 1
                out[k] = f"{n1}.{n2}"
    return out


def render_html(doc: Document) -> str:
    """The page: title, verdicts, table of contents, then the blocks (plotly.js inline once)."""
    anchors, numbers = _anchors(doc), _numbers(doc)
    toc, body = [], []
    for k, b in enumerate(doc.blocks):
        if isinstance(b, Heading):
            num = numbers.get(k)
            label = f"{num} {b.text}" if num else b.text
            if b.level <= 2:
                toc.append((b.level, anchors[k], label))
            body.append(f"<h{b.level + 1} id='{anchors[k]}'>{label}</h{b.level + 1}>")
        elif isinstance(b, Para):
            body.append(f"<p class='small'>{b.markup}</p>" if b.small else f"<p>{b.markup}</p>")
        elif isinstance(b, Verdicts):
            body.append("<div class='verdicts'>" + "".join(f"<p>{x}</p>" for x in b.lines) + "</div>")
        elif isinstance(b, Table):
            body.append(_html_table(b))
        elif isinstance(b, Plot):
            if b.html is not None:
                inner = b.html
            else:
                import base64

                png = b.png()
                inner = f"<img alt='{esc(re.sub('<[^>]+>', '', b.caption))}' src='data:image/png;base64," \
                        f"{base64.b64encode(png).decode('ascii')}'>"
            body.append(f"<figure>{inner}<figcaption>{b.caption}</figcaption></figure>")
        elif isinstance(b, Raw):
            body.append(b.html)
    # the table of contents goes after the first verdicts and the first table (results first)
    nav = ["<nav class='toc'><b>Contents</b><ol>"]
    open_sub = False
    for level, a, label in toc:
        if level == 1:
            if open_sub:
                nav.append("</ol></li>")
                open_sub = False
            nav.append(f"<li><a href='#{a}'>{label}</a>")
            nav.append("<ol>")
            open_sub = True
        else:
            nav.append(f"<li class='sub'><a href='#{a}'>{label}</a></li>")
    if open_sub:
        nav.append("</ol></li>")
    nav.append("</ol></nav>")
    nav_html = re.sub(r"<ol></ol>", "", "".join(nav))
    head = f"<h1>{esc(doc.title)}</h1>" + (f"<p class='small'>{doc.subtitle}</p>" if doc.subtitle else "")
    first_h = next((k for k, x in enumerate(body) if x.startswith("<h2")), len(body))
    html_doc = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
                f"<meta name='viewport' content='width=device-width'><title>{esc(doc.title)}</title>"
                f"<style>{_HTML_CSS}</style>{plotly_script()}</head><body>\n" + head
                + "\n".join(body[:first_h]) + nav_html + "\n".join(body[first_h:]) + "\n</body></html>\n")
    return html_doc


def _html_table(t: Table) -> str:
    out = ["<table><tr>" + "".join(f"<th{' class=left' if k in t.align_left else ''}>{h}</th>"
                                     for k, h in enumerate(t.header)) + "</tr>"]
    for r, row in enumerate(t.rows):
        cells = []
        for c, v in enumerate(row):
            cls = [x for x in ((t.cell_class(r, c) if t.cell_class else None), "left" if c in t.align_left else None) if x]
            cells.append(f"<td class='{' '.join(cls)}'>{v}</td>" if cls else f"<td>{v}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    if t.caption:
        out.append(f"<p class='small'>{t.caption}</p>")
    return "\n".join(out)


# -- PDF -----------------------------------------------------------------------------------------

_FONTS_READY = False


def _fonts() -> None:
    """DejaVu Sans (matplotlib's own copy) as the PDF's font family: it has ε, τ, µ, ², ±, ≤."""
    global _FONTS_READY
    if _FONTS_READY:
        return
    from reportlab.lib.fonts import addMapping
    from reportlab.pdfbase import pdfmetrics
    from reportlab.pdfbase.ttfonts import TTFont

    ttf = Path(get_data_path()) / "fonts" / "ttf"
    for name, file in (("DejaVu", "DejaVuSans.ttf"), ("DejaVu-Bold", "DejaVuSans-Bold.ttf"),
                       ("DejaVu-Oblique", "DejaVuSans-Oblique.ttf"), ("DejaVu-BoldOblique", "DejaVuSans-BoldOblique.ttf"),
                       ("DejaVuMono", "DejaVuSansMono.ttf")):
        pdfmetrics.registerFont(TTFont(name, str(ttf / file)))
    addMapping("DejaVu", 0, 0, "DejaVu")
    addMapping("DejaVu", 1, 0, "DejaVu-Bold")
    addMapping("DejaVu", 0, 1, "DejaVu-Oblique")
    addMapping("DejaVu", 1, 1, "DejaVu-BoldOblique")
    _FONTS_READY = True


def _pdf_markup(markup: str) -> str:
    """The shared markup as reportlab's paragraph markup."""
    s = markup
    for cls, colour in VERDICT_COLORS.items():
        s = re.sub(rf"<span class='{cls}'>(.*?)</span>", rf"<font color='{colour}'>\1</font>", s, flags=re.S)
    s = re.sub(r"<span[^>]*>(.*?)</span>", r"\1", s, flags=re.S)
    s = s.replace("<code>", "<font face='DejaVuMono'>").replace("</code>", "</font>")
    s = s.replace("<sup>", "<super>").replace("</sup>", "</super>").replace("<br>", "<br/>")
    s = re.sub(r"<a href='#([^']*)'>", r"<a href='#\1' color='#1f4e99'>", s)
    s = re.sub(r"<a href='(http[^']*)'>", r"<a href='\1' color='#1f4e99'>", s)
    return s


def render_pdf(doc: Document, path: str | Path) -> None:
    """The A4 PDF: a title page with the verdicts and the contents, then the blocks (tables as
    tables, figures two a page where they fit), page numbers in the footer."""
    _fonts()
    from reportlab import rl_config
    from reportlab.lib import colors
    from reportlab.lib.enums import TA_CENTER
    from reportlab.lib.pagesizes import A4
    from reportlab.lib.styles import ParagraphStyle
    from reportlab.lib.units import mm
    from reportlab.platypus import (Image, KeepTogether, PageBreak, Paragraph, Spacer, Table as RLTable,
                                    TableStyle)
    from reportlab.platypus.doctemplate import BaseDocTemplate, PageTemplate
    from reportlab.platypus.frames import Frame
    from reportlab.platypus.tableofcontents import TableOfContents

    base = ParagraphStyle("base", fontName="DejaVu", fontSize=9.2, leading=12.4, spaceAfter=4)
    small = ParagraphStyle("small", parent=base, fontSize=7.8, leading=10, textColor=colors.HexColor("#444444"))
    title = ParagraphStyle("title", parent=base, fontName="DejaVu-Bold", fontSize=19, leading=24, spaceAfter=10)
    sub = ParagraphStyle("sub", parent=base, fontSize=9, textColor=colors.HexColor("#444444"), spaceAfter=14)
    verdict_style = ParagraphStyle("verdict", parent=base, fontSize=11, leading=15, spaceAfter=6)
    h = {1: ParagraphStyle("h1", parent=base, fontName="DejaVu-Bold", fontSize=13.5, leading=17, spaceBefore=10,
                           spaceAfter=6, keepWithNext=1),
         2: ParagraphStyle("h2", parent=base, fontName="DejaVu-Bold", fontSize=11, leading=14, spaceBefore=8,
                           spaceAfter=4, keepWithNext=1),
         3: ParagraphStyle("h3", parent=base, fontName="DejaVu-Bold", fontSize=9.5, leading=12.5, spaceBefore=6,
                           spaceAfter=3, keepWithNext=1)}
    cell = ParagraphStyle("cell", parent=base, fontSize=7.4, leading=9, spaceAfter=0, alignment=TA_CENTER)
    cell_left = ParagraphStyle("cell_left", parent=cell, alignment=0)
    head_cell = ParagraphStyle("head_cell", parent=cell, fontName="DejaVu-Bold")
    caption = ParagraphStyle("caption", parent=small, spaceBefore=2, spaceAfter=10)

    margin = 17 * mm
    width, height = A4
    text_w, text_h = width - 2 * margin, height - 2 * margin - 8 * mm

    class _Doc(BaseDocTemplate):
        def afterFlowable(self, flowable):  # noqa: N802 (reportlab's name)
            level = getattr(flowable, "_toc_level", None)
            if level is not None:
                key = flowable._toc_key
                self.canv.bookmarkPage(key)
                self.canv.addOutlineEntry(re.sub("<[^>]+>", "", flowable.getPlainText()), key, level=level - 1,
                                          closed=level > 1)
                self.notify("TOCEntry", (level - 1, flowable.getPlainText(), self.page, key))

    def footer(canvas, d):
        canvas.saveState()
        canvas.setFont("DejaVu", 7.5)
        canvas.setFillColor(colors.HexColor("#666666"))
        canvas.drawString(margin, 10 * mm, doc.title)
        canvas.drawRightString(width - margin, 10 * mm, f"page {d.page}")
        canvas.restoreState()

    rl_config.useA85 = 0  # binary image streams: ASCII85 would cost seconds a figure and a quarter more bytes
    pdf = _Doc(str(path), pagesize=A4, leftMargin=margin, rightMargin=margin, topMargin=margin,
               bottomMargin=margin, title=doc.title, author="icaro")
    frame = Frame(margin, margin + 4 * mm, text_w, text_h, id="body", leftPadding=0, rightPadding=0,
                  topPadding=0, bottomPadding=0)
    pdf.addPageTemplates([PageTemplate(id="page", frames=[frame], onPage=footer)])

    toc = TableOfContents()
    toc.levelStyles = [ParagraphStyle("toc1", parent=base, fontSize=9.5, leftIndent=0, leading=13),
                       ParagraphStyle("toc2", parent=base, fontSize=8.5, leftIndent=14, leading=11)]
    anchors, numbers = _anchors(doc), _numbers(doc)
    story: list = [Paragraph(esc(doc.title), title)]
    if doc.subtitle:
        story.append(Paragraph(_pdf_markup(doc.subtitle), sub))
    first_heading = next((k for k, b in enumerate(doc.blocks) if isinstance(b, Heading)), len(doc.blocks))
    toc_placed = False

    def place_toc():
        story.extend([Spacer(1, 8), Paragraph("<b>Contents</b>", base), toc, PageBreak()])

    pending_heading: int | None = None
    for k, b in enumerate(doc.blocks):
        if k == first_heading and not toc_placed:
            place_toc()
            toc_placed = True
        if isinstance(b, Heading):
            num = numbers.get(k)
            label = f"{num} {b.text}" if num else b.text
            p = Paragraph(f"<a name='{anchors[k]}'/>" + _pdf_markup(label), h[min(b.level, 3)])
            if b.level <= 2:
                p._toc_level, p._toc_key = b.level, anchors[k]
            story.append(p)
            pending_heading = len(story) - 1  # a figure right after it keeps it on its page
        elif isinstance(b, Para):
            story.append(Paragraph(_pdf_markup(b.markup), small if b.small else base))
        elif isinstance(b, Verdicts):
            story.extend(Paragraph(_pdf_markup(x), verdict_style) for x in b.lines)
        elif isinstance(b, Table):
            ncol = len(b.header)
            data = [[Paragraph(_pdf_markup(x), head_cell) for x in b.header]]
            for row in b.rows:
                data.append([Paragraph(_pdf_markup(v), cell_left if c in b.align_left else cell)
                             for c, v in enumerate(row)])
            if b.col_widths:
                tot = float(sum(b.col_widths))
                widths = [text_w * w / tot for w in b.col_widths]
            else:
                def chars(x: str) -> int:
                    return len(re.sub("<[^>]+>", "", str(x)))

                # a column as wide as its widest cell (capped), its header allowed two or three lines
                lens = [max([chars(r[c]) for r in b.rows] + [max(chars(b.header[c]) / 2.5,
                                                                  max(map(len, str(b.header[c]).split() or [""])), 3)])
                        for c in range(ncol)]
                lens = [min(x, 45) + 2 for x in lens]
                tot = float(sum(lens))
                widths = [text_w * x / tot for x in lens]
            style = [("GRID", (0, 0), (-1, -1), 0.4, colors.HexColor("#b0b0b0")),
                     ("BACKGROUND", (0, 0), (-1, 0), colors.HexColor(CELL_COLORS["head"])),
                     ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
                     ("TOPPADDING", (0, 0), (-1, -1), 2), ("BOTTOMPADDING", (0, 0), (-1, -1), 2),
                     ("LEFTPADDING", (0, 0), (-1, -1), 3), ("RIGHTPADDING", (0, 0), (-1, -1), 3)]
            if b.cell_class:
                for r in range(len(b.rows)):
                    for c in range(ncol):
                        cls = b.cell_class(r, c)
                        if cls in CELL_COLORS:
                            style.append(("BACKGROUND", (c, r + 1), (c, r + 1), colors.HexColor(CELL_COLORS[cls])))
            t = RLTable(data, colWidths=widths, repeatRows=1, hAlign="LEFT")
            t.setStyle(TableStyle(style))
            story.append(Spacer(1, 3))
            story.append(t)
            if b.caption:
                story.append(Paragraph(_pdf_markup(b.caption), caption))
            else:
                story.append(Spacer(1, 8))
        elif isinstance(b, Plot) and b.figure is not None:
            png = b.png()
            w_in, h_in = b.figure.get_size_inches()
            w = text_w
            hh = w * h_in / w_in
            limit = text_h / 2 - 30  # two a page, with their captions
            if hh > limit:
                w, hh = w * limit / hh, limit
            img = Image(io.BytesIO(png), width=w, height=hh)
            group = [img, Paragraph(_pdf_markup(b.caption), caption)]
            if pending_heading is not None and pending_heading == len(story) - 1:
                group.insert(0, story.pop())
            story.append(KeepTogether(group))
    if not toc_placed:
        place_toc()
    pdf.multiBuild(story)
