"""icaro._document: one list of blocks rendered as HTML and as a typeset A4 PDF, and the one
notation (typeset) the reports share."""

from __future__ import annotations

import numpy as np
import pytest

from icaro._document import Document, Heading, Para, Plot, Table, Verdicts, esc, render_html, render_pdf, typeset, verdict
from icaro._report import Figure


def test_typeset_turns_the_code_notation_into_one_typeset_notation():
    assert typeset("tau_V share") == "τ<sub>V</sub> share"
    assert typeset("max|tau_M,i|") == "max|τ<sub>M,i</sub>|"
    assert typeset("eps < 1 %; eps' <= 18 %; tau ~ M qdd") == "ε &lt; 1 %; ε′ ≤ 18 %; τ ≈ M q̈"
    assert typeset("[S^T J_c^T][tau_a; lambda] = tau_tree") == "[Sᵀ J<sub>c</sub>ᵀ][τ<sub>a</sub>; λ] = τ<sub>tree</sub>"
    assert typeset("dev [um]; 3.4 um") == "dev (µm); 3.4 µm"
    assert typeset("native fwd (um), us/sample") == "native fwd (µm), µs/sample"
    assert typeset("let us/them, bus/stop") == "let us/them, bus/stop"  # only a unit before the slash
    assert typeset("a_max 1.4 m/s^2, omega_n") == "a<sub>max</sub> 1.4 m/s², ω<sub>n</sub>"
    assert typeset("x < y & z") == "x &lt; y &amp; z"  # escaped first
    assert typeset("paper_fidelity, fast_circle") == "paper_fidelity, fast_circle"  # names untouched


def _doc() -> Document:
    fig = Figure(figsize=(8, 4))
    fig.add_subplot().plot(np.arange(5), np.arange(5) ** 2)
    d = Document("A report", subtitle="made by a test")
    d.add(Verdicts([f"Gate: {verdict(True)}", f"Other: {verdict(False)}"]),
          Table(["case", "ε (%)"], [["a", "1.0"], ["b", "2.0"]], cell_class=lambda r, k: "fail" if (r, k) == (1, 1) else None),
          Heading("First", 1), Para("τ<sub>1</sub> in N"), Heading("Sub", 2), Plot(fig, esc("a <figure>")),
          Heading("Second", 1), Para("end", small=True))
    return d


def test_html_has_results_first_then_the_contents():
    page = render_html(_doc())
    assert page.index("PASSED") < page.index("<table") < page.index("nav class='toc'") < page.index("<h2 id='first'>")
    assert "<h2 id='first'>1 First</h2>" in page and "<h3 id='sub'>1.1 Sub</h3>" in page
    assert "<td class='fail'>2.0</td>" in page and "span class='fail'" in page
    assert "data:image/png;base64," in page and "a &lt;figure&gt;" in page
    assert page.count("Plotly") > 10  # plotly.js inline once, whatever the blocks


def test_pdf_is_a4_with_a_real_table_and_the_contents(tmp_path):
    pypdf = pytest.importorskip("pypdf")
    render_pdf(_doc(), tmp_path / "r.pdf")
    reader = pypdf.PdfReader(str(tmp_path / "r.pdf"))
    assert {(round(float(p.mediabox.width)), round(float(p.mediabox.height))) for p in reader.pages} == {(595, 842)}
    first = reader.pages[0].extract_text()
    assert "PASSED" in first and "Contents" in first and "1 First" in first
    text = "".join(p.extract_text() for p in reader.pages)
    assert "ε (%)" in text and "τ" in text  # Unicode symbols typeset in the embedded DejaVu Sans
    assert [o.title for o in reader.outline if not isinstance(o, list)][:2] == ["1 First", "2 Second"]


def test_a_table_of_text_escapes_every_cell_and_marks_up_its_header():
    t = Table.of_text(["tau_V (N)", "a<b"], [["x & y", 1.5]], header_markup=typeset, caption="c")
    assert list(t.header) == ["τ<sub>V</sub> (N)", "a&lt;b"]
    assert [list(r) for r in t.rows] == [["x &amp; y", "1.5"]]
    assert t.caption == "c"
    assert list(Table.of_text(["a<b"], []).header) == ["a&lt;b"]  # esc by default
