"""The reports as a reader gets them: report.html opened in headless Chromium (no console error,
nothing fetched from the network, the 3D robot view draws and playing it changes the picture),
report.pdf rendered page by page (A4 throughout, the page count the content needs).

Chromium is Debian's ``chromium`` package driven by Playwright (never a browser download);
``make browser`` installs it where the machine allows. Without it, or without poppler's
``pdftoppm``, the tests that need them are skipped, saying why.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
ICARO = Path(sys.executable).with_name("icaro")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
A4_PT = (595.276, 841.89)


def _run(args: list[str], out: Path) -> Path:
    proc = subprocess.run([str(ICARO), *args, "--out", str(out)], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    return out


@pytest.fixture(scope="module")
def validation_report(tmp_path_factory):
    """One real run of two cases (one gated, one not), few samples, with its reports."""
    return _run(["validate", "line", "paper_fidelity", "--samples", "120", "--engines", "pinocchio"],
                tmp_path_factory.mktemp("reports") / "validate")


@pytest.fixture(scope="module")
def control_report(tmp_path_factory):
    """A short control study: one case, two controllers, 0.4 s."""
    return _run(["control", "line", "--controllers", "pd,computed_torque_full", "--duration-cap", "0.4",
                 "--step-check", "none", "--jobs", "1"], tmp_path_factory.mktemp("reports") / "control")


@pytest.fixture(scope="module")
def identify_report(tmp_path_factory):
    """The identification study on one period of its exciting motion."""
    return _run(["identify", "--periods", "1"], tmp_path_factory.mktemp("reports") / "identify")


@pytest.fixture(scope="module")
def check_report(tmp_path_factory):
    """``icaro check`` on a mechanism of robots/: the four-bar, one engine, a short motion."""
    urdf = Path(__file__).resolve().parents[1] / "robots" / "four_bar.urdf"
    return _run(["check", str(urdf), "--engines", "pinocchio", "--samples", "61", "--duration", "0.6"],
                tmp_path_factory.mktemp("reports") / "check")


REPORTS = {"validation": ("validation_report", 2), "control": ("control_report", 1), "identify": ("identify_report", 1),
           "check": ("check_report", 1)}
"""Each report's fixture and the number of 3D robot views it carries."""


def _browser(tmp_path):
    if CHROMIUM is None:
        pytest.skip("no chromium on PATH (make browser, or apt-get install chromium, installs it)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="the playwright package is not installed")
    return sync_api, tmp_path / "profile"


def _canvas_signature(canvas) -> tuple[int, str]:
    """(number of pixels unlike the background, a digest of the pixels) of a WebGL canvas, read
    back through a screenshot of the element (WebGL buffers are not kept for toDataURL)."""
    import hashlib
    import io

    import numpy as np
    from PIL import Image

    im = np.asarray(Image.open(io.BytesIO(canvas.screenshot())).convert("RGB"), dtype=int)
    bg = im[2, 2]
    drawn = int((np.abs(im - bg).sum(axis=2) > 60).sum())
    return drawn, hashlib.sha256(im.tobytes()).hexdigest()


@pytest.mark.parametrize("report", list(REPORTS))
def test_html_loads_offline_and_the_robot_moves(report, request, tmp_path):
    sync_api, profile = _browser(tmp_path)
    fixture, views_expected = REPORTS[report]
    html = request.getfixturevalue(fixture) / "report.html"
    with sync_api.sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(str(profile), executable_path=CHROMIUM, headless=True,
                                                    args=CHROMIUM_ARGS, viewport={"width": 1200, "height": 900})
        try:
            page = ctx.new_page()
            errors, fetched = [], []
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("request", lambda r: fetched.append(r.url) if not r.url.startswith(("file:", "data:", "blob:")) else None)
            page.goto(html.as_uri(), wait_until="load", timeout=120_000)
            assert page.locator(".robot-view").count() == views_expected
            assert page.locator("nav.toc a").count() >= 3  # a table of contents
            # the plots and 3D views are drawn as the reader scrolls to them: each, brought into view in
            # turn, draws (one by one: a fast scroll past a plot while the page is busy drawing another
            # may leave it for when the reader comes back to it, which is the lazy drawing's design)
            n_plots = page.locator(".plot").count()
            assert n_plots >= 2
            for selector, n in ((".plot", n_plots), (".robot-view", views_expected)):
                for i in range(n):
                    element = page.locator(selector).nth(i)
                    element.scroll_into_view_if_needed()
                    element.locator(".main-svg").first.wait_for(state="attached", timeout=60_000)
            assert errors == [], errors
            assert fetched == [], fetched
            first = page.locator(".robot-view").first
            first.scroll_into_view_if_needed()
            page.wait_for_timeout(500)
            canvas = first.locator("canvas").first  # the WebGL scene only, not the slider
            drawn0, sig0 = _canvas_signature(canvas)
            assert drawn0 > 500, "the 3D view is blank"
            # play: the frames advance, the figure moves
            first.locator("g.updatemenu-button").first.click()
            page.wait_for_timeout(2500)
            drawn1, sig1 = _canvas_signature(canvas)
            assert drawn1 > 500 and sig1 != sig0, "playing the animation did not change the view"
            assert errors == [], errors
        finally:
            ctx.close()


@pytest.mark.parametrize("report", ["control", "identify", "check"])
def test_study_pdfs_are_a4_with_their_verdicts(report, request):
    pypdf = pytest.importorskip("pypdf")
    reader = pypdf.PdfReader(str(request.getfixturevalue(REPORTS[report][0]) / "report.pdf"))
    sizes = {(round(float(p.mediabox.width), 1), round(float(p.mediabox.height), 1)) for p in reader.pages}
    assert sizes == {(round(A4_PT[0], 1), round(A4_PT[1], 1))}
    first = reader.pages[0].extract_text()
    assert "Contents" in first and ("holds" in first or "within 3 σ" in first or "passed" in first.lower()), first[:400]


def test_validation_pdf_is_a4_throughout(validation_report, tmp_path):
    pypdf = pytest.importorskip("pypdf")
    reader = pypdf.PdfReader(str(validation_report / "report.pdf"))
    sizes = {(round(float(p.mediabox.width), 1), round(float(p.mediabox.height), 1)) for p in reader.pages}
    assert sizes == {(round(A4_PT[0], 1), round(A4_PT[1], 1))}
    # the title page, the findings, the engines, two cases of six figures (two a page), the method
    assert 8 <= len(reader.pages) <= 14, len(reader.pages)
    first = reader.pages[0].extract_text()
    assert "PASSED" in first and "Contents" in first
    text = "".join(p.extract_text() for p in reader.pages)
    for heading in ("Multibody engines", "Case line", "Case paper_fidelity", "Method and notation"):
        assert heading in text, heading
    assert "tau_" not in text and "[um]" not in text  # one notation, typeset
    if shutil.which("pdftoppm") is None:
        pytest.skip("no pdftoppm (apt-get install poppler-utils) to render the pages")
    subprocess.run(["pdftoppm", "-r", "20", "-png", str(validation_report / "report.pdf"), str(tmp_path / "p")],
                   check=True, timeout=120)
    pages = sorted(tmp_path.glob("p-*.png"))
    assert len(pages) == len(reader.pages)
    from PIL import Image

    for png in pages:
        w, h = Image.open(png).size
        assert abs(h / w - A4_PT[1] / A4_PT[0]) < 0.01, png.name
