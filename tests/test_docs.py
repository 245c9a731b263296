"""The documentation site's configuration (docs/conf.py; ``make docs`` builds the site and ``make test``
runs it): a warning fails the build (a broken link between pages, a docstring whose markup does not
parse), shown on a small project with the same configuration; the configuration's two fixes of the
tool's readings (the docstrings' plain-text bars, their relative references) do what they say and
no more; and every page of docs/ is in the site."""

from __future__ import annotations

import importlib
import re
import runpy
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("sphinx")
pytest.importorskip("myst_parser")

ROOT = Path(__file__).resolve().parent.parent
CONF = runpy.run_path(str(ROOT / "docs" / "conf.py"))


def _build(tmp_path: Path, page: str, module: str) -> subprocess.CompletedProcess:
    """A small site with docs/conf.py's configuration: an index, one Markdown page, one module's API
    page; built as ``make docs`` builds (-E -W --keep-going)."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "conf.py").write_text(textwrap.dedent(f"""
        import runpy, sys
        sys.path.insert(0, {str(tmp_path)!r})
        globals().update({{k: v for k, v in runpy.run_path({str(ROOT / "docs" / "conf.py")!r}).items()
                          if not k.startswith("__")}})
        """), encoding="utf-8")
    (src / "index.md").write_text("# Home\n\n```{toctree}\npage\napi\n```\n", encoding="utf-8")
    (src / "page.md").write_text(page, encoding="utf-8")
    (src / "api.md").write_text("# API\n\n```{eval-rst}\n.. automodule:: sample_module\n```\n", encoding="utf-8")
    (tmp_path / "sample_module.py").write_text(module, encoding="utf-8")
    return subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-E", "-W", "--keep-going", "-q",
                           str(src), str(tmp_path / "html")], capture_output=True, text=True, timeout=300)


GOOD_PAGE = "# A page\n\nBack [home](index.md); a norm |r| in prose.\n"
GOOD_MODULE = '''"""A module: max |r| below 1e-9, :math:`|x|^2`, the sibling :mod:`.other` (none here).

Layout::

    | a | b |
"""


def f(x: float) -> float:
    """|x|, the absolute value (m).

    Args:
        x: a length, m.
    """
    return abs(x)
'''


def test_a_clean_site_builds(tmp_path):
    proc = _build(tmp_path, GOOD_PAGE, GOOD_MODULE)
    assert proc.returncode == 0, proc.stderr
    html = (tmp_path / "html" / "api.html").read_text(encoding="utf-8")
    assert "max |r| below 1e-9" in html  # the bars read as written, not as a substitution


@pytest.mark.parametrize("page, module, warning", [
    (GOOD_PAGE.replace("index.md", "nowhere.md"), GOOD_MODULE, "target not found: 'nowhere.md'"),
    (GOOD_PAGE, GOOD_MODULE.replace("the absolute value", "the ``absolute value"), "Inline literal"),
    (GOOD_PAGE, GOOD_MODULE.replace("    Args:\n", "    Args:\n  x\n"), "unexpected unindent"),
], ids=["broken-link", "broken-docstring", "broken-section"])
def test_a_warning_fails_the_build(tmp_path, page, module, warning):
    proc = _build(tmp_path, page, module)
    assert proc.returncode != 0
    assert warning in proc.stderr, proc.stderr


def test_bars_are_escaped_outside_quotes_and_blocks():
    lines = ["max |r| < tol, :math:`|x|` and ``a|b``", "", "Table::", "", "    | a | b |", "", "after |q|",
             ".. math::", "", "   |y|", "back |z|"]
    CONF["_plain_bars"](None, "function", "icaro.multibody.closed_chain.close", None, {}, lines)
    assert lines[0] == r"max \|r\| < tol, :math:`|x|` and ``a|b``"
    assert lines[4] == "    | a | b |" and lines[9] == "   |y|"
    assert lines[6] == r"after \|q\|" and lines[10] == r"back \|z\|"


def test_relative_references_are_made_absolute():
    """A reference resolves as a relative import would (the package first, then the module), and one
    that imports nowhere is left as written (Sphinx then warns if it is ambiguous)."""
    importlib.import_module("icaro.multibody.pinocchio.constraints")  # autodoc has imported it when it reads it
    lines = [":mod:`.native` and :func:`~.tree.load_tree`, :class:`.nowhere.Thing`"]
    CONF["_plain_bars"](None, "module", "icaro.multibody.pinocchio.constraints", None, {}, lines)
    assert lines == [":mod:`~icaro.multibody.pinocchio.native` and "
                     ":func:`~icaro.multibody.pinocchio.tree.load_tree`, :class:`.nowhere.Thing`"]


def test_grouped_attributes_stay_one_field():
    lines = [":ivar parent, child: link names.", ":ivar axis: unit axis."]
    CONF["_plain_bars"](None, "class", "icaro.multibody.description.JointDescription", None, {}, lines)
    assert lines == [":ivar parent,\u200bchild: link names.", ":ivar axis: unit axis."]


def test_every_page_is_in_the_site():
    """docs/index.md's one toctree lists its pages and then globs the rest (a page another change adds
    is in the site without an edit, listed once); a page outside it would be a warning of the build."""
    index = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    assert index.count("```{toctree}") == 1 and ":glob:\n" in index and "\n*\napi/index\n```" in index
    for page in ("check", "closed-chains", "model", "validation", "engines", "identification", "control",
                 "codegen", "performance", "cli", "parameters", "api/index"):
        assert (ROOT / "docs" / f"{page}.md").is_file() and f"\n{page}\n" in index
    # the glob's own page: listed by name, the glob would match nothing, and an empty glob is a warning
    assert (ROOT / "docs" / "api-map.md").is_file() and "\napi-map\n" not in index


def test_the_readme_stays_short_and_maps_the_docs():
    """Issue 27, item 9: a README of about 300 lines at most, opening with any closed-chain robot, whose
    map links every page of the site it names (a page that moves or goes is a broken link here)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 320, "README.md over about 300 lines: move the detail to a page of docs/"
    assert "any closed-chain robot" in text.split("\n## ")[0]
    links = re.findall(r"\]\(((?:docs|robots)/[\w./-]+\.md)\)", text)
    assert links and all((ROOT / link).is_file() for link in links), [x for x in links if not (ROOT / x).is_file()]
