"""Sphinx configuration of icaro's documentation site (``make docs`` builds it into build/docs).

The pages are the Markdown files of this folder (myst-parser); the API reference is generated from
the package's docstrings (sphinx.ext.autosummary, recursive over ``icaro``, with autodoc and
napoleon), so a module added to the package gets its page without an edit here. The build runs with
``-W --keep-going``: a warning (a broken cross-reference, a docstring whose markup does not parse,
a page in no toctree) fails it.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # the checkout's icaro, whatever is installed

project = "icaro"
author = "the icaro authors"
copyright = "the icaro authors, BSD-3-Clause"
try:
    from icaro import __version__ as release
except Exception:  # pragma: no cover - the build then fails on the API pages, saying why
    release = "unknown"
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "api/generated/.doctrees"]
templates_path = ["_templates"]

# Markdown: `$...$` maths, ```{directive} blocks, heading anchors for the pages' in-page links
# ([text](#section-title)) down to level 4.
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 4

# The API reference: one page per module of the package (autosummary, recursive), members in
# source order, with their docstrings; NumPy/Google sections read by napoleon.
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "member-order": "bysource", "show-inheritance": True,
                           "ignore-module-all": True}  # a re-exported name documented where it is defined, once
autodoc_typehints = "description"
autodoc_preserve_defaults = True
napoleon_google_docstring = True
napoleon_numpy_docstring = True

html_theme = "alabaster"
html_title = "icaro"
html_static_path: list[str] = []
html_theme_options = {"description": "Dynamics of any closed-chain robot, in three engines, cross-checked",
                      "fixed_sidebar": True}
napoleon_use_ivar = True  # "Attributes:" as fields: a NamedTuple's fields are documented once, not twice

# -- the docstrings' plain-text maths -------------------------------------------------------------
# icaro's docstrings write norms and absolute values as plain text, |r|, max |τ_i|, |h_b|²/m_b;
# reStructuredText reads |...| as a substitution reference (there are none in the package), an
# error per norm. _plain_bars escapes those bars before the docstring is parsed, except inside
# backquotes (``code``, :math:`|x|`, whose LaTeX reads them) and in literal and directive blocks
# (``::`` and ``.. math::`` content), which keep their text as written.

import re  # noqa: E402

_QUOTED = re.compile(r"``.*?``|(:[\w:+-]+:)?`[^`]*`")


def _escape_bars(line: str) -> str:
    out, last = [], 0
    for m in _QUOTED.finditer(line):
        out.append(line[last:m.start()].replace("|", r"\|"))
        out.append(m.group(0))
        last = m.end()
    out.append(line[last:].replace("|", r"\|"))
    return "".join(out)


def _plain_bars(app, what, name, obj, options, lines: list[str]) -> None:
    block = None  # indentation of the line that opened a literal or directive block
    for k, line in enumerate(lines):
        indent = len(line) - len(line.lstrip())
        if block is not None:
            if not line.strip() or indent > block:
                continue
            block = None
        if line.rstrip().endswith("::"):
            block = indent
            if line.lstrip().startswith(".."):
                continue
        lines[k] = _escape_bars(line)
    for k, line in enumerate(lines):  # "name, type: ..." of an Attributes section (napoleon's :ivar:)
        m = _GROUPED.match(line)
        if m:
            lines[k] = m.group(1) + m.group(2).replace(", ", ",\u200b") + ":" + line[m.end():]
    module = _module_of(name)
    if module:
        lines[:] = [_RELATIVE.sub(lambda m: _absolute(m, module), line) for line in lines]


# Attributes listed together, "parent, child: link names.", become ``:ivar parent, child:``, which
# Sphinx reads as a variable "child" of type "parent," (a link to whatever is named so); the names
# are joined by a zero-width space instead, one field that reads as written.
_GROUPED = re.compile(r"(\s*:ivar )([\w, ]+?):")

# A docstring's relative reference means what a relative import would: :mod:`.native` in
# icaro.multibody.pinocchio.constraints is icaro.multibody.pinocchio.native, :func:`.dynamics.f` in
# icaro.paper.forward is icaro.paper.dynamics.f. Sphinx reads a leading dot as "any object whose
# name ends so" (every engine has a ``native``), ambiguous or wrong; _absolute writes the reference
# out in full, from the docstring's own module (its package first, then the module itself, then the
# packages above), the first name that imports; a name that imports nowhere is left as written.
_RELATIVE = re.compile(r"(:[\w:]+:)`(~?)\.([\w.]+)`")


def _module_of(name: str) -> str | None:
    """The module a documented object's dotted name lives in (the longest imported prefix)."""
    import sys

    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        if ".".join(parts[:i]) in sys.modules:
            return ".".join(parts[:i])
    return None


def _absolute(m: re.Match, module: str) -> str:
    import sys

    role, target = m.group(1), m.group(3)
    is_package = hasattr(sys.modules[module], "__path__")
    package = module if is_package else module.rpartition(".")[0]
    bases = [package, module]
    while package.count("."):
        package = package.rpartition(".")[0]
        bases.append(package)
    for base in filter(None, bases):  # a top-level module has no package
        full = f"{base}.{target}"
        if _object(full) is not None:
            return f"{role}`~{full}`"
    return m.group(0)


# -- cross-references -----------------------------------------------------------------------------
# A docstring's relative reference, :mod:`.native` in icaro.multibody.pinocchio.constraints, means the
# sibling module; Sphinx resolves it as any object whose name ends so (every engine has a
# ``native``) and warns that the target is ambiguous. _NearestPython keeps, among several
# matches, those nearest the current module (the longest common package prefix), and among
# equally near ones the shortest name (icaro.InputError, the re-export of icaro.errors.InputError:
# one class). A reference still ambiguous after that is warned about as before.

from sphinx.domains.python import PythonDomain  # noqa: E402


def _object(name: str):
    """The Python object a dotted name documents (None when it does not import)."""
    import importlib

    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except (ImportError, ValueError, TypeError):  # not a module, or not a name one can import
            continue
        try:
            for part in parts[i:]:
                obj = getattr(obj, part)
        except AttributeError:
            return None
        return obj
    return None


class _NearestPython(PythonDomain):
    def find_obj(self, env, modname, classname, name, type, searchmode=0):
        matches = super().find_obj(env, modname, classname, name, type, searchmode)
        if len(matches) < 2:
            return matches
        here = (modname or "").split(".")

        def near(match):
            there = match[0].split(".")
            n = 0
            while n < min(len(here), len(there)) and here[n] == there[n]:
                n += 1
            return n

        best = max(near(m) for m in matches)
        matches = [m for m in matches if near(m) == best]
        if len(matches) > 1 and len({id(_object(m[0])) for m in matches}) == 1 and _object(matches[0][0]) is not None:
            matches = [min(matches, key=lambda m: len(m[0]))]  # one object under several names
        return matches


def setup(app):
    app.add_domain(_NearestPython, override=True)
    app.connect("autodoc-process-docstring", _plain_bars, priority=600)
